"""Layer 6: the trace: every event of a run, as JSON Lines.

Line 1 of a trace file is a header {"format": 3, "graphsim", "scenario",
"params", "seed", "until"} (a launch's also lists its "programs", each with
its command line, the sha256 of its file and its absolute path, which older
traces lack); then one line per event {"seq", "t" (int ns), "kind", "node",
"entity", ...}; the last line is {"end": {"events": N, "digest": D}},
so a file cut short says so. The digest is sha256 over the canonical event
lines (compact JSON, sorted keys, one '\\n' after each); header and end line
are not part of it. Format-1 files (no end line, programs as plain command
lines) are still read.

Traces are data: they are parsed with json, never eval'd or unpickled, and
reading one never runs anything it names. Files are read line by line with a
bounded line length, and written to a temporary file renamed into place when
complete.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import IO, Any

from graphsim._version import __version__
from graphsim.errors import GraphsimError
from graphsim.eventkinds import BATCH_LINES, EventKind, LineBatch, flat_text

# 3: parameter events, the drop ledger's by_pub/by_n, and (World(trace_messages=True)) each publish's message
# and CDR size; traces of format 1 and 2 read the same, without them.
TRACE_FORMAT = 3
READABLE_FORMATS = (1, 2, 3)
MAX_LINE_BYTES = 16 * 2**20  # no event comes near it; a file with a longer line is not a trace

# One event as the kernel hands it over: [t, kind, node, entity, *values], kind an EventKind whose fields
# name the values: [5, DELIVER, "/s", "sub:/t", 3, 7].
Record = list[Any]
Event = tuple[int, str, str, str, tuple[Any, ...]]  # (t, kind, node, entity, fields: names and values alternating)


def canonical_line(seq: int, event: Event) -> str:
    """The event's line: compact JSON with sorted keys, exactly what json.dumps(sort_keys=True,
    separators=(",", ":")) would give (its kind's compiled writer makes it, see graphsim.eventkinds)."""
    t, kind, node, entity, fields = event
    layout = EventKind.of(kind, tuple(fields[::2]))
    return layout.line(seq, [t, layout, node, entity, *fields[1::2]], 0)


class Recorder:
    """An Instrument that keeps every event and can stream it.

    Kept events live in one flat list, record after record (see Record): no
    object per event, so a trace of millions of events is compact and the
    garbage collector has nothing to look at. With `stream`, each event is
    written as a line when it happens (in batches, see LineBatch) and the
    digest is computed on the way; with keep=False nothing stays in memory.
    """

    def __init__(self, *, keep: bool = True, stream: IO[str] | None = None,
                 header: dict[str, Any] | None = None) -> None:
        self._keep = keep
        self.keeps_events = keep  # events() works (a streaming-only recorder keeps none)
        self._flat: list[Any] = []
        self._stream = stream
        self._hash = hashlib.sha256() if stream is not None else None
        self._finished = False
        if stream is not None and header is not None:
            stream.write(json.dumps(make_header(**header), sort_keys=True) + "\n")
        # Streamed (or, keep=False without a stream, only counted) records not yet written: see flush.
        self._batch = LineBatch(self._write if stream is not None else None)
        # What the kernel hands each Record to (see graphsim.kernel.Instrument).
        self.sink: Callable[[Record], None] = (self._flat.extend if stream is None and keep
                                               else self._take if keep else self._batch.sink)

    def record(self, t: int, kind: str, node: str, entity: str, fields: dict[str, Any] | None) -> None:
        layout = EventKind.of(kind, tuple(fields) if fields else ())
        self.sink([t, layout, node, entity, *(fields.values() if fields else ())])

    def _take(self, record: Record) -> None:
        self._flat.extend(record)
        self._batch.sink(record)

    def _write(self, text: str) -> None:
        self._stream.write(text)  # type: ignore[union-attr]
        self._hash.update(text.encode())  # type: ignore[union-attr]

    def flush(self) -> None:
        """Write the streamed events not yet written: they go out in batches (their lines made in one go,
        one write and one hash update per batch); every World.run(), digest() and finish() ends with one."""
        self._batch.flush()

    def __len__(self) -> int:
        if self._stream is not None or not self._keep:
            return len(self._batch)
        return sum(1 for _ in self._starts())

    def _starts(self) -> Iterator[int]:
        """Where each kept record starts in the flat list."""
        flat = self._flat
        i = 0
        while i < len(flat):
            yield i
            i += 4 + flat[i + 1].size

    def _iter_events(self) -> Iterator[Event]:
        flat = self._flat
        for i in self._starts():
            kind = flat[i + 1]
            yield flat[i], kind.name, flat[i + 2], flat[i + 3], kind.pairs(flat[i + 4:i + 4 + kind.size])

    def lines(self) -> Iterator[str]:
        self._require_kept()
        flat = self._flat
        for seq, i in enumerate(self._starts()):
            yield flat[i + 1].line(seq, flat, i)

    def events(self, *kinds: str) -> list[dict[str, Any]]:
        """Every event as a dict (the parsed form of its line); given kinds, only the events of those kinds
        (the others are not decoded at all: a long run's end-of-run account reads goals among millions)."""
        if not kinds:
            return [json.loads(line) for line in self.lines()]
        self._require_kept()
        flat = self._flat
        return [json.loads(flat[i + 1].line(seq, flat, i)) for seq, i in enumerate(self._starts())
                if flat[i + 1].name in kinds]

    def to_dataframe(self) -> Any:
        """Its events as a pandas DataFrame (graphsim.observe.frames.events_frame)."""
        from graphsim.observe.frames import events_frame

        return events_frame(self)

    def texts(self) -> Iterator[tuple[str, int]]:
        """The kept trace as text in batches: (lines, each ending in a newline; how many)."""
        self._require_kept()
        flat = self._flat
        i = seq = 0
        while i < len(flat):
            text, i, n = flat_text(flat, i, seq, BATCH_LINES)
            seq += n
            yield text, n

    def digest(self) -> str:
        if self._hash is not None:
            self.flush()
            return self._hash.hexdigest()
        h = hashlib.sha256()
        for text, _ in self.texts():
            h.update(text.encode())
        return h.hexdigest()

    def finish(self) -> None:
        """A streaming Recorder's end line (event count and digest): the file is complete."""
        if self._stream is not None and not self._finished:
            self.flush()
            self._finished = True
            self._stream.write(json.dumps(end_line(self._batch.count, self.digest()), sort_keys=True) + "\n")

    def write_jsonl(self, path: str | Path, header: dict[str, Any], *, protect: Iterable[str | Path] = ()) -> None:
        """The whole trace to `path`, atomically (see write_trace_file); never over a file in `protect`."""
        write_trace_texts(path, header, self.texts(), protect=protect)

    def _require_kept(self) -> None:
        if not self._keep:
            raise GraphsimError("this Recorder was made with keep=False; read the streamed file instead")


def make_header(
    *, scenario: str | None, params: dict[str, Any], seed: int, until: float, **extra: Any
) -> dict[str, Any]:
    return {"format": TRACE_FORMAT, "graphsim": __version__, "scenario": scenario, "params": params,
            "seed": seed, "until": until, **extra}


def end_line(events: int, digest: str) -> dict[str, Any]:
    return {"end": {"events": events, "digest": digest}}


class TraceFileError(GraphsimError, ValueError):
    """A trace file that cannot be read, or a trace that cannot be written where asked."""


def write_trace_file(path: str | Path, header: dict[str, Any], lines: Iterable[str], *,
                     protect: Iterable[str | Path] = ()) -> None:
    """Header, event lines and end line to `path`: written beside it under a temporary name and renamed
    into place once complete, so a reader never sees half a trace; refuses to replace any file in
    `protect` (the programs a launch ran, the trace a replay reads)."""
    write_trace_texts(path, header, ((line + "\n", 1) for line in lines), protect=protect)


def check_trace_path(path: str | Path, protect: Iterable[str | Path] = ()) -> Path:
    """Where a trace can be written (checked before a run, so a long run does not end in this error)."""
    text = str(path)
    if not text:
        raise TraceFileError("--trace needs a file name, got ''; e.g. --trace run.jsonl")
    target = Path(text)
    if target.is_dir():
        raise TraceFileError(f"trace {text!r} is a directory; name a file, e.g. {text.rstrip('/')}/run.jsonl")
    real = os.path.realpath(target)
    for other in protect:
        if os.path.realpath(other) == real:
            raise TraceFileError(f"refusing to write the trace over {text!r}, an input of this run; pick another name")
    if not target.parent.is_dir():
        raise TraceFileError(f"cannot write trace {text!r}: folder {str(target.parent)!r} does not exist; create "
                             "it, or name a file in a folder that does")
    return target


def write_trace_texts(path: str | Path, header: dict[str, Any], texts: Iterable[tuple[str, int]], *,
                      protect: Iterable[str | Path] = ()) -> None:
    """write_trace_file, the event lines given in batches: (lines, each ending in a newline; how many)."""
    target = check_trace_path(path, protect)
    tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    digest = hashlib.sha256()
    count = 0
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(json.dumps(make_header(**header) if "format" not in header else header, sort_keys=True) + "\n")
            for text, lines in texts:
                f.write(text)
                digest.update(text.encode())
                count += lines
            f.write(json.dumps(end_line(count, digest.hexdigest()), sort_keys=True) + "\n")
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _check_header(where: str, header: Any) -> dict[str, Any]:
    if not isinstance(header, dict) or "format" not in header:
        raise TraceFileError(f"{where} line 1 is not a trace header; was this file written by graphsim?")
    fmt = header["format"]
    if not isinstance(fmt, int) or isinstance(fmt, bool):
        raise TraceFileError(f"{where} line 1: format must be an int, got {fmt!r}")
    if fmt not in READABLE_FORMATS:
        newer = fmt > max(READABLE_FORMATS)
        raise TraceFileError(f"{where} is trace format {fmt}; this graphsim reads formats "
                             f"{', '.join(map(str, READABLE_FORMATS))}" + ("; upgrade graphsim" if newer else ""))
    kinds: dict[str, tuple[type, ...]] = {"seed": (int,), "until": (int, float), "params": (dict,),
                                          "scenario": (str, type(None))}
    for key, types in kinds.items():
        value = header.get(key)
        if not isinstance(value, types) or isinstance(value, bool):
            names = " or ".join("null" if t is type(None) else t.__name__ for t in types)
            raise TraceFileError(f"{where} line 1: header field {key!r} must be {names}, got {value!r}")
    if header["seed"] < 0 or not header["until"] > 0 or not math.isfinite(header["until"]):
        raise TraceFileError(f"{where} line 1: seed must be >= 0 and until > 0, got {header['seed']!r}, "
                             f"{header['until']!r}")
    programs = header.get("programs")
    if programs is not None:
        ok = isinstance(programs, list) and programs and all(
            isinstance(p, str) or (isinstance(p, dict) and isinstance(p.get("command"), str)
                                   and isinstance(p.get("sha256"), str)) for p in programs)
        if not ok:
            raise TraceFileError(f"{where} line 1: header field 'programs' must list the launched programs")
    return header


_EVENT_KEYS: dict[str, type] = {"seq": int, "t": int, "kind": str, "node": str, "entity": str}


class TraceReader:
    """A trace file read as a stream: `header`, then iterate its event lines as (line number, canonical
    text, event). Memory stays bounded whatever the file's size; anything malformed (a line that is not
    JSON or not an event, a wrong header field, a line past MAX_LINE_BYTES, a file cut short, an end
    line that disagrees with the events) raises TraceFileError naming the line."""

    def __init__(self, path: str | Path, *, strict_end: bool = True) -> None:
        self.path = str(path)
        # strict_end=False: an end line that disagrees with the events is noted in `end_mismatch`, not
        # raised (a replay reports how an edited file diverges, then says it was edited).
        self.strict_end = strict_end
        self.end_mismatch: str | None = None
        self.where = f"trace {self.path!r}"
        try:
            self._file: IO[bytes] = open(self.path, "rb")
        except OSError as exc:
            raise TraceFileError(f"cannot read {self.where}: {exc.strerror}") from None
        self.lineno = 0
        first = self._line()
        if first is None:
            raise TraceFileError(f"{self.where} is empty; a trace starts with a header line")
        self.header = _check_header(self.where, self._json(first))
        self.end: dict[str, Any] | None = None
        self.events = 0

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> TraceReader:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _line(self) -> str | None:
        raw = self._file.readline(MAX_LINE_BYTES + 1)
        if not raw:
            return None
        self.lineno += 1
        if len(raw) > MAX_LINE_BYTES:
            raise TraceFileError(f"{self.where} line {self.lineno} is longer than {MAX_LINE_BYTES} bytes; "
                                 "this is not a graphsim trace")
        if not raw.endswith(b"\n"):
            raise TraceFileError(f"{self.where} is truncated at line {self.lineno} (it ends mid-line); the run "
                                 "that wrote it did not finish")
        try:
            return raw[:-1].decode("utf-8")
        except UnicodeDecodeError:
            raise TraceFileError(f"{self.where} line {self.lineno} is not UTF-8 text") from None

    def _json(self, text: str) -> Any:
        try:
            return json.loads(text)
        except json.JSONDecodeError as exc:
            raise TraceFileError(f"{self.where} line {self.lineno} is not JSON: {exc.msg}") from None
        except RecursionError:
            raise TraceFileError(f"{self.where} line {self.lineno} is nested too deeply to be an event") from None

    def __iter__(self) -> Iterator[tuple[int, str, dict[str, Any]]]:
        digest = hashlib.sha256()
        while True:
            text = self._line()
            if text is None:
                if self.header["format"] >= 2:
                    raise TraceFileError(f"{self.where} is truncated at line {self.lineno + 1}: it has no end line "
                                         "(the run that wrote it did not finish)")
                return
            event = self._json(text)
            if not isinstance(event, dict):
                raise TraceFileError(f"{self.where} line {self.lineno} is not an event object")
            if "end" in event and "seq" not in event:
                self._check_end(event, digest.hexdigest())
                return
            for key, kind in _EVENT_KEYS.items():
                value = event.get(key)
                if not isinstance(value, kind) or isinstance(value, bool):
                    raise TraceFileError(f"{self.where} line {self.lineno}: event field {key!r} must be "
                                         f"{kind.__name__}, got {value!r}")
            digest.update((text + "\n").encode())
            self.events += 1
            yield self.lineno, text, event

    def _check_end(self, line: dict[str, Any], digest: str) -> None:
        end = line["end"]
        if not isinstance(end, dict) or end.get("events") != self.events or end.get("digest") != digest:
            text = (f"{self.where} line {self.lineno}: the end line says {end!r}, but the file has "
                    f"{self.events} events with digest {digest}: the file was changed or corrupted")
            if self.strict_end:
                raise TraceFileError(text)
            self.end_mismatch = text
        if self._file.readline(1):
            raise TraceFileError(f"{self.where} has lines after its end line (line {self.lineno + 1})")
        self.end = end


def events_of(source: Any) -> Iterator[dict[str, Any]]:
    """The events of a Recorder, a trace file (streamed), or an iterable of event dicts, in order."""
    if isinstance(source, (str, Path)):
        with TraceReader(source) as reader:
            for _, _, event in reader:
                yield event
        return
    events = getattr(source, "events", None)
    yield from (events() if callable(events) else source)


def read_jsonl(path: str | Path) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """(header, events) of a trace file, validated (all in memory: for small traces and tests)."""
    with TraceReader(path) as reader:
        events = [event for _, _, event in reader]
        return reader.header, events


def digest_of_events(events: list[dict[str, Any]]) -> str:
    h = hashlib.sha256()
    for ev in events:
        h.update(json.dumps(ev, sort_keys=True, separators=(",", ":"), ensure_ascii=False).encode())
        h.update(b"\n")
    return h.hexdigest()
