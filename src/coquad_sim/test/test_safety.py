"""Bad input, watchdog failsafes, lockstep bookkeeping, determinism, config and frames."""

from pathlib import Path

import numpy as np
import pytest

from coquad_model.model import VehicleModel
from coquad_model.params import load_node_parameters
from coquad_model.rotations import (
    enu_flu_quaternion,
    quat_ned_frd_to_enu_flu,
    rotation_from_quat,
)
from coquad_model.sensor_kinds.odometry import odometry_twist
from coquad_model.vehicle import VehicleDescription
from coquad_ros.frames import marker_poses
from coquad_sim.config import SIM_PARAMETERS, NodeConfig, PlantConfig, configs_from_parameters
from coquad_sim.lockstep import Arrival, RealtimeArrivals, StepBarrier
from coquad_sim.plant import Plant
from coquad_sim.watchdog import CommandLimits, CommandWatchdog, hover_commands

CONFIG = Path(__file__).resolve().parents[3] / "src" / "coquad_bringup" / "config" / "coquad.yaml"
MODEL = VehicleModel.from_description(VehicleDescription())
HOVER = hover_commands(MODEL)


def make_watchdog(failsafe="level", timeout_s=0.5):
    return CommandWatchdog(2, CommandLimits.from_model(MODEL), timeout_s, failsafe, HOVER)


# ---------------------------------------------------------------- validation
@pytest.mark.parametrize("cmd", [
    (float("nan"), 0, 0, 0), (5.0, float("inf"), 0, 0), (5.0, 0, -float("inf"), 0),
    (5.0, 0, 0, float("nan")), (-3.0, 0, 0, 0), (1e3, 0, 0, 0), (5.0, 50.0, 0, 0),
    (5.0, 0, 0, 1.0)])
def test_bad_command_rejected_counted_and_state_stays_finite(cmd):
    wd = make_watchdog()
    plant = Plant(MODEL, PlantConfig(initial_position_ned_m=(0, 0, -5.0)))
    assert wd.offer(0, *HOVER[0], now_s=0.0) and wd.offer(1, *HOVER[1], now_s=0.0)
    assert not wd.offer(0, *cmd, now_s=0.004)
    assert wd.rejected == [1, 0] and wd.last_reason[0]
    applied = wd.commands(0.004)
    np.testing.assert_array_equal(applied, HOVER)     # last valid command held
    plant.advance(applied)
    assert np.isfinite(plant.true_state()).all()
    if not np.isfinite(cmd).all():                     # the plant itself refuses it too
        before = plant.true_state()
        with pytest.raises(ValueError, match="agent_commands"):
            plant.advance(np.array([cmd, HOVER[1]], dtype=float))
        np.testing.assert_array_equal(plant.true_state(), before)


def test_valid_range_accepts_the_allocator_limits():
    limits = CommandLimits.from_model(MODEL)
    q = MODEL.vehicle.quad
    assert limits.check(q.thrust_max_n, 0, 0, 0) is None
    assert limits.check(0.0, limits.moment_xy_max_nm, -limits.moment_xy_max_nm,
                        limits.moment_z_max_nm) is None
    assert limits.check(q.thrust_max_n * 1.06, 0, 0, 0) is not None


# ---------------------------------------------------------------- watchdog
@pytest.mark.parametrize("failsafe, expected", [
    ("hold", lambda last: last), ("level", lambda last: HOVER[1]),
    ("motors_off", lambda last: np.zeros(4))])
def test_watchdog_failsafes(failsafe, expected):
    wd = make_watchdog(failsafe, timeout_s=0.5)
    wd.reset(0.0)
    last = np.array([9.0, 0.1, -0.1, 0.01])
    t = 0.0
    while t < 0.5 + 1e-9:                              # both agents command until 0.5 s
        assert wd.offer(0, *HOVER[0], now_s=t) and wd.offer(1, *last, now_s=t)
        np.testing.assert_array_equal(wd.commands(t)[1], last)
        t += 0.004
    t_stop = t - 0.004
    while t - t_stop <= 0.5:                           # agent 2 goes silent: still held
        wd.offer(0, *HOVER[0], now_s=t)
        np.testing.assert_array_equal(wd.commands(t)[1], last)
        assert wd.engaged == [False, False]
        t += 0.004
    wd.offer(0, *HOVER[0], now_s=t)
    out = wd.commands(t)
    assert wd.engaged == [False, True] and wd.changed == [1] and wd.engagements == [0, 1]
    np.testing.assert_array_equal(out[1], expected(last))
    np.testing.assert_array_equal(out[0], HOVER[0])   # the other agent is unaffected
    # invalid commands do not refresh the watchdog
    assert not wd.offer(1, float("nan"), 0, 0, 0, now_s=t)
    wd.commands(t)
    assert wd.engaged[1]
    # a fresh valid command releases it
    wd.offer(1, *HOVER[1], now_s=t + 0.004)
    np.testing.assert_array_equal(wd.commands(t + 0.004)[1], HOVER[1])
    assert wd.engaged == [False, False] and wd.changed == [1]


def test_forced_failsafe_applies_for_one_step_only():
    wd = make_watchdog("motors_off")
    wd.offer(0, *HOVER[0], now_s=0.0)
    wd.offer(1, *HOVER[1], now_s=0.0)
    np.testing.assert_array_equal(wd.commands(0.004, force_failsafe=(1,))[1], np.zeros(4))
    np.testing.assert_array_equal(wd.commands(0.008)[1], HOVER[1])
    assert wd.engaged == [False, False]


def test_level_failsafe_holds_a_hovering_vehicle():
    plant = Plant(MODEL, PlantConfig(initial_position_ned_m=(0, 0, -5.0)))
    wd = make_watchdog("level", timeout_s=0.1)
    for _ in range(250):
        plant.advance(wd.commands(plant.time_s))      # nobody ever commands
    assert wd.engaged == [True, True]
    # motors off until the watchdog fired after 0.1 s (26 steps), then the hover share:
    # no more acceleration, no rotation
    x = plant.true_state()
    np.testing.assert_allclose(x[3:6], [0.0, 0.0, 9.81 * 26 * 0.004], atol=1e-9)
    np.testing.assert_allclose(x[6:], 0.0, atol=1e-9)
    np.testing.assert_allclose(plant.derivative()[3:], 0.0, atol=1e-9)


def test_configure_validates():
    wd = make_watchdog()
    with pytest.raises(ValueError, match="failsafe"):
        wd.configure(0.5, "land")
    with pytest.raises(ValueError, match="watchdog_timeout_s"):
        wd.configure(-1.0, "hold")


# ---------------------------------------------------------------- lockstep bookkeeping
def test_step_barrier():
    b = StepBarrier(3)
    b.begin(5)
    assert b.offer(0, 5) is Arrival.ACCEPTED and not b.complete
    assert b.offer(0, 5) is Arrival.DUPLICATE
    assert b.offer(1, 4) is Arrival.STALE and b.stale == [0, 1, 0]
    assert b.offer(1, 6) is Arrival.FUTURE
    assert b.missing() == (1, 2)
    assert b.offer(1, 5) is Arrival.ACCEPTED
    assert b.time_out() == (2,) and b.timeouts == [0, 0, 1]
    assert b.lost_agents() == (2,)
    b.begin(6)                      # the lost agent is not awaited
    b.offer(0, 6)
    b.offer(1, 6)
    assert b.complete and b.missing() == ()
    b.begin(7)
    assert b.offer(2, 7) is Arrival.ACCEPTED and b.lost_agents() == ()   # it is back
    b.time_out()
    assert b.lost_agents() == (0, 1)
    assert b.offer(0, 6) is Arrival.STALE and b.lost_agents() == (1,)  # answers k-1: back
    b.begin(7)
    b.offer(0, 7)
    b.offer(2, 7)
    b.offer(1, 3)                   # far behind: still lost
    assert b.complete and b.lost_agents() == (1,)
    b.lost[1] = False
    for j in (0, 1):
        b.offer(j, 7)
    assert b.complete
    b.begin(8)
    assert not b.complete and b.missing() == (0, 1, 2)


def test_realtime_arrivals():
    a = RealtimeArrivals(2)
    assert a.offer(0, 0, published_step=0)
    a.tick(0)                                          # agent 2 did not answer step 0
    assert a.missing == [0, 1]
    assert not a.offer(1, 0, published_step=1)         # late: state 1 is already out
    assert a.late == [0, 1]
    a.tick(1)
    assert a.missing == [1, 2]


# ---------------------------------------------------------------- determinism
NOISE = dict(position_std_m=0.01, velocity_std_m_s=0.01, attitude_std_rad=0.001,
             rate_std_rad_s=0.01)


def run(seed, noise=True, n=300):
    """Observed and true states of ``n`` wobbling hover steps in a steady wind with gusts, with
    the state noise of ``NOISE`` or without noise."""
    cfg = PlantConfig(initial_position_ned_m=(0, 0, -5.0), force_ned_n=(0.5, 0.0, 0.0),
                      gust_std_n=1.0, gust_time_constant_s=0.2, seed=seed,
                      **(NOISE if noise else {}))
    plant = Plant(MODEL, cfg)
    observed, true = [], []
    for k in range(n):
        u = HOVER.copy()
        u[:, 1] = 0.01 * np.sin(0.05 * k)
        plant.advance(u)
        observed.append(plant.observed_state())
        true.append(plant.true_state())
    return np.array(observed), np.array(true)


def test_same_seed_gives_the_same_run():
    a, ta = run(7)
    b, tb = run(7)
    c, tc = run(8)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(ta, tb)
    assert np.abs(a - c).max() > 1e-3 and np.abs(ta[-1] - tc[-1]).max() > 1e-4
    # noise is on the published state only: true and observed differ by about its std
    assert 0.001 < np.std(a[:, 0] - run(7, noise=False)[1][:, 0]) < 0.02


def test_disturbance_and_noise_off_by_default():
    plant = Plant(MODEL, PlantConfig(initial_position_ned_m=(0, 0, -5.0)))
    assert not plant.disturbance.enabled and not plant.noise.enabled
    for _ in range(10):
        plant.advance(HOVER)
    np.testing.assert_array_equal(plant.observed_state(), plant.true_state())
    assert plant.external_force_ned_n == (0.0, 0.0, 0.0)


def test_reset_restarts_the_same_run():
    plant = Plant(MODEL, PlantConfig(initial_position_ned_m=(0, 0, -5.0), gust_std_n=1.0,
                                     seed=3))
    first = []
    for _ in range(50):
        plant.advance(HOVER)
        first.append(plant.true_state())
    plant.reset()
    for x in first:
        plant.advance(HOVER)
        np.testing.assert_array_equal(plant.true_state(), x)


# ---------------------------------------------------------------- config
def test_config_file_sim_section_matches_the_schema():
    values = load_node_parameters(CONFIG, "sim")
    for p in SIM_PARAMETERS:
        assert p.name in values, f"config/coquad.yaml sim section lacks {p.name}"
        assert values[p.name] == p.default, p.name
        assert type(values[p.name]) is type(p.default), p.name
    plant, node = configs_from_parameters(values)
    assert plant == PlantConfig() and node == NodeConfig()
    assert plant.substeps == 4


@pytest.mark.parametrize("name, value", [
    ("physics_rate_hz", 1100.0), ("physics_rate_hz", 100.0), ("mode", "fast"),
    ("failsafe", "land"), ("initial_position_ned_m", [0.0, 0.0, 1.0]),
    ("disturbance.gust_std_n", -1.0), ("lockstep_timeout_s", 0.0), ("marker_decimation", 0),
    ("noise.rate_std_rad_s", float("nan")), ("seed", -1)])
def test_bad_parameters_are_refused_by_name(name, value):
    with pytest.raises(ValueError, match=f"^{name}"):
        configs_from_parameters({name: value})


def test_step_refuses_a_fraction_of_the_physics_step():
    plant = Plant(MODEL)
    plant.step(HOVER, 0.004)
    assert plant.time_s == pytest.approx(0.004)
    with pytest.raises(ValueError, match="dt_s"):
        plant.step(HOVER, 0.0015)


# ---------------------------------------------------------------- frames (REP-103)
def test_enu_flu_quaternion_matches_the_model():
    rng = np.random.default_rng(2)
    for _ in range(200):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        a, b = np.array(enu_flu_quaternion(q)), quat_ned_frd_to_enu_flu(q)
        assert np.allclose(a, b, atol=1e-12) or (abs(a[0]) < 1e-9 and np.allclose(a, -b))


def test_odometry_twist_in_flu_child_frame():
    rng = np.random.default_rng(4)
    for _ in range(50):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        v = rng.normal(size=3)
        w = rng.normal(size=3)
        lin, ang = odometry_twist(q, v, w)
        v_frd = rotation_from_quat(q).T @ v
        np.testing.assert_allclose(lin, v_frd * [1, -1, -1], atol=1e-12)
        np.testing.assert_allclose(ang, w * [1, -1, -1])
        # the FLU velocity rotated by the ENU/FLU attitude is the ENU world velocity
        r_enu = rotation_from_quat(np.array(enu_flu_quaternion(q)))
        np.testing.assert_allclose(r_enu @ lin, [v[1], v[0], -v[2]], atol=1e-12)


def test_marker_poses():
    poses = marker_poses(MODEL, np.array([1.0, 2.0, -3.0]), np.array([1.0, 0, 0, 0]))
    assert len(poses) == 1 + MODEL.n_agents
    np.testing.assert_allclose(poses[0][0], [2.0, 1.0, 3.0 + MODEL.mass.cg_structure_m[2]],
                               atol=1e-12)
    np.testing.assert_allclose(poses[1][0][:2], [2.0, 1.5], atol=1e-12)   # agent 1: x = +0.5
    # facing north (NED yaw 0) is ENU yaw +90 deg
    np.testing.assert_allclose(poses[0][1], [1 / np.sqrt(2), 0, 0, 1 / np.sqrt(2)], atol=1e-12)


def test_the_sim_core_refuses_malformed_commands_flying_on_the_last_valid_ones():
    """SimCore as its node and the runner drive it: NaN, infinite and out-of-range agent
    commands offered in flight are not applied, each counted and its reason kept (the status
    the node publishes), and the states stay finite and hovering."""
    from coquad_sim.config import SIM_NODE_PARAMETERS
    from coquad_sim.core import SimCore, SimFacts

    values = {s.name: s.default for s in SIM_NODE_PARAMETERS}
    values["initial_position_ned_m"] = [0.0, 0.0, -5.0]
    core = SimCore(values)
    hover = hover_commands(core.model)
    core.start(0.0)
    bad = [(np.nan, 0.0, 0.0, 0.0), (11.0, np.inf, 0.0, 0.0), (11.0, 0.0, -np.nan, 0.0),
           (1.0e6, 0.0, 0.0, 0.0), (-50.0, 0.0, 0.0, 0.0), (11.0, 0.0, 50.0, 0.0),
           (11.0, 0.0, 0.0, -20.0)]
    for k in range(50):
        now = core.sim_time_s
        for j, row in enumerate(hover):
            assert core.offer(j, *row, now)
        if k < len(bad):
            assert not core.offer(0, *bad[k], now)       # after agent_1's valid one: refused
        core.apply(now)
        out = core.advance()
        assert np.isfinite(out.state).all()
    assert core.rejection(0)[1] == len(bad) and core.rejection(0)[0]
    n = core.n_agents
    status = dict(core.status(SimFacts("running", 250.0, 0, 0, 0, 0, (), (),
                                       StepBarrier(n), RealtimeArrivals(n))).values)
    assert status["agent_1.rejected"] == len(bad) and status["agent_2.rejected"] == 0
    assert not status["failsafe_engaged"]
    assert abs(out.state[2] + 5.0) < 0.01, "the vehicle left its hover"


def test_the_sim_status_names_the_foreign_writers_its_node_refused():
    from coquad_model.status import WARN
    from coquad_sim.config import SIM_NODE_PARAMETERS
    from coquad_sim.core import SimCore, SimFacts

    core = SimCore({s.name: s.default for s in SIM_NODE_PARAMETERS})
    core.start(0.0)
    refused = (("foreign_writer /agent_1/cmd /probe", 12),)
    status = core.status(SimFacts("running", 250.0, 0, 0, 0, 0, (), (), StepBarrier(2),
                                  RealtimeArrivals(2), writers=refused))
    assert status.level == WARN and "/agent_1/cmd /probe" in status.message
    assert dict(status.values)["foreign_writer /agent_1/cmd /probe"] == 12
