# State of the rigid system (agents + payload) at its centre of mass.
# header.stamp: sim time of this state; header.frame_id: "ned" (world frame).
std_msgs/Header header

# [-] lockstep step index (counts control periods since the start; answered by every command).
uint64 step

# [m] position of the system CG in the world NED frame (x north, y east, z down).
float64[3] position_ned_m
# [m/s] velocity of the system CG in the world NED frame.
float64[3] velocity_ned_m_s
# [rad] ZYX Euler angles body FRD -> NED: roll phi, pitch theta, yaw psi.
float64[3] euler_rad
# [rad/s] Euler angle rates: phi_dot, theta_dot, psi_dot.
float64[3] euler_rate_rad_s
# [rad/s] body angular rates p, q, r in the body FRD frame.
float64[3] body_rate_frd_rad_s
