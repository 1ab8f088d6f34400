"""Layer 6: faults, scheduled on a World and applied in place.

Each fault starts at `at` (simulated seconds) and, when it has a duration
(`for`), is undone at its end; both moments are traced as `fault` events
(`what`: crash, restart, pause, resume, partition, heal, loss, delay, slow
and their `_end`), and listed in `Faults.applied`.

    crash      node, [restart=S]        the node's process dies; restarted S s later
    pause      node, for                no callback of the node starts (SIGSTOP)
    partition  a, b (node lists), [for] nothing passes between the two sets
    loss       [topic, publisher,       Gilbert-Elliott loss bursts
               subscriber], for,
               [p, r, loss_bad, loss_good]
    delay      [topic, publisher,       a latency spike
               subscriber], for,
               latency, [jitter]
    slow       service, for, extra      each request costs `extra` s more

A fault is written as words, `crash node=/server at=2 restart=0.5`, as a
mapping (a TOML table, a dict), or as a Fault. `random count=N from=T0 to=T1
[kinds=...]` draws N faults from the World's RNG stream "faults" over the
nodes and topics there are when the run starts.

A process is what a crash kills and a restart brings back. A World-API node is
one process; give it a factory (`restartable(node, factory)`) to restart it. A
launched program registers itself (graphsim.compat.launcher), so a crash of
any of its nodes kills it all and a restart runs the program again.
"""

from __future__ import annotations

import math
import shlex
import weakref
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from graphsim.errors import GraphsimError
from graphsim.eventkinds import FAULT
from graphsim.kernel import MAX_SECONDS, seconds_to_ns
from graphsim.node import Node
from graphsim.transport.link import GilbertElliott, Link, LinkRule
from graphsim.world import World


class FaultError(GraphsimError, ValueError):
    """A fault that cannot be applied: unknown kind or option, a bad value, a target that is not there."""


# kind -> option -> (kind of value, required); "at" is every fault's, "for" its duration.
_NUM, _TEXT, _LIST = "number", "text", "list"
OPTIONS: dict[str, dict[str, tuple[str, bool]]] = {
    "crash": {"node": (_TEXT, True), "restart": (_NUM, False)},
    "pause": {"node": (_TEXT, True), "for": (_NUM, True)},
    "partition": {"a": (_LIST, True), "b": (_LIST, True), "for": (_NUM, False)},
    "loss": {"topic": (_TEXT, False), "publisher": (_TEXT, False), "subscriber": (_TEXT, False), "for": (_NUM, True),
             "p": (_NUM, False), "r": (_NUM, False), "loss_bad": (_NUM, False), "loss_good": (_NUM, False)},
    "delay": {"topic": (_TEXT, False), "publisher": (_TEXT, False), "subscriber": (_TEXT, False),
              "for": (_NUM, True), "latency": (_NUM, True), "jitter": (_NUM, False)},
    "slow": {"service": (_TEXT, True), "for": (_NUM, True), "extra": (_NUM, True)},
}
RANDOM_OPTIONS = {"count": _NUM, "from": _NUM, "to": _NUM, "kinds": _LIST, "stream": _TEXT}
SYNTAX = "KIND key=value ... (e.g. 'crash node=/server at=2 restart=0.5'; kinds: " + ", ".join(OPTIONS) + ")"


def _fqn(name: str) -> str:
    return name if name.startswith("/") or any(c in name for c in "*?[") else "/" + name


@dataclass(frozen=True)
class Fault:
    """One fault: its kind, start (seconds), duration (None: for good) and options (see OPTIONS)."""

    kind: str
    at: float
    duration: float | None = None
    options: Mapping[str, Any] = field(default_factory=dict)

    @classmethod
    def from_mapping(cls, given: Mapping[str, Any], *, where: str = "fault") -> Fault:
        """A fault from a mapping of kind, at, for and options: validated, every problem named."""
        items = dict(given)
        kind = items.pop("kind", None)
        if kind not in OPTIONS:
            raise FaultError(f"{where}: unknown fault kind {kind!r}; use one of {', '.join(OPTIONS)}")
        allowed = OPTIONS[kind]
        if "at" not in items:
            raise FaultError(f"{where}: a {kind} fault needs at=SECONDS (when it starts)")
        at = _number(where, "at", items.pop("at"))
        options: dict[str, Any] = {}
        for key, value in items.items():
            if key not in allowed:
                raise FaultError(f"{where}: a {kind} fault has no option {key!r}; its options: at, "
                                 f"{', '.join(allowed)}")
            shape = allowed[key][0]
            if shape == _NUM:
                options[key] = _number(where, key, value)
            elif shape == _LIST:
                names = value.split(",") if isinstance(value, str) else value
                if not isinstance(names, (list, tuple)) or not names or not all(
                        isinstance(n, str) and n for n in names):
                    raise FaultError(f"{where}: {key} must be node names, e.g. {key}=/a,/b; got {value!r}")
                options[key] = tuple(_fqn(n) for n in names)
            else:
                if not isinstance(value, str) or not value:
                    raise FaultError(f"{where}: {key} must be a name, got {value!r}")
                options[key] = _fqn(value) if key in ("node", "topic", "publisher", "subscriber", "service") \
                    else value
        missing = [k for k, (_, required) in allowed.items() if required and k not in options]
        if missing:
            raise FaultError(f"{where}: a {kind} fault needs {', '.join(f'{k}=...' for k in missing)}")
        duration = options.pop("for", None)
        if duration is not None and duration <= 0:
            raise FaultError(f"{where}: for must be seconds > 0, got {duration!r}")
        try:  # the link's own checks, naming the bad value
            if kind == "loss":
                GilbertElliott(p=options.get("p", 0.1), r=options.get("r", 0.3),
                               loss_bad=options.get("loss_bad", 1.0), loss_good=options.get("loss_good", 0.0))
            if kind == "delay":
                Link(latency=options["latency"], jitter=options.get("jitter", 0.0))
        except GraphsimError as exc:
            raise FaultError(f"{where}: {exc}") from None
        return cls(kind, at, duration, options)

    @classmethod
    def parse(cls, text: str) -> Fault:
        """A fault from words: `crash node=/server at=2 restart=0.5`."""
        return cls.from_mapping(_words(text, SYNTAX), where=f"--fault {text!r}")

    def to_mapping(self) -> dict[str, Any]:
        out: dict[str, Any] = {"kind": self.kind, "at": self.at}
        if self.duration is not None:
            out["for"] = self.duration
        for key, value in self.options.items():
            out[key] = list(value) if isinstance(value, tuple) else value
        return out

    def words(self) -> str:
        """The fault as `--fault` takes it."""
        parts = [self.kind, f"at={self.at:g}"]
        if self.duration is not None:
            parts.append(f"for={self.duration:g}")
        for key, value in self.options.items():
            text = ",".join(value) if isinstance(value, tuple) else (f"{value:g}" if isinstance(value, float)
                                                                     else str(value))
            parts.append(f"{key}={text}")
        return " ".join(parts)


def _number(where: str, key: str, value: Any) -> float:
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            raise FaultError(f"{where}: {key} must be a number of seconds, got {value!r}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0 \
            or value > MAX_SECONDS:
        raise FaultError(f"{where}: {key} must be a finite number >= 0 (at most {MAX_SECONDS}), got {value!r}")
    return float(value)


def _words(text: str, syntax: str) -> dict[str, Any]:
    try:
        words = shlex.split(text)
    except ValueError as exc:
        raise FaultError(f"--fault {text!r}: {exc}; write {syntax}") from None
    if not words:
        raise FaultError(f"an empty --fault; write {syntax}")
    out: dict[str, Any] = {"kind": words[0]}
    for word in words[1:]:
        key, eq, value = word.partition("=")
        if not eq or not key:
            raise FaultError(f"--fault {text!r}: {word!r} is not key=value; write {syntax}")
        if key in out:
            raise FaultError(f"--fault {text!r}: {key} given twice")
        out[key] = value
    return out


def parse_faults(texts: Sequence[str]) -> list[Fault | RandomFaults]:
    """--fault arguments: faults, and `random ...` draws (made when the run starts)."""
    out: list[Fault | RandomFaults] = []
    for text in texts:
        if text.strip().startswith("random"):
            out.append(RandomFaults.from_mapping(_words(text, SYNTAX), where=f"--fault {text!r}"))
        else:
            out.append(Fault.parse(text))
    return out


def load_fault_file(path: str) -> list[Fault | RandomFaults]:
    """A TOML fault file: `[[fault]]` tables of kind, at, for and options (and `[[random]]` draws)."""
    import tomllib

    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except OSError as exc:
        raise FaultError(f"cannot read fault file {path}: {exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise FaultError(f"fault file {path} is not TOML: {exc}") from None
    unknown = sorted(set(data) - {"fault", "random"})
    if unknown:
        raise FaultError(f"fault file {path}: unknown table {unknown[0]!r}; use [[fault]] and [[random]]")
    out: list[Fault | RandomFaults] = []
    for i, table in enumerate(data.get("fault", [])):
        out.append(Fault.from_mapping(table, where=f"{path} fault #{i + 1}"))
    for i, table in enumerate(data.get("random", [])):
        out.append(RandomFaults.from_mapping({"kind": "random", **table}, where=f"{path} random #{i + 1}"))
    return out


@dataclass(frozen=True)
class RandomFaults:
    """`count` faults drawn from the World's RNG stream `stream`, starting in [start, end)."""

    count: int
    start: float
    end: float
    kinds: tuple[str, ...] = ("crash", "pause", "partition", "loss", "delay")
    stream: str = "faults"

    @classmethod
    def from_mapping(cls, given: Mapping[str, Any], *, where: str) -> RandomFaults:
        items = {k: v for k, v in given.items() if k != "kind"}
        for key in items:
            if key not in RANDOM_OPTIONS:
                raise FaultError(f"{where}: random has no option {key!r}; its options: {', '.join(RANDOM_OPTIONS)}")
        for key in ("count", "from", "to"):
            if key not in items:
                raise FaultError(f"{where}: random needs count=N from=SECONDS to=SECONDS")
        count = _number(where, "count", items["count"])
        if count != int(count) or not 1 <= count <= 1000:
            raise FaultError(f"{where}: count must be a whole number from 1 to 1000, got {items['count']!r}")
        start, end = _number(where, "from", items["from"]), _number(where, "to", items["to"])
        if not start < end:
            raise FaultError(f"{where}: from must be before to, got from={start:g} to={end:g}")
        kinds = items.get("kinds", cls.kinds)
        kinds = tuple(kinds.split(",")) if isinstance(kinds, str) else tuple(kinds)
        bad = [k for k in kinds if k not in ("crash", "pause", "partition", "loss", "delay")]
        if bad or not kinds:
            raise FaultError(f"{where}: random kinds must be among crash, pause, partition, loss, delay; got "
                             f"{','.join(kinds) or 'none'}")
        return cls(int(count), start, end, kinds, str(items.get("stream", "faults")))

    def to_mapping(self) -> dict[str, Any]:
        return {"kind": "random", "count": self.count, "from": self.start, "to": self.end, "kinds": list(self.kinds),
                "stream": self.stream}

    def words(self) -> str:
        return (f"random count={self.count} from={self.start:g} to={self.end:g} kinds={','.join(self.kinds)} "
                f"stream={self.stream}")

    def draw(self, world: World) -> list[Fault]:
        """The faults, from the nodes and topics of the World as it is now (deterministic for its seed); each
        starts no earlier than now."""
        rng = world.rng(self.stream)
        nodes = sorted(n.fqn for n in world.nodes if not n.crashed)
        topics = sorted(t for t in world.topics.topics if not t.startswith(("/rosout", "/parameter_events")))
        out = []
        for _ in range(self.count):
            kind = rng.choice(self.kinds)
            at = max(round(rng.uniform(self.start, self.end), 3), world.now)
            span = round(rng.uniform(0.1, max(0.1, (self.end - self.start) / 2)), 3)
            if kind in ("crash", "pause", "partition") and len(nodes) < (2 if kind == "partition" else 1):
                kind = "delay"
            if kind in ("loss", "delay") and not topics:
                continue
            if kind == "crash":
                out.append(Fault(kind, at, None, {"node": rng.choice(nodes)}))
            elif kind == "pause":
                out.append(Fault(kind, at, span, {"node": rng.choice(nodes)}))
            elif kind == "partition":
                shuffled = list(nodes)
                rng.shuffle(shuffled)
                cut = rng.randint(1, len(shuffled) - 1)
                out.append(Fault(kind, at, span, {"a": tuple(sorted(shuffled[:cut])),
                                                  "b": tuple(sorted(shuffled[cut:]))}))
            elif kind == "loss":
                out.append(Fault(kind, at, span, {"topic": rng.choice(topics), "p": 0.2, "r": 0.3}))
            else:
                out.append(Fault(kind, at, span, {"topic": rng.choice(topics),
                                                  "latency": round(rng.uniform(0.01, 0.5), 3)}))
        return out


class Process(Protocol):
    """What a crash kills and a restart brings back (a World-API node, a launched program)."""

    name: str

    def owns(self, node: Node) -> bool: ...

    def kill(self, reason: str) -> None: ...

    def restart(self) -> None: ...

    @property
    def restartable(self) -> bool: ...


class NodeProcess:
    """A World-API node as a process of its own; restarted by calling `factory(world)`."""

    def __init__(self, world: World, fqn: str, factory: Callable[[World], Any] | None) -> None:
        self.world = world
        self.name = fqn
        self.factory = factory

    def owns(self, node: Node) -> bool:
        return node.fqn == self.name

    def kill(self, reason: str) -> None:
        self.world.node(self.name).crash(reason)

    @property
    def restartable(self) -> bool:
        return self.factory is not None

    def restart(self) -> None:
        assert self.factory is not None
        self.factory(self.world)


_SCHEDULES: weakref.WeakKeyDictionary[World, Faults] = weakref.WeakKeyDictionary()


def existing_faults(world: World) -> Faults | None:
    """The World's fault schedule if it has one (Faults.of makes one)."""
    return _SCHEDULES.get(world)


class Faults:
    """A World's fault schedule. Add faults before or during a run; each applies at its time.

        >>> from graphsim.world import World
        >>> world = World()
        >>> node = world.create_node("worker")
        >>> faults = Faults.of(world)
        >>> faults.add("pause node=/worker at=1 for=0.5")
        >>> world.run(until=2.0)
        >>> [(t, what) for t, what, _ in faults.applied]
        [(1.0, 'pause'), (1.5, 'resume')]
    """

    def __init__(self, world: World) -> None:
        if world in _SCHEDULES:
            raise FaultError("this World has a fault schedule already; use Faults.of(world)")
        _SCHEDULES[world] = self
        self.world = world
        self.processes: list[Any] = []  # Process objects, the latest registered first to be asked
        self.applied: list[tuple[float, str, str]] = []  # (seconds, what, detail), as traced
        self.scheduled: list[Fault] = []
        self._down: dict[str, None] = {}  # nodes a crash fault took down (an ordered set)

    @classmethod
    def of(cls, world: World) -> Faults:
        """The World's fault schedule (made on first use): scenarios, launches and --fault share it."""
        found = _SCHEDULES.get(world)
        return found if found is not None else cls(world)

    # -- processes ----------------------------------------------------------------------
    def restartable(self, node: str | Node, factory: Callable[[World], Any]) -> None:
        """Let a crash of `node` be restarted: factory(world) builds it again (its node of the same name)."""
        fqn = node.fqn if isinstance(node, Node) else _fqn(node)
        self.processes.append(NodeProcess(self.world, fqn, factory))

    def register(self, process: Any) -> None:
        """A process (see Process) that owns some nodes: a launched program."""
        self.processes.append(process)

    def _process_of(self, fqn: str) -> Any:
        nodes = [n for n in self.world.nodes if n.fqn == fqn and not n.crashed]
        for process in reversed(self.processes):
            if process.name == fqn or (nodes and process.owns(nodes[-1])):
                return process
        if not nodes:
            names = ", ".join(sorted({n.fqn for n in self.world.nodes if not n.crashed})) or "none"
            raise FaultError(f"no running node {fqn} to fault at t={self.world.now:g} s; running nodes: {names}")
        return NodeProcess(self.world, fqn, None)

    # -- scheduling ---------------------------------------------------------------------
    def add(self, fault: Fault | RandomFaults | Mapping[str, Any] | str) -> None:
        """Schedule a fault, or a random draw of faults (made at its `from` time, over the graph as it is then)."""
        if isinstance(fault, str):
            for item in parse_faults([fault]):
                self.add(item)
            return
        if isinstance(fault, Mapping):
            fault = RandomFaults.from_mapping(fault, where="random faults") if fault.get("kind") == "random" \
                else Fault.from_mapping(fault)
        if isinstance(fault, RandomFaults):
            draw = fault

            def drawn(_: object = None) -> None:  # from the graph as it is then (a launch's programs are up)
                for item in draw.draw(self.world):
                    self.add(item)

            start = seconds_to_ns(fault.start, what="random from")
            if start > self.world.now_ns:
                self.world.kernel.call_at(start, drawn)
            else:
                drawn()
            return
        if not isinstance(fault, Fault):
            raise FaultError(f"a fault must be a Fault, a mapping or words; got {type(fault).__name__} {fault!r}")
        if fault.kind == "crash" and "restart" in fault.options and self._known_unrestartable(fault.options["node"]):
            raise FaultError(f"fault {fault.words()!r}: node {fault.options['node']} cannot be restarted; register "
                             "it with faults.restartable(node, factory) (launched programs restart by themselves)")
        at_ns = seconds_to_ns(fault.at, what="a fault's at")
        if at_ns < self.world.now_ns:
            raise FaultError(f"fault {fault.words()!r} starts at {fault.at:g} s, before now ({self.world.now:g} s)")
        self.scheduled.append(fault)
        self.world.kernel.call_at(at_ns, lambda _: self._start(fault))

    def _known_unrestartable(self, fqn: str) -> bool:
        exists = any(n.fqn == fqn for n in self.world.nodes)
        if not exists:
            return False  # made later (by a program, a scripted action): decided when the fault starts
        try:
            return not self._process_of(fqn).restartable
        except FaultError:
            return False

    def _note(self, what: str, detail: str, node: str = "") -> None:
        self.applied.append((self.world.now, what, detail))
        kernel = self.world.kernel
        if kernel.tracing:
            FAULT.emit(kernel, node, "fault", what, detail)

    def _later(self, seconds: float, fn: Callable[[], None]) -> None:
        self.world.kernel.call_at(self.world.now_ns + seconds_to_ns(seconds, what="a fault's for"), lambda _: fn())

    def _start(self, fault: Fault) -> None:
        o = fault.options
        kind = fault.kind
        if kind in ("crash", "pause") and self._gone(o["node"]):
            # It ran once and is down now (another fault's crash): nothing to do, and said so.
            self._note(f"{kind}_skipped", f"{o['node']} is not running", o["node"])
            return
        if kind == "crash":
            process = self._process_of(o["node"])
            if "restart" in o and not process.restartable:
                raise FaultError(f"fault {fault.words()!r}: node {o['node']} cannot be restarted; register it with "
                                 "faults.restartable(node, factory)")
            self._note("crash", process.name, o["node"])
            self._down[o["node"]] = None
            process.kill(f"fault injected: crash at t={fault.at:g} s")
            if "restart" in o:
                def restart() -> None:
                    if not self._live(o["node"]):
                        self._down.pop(o["node"], None)
                        self._note("restart", process.name, o["node"])
                        process.restart()
                    else:  # restarted meanwhile (another fault's restart, a respawn)
                        self._note("restart_skipped", f"{o['node']} is running already", o["node"])

                self._later(o["restart"], restart)
        elif kind == "pause":
            node = self._running(o["node"])
            self._note("pause", node.fqn, node.fqn)
            node.pause()

            def resume() -> None:
                self._note("resume", node.fqn, node.fqn)
                node.resume()

            self._later(_duration(fault), resume)
        elif kind == "partition":
            rules = [LinkRule(Link(down=True), publisher=x, subscriber=y)
                     for side, other in ((o["a"], o["b"]), (o["b"], o["a"])) for x in side for y in other]
            detail = f"{','.join(o['a'])} | {','.join(o['b'])}"
            self._note("partition", detail)
            for rule in rules:
                self.world.add_link_rule(rule)
            if fault.duration is not None:
                def heal() -> None:
                    self._note("heal", detail)
                    for rule in rules:
                        self.world.remove_link_rule(rule)

                self._later(fault.duration, heal)
        elif kind in ("loss", "delay"):
            if kind == "loss":
                burst = GilbertElliott(p=o.get("p", 0.1), r=o.get("r", 0.3), loss_bad=o.get("loss_bad", 1.0),
                                       loss_good=o.get("loss_good", 0.0))
                link = Link(burst=burst)
                detail = f"p={burst.p:g} r={burst.r:g} loss_bad={burst.loss_bad:g} (mean loss {burst.mean_loss:.3f})"
            else:
                link = Link(latency=o["latency"], jitter=o.get("jitter", 0.0))
                detail = f"latency={link.latency:g} s jitter={link.jitter:g} s"
            where = " ".join(f"{k}={o[k]}" for k in ("topic", "publisher", "subscriber") if k in o) or "everywhere"
            rule = self.world.add_link_rule(LinkRule(link, topic=o.get("topic"), publisher=o.get("publisher"),
                                                     subscriber=o.get("subscriber")))
            self._note(kind, f"{where}: {detail}")

            def end() -> None:
                self._note(f"{kind}_end", where)
                self.world.remove_link_rule(rule)

            self._later(_duration(fault), end)
        else:  # slow
            servers = [s for n in self.world.nodes if not n.crashed for s in n.services
                       if s.srv_name == o["service"]]
            if not servers:
                raise FaultError(f"fault {fault.words()!r}: no server of service {o['service']} at t="
                                 f"{self.world.now:g} s")
            for server in servers:
                server.set_extra_cost(o["extra"])
            self._note("slow", f"{o['service']}: +{o['extra']:g} s per request")

            def fast() -> None:
                self._note("slow_end", o["service"])
                for server in servers:
                    server.set_extra_cost(0.0)

            self._later(_duration(fault), fast)

    def _live(self, fqn: str) -> bool:
        return any(n.fqn == fqn and not n.crashed for n in self.world.nodes)

    def _gone(self, fqn: str) -> bool:
        """A fault crashed it (or a node of that name crashed) and none of that name runs now."""
        return not self._live(fqn) and (fqn in self._down or any(n.fqn == fqn for n in self.world.nodes))

    def _running(self, fqn: str) -> Node:
        for node in reversed(self.world.nodes):
            if node.fqn == fqn and not node.crashed:
                return node
        names = ", ".join(sorted({n.fqn for n in self.world.nodes if not n.crashed})) or "none"
        raise FaultError(f"no running node {fqn} to fault at t={self.world.now:g} s; running nodes: {names}")


def _duration(fault: Fault) -> float:
    assert fault.duration is not None  # required by OPTIONS for these kinds
    return fault.duration
