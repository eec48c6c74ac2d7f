"""``--sensing ideal|mocap|outdoor|odometry``: what the controller flies on.

``ideal`` (the default, the paper's missions): the sim publishes ``coquad/state``, no
estimator. ``mocap`` / ``outdoor`` / ``odometry``: the sim publishes every agent's sensors
(odometry: each agent's own autopilot estimate, ``agent_j/odometry``, what the PX4 bridge
publishes for a real vehicle) and the truth on ``coquad/ground_truth``; the ``estimator`` node
publishes ``coquad/state``. The profile is passed to both nodes as parameters
(``sim:sensing.profile``, ``estimator:profile``; the live view's topics too,
``viz:sensing``), so the run's launch_params.yaml and run.json
say what was flown.
"""

from __future__ import annotations

import argparse

from coquad_ros.graph import SENSING_PROFILES

OWNED = (("sim", "sensing.profile"), ("estimator", "profile"), ("viz", "sensing"))


def add_option(p: argparse.ArgumentParser) -> None:
    # None: not given (a --profile's, else ideal)
    p.add_argument("--sensing", choices=SENSING_PROFILES, default=None,
                   help="ideal (the default): fly on the sim's true state; mocap: motion "
                        "capture + IMU per "
                        "agent, fused by the estimator; outdoor: GNSS + barometer + "
                        "magnetometer + IMU per agent, fused by the estimator; odometry: "
                        "each agent's autopilot estimate (agent_j/odometry, as from the PX4 "
                        "bridges), fused by the estimator")


def owned_set(sets) -> str | None:
    """Why one of ``sets`` (``--set`` items) is refused: it sets what ``--sensing`` owns."""
    for item in sets:
        head = item.partition("=")[0]
        for node, name in OWNED:
            if head in (f"{node}:{name}", f"**:{name}"):
                return f"--set {item!r}: use --sensing (the launcher sets {node}:{name} from it)"
    return None


def profile_sets(profile: str) -> tuple[str, ...]:
    """The ``--set`` items a sensing profile stands for (none for ideal)."""
    if profile == "ideal":
        return ()
    return tuple(f"{node}:{name}={profile}" for node, name in OWNED)
