"""rotor_vib: real-time nonlinear FE vibration of an aero-engine rotor in maneuvering flight.

Sub-packages: ``model`` (rotor definition, elements, assembly, nonlinear supports, maneuver loads),
``solver`` (time integration), ``formats`` (bag files, CDR, batches as ROS messages), ``analysis``
(spectra, orbits, reports), ``flight`` (JSBSim flights), ``ros`` (the executables that spin a
node). Only ``ros`` imports rclpy (tested): everything else runs, and writes and reads bags,
without it.
"""

__version__ = '0.1.0'
