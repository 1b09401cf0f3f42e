"""Time integration of the nonlinear rotor model (no ROS here)."""
