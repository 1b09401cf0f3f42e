# Low-rate (a few Hz) summary of the simulation for dashboards and health checks.
# Per-bearing arrays are indexed like bearing_names.

std_msgs/Header header            # stamp: simulated time the summary refers to

float64 spool_speed               # rad/s, current rotor spin speed
float64 spool_speed_rpm           # rev/min, the same speed for display
float64 simulated_time            # s, simulated time since the state was (re)started
float64 real_time_factor          # simulated seconds per wall-clock second over the last status period (1.0 = real time)

uint64 steps_total                # internal integration steps since start
uint32 newton_iterations_max      # most Newton-Raphson iterations of any step in the last status period
float64 newton_iterations_mean    # mean Newton-Raphson iterations per step in the last status period
uint64 solver_failures            # steps that did not converge even after step halving, since start
uint64 late_steps                 # steps computed more than one publish period after their due tick, since start (a step of simulated time t is due at the tick after t; ordinary timer jitter, under a period, is not counted)
uint64 dropped_steps              # steps skipped to catch up with the clock, since start (a gap in first_sample_index)
uint32 state_resets               # times the state was reset (clock jumped back, solver diverged), since start

bool inputs_stale                 # true if twist or spool speed input is older than the stale timeout
string message                    # human-readable note on the latest event ("" when nothing to report)

string[] bearing_names            # bearing names, same order as in BearingDisplacement
float64[] bearing_rms             # m, RMS radial journal displacement over the last status period
float64[] once_per_rev_amplitude  # m, amplitude of the 1x (synchronous) component of journal x
float64[] once_per_rev_phase      # rad, phase of the 1x component of journal x relative to the shaft angle
