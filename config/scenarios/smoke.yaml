# A short run for trying things out: 20 ms at 20000 rpm with a 1 rad/s roll, v = 50 m/s.
name: smoke
rotor: ../gas_generator.yaml
duration_s: 0.02
time_step_s: 1.0e-5
output_sample_rate_hz: 25000
speed_profile_rpm: [[0.0, 20000]]
maneuver:
  model: consistent
  profile:
    - {t_s: 0.0, angular_velocity_rad_s: [1.0, 0.0, 0.0], velocity_m_s: [50.0, 0.0, 0.0]}
