# One batch of consecutive samples of every virtual sensor channel (casing accelerometers,
# proximity probes, keyphasor, tach), as a data-acquisition system records them.
#
# Timing as in BearingDisplacement: sample k (k = 0 .. n_samples-1) was taken at
#   header.stamp + k * sample_period
# and has the global index first_sample_index + k (sensor-rate samples since the start); a jump
# between (first_sample_index + n_samples) of one message and first_sample_index of the next is
# a gap.
#
# Layout: row-major [sample][channel]: channel c at sample k is samples[k * len(channel_names) + c].
# Units per channel: m/s^2 (accelerometer, after its resonance, noise, range and ADC), m (probe:
# the gap's change toward the probe, shaft relative to its mount), V (keyphasor), rad/s (tach).
# The sensor configuration (sensitivities, resonances, noise, ADC, positions) is in the bag's
# custom_data ("sensors_yaml") and in the node's parameters.

std_msgs/Header header        # stamp: time of sample 0; frame_id: rotor frame (directions)
float64 sample_period         # s, 1 / sensor rate (e.g. 1 / 25600)
uint64 first_sample_index     # global index of sample 0 (for gap detection)
uint32 n_samples              # number of samples in this batch

string[] channel_names        # e.g. ["acc_left_y", "prox_left_x", "keyphasor", "speed"]
string[] units                # one per channel: "m/s^2", "m", "V", "rad/s"
string[] kinds                # one per channel: "accelerometer", "probe", "keyphasor", "tach"
float64[] samples             # [sample][channel]
