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
