# The seed paper's Fig. 9: steady speeds 10000-45000 rpm in 500 rpm steps under a 1 and a 5 rad/s roll at
# v = 50 m/s; 1 s per case, the first 0.6 s discarded. (rotor-vib bifurcation runs the same for one
# maneuver and draws the diagram.)
name: fig9_roll
base_scenario: ../scenarios/steady_20000_roll_1.yaml
duration_s: 1.0
transient_s: 0.6
outputs: summary
sampling: grid
axes:
  speed_rpm: [10000, 10500, 11000, 11500, 12000, 12500, 13000, 13500, 14000, 14500, 15000, 15500, 16000, 16500,
              17000, 17500, 18000, 18500, 19000, 19500, 20000, 20500, 21000, 21500, 22000, 22500, 23000, 23500,
              24000, 24500, 25000, 25500, 26000, 26500, 27000, 27500, 28000, 28500, 29000, 29500, 30000, 30500,
              31000, 31500, 32000, 32500, 33000, 33500, 34000, 34500, 35000, 35500, 36000, 36500, 37000, 37500,
              38000, 38500, 39000, 39500, 40000, 40500, 41000, 41500, 42000, 42500, 43000, 43500, 44000, 44500,
              45000]
  roll_rate_rad_s: [1.0, 5.0]
  velocity_m_s: [50.0]
