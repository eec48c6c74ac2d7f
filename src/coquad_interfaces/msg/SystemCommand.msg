# Wrench the controller asks of the whole rigid system (U_F, U_Mx, U_My, U_Mz of eq. 18).
# header.stamp: stamp of the SystemState this command answers (sim time); frame_id "base_frd".
std_msgs/Header header

# [-] step index of the SystemState this command answers.
uint64 step

# [N] total thrust U_F = U1, along -z of the body FRD frame.
float64 thrust_n
# [N m] moments U_Mx, U_My, U_Mz (= U2, U3, U4) about the CG, body FRD frame.
float64[3] moment_frd_nm
