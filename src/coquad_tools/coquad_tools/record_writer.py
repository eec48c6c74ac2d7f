"""Writing a flight record as the recorder writes it (docs/interfaces.md): one channel per
topic, ``ros2msg`` schemas with the full definition (``msgdefs``), CDR payloads,
``log_time`` = ``publish_time`` = the message's sim time, ZSTD chunks. The runner's record
(``coquad_campaign.record``) and the tests' synthetic records write through ``write_mcap``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

from coquad_ros.msgdefs import message_definition


def type_name(cls) -> str:
    """``pkg/msg/Type`` of a message class."""
    return f"{cls.__module__.split('.')[0]}/msg/{cls.__name__}"


def write_mcap(path: Path, library: str, types: Mapping[str, type],
               messages: Iterable[tuple[str, int, bytes]], *,
               channel_name: Callable[[str], str] | None = None,
               chunk_size: int = 1024 * 1024,
               metadata: Mapping[str, Mapping[str, str]] | None = None) -> Path:
    """Write ``path``: a channel per topic of ``types`` (topic -> message class, registered in
    its order, one schema per type), then ``messages`` ``(topic, t_ns, CDR bytes)``, their
    sequence numbers their order. ``channel_name`` maps a topic to the name written (default:
    itself); ``metadata``: name -> key-values, metadata records written after the messages."""
    from mcap.writer import CompressionType, Writer

    with open(path, "wb") as f:
        w = Writer(f, compression=CompressionType.ZSTD, chunk_size=chunk_size)
        w.start(profile="ros2", library=library)
        schemas: dict[str, int] = {}
        channels: dict[str, int] = {}
        for topic, cls in types.items():
            name = type_name(cls)
            if name not in schemas:
                schemas[name] = w.register_schema(
                    name=name, encoding="ros2msg", data=message_definition(name).encode())
            channels[topic] = w.register_channel(
                topic=channel_name(topic) if channel_name else topic, message_encoding="cdr",
                schema_id=schemas[name])
        for seq, (topic, t_ns, data) in enumerate(messages):
            w.add_message(channel_id=channels[topic], log_time=t_ns, publish_time=t_ns,
                          data=data, sequence=seq)
        for name, values in (metadata or {}).items():
            w.add_metadata(name, dict(values))
        w.finish()
    return Path(path)
