"""Make a flight record that lost its end (recorder killed, disk full) readable again.

An MCAP file written up to a crash has its header, schemas, channels and every chunk flushed
before the crash, but no summary and no footer, so a seeking reader (Foxglove, ``ros2 bag``,
``mcap.reader.make_reader``) refuses it. ``repair`` streams what is there and writes it again
as a complete file (summary, indexes, footer), in the place of the original.

It never destroys what it cannot read: a file that does not start with the MCAP magic (a
report, an empty file, a directory) is refused and left as it is. The repaired copy is written
beside the original (``NAME.repairing``), flushed to disk and read back with a seeking reader;
only if it opens and holds every message recovered does it replace the original, atomically
(``os.replace``). No ``.orig`` copy is kept: the repaired file holds every message a reader
can get out of the original, and the original is never touched if the copy fails.

    python -m coquad_tools.record_repair runs/demo/run.mcap     # exit 0 done, 1 refused, 2 usage
"""

from __future__ import annotations

from dataclasses import dataclass
import os
from pathlib import Path
import sys

from mcap.exceptions import McapError
from mcap.reader import NonSeekingReader, make_reader
from mcap.writer import CompressionType, Writer

#: the first bytes of every MCAP file (the MCAP specification, "Magic")
MAGIC = b"\x89MCAP0\r\n"


class NotMcapError(ValueError):
    """The file is not an MCAP file (or is empty): it is refused, and left as it is."""


class RepairError(OSError):
    """The repaired copy did not read back whole: the original is left as it is."""


@dataclass(frozen=True)
class RepairResult:
    repaired: bool       # False: the file was complete already
    messages: int        # messages in the file now
    error: str = ""      # how the original ended (when repaired)


def is_complete(path: Path) -> bool:
    """True if a seeking reader opens the file (it has its summary and footer)."""
    try:
        with open(path, "rb") as f:
            return make_reader(f).get_summary() is not None
    except (McapError, OSError, ValueError, EOFError):
        return False


def check_mcap(path: Path) -> None:
    """Raise ``NotMcapError`` unless ``path`` is a file that starts with the MCAP magic."""
    path = Path(path)
    if path.is_dir():
        raise NotMcapError(f"{path} is a directory, not an MCAP file")
    with open(path, "rb") as f:
        head = f.read(len(MAGIC))
    if not head:
        raise NotMcapError(f"{path} is empty, not an MCAP file; left as it is")
    if head != MAGIC:
        raise NotMcapError(f"{path} is not an MCAP file (it starts with {head!r}, an MCAP "
                           f"with {MAGIC!r}); left as it is")


def count_messages(path: Path) -> int:
    """Messages a seeking reader finds in ``path`` (it must open: summary and footer)."""
    with open(path, "rb") as f:
        reader = make_reader(f)
        if reader.get_summary() is None:
            raise RepairError(f"{path}: the repaired copy has no summary")
        return sum(1 for _ in reader.iter_messages(log_time_order=False))


def repair(path: Path) -> RepairResult:
    """Rewrite ``path`` from what a streaming read recovers, if it is not complete.

    Raises ``NotMcapError`` if it is not an MCAP file, ``OSError`` if it cannot be read or
    the repaired copy cannot be written or does not read back whole; the original is then
    left as it was."""
    path = Path(path)
    check_mcap(path)
    if is_complete(path):
        with open(path, "rb") as f:
            stats = make_reader(f).get_summary().statistics
        return RepairResult(False, stats.message_count if stats else 0)
    tmp = path.with_name(path.name + ".repairing")
    count, error = 0, ""
    try:
        with open(path, "rb") as src:
            header = NonSeekingReader(src).get_header()
    except Exception:  # noqa: BLE001 - not even a header: an empty record
        header = None
    with open(path, "rb") as src, open(tmp, "wb") as dst:
        writer = Writer(dst, compression=CompressionType.ZSTD)
        schemas: dict[int, int] = {}
        channels: dict[int, int] = {}
        writer.start(profile=header.profile if header else "ros2",
                     library=header.library if header else "coquad_tools.record_repair")
        try:
            reader = NonSeekingReader(src)
            for schema, channel, message in reader.iter_messages(log_time_order=False):
                if schema is not None and schema.id not in schemas:
                    schemas[schema.id] = writer.register_schema(
                        name=schema.name, encoding=schema.encoding, data=schema.data)
                if channel.id not in channels:
                    channels[channel.id] = writer.register_channel(
                        topic=channel.topic, message_encoding=channel.message_encoding,
                        schema_id=schemas.get(channel.schema_id, 0),
                        metadata=dict(channel.metadata))
                writer.add_message(channel_id=channels[channel.id],
                                   log_time=message.log_time, publish_time=message.publish_time,
                                   data=message.data, sequence=message.sequence)
                count += 1
        except Exception as exc:  # noqa: BLE001 - a cut file ends with any of several errors
            error = f"{type(exc).__name__}: {exc}"
        src.seek(0)
        try:
            for record in NonSeekingReader(src).iter_metadata():   # the refused writers
                writer.add_metadata(record.name, dict(record.metadata))
        except Exception:  # noqa: BLE001, S110 - what precedes the cut is kept
            pass
        writer.finish()
        dst.flush()
        os.fsync(dst.fileno())
    try:
        kept = count_messages(tmp)
        if kept != count:
            raise RepairError(f"{tmp}: {kept} messages read back of {count} written")
    except Exception as exc:
        tmp.unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise
        raise RepairError(f"{tmp}: the repaired copy does not read back ({exc})") from None
    os.replace(tmp, path)
    return RepairResult(True, count, error or "no summary or footer")


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1 or args[0].startswith("-"):
        print("usage: python -m coquad_tools.record_repair FILE.mcap", file=sys.stderr)
        return 2
    try:
        r = repair(Path(args[0]))
    except NotMcapError as exc:
        print(f"record_repair: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:
        print(f"record_repair: {exc}", file=sys.stderr)
        return 1
    print(f"{args[0]}: " + (f"repaired ({r.error}); {r.messages} messages kept" if r.repaired
                            else f"complete, {r.messages} messages; nothing to do"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
