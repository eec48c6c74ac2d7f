"""Allocator: weighted right-inverse (errata 9), eq. 17 closed form (errata 9-10), limits (11)."""

import math

import numpy as np
import pytest

from coquad_control.allocator import (
    AllocationError,
    Allocator,
    AllocatorConfig,
    equal_effort_ratio,
    feasible_scale,
    paper_closed_form,
    paper_thrust_share,
    weighted_right_inverse,
)
from coquad_control.params import allocator_config
from coquad_model.mixing import system_mixing_matrix
from coquad_model.model import VehicleModel
from coquad_model.vehicle import AgentPlacement, PayloadSpec, VehicleDescription

RNG = np.random.default_rng(3)
MODEL = VehicleModel.from_description(VehicleDescription())


@pytest.fixture(autouse=True)
def _seeded_draws():
    """Every test draws the same numbers however the suite is ordered or split over workers
    (one generator shared by the module made a test's layout depend on those before it)."""
    global RNG
    RNG = np.random.default_rng(3)


def model_with(agents, payload=None):
    return VehicleModel.from_description(VehicleDescription(agents=tuple(agents),
                                                            payload=payload or PayloadSpec()))


def random_layout(n):
    return [AgentPlacement(tuple(RNG.uniform([-0.7, -0.7, -0.1], [0.7, 0.7, 0.0])),
                           float(RNG.uniform(-math.pi, math.pi))) for _ in range(n)]


@pytest.mark.parametrize("n", [2, 3, 4, 6])
def test_a_d_is_identity_for_random_layouts_with_relative_yaw(n):
    for _ in range(10):
        pos = RNG.uniform(-1, 1, size=(n, 3))
        yaws = RNG.uniform(-math.pi, math.pi, size=n)
        a = system_mixing_matrix(pos, yaws)
        for ratio in (0.5, 37.8, 1e3):
            d = weighted_right_inverse(a, ratio)
            np.testing.assert_allclose(a @ d, np.eye(4), atol=1e-12)


def test_d_is_the_weighted_minimum_norm_solution():
    pos, yaws = RNG.uniform(-1, 1, size=(3, 3)), RNG.uniform(-3, 3, size=3)
    a, r = system_mixing_matrix(pos, yaws), 5.0
    d = weighted_right_inverse(a, r)
    w = np.tile([1.0, r, r, r], 3)
    u0 = d @ np.array([20.0, 0.3, -0.4, 0.1])
    for _ in range(20):           # any other solution of A u = U costs more
        null = RNG.normal(size=12)
        null -= np.linalg.pinv(a) @ (a @ null)
        u = u0 + 0.1 * null
        assert (u * w) @ u >= (u0 * w) @ u0 - 1e-12


def test_equal_effort_ratio_is_the_rotor_level_minimum_norm():
    """Minimising sum Omega_i^4 gives D with w_M / w_F = 2 / l^2 (37.8 for l = 0.23 m)."""
    assert equal_effort_ratio(0.23) == pytest.approx(37.807, rel=1e-4)
    model = model_with(random_layout(3))
    g = model.rotor_matrix
    big_g = np.kron(np.eye(3), g)                  # stacked Omega^2 -> stacked u_j
    rotor_d = big_g @ np.linalg.pinv(model.mixing @ big_g)
    d = Allocator(model).d
    np.testing.assert_allclose(d, rotor_d, atol=1e-10)


def test_yaw_weight_does_not_change_d():
    a = system_mixing_matrix(RNG.uniform(-1, 1, size=(3, 3)), RNG.uniform(-3, 3, size=3))
    w_inv = np.tile([1.0, 0.1, 0.1, 1e-4], 3)      # very different z weight
    d = (w_inv[:, None] * a.T) @ np.linalg.inv((a * w_inv) @ a.T)
    np.testing.assert_allclose(d, weighted_right_inverse(a, 10.0), atol=1e-12)


def test_u_f_column_is_a_pure_force_for_an_asymmetric_payload():
    """Errata 10: the thrust column (weighted D and eq. 17's mass share) makes no moment."""
    payload = PayloadSpec(cg_offset_m=(0.3, 0.0, 0.0))
    model = model_with([AgentPlacement((0.5, 0, -0.06)), AgentPlacement((-0.5, 0, -0.06))],
                       payload)
    d = Allocator(model).d
    np.testing.assert_allclose(model.mixing @ d[:, 0], [1, 0, 0, 0], atol=1e-14)
    share = paper_thrust_share(model)
    u_f = np.zeros(8)
    u_f[[0, 4]] = share
    np.testing.assert_allclose(model.mixing @ u_f, [1, 0, 0, 0], atol=1e-14)
    # the printed m_pj = m_p (1 - |x_j / (x1 - x2)|) with structure-frame x is not a pure force
    m, mp, total = 0.65, 1.0, model.mass.mass_kg
    printed = np.zeros(8)
    printed[[0, 4]] = [(m + mp * (1 - 0.5)) / total, (m + mp * (1 - 0.5)) / total]
    assert abs((model.mixing @ printed)[2]) > 1e-2
    with pytest.raises(AllocationError, match="not a right-inverse"):
        paper_closed_form(model, 37.8)       # eq. 17's u_My leaks thrust off balance


@pytest.mark.parametrize("yaws", [(0.0, 0.0), (0.4, -1.1)])
def test_paper_closed_form_equals_d_in_the_symmetric_two_agent_case(yaws):
    model = model_with([AgentPlacement((0.5, 0, -0.06), yaws[0]),
                        AgentPlacement((-0.5, 0, -0.06), yaws[1])])
    for ratio in (1.0, 37.8):
        dp = paper_closed_form(model, ratio)
        np.testing.assert_allclose(dp, weighted_right_inverse(model.mixing, ratio), atol=1e-14)
    # errata 9: the printed signs (+y_j, +s psi_j in u_Mx; -x_j, -s psi_j in u_My) are not
    dp = paper_closed_form(model, 37.8)
    printed = dp.copy()
    for j in range(2):
        printed[4 * j, 2] *= -1
        printed[4 * j + 1, 2] *= -1
        printed[4 * j + 2, 1] *= -1
    assert np.abs(model.mixing @ printed - np.eye(4)).max() > 0.1


def test_paper_mode_refuses_other_layouts():
    with pytest.raises(AllocationError, match="2 agents"):
        Allocator(model_with(random_layout(3)), AllocatorConfig(mode="paper"))
    with pytest.raises(AllocationError, match="x axis"):
        Allocator(model_with([AgentPlacement((0.5, 0.2, 0)), AgentPlacement((-0.5, -0.2, 0))]),
                  AllocatorConfig(mode="paper"))
    with pytest.raises(AllocationError, match="mode"):
        AllocatorConfig(mode="magic")


def rotor_speeds_sq(model, u):
    return np.array([model.rotor_matrix_inv @ row for row in u])


def test_remix_reproduces_the_command_when_nothing_saturates():
    for model in (MODEL, model_with(random_layout(4))):
        alloc = Allocator(model)
        hover = model.weight_n
        for _ in range(50):
            c = np.array([hover * RNG.uniform(0.8, 1.2), *RNG.normal(0, 0.05, 3)])
            res = alloc.allocate(c)
            assert not res.any_saturated and res.cut == ()
            np.testing.assert_allclose(model.mixing @ res.u.ravel(), c, atol=1e-10)
            np.testing.assert_array_equal(res.wrench, c)


def test_limits_are_respected_and_yaw_is_given_up_first():
    """Errata 11: no negative or excess rotor thrust; yaw is given up before roll/pitch."""
    alloc = Allocator(MODEL)
    q = MODEL.vehicle.quad
    lo, hi = q.rotor_speed_min_rad_s**2, q.rotor_speed_max_rad_s**2
    c = np.array([MODEL.weight_n, 0.5, 1.0, 3.0])          # far too much yaw
    res = alloc.allocate(c)
    assert 0.0 <= res.yaw_scale < 1.0 and res.roll_pitch_scale == 1.0
    assert res.saturated.all() and res.cut == ("yaw",)
    out = MODEL.mixing @ res.u.ravel()
    np.testing.assert_allclose(res.wrench, out, atol=1e-12)
    np.testing.assert_allclose(out[:3], c[:3], atol=1e-9)   # thrust and roll/pitch kept
    assert 0.0 < out[3] < c[3]
    w2 = rotor_speeds_sq(MODEL, res.u)
    assert w2.min() >= lo - 1e-6 and w2.max() <= hi * (1 + 1e-9)
    assert np.isclose(w2, hi, rtol=1e-9).any() or np.isclose(w2, lo, atol=1e-6).any()
    # the factor is the largest feasible one
    bigger = alloc.unconstrained(np.array([*c[:3], out[3] * 1.001]))
    w2b = rotor_speeds_sq(MODEL, bigger)
    assert w2b.min() < lo or w2b.max() > hi


def test_roll_pitch_scaled_then_thrust_clipped():
    alloc = Allocator(MODEL)
    c = np.array([MODEL.weight_n, 10.0, 0.0, 0.2])
    res = alloc.allocate(c)
    assert res.yaw_scale == 0.0 and 0.0 < res.roll_pitch_scale < 1.0
    assert res.cut == ("roll_pitch", "yaw")
    out = MODEL.mixing @ res.u.ravel()
    assert out[0] == pytest.approx(c[0]) and out[3] == pytest.approx(0.0, abs=1e-12)
    res = alloc.allocate(np.array([1000.0, 0.0, 0.0, 0.0]))
    assert res.thrust_clipped and res.cut == ("thrust",)
    assert (MODEL.mixing @ res.u.ravel())[0] == pytest.approx(alloc.thrust_max_n)
    res = alloc.allocate(np.array([0.0, 0.5, 0.0, 0.0]))    # moment without thrust
    assert rotor_speeds_sq(MODEL, res.u).min() >= -1e-9     # never negative thrust
    assert (res.u[:, 0] >= -1e-12).all()


def test_random_commands_always_within_rotor_limits():
    model = model_with(random_layout(3))
    alloc = Allocator(model)
    q = model.vehicle.quad
    for _ in range(200):
        c = np.array([RNG.uniform(-10, 80), *RNG.normal(0, 3, 3)])
        w2 = rotor_speeds_sq(model, alloc.allocate(c).u)
        assert w2.min() >= q.rotor_speed_min_rad_s**2 - 1e-6
        assert w2.max() <= q.rotor_speed_max_rad_s**2 * (1 + 1e-9)
    with pytest.raises(ValueError, match="not finite"):
        alloc.allocate(np.array([np.nan, 0, 0, 0]))


def test_feasible_scale_is_exact():
    base, d = np.array([1.0, 2.0]), np.array([1.0, -4.0])
    assert feasible_scale(base, d, 0.0, 3.0) == pytest.approx(0.5)
    assert feasible_scale(np.array([4.0]), d[:1], 0.0, 3.0) == -1.0


def test_desaturation_setting():
    with pytest.raises(AllocationError, match="desaturation"):
        AllocatorConfig(desaturation="clip")
    assert allocator_config({"desaturation": "priorities"}).desaturation == "priorities"
    assert allocator_config({}).desaturation == "scaling"        # the scaling by default


def test_priorities_desaturation_keeps_roll_pitch_and_thrust_exactly():
    """The same command as above, far too much yaw: the constrained allocation keeps thrust and
    roll/pitch and delivers at least the scaled yaw (it is not bound to D's yaw column)."""
    c = np.array([MODEL.weight_n, 0.5, 1.0, 3.0])
    scaled = Allocator(MODEL).allocate(c)
    res = Allocator(MODEL, AllocatorConfig(desaturation="priorities")).allocate(c)
    assert res.cut == ("yaw",) and not res.thrust_clipped and res.roll_pitch_scale == 1.0
    np.testing.assert_allclose(res.wrench[:3], c[:3], atol=1e-9)
    assert scaled.wrench[3] - 1e-9 <= res.wrench[3] < c[3]
    assert res.yaw_scale == pytest.approx(res.wrench[3] / c[3])
