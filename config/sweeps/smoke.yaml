# A small sweep that finishes in well under two minutes here: 6 short cases.
name: smoke
base_scenario: ../scenarios/steady_20000_roll_1.yaml
duration_s: 0.06
transient_s: 0.03
outputs: summary
sampling: grid
axes:
  speed_rpm: [15000, 20000, 27000]
  roll_rate_rad_s: [1.0, 5.0]
