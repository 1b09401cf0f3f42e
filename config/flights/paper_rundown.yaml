# The seed paper's run-down cases (Section 4: 45000 rpm run down in 0.5, 1 and 1.5 s, also during a roll)
# as the F-16's F100 does them: at full throttle (N2 100 %, 45000 rpm) the throttle is chopped to idle,
# and the spool runs down to idle N2 (53 %, 23850 rpm: an engine in flight does not stop) in about
# 1.1 s, through the rotor's second critical speed (26523 rpm); then the same during a 1.5 rad/s roll.
name: paper_rundown
aircraft: f16
initial: {altitude_m: 3048, airspeed_m_s: 180, heading_deg: 0}
settle_s: 1.0
duration_s: 14.0
commands:
  - {t_s: 0.0, label: full throttle, throttle: 1.0}
  - {t_s: 4.0, label: throttle chop, throttle: 0.0}
  - {t_s: 7.0, label: full throttle again, throttle: 1.0}
  - {t_s: 10.5, label: "roll 1.5 rad/s, throttle chop", roll_rate_rad_s: 1.5, throttle: 0.0}
