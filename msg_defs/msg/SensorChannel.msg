# One channel of a SensorBatch as its own message, for viewers that plot one array of a message
# (Foxglove's Plot: /rotor/view/sensor/<channel>.samples[:] against the index is the batch's
# waveform). Written beside rotor/sensors (rotor-vib simulate, rotor_vib_foxglove); the samples
# are the same as in the batch.

std_msgs/Header header        # stamp: time of sample 0; frame_id: rotor frame
string name                   # channel name, e.g. "acc_left_y"
string unit                   # "m/s^2", "m", "V", "rad/s"
string kind                   # "accelerometer", "probe", "keyphasor", "tach"
float64 sample_period         # s, 1 / sensor rate
uint64 first_sample_index     # global index of sample 0 (as in SensorBatch)
float64[] samples             # this channel's samples, in time order
