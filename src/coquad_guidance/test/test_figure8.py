"""The figure-eight mission's reference (a lemniscate of Gerono) and its distance to the path."""

import math

import numpy as np
import pytest

from coquad_guidance.missions import TRAJECTORY, Mission, MissionParams
from coquad_guidance.missions.figure8 import Figure8Settings, path_distance_m

DT = 0.002


def fly_reference(seconds: float, params: MissionParams | None = None):
    """The reference of a vehicle that follows it exactly; rows t, x, y, vx, vy, ax, ay."""
    m = Mission(params or MissionParams(mission="figure8"))
    m.start(0.0, 0.0, 0.0)
    m.step(DT, 0.0, 0.0, -3.0)          # take-off done: the eight starts at the crossing
    assert m.phase == "figure8" and m.cmd.mode == TRAJECTORY
    rows = []
    for k in range(round(seconds / DT)):
        c = m.step(DT, m.cmd.x_m, m.cmd.y_m, -3.0)
        rows.append((k * DT, c.x_m, c.y_m, c.vx_m_s, c.vy_m_s, c.ax_m_s2, c.ay_m_s2))
    return np.array(rows)


def test_the_reference_is_the_40_by_20_m_lemniscate_through_the_origin():
    r = fly_reference(100.0)
    assert r[:, 1].max() == pytest.approx(20.0, abs=0.01)
    assert r[:, 1].min() == pytest.approx(-20.0, abs=0.01)
    assert r[:, 2].max() == pytest.approx(10.0, abs=0.01)
    assert r[:, 2].min() == pytest.approx(-10.0, abs=0.01)
    # Gerono: x^4 = a^2 (x^2 - y'^2) with x = X / (L/2), y' = Y / (W/2) / 2 ... in unit form:
    # (x / a)^4 = (x / a)^2 - (y / b)^2 for x = a sin t, y = b sin t cos t (a = 20, b = 20)
    u, v = r[:, 1] / 20.0, r[:, 2] / 20.0
    assert np.max(np.abs(u ** 4 - u ** 2 + v ** 2)) < 1e-12


def test_speed_ramps_to_4_m_s_at_the_crossing_and_the_reference_is_consistent():
    r = fly_reference(100.0)
    speed = np.hypot(r[:, 3], r[:, 4])
    assert speed.max() == pytest.approx(4.0, rel=1e-3)
    assert speed.max() <= 4.0 + 1e-9
    # no jump: the speed starts at 0 and changes at most by the ramp (1 m/s^2 at the crossing)
    assert speed[0] < 1e-2 and np.max(np.abs(np.diff(speed))) / DT < 1.0 + 1e-6
    # velocity and acceleration are the derivatives of position and velocity
    for p, v in ((1, 3), (2, 4), (3, 5), (4, 6)):
        d = np.diff(r[:, p]) / DT
        mid = 0.5 * (r[1:, v] + r[:-1, v])
        assert np.max(np.abs(d - mid)) < 2e-3
    # at the lobes' ends the speed is W |f'| theta_d: 20 / sqrt(800) of the crossing's
    ends = np.abs(np.abs(r[:, 1]) - 20.0) < 1e-3
    assert speed[ends][-1] == pytest.approx(4.0 * 20.0 / math.sqrt(800.0), rel=1e-3)


def test_a_centre_away_from_the_start_is_joined_first():
    p = MissionParams(mission="figure8", settings=(("figure8", Figure8Settings((30.0, 0.0))),))
    m = Mission(p)
    m.start(0.0, 0.0, 0.0)
    m.step(DT, 0.0, 0.0, -3.0)
    assert m.phase == "join" and (m.cmd.x_sp_m, m.cmd.y_sp_m) == (30.0, 0.0)
    m.step(DT, 29.9, 0.0, -3.0)
    assert m.phase == "figure8" and m.cmd.x_m == pytest.approx(30.0)


def test_distance_to_the_path():
    s = Figure8Settings()
    th = np.linspace(0.0, 2.0 * math.pi, 997)
    (x, y), (dx, dy), _ = s.point(th)
    assert np.max(path_distance_m(np.column_stack([x, y]), s)) < 1e-9
    # 0.3 m along the normal (away from the crossing, where the normal leaves the curve)
    n = np.column_stack([-dy, dx]) / np.hypot(dx, dy)[:, None]
    far = np.abs(np.sin(2.0 * th)) > 0.5
    off = np.column_stack([x, y])[far] + 0.3 * n[far]
    assert path_distance_m(off, s) == pytest.approx(np.full(far.sum(), 0.3), abs=1e-6)
    assert path_distance_m([[25.0, 0.0]], s)[0] == pytest.approx(5.0, abs=1e-6)  # beyond an end
    # near the crossing: the nearest point may be on the other branch than the nearest sample
    rng = np.random.default_rng(3)
    pts = rng.uniform(-1.0, 1.0, (400, 2))
    dense = np.linspace(0.0, 2.0 * math.pi, 400_000, endpoint=False)
    (cx, cy), _, _ = s.point(dense)
    brute = np.array([np.min(np.hypot(cx - a, cy - b)) for a, b in pts])
    got = path_distance_m(pts, s)
    assert np.all(got <= brute + 1e-12)        # a point of the curve: never beyond the samples'
    assert got == pytest.approx(brute, abs=5e-5)   # and within their spacing (0.3 mm)


def test_settings_are_validated_by_name():
    from coquad_guidance.checks import GuidanceConfigError
    with pytest.raises(GuidanceConfigError, match="figure8.width_m"):
        Figure8Settings(width_m=0.0)
    with pytest.raises(GuidanceConfigError, match="figure8.length_m"):
        MissionParams(settings=(("figure8", Figure8Settings(length_m=500.0)),))
