# Desired states of the tracking controller (eq. 25 and 32, X_d of eq. 34) with feed-forward.
# header.stamp: stamp of the SystemState this reference was computed from (sim time);
# header.frame_id: "ned" (world frame, as z_ned_m).
std_msgs/Header header

# [-] step index of the SystemState this reference was computed from.
uint64 step

# [rad] desired ZYX Euler angles phi_d, theta_d, psi_d (body FRD -> NED).
float64[3] euler_rad
# [rad/s] desired Euler angle rates phi_dot_d, theta_dot_d, psi_dot_d.
float64[3] euler_rate_rad_s
# [rad/s^2] Euler angle acceleration feed-forward.
float64[3] euler_accel_rad_s2

# [m] desired CG z in the world NED frame (down; altitude = -z).
float64 z_ned_m
# [m/s] desired z rate in NED (down positive).
float64 z_rate_ned_m_s
# [m/s^2] desired z acceleration in NED (down positive), feed-forward for U_F.
float64 z_accel_ned_m_s2
