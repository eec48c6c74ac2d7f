# Lockstep sensor manifest of one control step (coquad/sensor_step), published by the sim after
# every sensor message of that step (sensing profile not ideal). The estimator fuses step k once
# it holds every message announced here: its output does not depend on arrival order.
# header.stamp: sim time t_k of the step; header.frame_id: "ned".
std_msgs/Header header

# [-] lockstep step index k.
uint64 step

# Relative names of the sensor topics published at this step (e.g. "agent_1/imu").
string[] topics
# [-] number of messages published on each of those topics at this step.
uint32[] counts
