"""The rclpy adapter: the node, message conversions and QoS.

The only part of the package that imports rclpy.
"""

# what the node logs when its simulation is prepared and it steps (ros/node.py); ros/flight_session
# waits for it before it starts a flight
STARTED_LOG = 'started: rotor '
