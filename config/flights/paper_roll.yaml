# The seed paper's steady-roll cases (Section 4: roll at 1, 3 and 5 rad/s, v = 50 m/s) as the F-16 can
# fly them: a steady 1 rad/s roll, then full aileron, which JSBSim's F-16 flight-control system turns
# into about 2.3 rad/s (peak 2.7). 3 and 5 rad/s are beyond the aircraft; v is about 206 m/s (true).
name: paper_roll
aircraft: f16
initial: {altitude_m: 3048, airspeed_m_s: 180, heading_deg: 0}
settle_s: 1.0
duration_s: 9.0
commands:
  - {t_s: 1.0, label: "steady roll, 1 rad/s", roll_rate_rad_s: 1.0}
  - {t_s: 4.5, label: full aileron roll, aileron: 1.0}
  - {t_s: 7.5, label: wings level, bank_deg: 0}
