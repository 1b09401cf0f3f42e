"""The rotor model: definition (YAML), finite elements, assembly.

No ROS here.
"""
