"""The estimate degraded through the whole graph (--sensing mocap, lockstep): every position
source lost, the controller node holds and then engages its failsafe (its own /diagnostics),
the verdict names it. The missions flown on the estimate are in-process:
test_estimation_missions.py.
"""

import numpy as np
import pytest

from coquad_testing.graph_run import launch
from coquad_tools.evaluation import read_statuses
from coquad_tools.recording import read_run

pytestmark = pytest.mark.graph
SHORT = ("--scenario", "setpoint", "--set", "guidance:setpoint_xy_ned_m=[2.0, 1.0]")


def test_every_position_source_lost_degrades_within_half_a_second(ros_domain, tmp_path):
    """Every mocap body lost at 3 s (at altitude) for good: the estimate is degraded (NaN
    position) within 0.5 s, the controller holds its last command and then engages its
    failsafe (``hold_timeout_s``), and the verdict names it (exit 7)."""
    sim = "sim:sensing.mocap."
    lost_at = 3.0
    r = launch(tmp_path / "lost", ros_domain, *SHORT, "--duration", "5", "--no-report",
               "--sensing", "mocap", "--set", f"{sim}outage_agent=-1",
               "--set", f"{sim}outage_start_s={lost_at}", "--set", f"{sim}outage_duration_s=100")
    f = read_run(r.out)
    te = f.tracking_error
    est = f.estimate
    degraded_at = float(est.t_s[~np.isfinite(est["position_ned_m"][:, 0])][0])
    failsafe_at = float(te.t_s[te["degraded"] > 0][0])
    statuses = read_statuses(r.out / "run.mcap", "estimator")
    reported = next(s[0] for s in statuses if s[3].get("degraded") is True)
    engaged = next((s[0] for s in read_statuses(r.out / "run.mcap", "controller")
                    if s[2].startswith("failsafe")), None)
    print(f"every source lost at {lost_at:g} s: estimate degraded at {degraded_at:.3f} s, "
          f"reported at {reported:.3f} s, controller holding from {failsafe_at:.3f} s, "
          f"failsafe from {engaged} s; exit {r.code}: {r.verdict['summary']}")
    assert np.isfinite(est["position_ned_m"][est.t_s < lost_at]).all(), "degraded too early"
    assert lost_at < degraded_at <= lost_at + 0.5
    assert reported <= lost_at + 0.5
    assert failsafe_at <= degraded_at + 0.01
    assert engaged is not None and engaged > failsafe_at, "the controller never engaged"
    assert r.code == 7 and any(f.get("source") == "controller" for f in r.verdict["findings"])
