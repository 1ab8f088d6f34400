"""message_filters: subscriptions as filters, a time cache, and exact and approximate time synchronizers.

The Python package of ROS 2's message_filters, in simulated time: a Subscriber is an ordinary subscription
(its QoS, drops and costs apply), a headerless message under allow_headerless is stamped with the simulated
ROS time, and the synchronizers hold at most `queue_size` stamps per input (the oldest go first), so a
long run stays flat in memory.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from typing import Any

from graphsim.compat.threads import make_lock
from graphsim.timebase import Duration, Time

__all__ = ["ApproximateTimeSynchronizer", "Cache", "SimpleFilter", "Subscriber", "TimeSynchronizer"]


def _stamp_of(msg: Any, allow_headerless: bool, who: str) -> Time | None:
    """The message's header stamp as a Time; now for a headerless one if allowed, else None (warned)."""
    header = getattr(msg, "header", None)
    stamp = getattr(header, "stamp", None)
    if stamp is None:
        from graphsim.compat.rclpy.clock import ROSClock
        from graphsim.compat.rclpy.logging import get_logger

        if not allow_headerless:
            get_logger(who).warning(
                "can not use message filters for messages without timestamp information when 'allow_headerless' "
                "is disabled; enable the constructor option 'allow_headerless' to stamp them with the ROS time")
            return None
        return ROSClock().now()
    return stamp if isinstance(stamp, Time) else Time.from_msg(stamp)


class SimpleFilter:
    """A filter's output: callbacks called with its messages, then the arguments given at registration."""

    def __init__(self) -> None:
        self.callbacks: dict[int, tuple[Callable[..., Any], tuple[Any, ...]]] = {}

    def registerCallback(self, cb: Callable[..., Any], *args: Any) -> int:  # message_filters' name
        conn = len(self.callbacks)
        self.callbacks[conn] = (cb, args)
        return conn

    def signalMessage(self, *msg: Any) -> None:  # message_filters' name
        for cb, args in list(self.callbacks.values()):
            cb(*msg, *args)


class Subscriber(SimpleFilter):
    """Subscriber(node, msg_type, topic, qos_profile=10, **create_subscription keywords)."""

    def __init__(self, node: Any, msg_type: Any, topic: str, qos_profile: Any = 10, **kwargs: Any) -> None:
        super().__init__()
        self.node = node
        self.topic = topic
        self.sub = node.create_subscription(msg_type, topic, self.callback, qos_profile, **kwargs)

    def callback(self, msg: Any) -> None:
        self.signalMessage(msg)

    def getTopic(self) -> str:  # message_filters' name
        return self.topic

    def __getattr__(self, key: str) -> Any:  # the subscription's own API, as message_filters serves it
        if key == "sub":
            raise AttributeError(key)
        return getattr(self.sub, key)


class Cache(SimpleFilter):
    """The newest `cache_size` messages of a filter, by stamp, for queries by time."""

    def __init__(self, f: SimpleFilter, cache_size: int = 1, allow_headerless: bool = False) -> None:
        super().__init__()
        if not isinstance(cache_size, int) or isinstance(cache_size, bool) or cache_size < 1:
            raise ValueError(f"cache_size must be a positive int, got {cache_size!r}")
        self.cache_size = cache_size
        self.allow_headerless = allow_headerless
        self.cache_msgs: list[Any] = []
        self.cache_times: list[Time] = []
        self.connectInput(f)

    def connectInput(self, f: SimpleFilter) -> None:  # message_filters' name
        self.incoming_connection = f.registerCallback(self.add)

    def add(self, msg: Any) -> None:
        stamp = _stamp_of(msg, self.allow_headerless, "message_filters_cache")
        if stamp is None:
            return
        self.cache_times.append(stamp)
        self.cache_msgs.append(msg)
        if len(self.cache_msgs) > self.cache_size:  # a ring: the oldest goes
            del self.cache_msgs[0], self.cache_times[0]
        self.signalMessage(msg)

    def getInterval(self, from_stamp: Time, to_stamp: Time) -> list[Any]:  # message_filters' name
        if not from_stamp <= to_stamp:
            raise ValueError(f"from_stamp {from_stamp} is after to_stamp {to_stamp}")
        return [m for m, t in zip(self.cache_msgs, self.cache_times, strict=True) if from_stamp <= t <= to_stamp]

    def getElemAfterTime(self, stamp: Time) -> Any:  # message_filters' name: the oldest at or after stamp
        return next((m for m, t in zip(self.cache_msgs, self.cache_times, strict=True) if t >= stamp), None)

    def getElemBeforeTime(self, stamp: Time) -> Any:  # message_filters' name: the newest at or before stamp
        older = [m for m, t in zip(self.cache_msgs, self.cache_times, strict=True) if t <= stamp]
        return older[-1] if older else None

    def getLastestTime(self) -> Time | None:  # message_filters' name, spelled so
        return self.cache_times[-1] if self.cache_times else None

    def getOldestTime(self) -> Time | None:  # message_filters' name
        return self.cache_times[0] if self.cache_times else None

    def getLast(self) -> Any:  # message_filters' name
        return self.cache_msgs[-1] if self.cache_msgs else None


class TimeSynchronizer(SimpleFilter):
    """Calls back with one message per input once every input has a message of the same stamp."""

    def __init__(self, fs: Sequence[SimpleFilter], queue_size: int) -> None:
        super().__init__()
        if not isinstance(queue_size, int) or isinstance(queue_size, bool) or queue_size < 1:
            raise ValueError(f"queue_size must be a positive int, got {queue_size!r}")
        self.queue_size = queue_size
        self.lock = make_lock()  # a simulated lock: a callback that blocks holds it, as message_filters' does
        self.connectInput(fs)

    def connectInput(self, fs: Sequence[SimpleFilter]) -> None:  # message_filters' name
        self.queues: list[dict[int, Any]] = [{} for _ in fs]
        self.input_connections = [f.registerCallback(self.add, q, i) for i, (f, q) in enumerate(zip(fs, self.queues,
                                                                                                   strict=True))]

    def _keep(self, queue: dict[int, Any], stamp_ns: int, msg: Any) -> None:
        queue[stamp_ns] = msg
        while len(queue) > self.queue_size:  # bounded: the oldest stamp goes
            del queue[min(queue)]

    def add(self, msg: Any, my_queue: dict[int, Any], my_queue_index: int | None = None) -> None:
        with self.lock:
            self._keep(my_queue, Time.from_msg(msg.header.stamp).nanoseconds, msg)
            common = set.intersection(*(set(q) for q in self.queues))
            for t in sorted(common):
                msgs = [q.pop(t) for q in self.queues]
                self.signalMessage(*msgs)


class ApproximateTimeSynchronizer(TimeSynchronizer):
    """As TimeSynchronizer, with stamps that may differ by less than `slop` seconds.

    When a message arrives, the other inputs' stamps within slop of it are tried, closest first, and the
    first set whose stamps all lie within less than slop of each other is called back and taken out.
    """

    def __init__(self, fs: Sequence[SimpleFilter], queue_size: int, slop: float,
                 allow_headerless: bool = False) -> None:
        super().__init__(fs, queue_size)
        self.slop = Duration(seconds=slop)
        self.allow_headerless = allow_headerless

    def add(self, msg: Any, my_queue: dict[int, Any], my_queue_index: int | None = None) -> None:
        stamp = _stamp_of(msg, self.allow_headerless, "message_filters_approx")
        if stamp is None:
            return
        slop = self.slop.nanoseconds
        with self.lock:
            self._keep(my_queue, stamp.nanoseconds, msg)
            others = [q for i, q in enumerate(self.queues) if i != my_queue_index] if my_queue_index is not None \
                else self.queues
            candidates = []
            for q in others:
                near = sorted((abs(s - stamp.nanoseconds), s) for s in q if abs(s - stamp.nanoseconds) <= slop)
                if not near:
                    return
                candidates.append([s for _, s in near])
            for combo in itertools.product(*candidates):
                stamps = list(combo)
                if my_queue_index is not None:
                    stamps.insert(my_queue_index, stamp.nanoseconds)
                if max(stamps) - min(stamps) < slop and all(s in q for q, s in zip(self.queues, stamps, strict=True)):
                    msgs = [q.pop(s) for q, s in zip(self.queues, stamps, strict=True)]
                    self.signalMessage(*msgs)
                    return
