"""The markers of coquad/markers (coquad_ros.telemetry, frames, marker_wire): the rotors'
thrust segments and the CG's trail, in the world ENU frame, as CDR bytes rclpy reads."""

import numpy as np

from coquad_model import layout as ly
from coquad_model.model import VehicleModel
from coquad_model.params import VEHICLE_PARAMETERS, vehicle_from_parameters
from coquad_model.rotations import quat_from_euler
from coquad_ros import telemetry, topics
from coquad_ros.frames import marker_poses, rotor_arrows, rotor_positions_m
from coquad_ros.marker_wire import MarkerWriter

MODEL = VehicleModel.from_description(
    vehicle_from_parameters({p.name: p.default for p in VEHICLE_PARAMETERS}))
N = MODEL.n_agents


def test_each_rotor_sits_at_its_arm_and_the_rotors_make_the_agents_mixing():
    r = rotor_positions_m(MODEL)
    assert r.shape == (4 * N, 3)
    arm = MODEL.vehicle.quad.arm_length_m
    for j in range(N):
        rotors = r[4 * j:4 * j + 4] - MODEL.mass.agent_positions_m[j]
        np.testing.assert_allclose(np.linalg.norm(rotors, axis=1), arm, atol=1e-12)
        np.testing.assert_allclose(rotors.mean(axis=0), 0.0, atol=1e-12)
    # equal rotor thrusts T: the roll/pitch moments about the CG are those of the agents'
    # thrusts 4T at their CGs (eq. 14: (-y T, x T))
    t = 2.0
    moment = sum(np.array([-p[1] * t, p[0] * t]) for p in r)
    want = sum(np.array([-p[1] * 4 * t, p[0] * 4 * t]) for p in MODEL.mass.agent_positions_m)
    np.testing.assert_allclose(moment, want, atol=1e-12)


def test_a_thrust_points_up_the_body_and_is_as_long_as_its_newtons():
    thrusts = np.arange(1.0, 4 * N + 1).reshape(N, 4)
    level = rotor_arrows(rotor_positions_m(MODEL), np.array([1.0, 2.0, -3.0]),
                         np.array([1.0, 0.0, 0.0, 0.0]), thrusts, 0.1)
    up = level[:, 1] - level[:, 0]
    np.testing.assert_allclose(up[:, :2], 0.0, atol=1e-12)
    np.testing.assert_allclose(up[:, 2], 0.1 * thrusts.ravel(), atol=1e-12)   # ENU up
    first = rotor_positions_m(MODEL)[0]
    np.testing.assert_allclose(level[0, 0], [2.0 + first[1], 1.0 + first[0], 3.0 - first[2]],
                               atol=1e-12)
    # rolled 90 deg right (NED roll +pi/2): the thrust axis (body -z) points east, ENU +x
    q = quat_from_euler(np.array([np.pi / 2, 0.0, 0.0]))
    rolled = rotor_arrows(rotor_positions_m(MODEL), np.zeros(3), q, np.ones((N, 4)), 1.0)
    np.testing.assert_allclose(rolled[:, 1] - rolled[:, 0], [[1.0, 0.0, 0.0]] * 4 * N,
                               atol=1e-12)


def _decoded(data: bytes):
    from rclpy.serialization import deserialize_message
    from visualization_msgs.msg import MarkerArray
    return deserialize_message(data, MarkerArray)


def test_the_markers_carry_the_thrusts_and_a_bounded_trail_in_the_world_frame():
    writer = MarkerWriter(MODEL)
    x = np.zeros(15)
    thrusts = np.full((N, 4), 3.0)
    for k in range(telemetry.TRAIL_POINTS * 3 + 5):   # the trail's buffer slides back twice
        x[0] = 0.01 * k                               # north
        data = writer.pack(x, 1, 2, thrusts if k == 0 else None)
    markers = _decoded(data).markers
    by_ns = {m.ns: m for m in markers}
    assert [(m.ns, m.id) for m in markers] == [(ns, i) for ns, i, *_ in
                                              telemetry.marker_specs(MODEL)]
    assert {m.header.frame_id for m in markers} == {topics.WORLD_FRAME_ENU}
    trail = by_ns["trail"].points
    assert len(trail) == telemetry.TRAIL_POINTS
    assert [p.y for p in trail] == [0.01 * k for k in range(2 * telemetry.TRAIL_POINTS + 5,
                                                            3 * telemetry.TRAIL_POINTS + 5)]
    seg = by_ns["thrust"].points
    assert len(seg) == 8 * N
    assert seg[1].z - seg[0].z == 3.0 * telemetry.THRUST_ARROW_M_PER_N   # kept from k = 0
    assert {(m.header.stamp.sec, m.header.stamp.nanosec) for m in markers} == {(1, 2)}


def test_the_markers_bytes_are_what_rclpy_reads_and_writes():
    """Each pack is a MarkerArray rclpy reads, of the poses ``frames`` gives and of the
    length rclpy serializes it to (the padding's value aside: Fast CDR leaves stale bytes)."""
    from rclpy.serialization import serialize_message
    rng = np.random.default_rng(7)
    writer = MarkerWriter(MODEL)
    for k in range(telemetry.TRAIL_POINTS + 20):
        x = rng.normal(size=15)
        thrusts = rng.uniform(0.0, 9.0, size=(N, 4))
        data = writer.pack(x, k, 1000 * k, thrusts)
        msg = _decoded(data)
        assert len(serialize_message(msg)) == len(data)
        q = quat_from_euler(x[ly.EULER])
        for m, (pos, quat) in zip(msg.markers, marker_poses(MODEL, x[ly.POSITION], q)):
            p, o = m.pose.position, m.pose.orientation
            assert [p.x, p.y, p.z, o.w, o.x, o.y, o.z] == [*pos, *quat]
        ends = rotor_arrows(rotor_positions_m(MODEL), x[ly.POSITION], q, thrusts,
                            telemetry.THRUST_ARROW_M_PER_N).reshape(-1, 3)
        assert [[p.x, p.y, p.z] for p in msg.markers[1 + N].points] == ends.tolist()
        n, e, d = x[ly.POSITION]
        last = msg.markers[-1].points[-1]
        assert (last.x, last.y, last.z) == (e, n, -d)


def _reference_markers_object():
    """Guidance's reference markers as rclpy message objects, the form the bytes replace: the
    path (a line strip, the newest TRAIL_POINTS position references) and the set-point (a
    sphere), world ENU."""
    from visualization_msgs.msg import Marker, MarkerArray
    markers = MarkerArray()
    for ns, kind, scale, rgb in (("reference", Marker.LINE_STRIP, (0.02, 0.0, 0.0),
                                  (1.0, 1.0, 1.0)),
                                 ("setpoint", Marker.SPHERE, (0.15, 0.15, 0.15),
                                  (1.0, 0.9, 0.0))):
        m = Marker()
        m.header.frame_id = topics.WORLD_FRAME_ENU
        m.ns, m.id, m.type, m.action = ns, 0, kind, Marker.ADD
        m.scale.x, m.scale.y, m.scale.z = scale
        m.color.r, m.color.g, m.color.b, m.color.a = (*rgb, 1.0)
        markers.markers.append(m)
    return markers


def test_reference_markers_are_the_path_and_the_set_point_rclpy_reads():
    from geometry_msgs.msg import Point
    from rclpy.serialization import deserialize_message, serialize_message
    from visualization_msgs.msg import MarkerArray

    from coquad_ros.marker_wire import ReferenceMarkerWriter
    writer, expected = ReferenceMarkerWriter(), _reference_markers_object()
    path, setpoint = expected.markers
    rng = np.random.default_rng(11)
    for _ in range(2 * telemetry.TRAIL_POINTS + 30):     # past a slide of the window
        pos, sp = rng.normal(size=3) * 20.0, rng.normal(size=3) * 20.0
        sec, nsec = int(rng.integers(0, 2**31)), int(rng.integers(0, 10**9))
        mine = writer.pack(pos, sp, sec, nsec)
        for m in expected.markers:
            m.header.stamp.sec, m.header.stamp.nanosec = sec, nsec
        path.points.append(Point(x=float(pos[1]), y=float(pos[0]), z=float(-pos[2])))
        del path.points[:-telemetry.TRAIL_POINTS]
        setpoint.pose.position.x, setpoint.pose.position.y = float(sp[1]), float(sp[0])
        setpoint.pose.position.z = float(-sp[2])
        theirs = serialize_message(expected)
        assert len(mine) == len(theirs)
        assert deserialize_message(mine, MarkerArray) == deserialize_message(theirs,
                                                                             MarkerArray)
    assert len(path.points) == telemetry.TRAIL_POINTS
