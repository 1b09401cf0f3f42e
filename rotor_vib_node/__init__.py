"""rotor_vib: real-time nonlinear finite-element vibration of an aero-engine rotor in maneuvering flight.

Sub-packages: ``model`` (rotor definition, elements, assembly, nonlinear supports, maneuver loads),
``solver`` (time integration), ``ros`` (the rclpy adapter: node, conversions), ``analysis``.
Only ``ros`` imports rclpy.
"""

__version__ = "0.1.0"
