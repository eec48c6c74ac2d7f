"""A record cut short (recorder killed, disk full) is made complete again."""

from pathlib import Path

from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer
import pytest

from coquad_tools.record_repair import is_complete, main, repair


def _write(path: Path, n: int, finish: bool, chunk_size: int = 512) -> None:
    f = open(path, "wb")
    w = Writer(f, compression=CompressionType.ZSTD, chunk_size=chunk_size)
    w.start(profile="ros2", library="test")
    sid = w.register_schema(name="std_msgs/msg/String", encoding="ros2msg", data=b"string data")
    cid = w.register_channel(topic="/chatter", message_encoding="cdr", schema_id=sid)
    for i in range(n):
        w.add_message(channel_id=cid, log_time=i, publish_time=i,
                      data=bytes(40) + bytes([i % 256]), sequence=i)
    if finish:
        w.finish()
    else:
        w.flush()        # what the recorder has flushed before it was killed
    f.close()


def _messages(path: Path) -> int:
    with open(path, "rb") as f:
        return sum(1 for _ in make_reader(f).iter_messages())


def test_complete_file_is_left_alone(tmp_path):
    p = tmp_path / "run.mcap"
    _write(p, 100, finish=True)
    before = p.read_bytes()
    r = repair(p)
    assert not r.repaired and r.messages == 100 and p.read_bytes() == before


def test_file_without_footer_is_repaired_and_keeps_every_flushed_message(tmp_path):
    p = tmp_path / "run.mcap"
    _write(p, 300, finish=False)
    assert not is_complete(p)
    r = repair(p)
    assert r.repaired and r.messages == 300
    assert is_complete(p) and _messages(p) == 300


def test_file_cut_in_a_chunk_keeps_what_precedes(tmp_path, capsys):
    p = tmp_path / "run.mcap"
    _write(p, 300, finish=False)
    data = p.read_bytes()
    p.write_bytes(data[: len(data) * 2 // 3])          # killed in the middle of a write
    assert main([str(p)]) == 0
    assert "repaired" in capsys.readouterr().out
    n = _messages(p)
    assert 0 < n < 300


@pytest.mark.parametrize("argv", [[], ["-h"], ["a", "b"]])
def test_cli_usage(argv):
    assert main(argv) == 2


@pytest.mark.parametrize("content", [b"", b"# coquad flight report\n" * 300, bytes(range(256))])
def test_a_file_that_is_not_an_mcap_is_refused_and_left_as_it_is(tmp_path, capsys, content):
    p = tmp_path / "report.md"
    p.write_bytes(content)
    assert main([str(p)]) == 1
    assert p.read_bytes() == content
    assert "not an MCAP" in capsys.readouterr().err
    assert sorted(x.name for x in tmp_path.iterdir()) == ["report.md"]


def test_a_directory_is_refused(tmp_path, capsys):
    assert main([str(tmp_path)]) == 1
    assert "directory" in capsys.readouterr().err


def test_a_repaired_copy_that_does_not_read_back_leaves_the_original(tmp_path, monkeypatch):
    import coquad_tools.record_repair as rr
    p = tmp_path / "run.mcap"
    _write(p, 300, finish=False)
    before = p.read_bytes()
    monkeypatch.setattr(rr, "count_messages", lambda path: 299)     # one message lost on the way
    with pytest.raises(OSError, match="299 messages read back of 300"):
        repair(p)
    assert p.read_bytes() == before
    assert sorted(x.name for x in tmp_path.iterdir()) == ["run.mcap"]
