# How far the recorder has written the flight: the step protocol's back-pressure.
# Published by the recorder on coquad/record_progress every few states and when it is idle;
# in lockstep the sim does not run more than sim.record_window_steps ahead of it.
# header.stamp: stamp of the newest state written (sim time); header.frame_id: "".
std_msgs/Header header

# [-] step of the newest coquad/state message written to the record.
uint64 step

# [-] messages written so far, every topic.
uint64 messages
