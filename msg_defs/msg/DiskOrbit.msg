# One batch of consecutive output samples of the lateral position of every disk.
#
# Timing and gap detection as in BearingDisplacement: sample k was taken at
# header.stamp + k * sample_period and has global index first_sample_index + k.
#
# Layout of x and y: row-major [sample][disk], i.e. the value of disk d at sample k
# is at index k * len(disk_names) + d.

std_msgs/Header header        # stamp: time of sample 0; frame_id: rotor frame
float64 sample_period         # s, time between consecutive samples
uint64 first_sample_index     # global index of sample 0 (for gap detection)
uint32 n_samples              # number of samples in this batch

string[] disk_names           # e.g. ["disk1", "impeller_front"]
uint32[] node_indices         # finite-element node index of each disk (0-based)

float64[] x                   # m, disk centre displacement, x; [sample][disk]
float64[] y                   # m, disk centre displacement, y; [sample][disk]
