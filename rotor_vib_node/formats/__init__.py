"""Data formats: rosbag2 MCAP bags written and read, CDR, batches as ``rotor_vib_msgs`` messages.

Message types, but no rclpy (``tests/test_layering.py``): ``rotor-vib simulate``, the benchmarks
and the analysis write and read bags without a ROS context. (Not called ``io``: that would shadow
the standard library's module of the name.)
"""
