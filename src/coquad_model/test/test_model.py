"""Vehicle model: rotations (eq. 1-2, 6-7), mass properties (eq. 3-5), mixing (eq. 14, 21)."""

import math

import numpy as np
import pytest

from coquad_model import rotations as rot
from coquad_model.mass_properties import compute_mass_properties
from coquad_model.mixing import ROTOR_POSITIONS, rotor_matrix, system_mixing_matrix
from coquad_model.model import VehicleModel
from coquad_model.params import (
    VEHICLE_PARAMETERS,
    ParameterSpec,
    check_value,
    load_node_parameters,
    vehicle_from_parameters,
)
from coquad_model.validation import ConfigError
from coquad_model.vehicle import (
    AgentPlacement,
    PayloadSpec,
    QuadrotorSpec,
    VehicleConfigError,
    VehicleDescription,
    line_layout,
)

RNG = np.random.default_rng(7)


def random_euler(n=50):
    return RNG.uniform([-math.pi, -1.5, -math.pi], [math.pi, 1.5, math.pi], size=(n, 3))


def test_eq2_rotation_is_orthonormal_and_zyx():
    """Errata 1-2: eq. 2 is Rz(psi) Ry(theta) Rx(phi); (2,2) uses s(psi)."""
    for e in random_euler():
        r = rot.rotation_body_to_world(e)
        np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-12)
        phi, theta, psi = e
        rx = np.array([[1, 0, 0], [0, math.cos(phi), -math.sin(phi)],
                       [0, math.sin(phi), math.cos(phi)]])
        ry = np.array([[math.cos(theta), 0, math.sin(theta)], [0, 1, 0],
                       [-math.sin(theta), 0, math.cos(theta)]])
        np.testing.assert_allclose(r, rot.rot_z(psi) @ ry @ rx, atol=1e-12)


def test_quaternion_round_trip_matches_eq2():
    for e in random_euler():
        q = rot.quat_from_euler(e)
        np.testing.assert_allclose(rot.rotation_from_quat(q), rot.rotation_body_to_world(e),
                                   atol=1e-12)
        np.testing.assert_allclose(rot.euler_from_quat(q), e, atol=1e-9)
        np.testing.assert_allclose(rot.quat_from_matrix(rot.rotation_from_quat(q)),
                                   q if q[0] >= 0 else -q, atol=1e-12)


def test_eq6_euler_rates_inverse():
    for e in random_euler():
        w = RNG.normal(size=3)
        rates = rot.body_rates_to_euler_rates(e, w)
        np.testing.assert_allclose(rot.euler_rate_matrix(e) @ rates, w, atol=1e-9)


def test_enu_conversion_is_rep103():
    np.testing.assert_allclose(rot.ned_to_enu(np.array([1.0, 2.0, 3.0])), [2.0, 1.0, -3.0])
    # level, heading north in NED = heading +90 deg (yaw pi/2) in ENU
    q = rot.quat_ned_frd_to_enu_flu(rot.quat_from_euler(np.zeros(3)))
    np.testing.assert_allclose(rot.euler_from_quat(q), [0.0, 0.0, math.pi / 2], atol=1e-12)


def test_eq3_to_5_symmetric_closed_form():
    """Two agents at +-a on x, payload at origin, no z offsets: eq. 3-5 in closed form."""
    quad, payload = QuadrotorSpec(), PayloadSpec()
    a = 0.5
    v = VehicleDescription(agents=(AgentPlacement((a, 0, 0)), AgentPlacement((-a, 0, 0))))
    mp = compute_mass_properties(v)
    m, ix, iy, iz = quad.mass_kg, *quad.inertia_kg_m2
    w, h, length, mpl = payload.width_m, payload.height_m, payload.length_m, payload.mass_kg
    assert mp.mass_kg == pytest.approx(2 * m + mpl)
    np.testing.assert_allclose(mp.cg_structure_m, 0.0, atol=1e-15)
    expected = np.diag([2 * ix + mpl * (h**2 + w**2) / 12,
                        2 * (iy + m * a**2) + mpl * (length**2 + h**2) / 12,
                        2 * (iz + m * a**2) + mpl * (length**2 + w**2) / 12])
    np.testing.assert_allclose(mp.inertia_kg_m2, expected, rtol=1e-12)


def test_eq5_matches_point_mass_sum():
    """Errata 3: parallel axis with each body's own mass; point masses with zero inertia."""
    tiny = QuadrotorSpec(inertia_kg_m2=(1e-12, 1e-12, 1e-12))
    payload = PayloadSpec(mass_kg=1e-9)
    agents = tuple(AgentPlacement(tuple(RNG.uniform(-1, 1, 3)), RNG.uniform(-3, 3))
                   for _ in range(4))
    v = VehicleDescription(quad=tiny, payload=payload, agents=agents)
    mp = compute_mass_properties(v)
    i_pts = sum(tiny.mass_kg * (r @ r * np.eye(3) - np.outer(r, r))
                for r in mp.agent_positions_m)
    np.testing.assert_allclose(mp.inertia_kg_m2, i_pts, atol=1e-8)


def test_asymmetric_payload_moves_cg_and_inertia():
    off = 0.3
    v = VehicleDescription(payload=PayloadSpec(cg_offset_m=(off, 0.0, 0.0)),
                           agents=(AgentPlacement((0.5, 0, 0)), AgentPlacement((-0.5, 0, 0))))
    mp = compute_mass_properties(v)
    m_total = v.total_mass_kg
    assert mp.cg_structure_m[0] == pytest.approx(v.payload.mass_kg * off / m_total)
    x_p = off - mp.cg_structure_m[0]
    xs = mp.agent_positions_m[:, 0]
    iy = (2 * v.quad.inertia_kg_m2[1] + v.quad.mass_kg * np.sum(xs**2)
          + v.payload.inertia_about_cg_kg_m2[1, 1] + v.payload.mass_kg * x_p**2)
    assert mp.inertia_kg_m2[1, 1] == pytest.approx(iy, rel=1e-12)


def test_relative_yaw_rotates_agent_inertia():
    v = VehicleDescription(agents=(AgentPlacement((0.5, 0, 0), math.pi / 2),
                                   AgentPlacement((-0.5, 0, 0), math.pi / 2)),
                           quad=QuadrotorSpec(inertia_kg_m2=(1e-3, 5e-3, 9e-3)))
    base = VehicleDescription(agents=v.agents[:1] + (AgentPlacement((-0.5, 0, 0), 0.0),),
                              quad=v.quad)
    d = compute_mass_properties(v).inertia_kg_m2 - compute_mass_properties(base).inertia_kg_m2
    np.testing.assert_allclose(np.diag(d), [4e-3, -4e-3, 0.0], atol=1e-15)


def test_eq21_rotor_matrix_is_r_cross_f():
    """Eq. 9/13/21 as printed, derived from rotor positions and one spin table (errata 6)."""
    q = QuadrotorSpec()
    g = rotor_matrix(q)
    b, d, arm = q.thrust_coeff_n_s2, q.drag_coeff_nm_s2, q.arm_length_m
    w2 = RNG.uniform(0, 1e5, 4)
    expected = [b * w2.sum(), arm * b * (w2[3] - w2[1]), arm * b * (w2[2] - w2[0]),
                d * (-w2[0] + w2[1] - w2[2] + w2[3])]
    np.testing.assert_allclose(g @ w2, expected, rtol=1e-12)
    for i, r in enumerate(ROTOR_POSITIONS * arm):
        f = np.array([0.0, 0.0, -b * w2[i]])
        np.testing.assert_allclose((g[:, i] * w2[i])[1:3], np.cross(r, f)[:2], atol=1e-12)


def test_eq14_mixing_is_r_cross_f_in_frd():
    """Errata 7: a pure thrust of agent j gives (-y_j T, +x_j T, 0); its moments rotate."""
    pos = RNG.uniform(-1, 1, (3, 3))
    yaws = RNG.uniform(-3, 3, 3)
    a = system_mixing_matrix(pos, yaws)
    for j in range(3):
        t = 2.5
        u = np.zeros(12)
        u[4 * j] = t
        np.testing.assert_allclose(a @ u, [t, *np.cross(pos[j], [0, 0, -t])[:2], 0.0],
                                   atol=1e-12)
        m = RNG.normal(size=3)
        u = np.zeros(12)
        u[4 * j + 1: 4 * j + 4] = m
        np.testing.assert_allclose(a @ u, [0.0, *(rot.rot_z(yaws[j]) @ m)], atol=1e-12)


def test_model_bundle_and_hover_margin():
    m = VehicleModel.from_description(VehicleDescription())
    assert m.mixing.shape == (4, 8)
    np.testing.assert_allclose(m.rotor_matrix @ m.rotor_matrix_inv, np.eye(4), atol=1e-12)
    hover_per_agent = m.weight_n / m.n_agents
    assert hover_per_agent < 0.5 * m.vehicle.quad.thrust_max_n   # errata 14: lift with margin
    assert 0.013 < m.principal_inertia_kg_m2[0] < 0.02            # errata 17: about 0.015


@pytest.mark.parametrize("n", [2, 3, 4, 8])
def test_layouts_from_configuration(n):
    """Errata 4: the number of agents is data (eq. 4-5 and 14 for N agents)."""
    v = VehicleDescription(agents=line_layout(n))
    m = VehicleModel.from_description(v)
    assert m.mixing.shape == (4, 4 * n)
    np.testing.assert_allclose(m.mass.agent_positions_m[:, 0].sum(), 0.0, atol=1e-12)


@pytest.mark.parametrize("name,value", [
    ("vehicle.quad.mass_kg", -1.0),
    ("vehicle.payload.length_m", 0.0),
    ("vehicle.quad.rotor_speed_max_rad_s", 100.0),   # below hover
    ("vehicle.agent_yaw_rad", [0.0]),
])
def test_bad_parameters_are_refused_by_name(name, value):
    with pytest.raises(VehicleConfigError, match=name.replace(".", r"\.")):
        vehicle_from_parameters({name: value})


def test_default_config_file_is_the_default_vehicle(tmp_path):
    from pathlib import Path
    cfg = Path(__file__).resolve().parents[3] / "src" / "coquad_bringup" / "config" / "coquad.yaml"
    values = load_node_parameters(cfg, "sim")
    assert vehicle_from_parameters(values) == VehicleDescription()
    assert {p.name for p in VEHICLE_PARAMETERS} <= set(values)


def test_line_layout_parameters_build_a_valid_vehicle():
    from coquad_model.params import line_layout_parameters, vehicle_from_parameters
    for n in (2, 3, 5):
        values = line_layout_parameters(n)
        v = vehicle_from_parameters(values)
        assert v.n_agents == n
        xs = [a.position_m[0] for a in v.agents]
        assert xs == sorted(xs, reverse=True) and sum(xs) == pytest.approx(0.0)
        assert xs[0] - xs[1] == pytest.approx(1.0)
        assert v.payload.length_m == max(1.5, 1.0 * n)    # the default beam, longer if needed
    long_beam = line_layout_parameters(3, {"vehicle.payload.length_m": 4.0})
    assert long_beam["vehicle.payload.length_m"] == 4.0
    assert line_layout_parameters(4, spacing_m=0.5)["vehicle.agent_x_m"] == [0.75, 0.25, -0.25,
                                                                              -0.75]


def test_check_value_enforces_what_a_descriptor_would():
    rate = ParameterSpec("x.rate_hz", 1.0, "[Hz]", 0.5, 10.0)
    for ok in (0.5, 3, 10.0):
        check_value(rate, ok)
    for bad, why in ((0.4, r"0\.4 is outside \[0\.5, 10\.0\]"),
                     (10.5, r"10\.5 is outside \[0\.5, 10\.0\]"),
                     (float("nan"), "must be finite"), (True, "must be a number"),
                     ("2", "must be a number")):
        with pytest.raises(ConfigError, match=rf"^x\.rate_hz: {why}"):
            check_value(rate, bad)
    field = ParameterSpec("x.field_t", [0.0, 0.0, 1.0], "[T]", length=3)
    check_value(field, (1.0, 2.0, 3.0))
    for bad in ([1.0, 2.0], [1.0, float("inf"), 0.0]):
        with pytest.raises(ConfigError, match=r"^x\.field_t: must be 3 finite values"):
            check_value(field, bad)
    check_value(ParameterSpec("x.name", "a", ""), "anything")   # no bounds for strings
