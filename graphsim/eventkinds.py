"""Layer 1: the kinds of trace event, each declared once: its name and its fields.

A record is what the kernel hands its instruments: [t, kind, node, entity,
*values], `kind` an EventKind whose `fields` name the values, in order. From
the declaration come the fast paths, generated once per kind:

- `kind.emit(kernel, node, entity, *values)`: a function of exactly those
  values (a wrong count is a TypeError) that builds the record and sinks it;
  the hottest sites build the same list inline, `[now, KIND, node, entity,
  *values]`, and a test checks every record's length against its kind;
- `kind.line(seq, flat, i)`: the canonical JSON line of the record at
  flat[i:] (compact, sorted keys: exactly json.dumps(sort_keys=True,
  separators=(",", ":"), ensure_ascii=False)), an f-string compiled per kind;
- `kind.write(out, seq, flat, i)`: the same line, appended to `out` in pieces:
  the text between the values is made once per node and entity, so only the
  numbers are formatted per record. The compiled build streams with it (a
  native loop beats the f-string); interpreted, the f-string is faster, and
  `lines_text` picks for the build that runs.

A kind may have several declarations (a drop of a queue_full sample also
names the sample that pushed it out); `EventKind.of(name, fields)` finds the
declaration of a layout, or makes one for fields an instrument brought.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from typing import Any, Final

RESERVED = ("seq", "t", "kind", "node", "entity")  # every event's own keys


@cache
def _json() -> tuple[Callable[[Any], str], Callable[[str], str]]:
    """(encode any value, encode a str) as the canonical lines have them (json loaded when first needed)."""
    import json

    encoder = json.JSONEncoder(sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return encoder.encode, json.encoder.encode_basestring  # what the encoder does with a str (ensure_ascii=False)


# A value in a line: str and int (the usual ones) by hand, the rest as json does them.
_VALUE = "({0} if (x := r[i + {1}]).__class__ is str else str(x) if x.__class__ is int else J(x))"


class EventKind:
    """One kind of trace event with one layout of fields, and the encoders generated from it."""

    __slots__ = ("_encode", "_encode_str", "_heads", "_kept", "_plan", "_sorted", "emit", "fields", "line",
                 "name", "plain", "size")

    def __init__(self, name: str, fields: tuple[Any, ...] = ()) -> None:
        clash = [f for f in fields if f in RESERVED]
        if clash:  # it would overwrite the event's own seq, t, kind, node or entity
            from graphsim.kernel_errors import GraphsimInternalError

            raise GraphsimInternalError(f"trace field {clash[0]!r} is reserved for every event; name it otherwise")
        self.name = name
        self.fields = fields
        self.size = len(fields)
        # Compiled on first use (importing graphsim compiles nothing), then called directly.
        self.line: Callable[[int, list[Any], int], str] = self._first_line
        self.emit: Callable[..., None] = self._first_emit
        # Field names that are identifiers, none twice: the fast writers; other names go through a dict.
        keys = [*RESERVED, *fields]
        self.plain = all(isinstance(f, str) and f.isidentifier() for f in fields) and len(set(keys)) == len(keys)
        # The plan of write(): the keys in sorted order with where each value is (see _WHERE), and the
        # positions of the values formatted per record (seq and t and the fields, -1 for seq).
        self._sorted: list[tuple[str, int]] = []
        self._plan: list[int] = []
        if self.plain:
            where = _WHERE | {f: 4 + j for j, f in enumerate(fields)}
            self._sorted = [(key, where[key]) for key in sorted(keys)]
            self._plan = [w for _, w in self._sorted if w not in (_KIND, _NODE, _ENTITY)]
        self._heads: dict[str, dict[str, list[str]]] = {}  # node -> entity -> the text between the values
        self._kept = 0  # how many texts _heads holds (bounded: see _MAX_HEADS)
        self._encode: Callable[[Any], str] | None = None  # json's, loaded when the first line is written
        self._encode_str: Callable[[str], str] | None = None
        if len(_LAYOUTS) < 4096:  # graphsim's own are a few dozen; instruments' fields bring a few more
            _LAYOUTS[(name, fields)] = self

    @staticmethod
    def of(name: str, fields: tuple[Any, ...]) -> EventKind:
        """The declaration of this layout (made now if none was: fields an instrument or a user brought)."""
        kind = _LAYOUTS.get((name, fields))
        return kind if kind is not None else EventKind(name, fields)

    def _first_line(self, seq: int, r: list[Any], i: int) -> str:
        self.line = _line_writer(self)
        return self.line(seq, r, i)

    def _first_emit(self, kernel: Any, node: str, entity: str, *values: Any) -> None:
        self.emit = _emitter(self)
        self.emit(kernel, node, entity, *values)

    def write(self, out: list[str], seq: int, r: list[Any], i: int) -> None:
        """Append the line of the record at r[i:] to `out`, in pieces (no newline): the same text as
        line(seq, r, i)."""
        if not self.plain:
            out.append(self.line(seq, r, i))
            return
        node = r[i + 2]
        entity = r[i + 3]
        texts: list[str] | None = None
        if type(node) is str and type(entity) is str:
            by_entity = self._heads.get(node)
            if by_entity is not None:
                texts = by_entity.get(entity)
        if texts is None:
            texts = self._texts(node, entity)
        encode = self._encode
        encode_str = self._encode_str
        assert encode is not None and encode_str is not None  # _texts loaded them
        out.append(texts[0])
        j = 1
        for k in self._plan:
            x = seq if k < 0 else r[i + k]
            if type(x) is int:
                out.append(str(x))
            elif type(x) is str:
                out.append(encode_str(x))
            else:
                out.append(encode(x))
            out.append(texts[j])
            j += 1

    def _texts(self, node: Any, entity: Any) -> list[str]:
        """The constant text of this kind's lines for one node and entity: what comes before, between and
        after the values of the plan. Kept for the next record of the pair, up to _MAX_HEADS pairs."""
        if self._encode is None:
            self._encode, self._encode_str = _json()
        encode = self._encode
        texts: list[str] = []
        text = "{"
        for n, (key, w) in enumerate(self._sorted):
            text += ("," if n else "") + encode(key) + ":"
            if w == _KIND:
                text += encode(self.name)
            elif w == _NODE:
                text += encode(node)
            elif w == _ENTITY:
                text += encode(entity)
            else:
                texts.append(text)
                text = ""
        texts.append(text + "}")
        if type(node) is str and type(entity) is str and self._kept < _MAX_HEADS:
            self._kept += 1
            self._heads.setdefault(node, {})[entity] = texts
        return texts

    def pairs(self, values: list[Any] | tuple[Any, ...]) -> tuple[Any, ...]:
        """Field names and values alternating: ("pub", 3, "n", 7)."""
        return tuple(x for item in zip(self.fields, values, strict=True) for x in item)

    def __repr__(self) -> str:
        return f"EventKind({self.name!r}, {self.fields!r})"


_LAYOUTS: dict[tuple[str, tuple[Any, ...]], EventKind] = {}
# Where write() finds a key's value: a record position, or one of these. seq is write()'s argument; the
# kind, node and entity are folded into the constant text.
_SEQ: Final = -1
_KIND: Final = -2
_NODE: Final = 2
_ENTITY: Final = 3
_WHERE: Final = {"seq": _SEQ, "t": 0, "kind": _KIND, "node": _NODE, "entity": _ENTITY}
BATCH_LINES: Final = 512  # lines a trace writes, and hashes, at a time (streamed or kept)
_MAX_HEADS: Final = 16384  # (node, entity) texts kept per kind: a few per entity of a large graph
# Compiled by mypyc (a .so, not this .py): write() in a native loop beats the f-string; interpreted, not.
NATIVE: Final = not __file__.endswith(".py")


def lines_text(records: list[list[Any]], seq: int) -> str:
    """The lines of these records, numbered from seq, each ending in a newline: a streamed batch."""
    if not NATIVE:
        return "\n".join([r[1].line(s, r, 0) for s, r in enumerate(records, seq)]) + "\n"
    out: list[str] = []
    for r in records:
        kind: EventKind = r[1]
        kind.write(out, seq, r, 0)
        out.append("\n")
        seq += 1
    return "".join(out)


def flat_text(flat: list[Any], i: int, seq: int, count: int) -> tuple[str, int, int]:
    """The lines of up to `count` records kept one after another in `flat` from position i (a Recorder's
    kept trace), numbered from seq, each ending in a newline; where the record after them starts; and
    how many lines there are."""
    out: list[str] = []
    end = len(flat)
    first = seq
    while seq - first < count and i < end:
        kind: EventKind = flat[i + 1]
        if NATIVE:
            kind.write(out, seq, flat, i)
        else:
            out.append(kind.line(seq, flat, i))
        out.append("\n")
        i += 4 + kind.size
        seq += 1
    return "".join(out), i, seq - first


class LineBatch:
    """Records streamed as lines: sink() keeps each record and, every `size` of them and at flush(),
    hands their lines (numbered on from the last, see lines_text) to `write` as one text. Compiled with
    the kernel, so the per-record step costs no interpreted call; write=None only counts."""

    __slots__ = ("count", "pending", "size", "write")

    def __init__(self, write: Callable[[str], None] | None, size: int = BATCH_LINES) -> None:
        self.write = write
        self.size = size
        self.count = 0  # records flushed
        self.pending: list[list[Any]] = []

    def sink(self, record: list[Any]) -> None:
        pending = self.pending
        pending.append(record)
        if len(pending) >= self.size:
            self.flush()

    def flush(self) -> None:
        pending = self.pending
        if not pending:
            return
        write = self.write
        if write is not None:
            write(lines_text(pending, self.count))  # if it raises (a full disk), nothing counts as written
        self.count += len(pending)
        pending.clear()

    def __len__(self) -> int:
        return self.count + len(self.pending)


def _emitter(kind: EventKind) -> Callable[..., None]:
    values = ", ".join(f"v{j}" for j in range(kind.size))
    head = f"def emit(kernel, node, entity{', ' if values else ''}{values}):\n"
    source = head + f"    kernel.sink([kernel.now, K, node, entity{', ' if values else ''}{values}])\n"
    namespace: dict[str, Any] = {"K": kind}
    exec(compile(source, "<graphsim event emitter>", "exec"), namespace)
    emit: Callable[..., None] = namespace["emit"]
    return emit


def _line_writer(kind: EventKind) -> Callable[[int, list[Any], int], str]:
    encode, encode_str = _json()
    name, fields = kind.name, kind.fields
    if not kind.plain:
        def slow(seq: int, r: list[Any], i: int) -> str:  # names that are not identifiers: the dict does it
            obj: dict[str, Any] = {"seq": seq, "t": r[i], "kind": name, "node": r[i + 2], "entity": r[i + 3]}
            for j, f in enumerate(fields):
                obj[f] = r[i + 4 + j]
            return encode(obj)

        return slow
    parts = []
    for key, where in kind._sorted:  # seq is the argument, the kind a constant, the rest r[i + where]
        expr = "str(seq)" if where == _SEQ else "KIND" if where == _KIND else _VALUE.format("E(x)", where)
        parts.append(encode(key) + ":{" + expr + "}")  # identifiers: nothing to escape
    source = "def line(seq, r, i):\n    return f'{{" + ",".join(parts) + "}}'\n"
    namespace: dict[str, Any] = {"E": encode_str, "J": encode, "KIND": encode(name)}
    exec(compile(source, "<graphsim trace line writer>", "exec"), namespace)
    line: Callable[[int, list[Any], int], str] = namespace["line"]
    return line


# -- graphsim's event kinds -------------------------------------------------------------------------
# Topics (ROS2-BEHAVIOUR A, B): a sample is named by its writer's gid (pub) and its number there (n).
PUBLISH: Final = EventKind("publish", ("pub", "n"))
PUBLISH_MESSAGE: Final = EventKind("publish", ("pub", "n", "size", "msg"))  # World(trace_messages=True)
PUBLISH_TO: Final = EventKind("publish", ("pub", "n", "to"))  # a reliable resend to one reader
PUBLISH_BLOCKED: Final = EventKind("publish_blocked", ("pub", "waiting_for"))
PUBLISH_FAILED: Final = EventKind("publish_failed", ("pub", "waited_ns", "waiting_for"))
DELIVER: Final = EventKind("deliver", ("pub", "n"))
TAKE: Final = EventKind("take", ("pub", "n"))
DROP: Final = EventKind("drop", ("reason", "pub", "n"))
DROP_FOR: Final = EventKind("drop", ("reason", "pub", "n", "sub"))  # dropped on the way to one reader
DROP_PUSHED_OUT: Final = EventKind("drop", ("reason", "pub", "n", "by_pub", "by_n"))  # queue_full: the drop ledger
DROP_RESPONSE: Final = EventKind("drop", ("reason", "request"))  # a service response nobody waits for
MATCH: Final = EventKind("match", ("pub", "sub"))
INCOMPATIBLE: Final = EventKind("incompatible", ("pub", "sub", "policy"))  # of type
INCOMPATIBLE_QOS: Final = EventKind("incompatible", ("pub", "sub", "policy", "reason"))
# Executors (C)
CALLBACK_START: Final = EventKind("callback_start")
CALLBACK_END: Final = EventKind("callback_end")
CALLBACK_ERROR: Final = EventKind("callback_error", ("error",))
# Services, actions, parameters (E, F, G)
REQUEST_TIMEOUT: Final = EventKind("request_timeout", ("request",))
GOAL: Final = EventKind("goal", ("goal", "event", "from", "to"))
PARAM: Final = EventKind("param", ("change", "type", "value"))
# Entities and nodes
CREATE: Final = EventKind("create", ("what",))
CREATE_TIMER: Final = EventKind("create", ("what", "period"))
CREATE_TYPED: Final = EventKind("create", ("what", "type"))  # services, clients, action servers and clients
CREATE_ENDPOINT: Final = EventKind("create", ("what", "type", "qos", "gid"))  # publishers and subscriptions
DESTROY: Final = EventKind("destroy")
NODE_CRASHED: Final = EventKind("node_crashed", ("error",))
NODE_PAUSED: Final = EventKind("node_paused")
NODE_RESUMED: Final = EventKind("node_resumed")
PARTICIPANT_LOST: Final = EventKind("participant_lost", ("lease_ns",))
# Logs, faults, checks
LOG: Final = EventKind("log", ("level", "text"))
FAULT: Final = EventKind("fault", ("what", "detail"))
LIVENESS: Final = EventKind("liveness", ("what", "held", "after_ns"))
