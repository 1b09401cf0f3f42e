# The amplitude spectrum of one channel over its latest samples (Hann window, single-sided peak
# amplitude in the channel's unit), for viewers: Foxglove's Plot draws amplitude[:] against
# frequency[:] (a message path x axis). Written beside the samples it was computed from.

std_msgs/Header header        # stamp: time of the window's last sample; frame_id: rotor frame
string name                   # channel name, e.g. "acc_left_y"
string unit                   # unit of amplitude (the channel's)
float64 window_s              # s, length of the analysed window
float64[] frequency           # Hz, bin frequencies (0 .. Nyquist)
float64[] amplitude           # peak amplitude per bin, the channel's unit
