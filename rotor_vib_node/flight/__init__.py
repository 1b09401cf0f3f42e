"""Flight-simulator side (no ROS).

JSBSim flights from maneuver scripts, and the conversion of what JSBSim computes
(forward-right-down body axes, feet) to what the node takes (REP-103, SI).
"""
