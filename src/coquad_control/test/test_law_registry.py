"""The control-law seam: a law is one factory registered by name (registry.py), implementing
law.ControlLaw; the core and the node build whatever ``controller`` names.

The stand-in law below is registered through the same path as TLQR and PD and flown through
ControllerCore and the controller node, neither of which knows it."""

import math

import numpy as np
import pytest

from coquad_control import registry
from coquad_control.controller_core import ControllerConfig, ControllerCore
from coquad_control.law import ControlLaw, LawOutput
from coquad_model import layout as ly
from coquad_model.model import VehicleModel
from coquad_model.vehicle import VehicleDescription

MODEL = VehicleModel.from_description(VehicleDescription())
STANDIN = "hover_standin"


class HoverLaw:
    """Stand-in: hover thrust ``M g / (cos phi cos theta)`` (eq. 16 at z_dd = 0), zero moments;
    the errors as the linear laws define them (``X - X_d``, yaw wrapped)."""

    def __init__(self, model, config):
        self.weight_n = model.weight_n
        self.steps = 0

    def step(self, t_s, dt_s, x, ref):
        self.steps += 1
        e = [x[ly.EULER.start + i] - ref[ly.REF_EULER.start + i] for i in range(3)]
        e[2] = math.remainder(e[2], 2 * math.pi)
        e += [x[ly.EULER_RATE.start + i] - ref[ly.REF_EULER_RATE.start + i] for i in range(3)]
        e += [x[ly.POSITION.start + 2] - ref[ly.REF_Z],
              x[ly.VELOCITY.start + 2] - ref[ly.REF_Z_RATE]]
        tilt = math.cos(x[ly.EULER.start]) * math.cos(x[ly.EULER.start + 1])
        return LawOutput((self.weight_n / tilt, 0.0, 0.0, 0.0), tuple(e),
                         (("steps", self.steps),))

    def reset(self):
        self.steps = 0

    def take_state(self, previous):
        pass

    def describe(self):
        return f"controller {STANDIN}: hover thrust {self.weight_n:.3f} N"


@pytest.fixture
def standin():
    registry.register(STANDIN, HoverLaw)
    yield STANDIN
    registry.unregister(STANDIN)


def hover_state(z=-2.0):
    x = np.zeros(15)
    x[ly.POSITION.start + 2] = z
    return x


def test_the_builtin_laws_implement_the_protocol():
    for name in ("tlqr", "pd"):
        law = ControllerCore(MODEL, ControllerConfig(controller=name)).law
        assert isinstance(law, ControlLaw), name
        out = law.step(0.0, 0.004, hover_state().tolist(), ly.make_reference(z_ned_m=-2.0))
        assert out.command[0] == pytest.approx(MODEL.weight_n) and len(out.error) == 8


def test_a_registered_law_flies_through_the_core(standin):
    from coquad_control import CONTROLLERS
    assert standin in CONTROLLERS and CONTROLLERS[0] == "tlqr"
    core = ControllerCore(MODEL, ControllerConfig(controller=standin))
    assert isinstance(core.law, ControlLaw) and core.gains is None
    assert core.describe().startswith(f"controller {standin}")
    x = hover_state(-2.0)
    x[ly.EULER.start] = 0.1
    assert core.update(0.0, x, None) == "idle" and core.command == [0.0] * 4
    assert core.update(0.004, x, ly.make_reference(z_ned_m=-2.5)) == "nominal"
    assert core.command == [MODEL.weight_n / math.cos(0.1), 0.0, 0.0, 0.0]
    assert core.error[0] == 0.1 and core.error[6] == pytest.approx(0.5) and not core.degraded
    x[0] = math.nan                                   # the core's hold and failsafe around it
    assert core.update(0.008, x, ly.make_reference()) == "hold" and core.degraded
    assert core.command[0] == MODEL.weight_n / math.cos(0.1)
    assert core.update(1.0, x, ly.make_reference()) == "failsafe"


def test_a_law_registered_by_module_path_is_the_builtin_exactly():
    registry.register("tlqr_by_path", "coquad_control.linear_laws:build_tlqr")
    try:
        a = ControllerCore(MODEL, ControllerConfig(controller="tlqr"))
        b = ControllerCore(MODEL, ControllerConfig(controller="tlqr_by_path"))
        x, ref = hover_state(-1.9), ly.make_reference((0.05, 0.0, 0.0), z_ned_m=-2.0)
        for k in range(5):
            a.update(0.004 * k, x, ref)
            b.update(0.004 * k, x, ref)
            assert a.command == b.command and a.error == b.error
    finally:
        registry.unregister("tlqr_by_path")


def test_names_are_checked():
    with pytest.raises(ValueError, match=r"controller: must be one of \('tlqr', 'pd'"):
        ControllerConfig(controller="lee_se3")
    with pytest.raises(ValueError, match="registered already"):
        registry.register("pd", HoverLaw)
    with pytest.raises(ValueError, match="identifier"):
        registry.register("no way", HoverLaw)


def test_the_controller_node_builds_a_registered_law(standin, ros_context):
    rclpy = pytest.importorskip("rclpy")
    from rclpy.parameter import Parameter

    from coquad_control.controller_node import ControllerNode
    ctrl = ControllerNode(context=ros_context,
                          parameter_overrides=[Parameter("controller", value=standin)])
    try:
        assert isinstance(ctrl.core.law, HoverLaw)
        r = ctrl.set_parameters([Parameter("controller", value="pd")])
        assert r[0].successful and ctrl.core.config.controller == "pd"
        r = ctrl.set_parameters([Parameter("controller", value="lee_se3")])
        assert not r[0].successful and standin in r[0].reason
    finally:
        ctrl.destroy_node()
    assert rclpy.ok(context=ros_context)
