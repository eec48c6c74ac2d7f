"""Which readings make an estimator step (coquad_estimation.assembly.StepAssembler), pure: a
manifest's step is fused once every reading it announces is in, whatever came first, in step
order; in lockstep the odometry profile's step waits for the commands that answered the
previous state, unless the next step's manifest shows the plant went on without them."""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace

from coquad_estimation.assembly import StepAssembler
from coquad_estimation.core import EstimatorStep, Reading
from coquad_estimation.params import ESTIMATOR_NODE_PARAMETERS, estimator_config


class Core:
    """Records the steps and commands it is given."""

    def __init__(self, config) -> None:
        self.config, self.n = config, 2
        self.steps, self.commands = [], []
        self.fusion = SimpleNamespace(counters=SimpleNamespace(too_old=0))

    def step(self, k, t_ns, readings):
        self.steps.append((k, t_ns, [(r.agent, r.stamp_ns) for r in readings]))
        return EstimatorStep(None, None, ())

    def add_commands(self, t_ns, rows):
        self.commands.append((t_ns, rows))
        return ()


def _assembler(lockstep: bool) -> tuple[StepAssembler, Core, list[str]]:
    values = {s.name: s.default for s in ESTIMATOR_NODE_PARAMETERS}
    values.update({"profile": "odometry", "step_source": "manifest"})
    core = Core(replace(estimator_config(values), lockstep=lockstep))
    names = ["agent_1/odometry", "agent_2/odometry"]
    topics = [SimpleNamespace(name=n, channel=SimpleNamespace(name="odometry"), agent=j)
              for j, n in enumerate(names)]
    return StepAssembler(core, topics, lambda: 0), core, names


def _reading(j: int, t_ns: int) -> Reading:
    return Reading("odometry", j, t_ns, None)


def test_a_step_is_fused_when_its_manifest_and_every_announced_reading_are_in():
    asm, core, names = _assembler(lockstep=False)
    assert asm.sensor(names[0], _reading(0, 10)) == []
    assert asm.manifest(1, 20, {names[0]: 0, names[1]: 1}) == []   # step 0 not announced
    assert asm.manifest(0, 10, {names[0]: 1, names[1]: 1}) == []   # agent 2's reading due
    fused = asm.sensor(names[1], _reading(1, 10))                  # completes step 0 only
    assert [f.step for f in fused] == [0] and asm.last_fused_ns == 10
    fused = asm.sensor(names[1], _reading(1, 20))
    assert [(f.step, f.stamp_ns) for f in fused] == [(1, 20)]
    assert core.steps == [(0, 10, [(0, 10), (1, 10)]), (1, 20, [(1, 20)])]


def test_lockstep_waits_for_the_commands_of_the_last_state_fused():
    asm, core, names = _assembler(lockstep=True)
    assert [f.step for f in asm.manifest(0, 10, {names[0]: 0, names[1]: 0})] == [0]
    assert asm.manifest(1, 20, {names[0]: 0, names[1]: 0}) == []   # commands of state 0 due
    assert asm.command(0, 10, [1.0, 0.0, 0.0, 0.0]) == []          # agent 2's still due
    fused = asm.command(1, 10, [2.0, 0.0, 0.0, 0.0])
    assert [f.step for f in fused] == [None, 1]                    # the set, then step 1
    assert core.commands == [(10, [[1.0, 0.0, 0.0, 0.0], [2.0, 0.0, 0.0, 0.0]])]
    assert asm.manifest(2, 30, {names[0]: 0, names[1]: 0}) == []
    fused = asm.manifest(3, 40, {names[0]: 0, names[1]: 0})        # the plant went on
    assert [f.step for f in fused] == [2]
