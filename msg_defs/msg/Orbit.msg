# One disk's (or journal's) orbit over one output batch, for viewers: Foxglove's Plot draws y[:]
# against x[:] (a message path x axis). The same values as in DiskOrbit, one disk per message.

std_msgs/Header header        # stamp: time of sample 0; frame_id: rotor frame
string name                   # disk name, e.g. "disk1"
float64 sample_period         # s, time between consecutive samples
float64[] x                   # m, centre displacement x (REP-103 rotor frame)
float64[] y                   # m, centre displacement y
