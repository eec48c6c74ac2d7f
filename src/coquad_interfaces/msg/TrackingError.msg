# Tracking errors X - X_d of the controller (eq. 34), for logging.
# header.stamp: stamp of the SystemState they were computed from (sim time);
# header.frame_id: "" (no spatial frame: errors of Euler angles and of NED z).
std_msgs/Header header

# [-] step index of the SystemState they were computed from.
uint64 step

# [rad] Euler angle errors phi - phi_d, theta - theta_d, psi - psi_d (psi wrapped to [-pi, pi)).
float64[3] euler_error_rad
# [rad/s] Euler rate errors.
float64[3] euler_rate_error_rad_s
# [m] z error z - z_d, world NED (down positive).
float64 z_error_m
# [m/s] z rate error, world NED.
float64 z_rate_error_m_s
# True while the controller holds its last good command or commands the failsafe.
bool degraded
