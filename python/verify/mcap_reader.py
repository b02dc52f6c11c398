"""A reader of MCAP files written from the format's specification (https://mcap.dev/spec),
independent of the simulator's writer and of the ``mcap`` package.

It walks the records of the data section, opens uncompressed chunks, and yields the messages
of the topics asked for, decoding only their JSON payloads. Compressed chunks (zstd, lz4) are
refused with a clear error: our logs never use them.
"""

from __future__ import annotations

import json
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Iterable, Iterator, List, Optional, Set

MAGIC = b"\x89MCAP0\r\n"

# Record opcodes (spec, "Records").
HEADER, FOOTER, SCHEMA, CHANNEL, MESSAGE, CHUNK = 0x01, 0x02, 0x03, 0x04, 0x05, 0x06
DATA_END = 0x0F


class McapFormatError(ValueError):
    """The file is not a complete MCAP file this reader understands."""


@dataclass(frozen=True)
class Message:
    """One decoded message: its topic, log time [s] and JSON payload."""

    topic: str
    ns: int
    data: Dict[str, Any]

    @property
    def time(self) -> float:
        """Log time [s]."""
        return self.ns * 1e-9


def _string(buf: memoryview, at: int) -> tuple[str, int]:
    (n,) = struct.unpack_from("<I", buf, at)
    at += 4
    return bytes(buf[at : at + n]).decode("utf-8"), at + n


class _Walker:
    def __init__(self, topics: Optional[Set[str]]) -> None:
        self.topics = topics
        self.channels: Dict[int, str] = {}
        self.wanted: Set[int] = set()
        self.ended = False

    def records(self, buf: memoryview, start: int, end: int) -> Iterator[Message]:
        at = start
        while at < end:
            if at + 9 > end:
                raise McapFormatError(f"a record header is cut off at byte {at}")
            op = buf[at]
            (length,) = struct.unpack_from("<Q", buf, at + 1)
            body = at + 9
            if body + length > end:
                raise McapFormatError(f"record 0x{op:02x} at byte {at} runs past the end")
            if op == CHANNEL:
                (cid, _schema) = struct.unpack_from("<HH", buf, body)
                topic, _ = _string(buf, body + 4)
                self.channels[cid] = topic
                if self.topics is None or topic in self.topics:
                    self.wanted.add(cid)
            elif op == MESSAGE:
                (cid,) = struct.unpack_from("<H", buf, body)
                if cid in self.wanted:
                    (log_time,) = struct.unpack_from("<Q", buf, body + 6)
                    payload = bytes(buf[body + 22 : body + length])
                    yield Message(self.channels[cid], log_time, json.loads(payload))
            elif op == CHUNK:
                # start, end, uncompressed size, crc, compression, records.
                pos = body + 8 + 8 + 8 + 4
                compression, pos = _string(buf, pos)
                (size,) = struct.unpack_from("<Q", buf, pos)
                pos += 8
                if compression:
                    raise McapFormatError(f"compressed chunk ({compression}) not supported")
                yield from self.records(buf, pos, pos + size)
            elif op == DATA_END:
                self.ended = True
                return
            at = body + length


def read_messages(path: Path | str, topics: Optional[Iterable[str]] = None) -> List[Message]:
    """Every message of ``topics`` (all topics if ``None``) in file order.

    Raises :class:`McapFormatError` for a file that is not a complete MCAP file (bad magic,
    a record cut off, no data-end record).
    """
    raw = Path(path).read_bytes()
    if raw[: len(MAGIC)] != MAGIC or raw[-len(MAGIC) :] != MAGIC:
        raise McapFormatError(f"{path}: no MCAP magic at both ends (a torn or foreign file)")
    walker = _Walker(set(topics) if topics is not None else None)
    out = list(walker.records(memoryview(raw), len(MAGIC), len(raw) - len(MAGIC)))
    if not walker.ended:
        raise McapFormatError(f"{path}: the data section has no end record")
    return out


def by_topic(messages: Iterable[Message]) -> Dict[str, List[Message]]:
    """Group messages by topic, each list in file order."""
    out: Dict[str, List[Message]] = {}
    for m in messages:
        out.setdefault(m.topic, []).append(m)
    return out
