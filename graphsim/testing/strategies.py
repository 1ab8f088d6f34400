"""Layer 7: hypothesis strategies for ROS 2 graphs (plural nouns, keyword-only options, validated).

    >>> from hypothesis import given
    >>> @given(qos_profiles(max_depth=5))
    ... def test_depth(qos):
    ...     assert 1 <= qos.depth <= 5
    >>> test_depth()

Everything shrinks toward the simple case: depth 1, RELIABLE VOLATILE, zero
cost, no faults (so a failing property reports the smallest schedule of
faults that still fails). hypothesis is a test dependency: importing this
module imports it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from hypothesis import strategies as st

from graphsim.executor.costs import Exponential, Uniform
from graphsim.faults import Fault
from graphsim.kernel import MAX_SECONDS
from graphsim.kernel_errors import InvalidArgumentError
from graphsim.msgs import Message, field_types, lookup_type
from graphsim.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from graphsim.testing.specs import graph_specs

__all__ = ["costs", "fault_schedules", "graphs", "messages", "qos_profiles", "workloads"]


def _positive(name: str, value: Any, *, integer: bool = False, zero: bool = False) -> None:
    kinds = (int,) if integer else (int, float)
    if isinstance(value, bool) or not isinstance(value, kinds) or not math.isfinite(value) \
            or value < 0 or (value == 0 and not zero) or value > MAX_SECONDS:
        raise InvalidArgumentError(f"{name} must be a finite {'int' if integer else 'number'} "
                                   f"{'>= 0' if zero else '> 0'}, got {value!r}")


def qos_profiles(*, max_depth: int = 100, reliabilities: Sequence[ReliabilityPolicy] | None = None,
                 durabilities: Sequence[DurabilityPolicy] | None = None,
                 histories: Sequence[HistoryPolicy] | None = None) -> st.SearchStrategy[QoSProfile]:
    """QoS profiles; choose among the given policies (default: RELIABLE/BEST_EFFORT, VOLATILE/TRANSIENT_LOCAL,
    KEEP_LAST/KEEP_ALL), depth 1..max_depth."""
    _positive("max_depth", max_depth, integer=True)
    rel = list(reliabilities or (ReliabilityPolicy.RELIABLE, ReliabilityPolicy.BEST_EFFORT))
    dur = list(durabilities or (DurabilityPolicy.VOLATILE, DurabilityPolicy.TRANSIENT_LOCAL))
    hist = list(histories or (HistoryPolicy.KEEP_LAST, HistoryPolicy.KEEP_ALL))
    return st.builds(lambda h, d, r, u: QoSProfile(history=h, depth=d, reliability=r, durability=u),
                     st.sampled_from(hist), st.integers(1, max_depth), st.sampled_from(rel), st.sampled_from(dur))


_PRIMITIVES: dict[str, Any] = {
    "bool": st.booleans(),
    "byte": st.binary(min_size=1, max_size=1),
    "char": st.integers(0, 255),
    "float32": st.floats(width=32, allow_nan=False, allow_infinity=False),
    "float64": st.floats(allow_nan=False, allow_infinity=False),
    "int8": st.integers(-(2**7), 2**7 - 1), "uint8": st.integers(0, 2**8 - 1),
    "int16": st.integers(-(2**15), 2**15 - 1), "uint16": st.integers(0, 2**16 - 1),
    "int32": st.integers(-(2**31), 2**31 - 1), "uint32": st.integers(0, 2**32 - 1),
    "int64": st.integers(-(2**63), 2**63 - 1), "uint64": st.integers(0, 2**64 - 1),
    "string": st.text(max_size=20), "wstring": st.text(max_size=20),
}


def _field(type_text: str, max_size: int) -> Any:
    base, _, rest = type_text.partition("[")
    base = base.split("<")[0]
    element = _PRIMITIVES.get(base)
    if element is None:
        element = messages(lookup_type(base), max_size=max_size)
    if not rest:
        return element
    bound = rest.rstrip("]")
    if bound and not bound.startswith("<="):  # fixed size: exactly that many
        n = int(bound)
        values = st.lists(element, min_size=n, max_size=n)
    else:
        limit = min(int(bound[2:]), max_size) if bound.startswith("<=") else max_size
        values = st.lists(element, max_size=limit)
    if base in ("byte",):
        return values.map(lambda xs: [x for x in xs])
    return values


def messages(msg_type: type[Message], *, max_size: int = 5) -> st.SearchStrategy[Message]:
    """Messages of `msg_type` with every field drawn within its ROS type's range (sequences up to max_size)."""
    if not (isinstance(msg_type, type) and issubclass(msg_type, Message)):
        raise InvalidArgumentError(f"messages() needs a message class (e.g. std_msgs.msg.String), got {msg_type!r}")
    _positive("max_size", max_size, integer=True, zero=True)
    fields = {name: _field(text, max_size) for name, text in field_types(msg_type).items()}
    return st.fixed_dictionaries(fields).map(lambda values: msg_type(**values))


def costs(*, max_seconds: float = 0.1, distributions: bool = True) -> st.SearchStrategy[Any]:
    """Callback costs: 0, fixed seconds up to max_seconds, and (if `distributions`) Uniform and Exponential."""
    _positive("max_seconds", max_seconds)
    fixed = st.one_of(st.just(0.0), st.floats(0.0, max_seconds, allow_nan=False))
    if not distributions:
        return fixed
    uniform = st.tuples(st.floats(0.0, max_seconds), st.floats(0.0, max_seconds)).map(
        lambda ab: Uniform(min(ab), max(ab)))
    exponential = st.floats(max_seconds / 100, max_seconds).map(lambda mean: Exponential(mean))
    return st.one_of(fixed, uniform, exponential)


def graphs(*, max_nodes: int = 4, max_topics: int = 3) -> st.SearchStrategy[dict[str, Any]]:
    """Graph specs (nodes, executors, publishers and subscriptions with types and QoS, links): JSON data, so a
    failing one prints as a replay command (graphsim.testing.specs.replay_command, run it with .run)."""
    _positive("max_nodes", max_nodes, integer=True)
    _positive("max_topics", max_topics, integer=True)
    strategy: st.SearchStrategy[dict[str, Any]] = graph_specs(max_nodes=max_nodes, max_topics=max_topics)
    return strategy


def workloads(*, max_rate_hz: float = 1000.0, max_cost: float = 0.05,
              max_duration: float = 5.0) -> st.SearchStrategy[dict[str, Any]]:
    """A publisher's workload: rate_hz, burst (messages per tick), cost (seconds per callback), duration."""
    _positive("max_rate_hz", max_rate_hz)
    _positive("max_cost", max_cost, zero=True)
    _positive("max_duration", max_duration)
    return st.fixed_dictionaries({
        "rate_hz": st.floats(min(1.0, max_rate_hz), max_rate_hz),
        "burst": st.integers(1, 5),
        "cost": st.floats(0.0, max_cost),
        "duration": st.floats(min(0.1, max_duration), max_duration),
    })


def fault_schedules(*, nodes: Sequence[str], topics: Sequence[str] = (), start: float = 0.0, end: float = 5.0,
                    max_faults: int = 3, kinds: Sequence[str] = ("crash", "pause", "partition", "loss", "delay"),
                    restartable: Sequence[str] = ()) -> st.SearchStrategy[list[Fault]]:
    """Lists of faults over the given nodes and topics, starting in [start, end); they shrink toward fewer,
    earlier and simpler faults. A crash of a node in `restartable` may restart it."""
    _positive("end", end)
    _positive("start", start, zero=True)
    if not start < end:
        raise InvalidArgumentError(f"start must be before end, got start={start!r} end={end!r}")
    _positive("max_faults", max_faults, integer=True, zero=True)
    names = sorted(nodes)
    if not names:
        raise InvalidArgumentError("fault_schedules() needs the nodes it may fault, e.g. nodes=['/talker']")
    chosen = [k for k in kinds if k in ("crash", "pause", "partition", "loss", "delay")]
    if len(chosen) != len(kinds) or not chosen:
        raise InvalidArgumentError(f"kinds must be among crash, pause, partition, loss, delay; got {list(kinds)}")
    if len(names) < 2 and "partition" in chosen:
        chosen.remove("partition")
    if not topics:
        chosen = [k for k in chosen if k not in ("loss", "delay")]
    if not chosen:
        raise InvalidArgumentError("no fault kind fits: give topics for loss and delay, or two nodes for a partition")
    at = st.floats(start, end, exclude_max=True).map(lambda t: round(t, 3))
    span = st.floats(0.01, max(0.01, end - start)).map(lambda t: round(t, 3))
    node = st.sampled_from(names)
    topic = st.sampled_from(sorted(topics)) if topics else st.nothing()

    def crash(t: float, name: str, back: float | None) -> Fault:
        return Fault("crash", t, None, {"node": name, **({"restart": back} if back is not None else {})})

    restart = st.one_of(st.none(), span) if restartable else st.none()
    by_kind = {
        "crash": st.builds(lambda t, n, b: crash(t, n, b if n in restartable else None), at, node, restart),
        "pause": st.builds(lambda t, d, n: Fault("pause", t, d, {"node": n}), at, span, node),
        "partition": st.builds(lambda t, d, side: Fault("partition", t, d, {
            "a": tuple(side), "b": tuple(n for n in names if n not in side)}), at, span,
            st.lists(node, min_size=1, max_size=len(names) - 1, unique=True).map(sorted)),
        "loss": st.builds(lambda t, d, tp, p, r: Fault("loss", t, d, {"topic": tp, "p": p, "r": r}), at, span, topic,
                          st.sampled_from([0.05, 0.2, 0.5]), st.sampled_from([0.5, 0.3, 0.1])),
        "delay": st.builds(lambda t, d, tp, lat: Fault("delay", t, d, {"topic": tp, "latency": lat}), at, span,
                           topic, st.sampled_from([0.01, 0.1, 0.5])),
    }
    return st.lists(st.one_of(*(by_kind[k] for k in chosen)), max_size=max_faults)
