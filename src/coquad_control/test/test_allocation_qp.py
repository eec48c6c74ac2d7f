"""Constrained allocation (allocation_qp.py): the weighted right-inverse away from the limits,
lexicographic priorities against an independent computation (allocation_reference.py), the
bench's cases and accuracy, failed rotors at zero."""

import math

import numpy as np
import pytest

from coquad_control import allocation_qp as qp_module
from coquad_control.allocation_qp import PrioritizedAllocation, effectiveness_map
from coquad_control.allocation_reference import cases, reference_allocation
from coquad_control.allocator import Allocator, AllocatorConfig, equal_effort_ratio
from coquad_model.model import VehicleModel
from coquad_model.vehicle import AgentPlacement, VehicleDescription

RNG = np.random.default_rng(26)


@pytest.fixture(autouse=True)
def _seeded_draws():
    """Every test draws the same numbers however the suite is ordered or split over workers."""
    global RNG
    RNG = np.random.default_rng(26)
BEAM = VehicleModel.from_description(VehicleDescription())
#: the bench's cases, short: every STRIDE-th command is compared with the reference
CASES = cases(400)
STRIDE = 50


def ratio_of(model):
    return equal_effort_ratio(model.vehicle.quad.arm_length_m)


def random_model(n):
    agents = tuple(AgentPlacement(tuple(RNG.uniform([-0.8, -0.8, -0.1], [0.8, 0.8, 0.0])),
                                  float(RNG.uniform(-math.pi, math.pi))) for _ in range(n))
    return VehicleModel.from_description(VehicleDescription(agents=agents))


def right_inverse_x(model, command):
    """Squared rotor speeds of eq. 17-18's weighted right-inverse, no limits."""
    u = Allocator(model).unconstrained(command)
    return (u @ model.rotor_matrix_inv.T).ravel()


@pytest.mark.parametrize("n", [2, 3, 4, 6])
def test_equals_the_weighted_right_inverse_away_from_the_limits(n):
    """Commands made by rotors inside their limits; those whose right-inverse answer keeps 2 %
    off every limit are compared (the others are not this test's case)."""
    hi = BEAM.vehicle.quad.rotor_speed_max_rad_s**2
    compared = 0
    for _ in range(5):
        model = random_model(n)
        qp = PrioritizedAllocation(model, ratio_of(model), np.ones((n, 4)))
        k = effectiveness_map(model, np.ones((n, 4)))
        for _ in range(40):
            command = k @ RNG.uniform(0.3, 0.7, 4 * n) * hi
            x0 = right_inverse_x(model, command)
            if not (0.02 * hi < x0.min() and x0.max() < 0.98 * hi):
                continue
            x, wrench, cut = qp.solve(command)
            assert cut == ()
            np.testing.assert_allclose(x / hi, x0 / hi, rtol=0, atol=1e-9)
            np.testing.assert_allclose(wrench, command, rtol=1e-9, atol=1e-9)
            compared += 1
    assert compared >= 50


def test_priorities_fast_path_is_the_scaling_allocators_answer_bit_for_bit():
    scaling, priorities = Allocator(BEAM), Allocator(BEAM, AllocatorConfig(
        desaturation="priorities"))
    for _ in range(50):
        command = np.array([BEAM.weight_n, *RNG.normal(0.0, 0.3, 2), RNG.normal(0.0, 0.05)])
        a, b = scaling.allocate(command), priorities.allocate(command)
        assert not a.any_saturated
        assert np.array_equal(a.u, b.u) and b.cut == ()


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_lexicographic_priorities_match_the_independent_reference(case):
    """The bench's accuracy numbers (bench/allocation.py, DAQP row): achieved wrench within
    1e-9 of the reference (relative to its largest component), rotors within 1e-6 of
    Omega_max^2 (the reference's SLSQP is the looser of the two)."""
    qp = PrioritizedAllocation(case.model, ratio_of(case.model), case.eff)
    hi = case.model.vehicle.quad.rotor_speed_max_rad_s**2
    cut_any = 0
    for k, command in enumerate(case.commands):
        x, wrench, cut = qp.solve(command)        # every period: the warm start as in flight
        if k % STRIDE:
            continue
        x_ref, v_ref = reference_allocation(case.model, case.eff, command)
        assert np.abs(wrench - v_ref).max() <= 1e-9 * max(1.0, np.abs(v_ref).max())
        assert np.abs(x - x_ref).max() <= 1e-6 * hi
        errors = np.abs(v_ref - command) > 1e-6 * np.maximum(1.0, np.abs(command))
        assert cut == tuple(name for name, rows in qp_module.LEVELS if errors[list(rows)].any())
        cut_any += bool(cut)
    assert 0 < cut_any < len(case.commands[::STRIDE])   # the case leaves the attainable set


def test_yaw_is_given_up_first_to_its_closed_form_limit():
    """beam2 at hover with a yaw moment no rotor set can make: roll, pitch and thrust exact,
    yaw at its largest with both agents at M g / 2 on rotors 2 and 4 only, d M g / b."""
    qp = PrioritizedAllocation(BEAM, ratio_of(BEAM), np.ones((2, 4)))
    q = BEAM.vehicle.quad
    x, wrench, cut = qp.solve(np.array([BEAM.weight_n, 0.0, 0.0, 10.0]))
    assert cut == ("yaw",)
    np.testing.assert_allclose(wrench[:3], [BEAM.weight_n, 0.0, 0.0], atol=1e-9)
    assert wrench[3] == pytest.approx(q.drag_coeff_nm_s2 * BEAM.weight_n / q.thrust_coeff_n_s2,
                                      rel=1e-9)


def test_roll_pitch_kept_at_the_cost_of_thrust():
    """Full thrust with a large pitch moment: the pitch moment is delivered (it is attainable
    on its own), the thrust is what is left."""
    qp = PrioritizedAllocation(BEAM, ratio_of(BEAM), np.ones((2, 4)))
    x, wrench, cut = qp.solve(np.array([2.2 * BEAM.weight_n, 0.0, 8.0, 0.0]))
    assert "thrust" in cut and "roll_pitch" not in cut
    assert wrench[2] == pytest.approx(8.0, abs=1e-9)
    assert wrench[0] < 2.2 * BEAM.weight_n


@pytest.mark.parametrize("seed", range(5))
def test_a_failed_rotor_gets_exactly_zero(seed):
    rng = np.random.default_rng(seed)
    model = random_model(4)
    eff = rng.choice([0.0, 0.5, 1.0], size=(4, 4), p=[0.2, 0.2, 0.6])
    qp = PrioritizedAllocation(model, ratio_of(model), eff)
    for _ in range(10):
        command = np.array([model.weight_n * rng.uniform(0.5, 1.5), *rng.normal(0, 2.0, 2),
                            rng.normal(0, 0.3)])
        x, wrench, _ = qp.solve(command)
        assert np.all(x[eff.ravel() == 0.0] == 0.0)
        hi = model.vehicle.quad.rotor_speed_max_rad_s**2
        assert x.min() >= 0.0 and x.max() <= hi
        np.testing.assert_allclose(wrench, effectiveness_map(model, eff) @ x)


def test_a_lost_agent_is_sent_zero_and_the_wrench_counts_the_effectiveness():
    sq = next(c for c in CASES if c.name == "square4 agent 1 lost")
    alloc = Allocator(sq.model)
    alloc.set_effectiveness(sq.eff)
    res = alloc.allocate(np.array([sq.model.weight_n, 0.5, -0.5, 0.05]))
    assert np.all(res.u[0] == 0.0) and res.cut == ()
    x = (res.u @ sq.model.rotor_matrix_inv.T).ravel()
    np.testing.assert_allclose(res.wrench, effectiveness_map(sq.model, sq.eff) @ x, atol=1e-9)
    np.testing.assert_allclose(res.wrench, [sq.model.weight_n, 0.5, -0.5, 0.05], atol=1e-9)


@pytest.mark.parametrize("eff, message", [
    (np.ones((3, 4)), "shape"), (np.ones((2, 3)), "shape"),
    (np.full((2, 4), 1.5), "in \\[0, 1\\]"), (np.full((2, 4), -0.1), "in \\[0, 1\\]"),
    (np.full((2, 4), math.nan), "in \\[0, 1\\]")])
def test_invalid_effectiveness_is_refused_by_name(eff, message):
    with pytest.raises(ValueError, match=message):
        qp_module.check_effectiveness(eff, 2)
    alloc = Allocator(BEAM)
    with pytest.raises(ValueError, match="effectiveness"):
        alloc.set_effectiveness(eff)
    assert np.array_equal(alloc.effectiveness, np.ones((2, 4)))    # the old one kept
