"""The runner's flight from memory (``Record.flight``: what the case's report and the
in-process tests read, ``coquad_testing.in_process.fly(...).flight``) is what ``read_run``
reads from the run.mcap the runner writes: every row of every series, the statuses, the
counts. A test may then read the flight without writing its record."""

import numpy as np
import pytest

from coquad_campaign.case import fly_with_rows
from coquad_tools.recording import read_run

SERIES = ("state", "estimate", "reference", "position_reference", "system_command",
          "tracking_error")


def same_series(a, b, what: str) -> None:
    assert (a is None) == (b is None), what
    if a is None:
        return
    assert np.array_equal(a.step, b.step) and np.array_equal(a.t_s, b.t_s), what
    assert a.fields.keys() == b.fields.keys(), what
    for name in a.fields:
        assert np.array_equal(a[name], b[name], equal_nan=True), f"{what}.{name}"


@pytest.mark.parametrize("sensing", ["ideal", "mocap"])
def test_the_flight_from_memory_is_its_record_read(sensing, tmp_path):
    args = ["--duration", "1.5", "--sensing", sensing, "--set", "sim:disturbance.gust_std_n=0.3"]
    _, memory = fly_with_rows(args, tmp_path, record=True)
    read = read_run(tmp_path)
    assert (read.estimate is not None) == (sensing != "ideal")
    for key in SERIES:
        same_series(getattr(memory, key), getattr(read, key), key)
    assert memory.agents.keys() == read.agents.keys() == {1, 2}
    for j in read.agents:
        same_series(memory.agents[j], read.agents[j], f"agent {j}")
    assert memory.counts == read.counts
    assert np.array_equal(memory.state_steps_raw, read.state_steps_raw)
    assert memory.diagnostics == read.diagnostics
    assert memory.status_history == read.status_history
    assert memory.sim_status_history == read.sim_status_history
