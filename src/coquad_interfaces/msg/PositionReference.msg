# Output of the horizontal and vertical reference generators, for logging and plots.
# header.stamp: stamp of the SystemState it was computed from (sim time); frame_id "ned".
std_msgs/Header header

# [-] step index of the SystemState this reference was computed from.
uint64 step

# [m] reference position of the CG in the world NED frame.
float64[3] position_ned_m
# [m/s] reference velocity in the world NED frame.
float64[3] velocity_ned_m_s
# [m/s^2] reference acceleration in the world NED frame.
float64[3] accel_ned_m_s2
# [m] current mission set-point (goal) in the world NED frame.
float64[3] setpoint_ned_m
# [rad] reference heading (yaw), NED.
float64 yaw_rad
