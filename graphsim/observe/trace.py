"""Layer 6: the trace: every event of a run, as JSON Lines.

Line 1 of a trace file is a header {"format": 1, "graphsim", "scenario",
"params", "seed", "until"}; every other line is one event {"seq", "t" (int
ns), "kind", "node", "entity", ...}. The digest is sha256 over the canonical
event lines (compact JSON, sorted keys, one '\\n' after each); the header is
not part of it. Traces are data: they are parsed with json, never eval'd or
unpickled.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any

from graphsim._version import __version__
from graphsim.errors import GraphsimError
from graphsim.kernel import flat_fields

TRACE_FORMAT = 1
_RESERVED = ("seq", "t", "kind", "node", "entity")

# One event as the kernel hands it over: (t, kind, node, entity, n, *fields), the n fields alternating
# names and values: (5, "deliver", "/s", "sub:/t", 4, "pub", 3, "n", 7).
Record = list[Any]
Event = tuple[int, str, str, str, tuple[Any, ...]]  # (t, kind, node, entity, fields)

_ENCODER = json.JSONEncoder(sort_keys=True, separators=(",", ":"), ensure_ascii=False)
_encode_str = json.encoder.encode_basestring  # what _ENCODER does with a str (ensure_ascii=False)
# Per set of field names: (index into (seq, t, kind, node, entity, *values), '"key":') in sorted key
# order, or None where the names clash (then the dict does it, as before).
_PLANS: dict[tuple[Any, ...], tuple[tuple[int, str], ...] | None] = {}


def _plan(names: tuple[Any, ...]) -> tuple[tuple[int, str], ...] | None:
    keys = [*_RESERVED, *names]
    plan = None
    if all(isinstance(k, str) for k in names) and len(set(keys)) == len(keys):
        place = {k: i for i, k in enumerate(keys)}
        plan = tuple((place[k], _ENCODER.encode(k) + ":") for k in sorted(keys))
    _PLANS[names] = plan
    return plan


def canonical_line(seq: int, event: Event) -> str:
    """The event's line: compact JSON with sorted keys. Streaming writes millions of these, so the key
    order is worked out once per set of field names and ints and strs are encoded directly; the
    result is exactly what json.dumps(sort_keys=True, separators=(",", ":")) would give."""
    t, kind, node, entity, fields = event
    names = fields[0::2]
    plan = _PLANS[names] if names in _PLANS else _plan(names)
    if plan is None:
        obj: dict[str, Any] = {"seq": seq, "t": t, "kind": kind, "node": node, "entity": entity}
        for i in range(0, len(fields), 2):
            obj[fields[i]] = fields[i + 1]
        return _ENCODER.encode(obj)
    values = (seq, t, kind, node, entity, *fields[1::2])
    parts = []
    for i, key in plan:
        v = values[i]
        kind_of = type(v)
        parts.append(key + (str(v) if kind_of is int else _encode_str(v) if kind_of is str else _ENCODER.encode(v)))
    return "{" + ",".join(parts) + "}"


class Recorder:
    """An Instrument that keeps every event and can stream it.

    Kept events live in one flat list, record after record (see Record): no
    object per event, so a trace of millions of events is compact and the
    garbage collector has nothing to look at. With `stream`, each event is
    written as a line when it happens and the digest is computed on the way;
    with keep=False nothing stays in memory.
    """

    def __init__(self, *, keep: bool = True, stream: IO[str] | None = None) -> None:
        self._keep = keep
        self._flat: list[Any] = []
        self._stream = stream
        self._hash = hashlib.sha256() if stream is not None else None
        self._count = 0
        # What the kernel hands each Record to (see graphsim.kernel.Instrument).
        self.sink: Callable[[Record], None] = self._flat.extend if stream is None and keep else self._take

    def record(self, t: int, kind: str, node: str, entity: str, fields: dict[str, Any] | None) -> None:
        items = flat_fields(fields) if fields else ()
        self.sink([t, kind, node, entity, len(items), *items])

    def _take(self, record: Record) -> None:
        if self._keep:
            self._flat.extend(record)
        if self._stream is not None:
            line = canonical_line(self._count, _event(record, 0)) + "\n"
            self._stream.write(line)
            self._hash.update(line.encode())  # type: ignore[union-attr]
        self._count += 1

    def __len__(self) -> int:
        if self._stream is not None or not self._keep:
            return self._count  # _take counts
        return sum(1 for _ in self._iter_events())

    def _iter_events(self) -> Iterator[Event]:
        flat = self._flat
        i = 0
        while i < len(flat):
            yield _event(flat, i)
            i += 5 + flat[i + 4]

    def lines(self) -> Iterator[str]:
        self._require_kept()
        for seq, event in enumerate(self._iter_events()):
            yield canonical_line(seq, event)

    def events(self) -> list[dict[str, Any]]:
        """Every event as a dict (the parsed form of its line)."""
        return [json.loads(line) for line in self.lines()]

    def digest(self) -> str:
        if self._hash is not None:
            return self._hash.hexdigest()
        h = hashlib.sha256()
        for line in self.lines():
            h.update(line.encode())
            h.update(b"\n")
        return h.hexdigest()

    def write_jsonl(self, path: str | Path, header: dict[str, Any]) -> None:
        with open(path, "w", encoding="utf-8") as f:
            f.write(json.dumps(make_header(**header), sort_keys=True) + "\n")
            for line in self.lines():
                f.write(line + "\n")

    def _require_kept(self) -> None:
        if not self._keep:
            raise GraphsimError("this Recorder was made with keep=False; read the streamed file instead")


def _event(flat: list[Any], i: int) -> Event:
    n = flat[i + 4]
    return flat[i], flat[i + 1], flat[i + 2], flat[i + 3], tuple(flat[i + 5:i + 5 + n])


def make_header(
    *, scenario: str | None, params: dict[str, Any], seed: int, until: float, **extra: Any
) -> dict[str, Any]:
    return {"format": TRACE_FORMAT, "graphsim": __version__, "scenario": scenario, "params": params,
            "seed": seed, "until": until, **extra}


def read_jsonl(path: str | Path) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """(header, events) of a trace file, validated."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise GraphsimError(f"cannot read trace {str(p)!r}: {exc.strerror}") from None
    lines = text.splitlines()
    if not lines:
        raise GraphsimError(f"trace {str(p)!r} is empty; a trace starts with a header line")
    try:
        header = json.loads(lines[0])
        events = [json.loads(line) for line in lines[1:] if line]
    except json.JSONDecodeError as exc:
        raise GraphsimError(f"trace {str(p)!r} is not JSON Lines: line {exc.lineno}: {exc.msg}") from None
    if not isinstance(header, dict) or header.get("format") != TRACE_FORMAT:
        raise GraphsimError(f"trace {str(p)!r} has no format-{TRACE_FORMAT} header; was it written by graphsim?")
    return header, events


def digest_of_events(events: list[dict[str, Any]]) -> str:
    h = hashlib.sha256()
    for ev in events:
        h.update(json.dumps(ev, sort_keys=True, separators=(",", ":"), ensure_ascii=False).encode())
        h.update(b"\n")
    return h.hexdigest()
