"""Unit factors for the edges (configuration, messages, plots); inside, everything is SI.

Multiply to convert into SI, divide to convert out of it: ``speed_rad_s = speed_rpm *
RAD_S_PER_RPM``, ``length_mm = length_m / MM``.
"""

import math

MM = 1e-3  # m per mm
RAD_S_PER_RPM = 2.0 * math.pi / 60.0  # rad/s per rev/min
RPM_PER_RAD_S = 1.0 / RAD_S_PER_RPM  # rev/min per rad/s
