# The seed paper's pitch cases (Section 4: pitch rate 1, 3, 5 rad/s, v = 50 m/s) as the F-16 can fly
# them: a 7 g pull-up from 200 m/s, about 0.5 rad/s at its onset and 0.3 rad/s sustained (q = g (n - 1)
# / V for a pull-up through the horizontal). Larger pitch rates are beyond any aircraft at these loads.
name: paper_pullup
aircraft: f16
initial: {altitude_m: 3048, airspeed_m_s: 200, heading_deg: 0}
settle_s: 1.0
duration_s: 8.0
commands:
  - {t_s: 1.0, label: "pull-up, 7 g", load_factor_g: 7.0}
  - {t_s: 4.0, label: "push over to level", pitch_deg: 0}
