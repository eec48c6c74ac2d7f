# Command for one agent (eq. 21): thrust and moments in that agent's own FRD frame.
# Published by the allocator on agent_j/cmd, consumed by the plant or a hardware driver.
# header.stamp is the stamp of the SystemState this command answers (sim time);
# header.frame_id is the agent frame, "agent_j".
std_msgs/Header header

# [-] lockstep step index of the SystemState this command answers.
uint64 step

# [N] collective rotor thrust, along -z of the agent frame (>= 0).
float64 thrust_n
# [N m] moment about x (forward) of the agent frame.
float64 moment_x_nm
# [N m] moment about y (right) of the agent frame.
float64 moment_y_nm
# [N m] moment about z (down) of the agent frame.
float64 moment_z_nm

# True if the allocator clipped this command to the agent's limits.
bool saturated
