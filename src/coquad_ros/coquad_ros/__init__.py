"""coquad_ros: the ROS-side helpers every coquad node shares.

Topic names, QoS profiles (named once), parameter declaration from the pure schemas,
message <-> array conversion and the node entry-point idiom. The pure cores never import
this package; it is the thin layer between them and rclpy.
"""
