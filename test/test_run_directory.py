"""A new run never deletes the previous one before it has started; a run whose launcher was
killed is repaired and kept (rundir, and one launch that never connects)."""

from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys

from mcap.writer import CompressionType, Writer
import pytest

from coquad_bringup import rundir
from coquad_tools.record_repair import is_complete

PREVIOUS = {"run.mcap": "previous record", "metrics.json": "{}", "report.md": "# previous",
            "run.json": "{}", "fig_a.png": "png"}


def _previous_run(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for name, text in PREVIOUS.items():
        (out / name).write_text(text)


def _unchanged(out: Path) -> bool:
    return all((out / n).is_file() and (out / n).read_text() == t for n, t in PREVIOUS.items())


def _cut_record(path: Path, n: int = 50) -> None:
    f = open(path, "wb")
    w = Writer(f, compression=CompressionType.ZSTD, chunk_size=256)
    w.start(profile="ros2", library="test")
    sid = w.register_schema(name="std_msgs/msg/String", encoding="ros2msg", data=b"string data")
    cid = w.register_channel(topic="/chatter", message_encoding="cdr", schema_id=sid)
    for i in range(n):
        w.add_message(channel_id=cid, log_time=i, publish_time=i, data=bytes(40), sequence=i)
    w.flush()                       # no summary, no footer: the recorder was killed
    f.close()


def test_a_run_that_never_starts_gets_the_previous_one_back(tmp_path):
    out = tmp_path / "run"
    _previous_run(out)
    rundir.set_aside(out, print)
    assert not (out / "run.mcap").exists()
    (out / "run.mcap").write_text("this attempt")           # the new recorder's file
    assert rundir.restore_aside(out)
    assert _unchanged(out) and not (out / rundir.ASIDE).exists()


def test_a_run_that_starts_deletes_the_previous_one(tmp_path):
    out = tmp_path / "run"
    _previous_run(out)
    rundir.set_aside(out, print)
    rundir.drop_aside(out)
    assert not (out / rundir.ASIDE).exists() and not (out / "report.md").exists()
    assert not rundir.restore_aside(out)


def test_a_launch_killed_before_the_start_is_undone_by_the_next(tmp_path):
    out = tmp_path / "run"
    _previous_run(out)
    rundir.set_aside(out, print)
    (out / "run.mcap").write_text("killed attempt")      # SIGKILL: nothing restored
    said = []
    rundir.set_aside(out, said.append)
    assert any("restored" in s for s in said)
    assert rundir.restore_aside(out) and _unchanged(out)


def test_a_run_whose_launcher_was_killed_in_flight_is_repaired_and_kept(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    _cut_record(out / "run.mcap")
    (out / "launch_params.yaml").write_text("{}")          # no run.json: never finished
    said = []
    rundir.set_aside(out, said.append)
    kept = [p for p in out.iterdir() if p.name.startswith("interrupted-")]
    assert len(kept) == 1, said
    assert is_complete(kept[0] / "run.mcap") and (kept[0] / "launch_params.yaml").is_file()
    assert not (out / "run.mcap").exists()
    assert "kept in" in said[0] and "50 messages" in said[0]


@pytest.mark.graph
def test_a_launch_that_never_connects_keeps_the_previous_run(ros_domain, tmp_path):
    out = tmp_path / "run"
    _previous_run(out)
    env = {**os.environ, "ROS_DOMAIN_ID": str(ros_domain)}
    # the recorder alone: the other nodes never come, the launcher gives up (exit 2)
    r = subprocess.run([sys.executable, "-m", "coquad_bringup", "--out", str(out), "--only",
                        "recorder", "--connect-timeout", "3", "--census-wait", "0.5",
                        "--no-report"], capture_output=True, text=True, timeout=120, env=env)
    assert r.returncode == 2, r.stdout + r.stderr
    assert _unchanged(out), sorted(p.name for p in out.iterdir())
    assert "previous run's results" in r.stdout
    assert (out / "logs" / "recorder.log").is_file()
