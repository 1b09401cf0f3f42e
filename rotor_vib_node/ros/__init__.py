"""The rclpy adapter: the node, message conversions and QoS.

The only part of the package that imports rclpy.
"""
