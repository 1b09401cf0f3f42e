# One batch of consecutive output samples of every bearing of the rotor.
#
# Timing: sample k of this batch (k = 0 .. n_samples-1) was taken at
#   header.stamp + k * sample_period
# and has the global index first_sample_index + k. The global index counts output
# samples since the simulation (re)started; a subscriber detects lost or skipped
# samples as a jump between (first_sample_index + n_samples) of one message and
# first_sample_index of the next.
#
# Layout of the per-bearing arrays: row-major [sample][bearing], i.e. the value of
# bearing b at sample k is at index k * len(bearing_names) + b.
#
# Frame: positions are in the rotor frame named by header.frame_id (z along the spin
# axis pointing forward, y up, x = y cross z pointing left); see the package README
# for its fixed relation to base_link (REP-103).

std_msgs/Header header        # stamp: time of sample 0; frame_id: rotor frame
float64 sample_period         # s, time between consecutive samples
uint64 first_sample_index     # global index of sample 0 (for gap detection)
uint32 n_samples              # number of samples in this batch

float64[] spool_speed         # rad/s, rotor spin speed, one per sample
float64[] shaft_angle         # rad, rotor spin angle (integral of speed), wrapped to [0, 2 pi), one per sample

string[] bearing_names        # e.g. ["left", "right"]

float64[] journal_x           # m, shaft journal displacement at the bearing, x; [sample][bearing]
float64[] journal_y           # m, shaft journal displacement at the bearing, y; [sample][bearing]
float64[] ring_x              # m, squeeze-film damper ring (bearing outer race) displacement, x; [sample][bearing]
float64[] ring_y              # m, squeeze-film damper ring (bearing outer race) displacement, y; [sample][bearing]
