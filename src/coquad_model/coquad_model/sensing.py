"""The sensing profiles and their sensor kinds: one table for the sim's sensors, the
estimator, the sensor messages and the graph's contract. Pure."""

from __future__ import annotations

#: the sensor kinds of each profile (``--sensing``, ``sensing.profile``), in the order the sim
#: samples and publishes them; ideal: no sensors, the sim publishes the state itself
PROFILE_KINDS: dict[str, tuple[str, ...]] = {
    "ideal": (),
    "mocap": ("mocap", "imu"),
    "outdoor": ("gnss", "baro", "mag", "imu"),
    "odometry": ("odometry",),
}
SENSING_PROFILES = tuple(PROFILE_KINDS)
#: the profiles the estimator fuses (every one but ideal)
ESTIMATED_PROFILES = tuple(p for p, kinds in PROFILE_KINDS.items() if kinds)

#: [m] (horizontal, altitude) the position a flight can be judged to under each profile, when
#: coarser than the missions' own tolerances: the vehicle flies its estimate, so its true
#: final error is the estimate's. outdoor: the sim's GNSS has 1.0 m horizontal std per axis
#: (``sensor_figures`` gnss.horizontal_std_m; a u-blox NEO-M8 states 2.5 m CEP, 2.0 m with
#: SBAS: UBX-15031086, "Horizontal position accuracy"), which the estimator averages down
#: with the IMU to an estimate some 0.2 m off at a hold; 0.5 m is 2.5 times that. Its altitude
#: comes from the barometer (1.2 Pa, about 0.1 m std: gnss.vertical_std_m 2.0 m is coarser):
#: 0.3 m, 3 std. Profiles not listed (ideal, mocap at 0.5 mm, odometry at 2 cm std) keep the
#: missions' tolerances.
POSITION_ACCURACY_M: dict[str, tuple[float, float]] = {
    "outdoor": (0.5, 0.3),
}
