"""Layer 5: the World: the simulated ROS 2 graph and its clock.

    >>> from graphsim.msgs.std_msgs import String
    >>> world = World(seed=0)
    >>> talker = world.create_node("talker")
    >>> pub = talker.create_publisher(String, "chatter", 10)
    >>> tick = talker.create_timer(0.5, lambda: pub.publish(String(data="hi")))
    >>> heard = []
    >>> sub = world.create_node("listener").create_subscription(String, "chatter", heard.append, 10)
    >>> world.run(until=2.0)
    >>> len(heard), world.now
    (3, 2.0)
"""

from __future__ import annotations

import itertools
import os
import random
import sys
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from typing import IO, TYPE_CHECKING

from graphsim.errors import GraphsimError
from graphsim.executor.executor import Executor, SingleThreadedExecutor

if TYPE_CHECKING:
    import simpy

from graphsim import eventkinds as kinds
from graphsim.kernel import Instrument, Kernel, ns_to_seconds, seconds_to_ns
from graphsim.kernel_errors import InstantLoopError, InvalidArgumentError, NotFoundError
from graphsim.logs import CALLER_TOKENS, LoggingSeverity, LogLevels, LogRecord
from graphsim.node import Node
from graphsim.qos import MAX_DEPTH
from graphsim.stats import WorldStatistics
from graphsim.transport.discovery import GraphView
from graphsim.transport.link import Link, LinkRule
from graphsim.transport.services import ServiceChannels
from graphsim.transport.topics import Publisher, Subscription, TopicGraph

STUCK_LOOK_EVENTS = 10_000  # once an instant's budget runs out, this many more show what keeps running


_GRAPHSIM = os.path.dirname(os.path.abspath(__file__))


# rmw's upper bound for a domain id (ROS_DOMAIN_ID; DDS maps it to ports: 232 is the largest that fits).
MAX_DOMAIN_ID = 232

def _caller() -> tuple[str, str, int]:
    """The user code that logged: the innermost frame outside graphsim (rclpy's CallerId)."""
    frame = sys._getframe(2)
    while frame is not None and frame.f_code.co_filename.startswith(_GRAPHSIM):
        frame = frame.f_back  # type: ignore[assignment]
    if frame is None:
        return "", "", 0
    return frame.f_code.co_name, frame.f_code.co_filename, frame.f_lineno


class World:
    """Owns the kernel (and through it the simpy.Environment), the nodes and the topics.

    Time is simulated: `run(until=seconds)` advances it; nothing waits on the
    wall clock. Same code, parameters and seed -> the same trace.
    """

    def __init__(
        self,
        seed: int = 0,
        *,
        instruments: Iterable[Instrument] = (),
        log_stream: IO[str] | None = None,
        max_samples: int = 5000,
        max_blocking_time: float = 0.1,
        max_events_per_instant: int = 1_000_000,
        log_history: int | None = 1000,
        participant_lease: float = 20.0,
        trace_messages: bool = False,
        schedule_seed: int | None = None,
    ) -> None:
        # schedule_seed: explore another of the orders ROS leaves open (see Kernel.shuffle); None: the usual.
        self.kernel = Kernel(seed, max_events_per_instant=max_events_per_instant, schedule_seed=schedule_seed)
        self.kernel.trace_messages = bool(trace_messages)  # publish events carry the message and its size
        self.kernel.on_stuck = self._stuck
        # How long after a node crashes its peers' discovery drops it (Fast DDS's participant lease, 20 s).
        self.participant_lease_ns = seconds_to_ns(participant_lease, what="participant_lease")
        self._stuck_runs: dict[tuple[str, str], int] | None = None
        if isinstance(max_samples, bool) or not isinstance(max_samples, int) or not 1 <= max_samples <= MAX_DEPTH:
            raise InvalidArgumentError(f"max_samples must be an int in [1, {MAX_DEPTH}], got {max_samples!r}")
        blocking_ns = seconds_to_ns(max_blocking_time, what="max_blocking_time")
        self.topics = TopicGraph(self.kernel, max_samples=max_samples, max_blocking_ns=blocking_ns)
        self.services = ServiceChannels(self.kernel, self.topics)
        self.graph = GraphView(self.topics, self.services.requests, lambda: self._nodes)  # nodes' graph queries
        self._nodes: list[Node] = []
        self._node_names: dict[str, int] = {}  # fqn -> how many nodes have it (a graph may have 10^4 nodes)
        self._executors: dict[Executor, None] = {}  # an ordered set
        # The latest log records (a bounded ring: a Recorder, if attached, has them all); None keeps all.
        if log_history is not None and (isinstance(log_history, bool) or not isinstance(log_history, int)
                                        or log_history < 0):
            raise InvalidArgumentError(f"log_history must be an int >= 0 or None, got {log_history!r}")
        self.logs: deque[LogRecord] = deque(maxlen=log_history)
        self.log_levels = LogLevels()  # the severities of graphsim's own nodes' loggers
        self._log_stream = log_stream
        # rcutils' console format, read from the environment as rcutils reads it (the printed lines only)
        self._console_format = os.environ.get("RCUTILS_CONSOLE_OUTPUT_FORMAT") or None
        self._failure: BaseException | None = None
        for inst in instruments:
            self.add_instrument(inst)

    # -- kernel passthroughs -----------------------------------------------------------
    @property
    def seed(self) -> int:
        return self.kernel.seed

    @property
    def env(self) -> simpy.Environment:
        """A simpy.Environment on the simulated clock, for simpy code of your own (made on first use)."""
        env: simpy.Environment = self.kernel.env
        return env

    def node_name_counts(self) -> dict[str, int]:
        """How many nodes were created with each fully qualified name (a name used twice is a lint)."""
        return dict(self._node_names)

    @property
    def now(self) -> float:
        """Simulated seconds since the start."""
        return ns_to_seconds(self.kernel.now)

    @property
    def now_ns(self) -> int:
        return self.kernel.now

    def rng(self, name: str) -> random.Random:
        """The named random stream (random.Random) for your own entities."""
        return self.kernel.rng(name)

    def add_instrument(self, instrument: Instrument) -> None:
        self.kernel.add_instrument(instrument)

    # -- nodes and executors -----------------------------------------------------------
    def create_node(
        self,
        node_name: str,
        *,
        namespace: str = "",
        executor: Executor | None = None,
        on_exception: str = "raise",
        remappings: Iterable[tuple[str, str]] | Sequence[str] = (),
        ros_endpoints: bool = False,
        domain_id: int = 0,
    ) -> Node:
        """A node; by default spun by an executor of its own, like one `ros2 run` process.

        `ros_endpoints=True` gives it what every rclpy node has (G5): use_sim_time, /parameter_events,
        /rosout and the parameter services. `domain_id` is its ROS domain (ROS_DOMAIN_ID): nodes of two
        domains never see each other.
        """
        if isinstance(domain_id, bool) or not isinstance(domain_id, int) or not 0 <= domain_id <= MAX_DOMAIN_ID:
            raise InvalidArgumentError(f"domain_id must be an int from 0 to {MAX_DOMAIN_ID} (ROS_DOMAIN_ID), got "
                                       f"{domain_id!r}")
        node = Node(self, node_name, namespace, on_exception=on_exception, remappings=remappings,
                    domain_id=domain_id)
        self._register_node(node)
        if ros_endpoints:
            node._setup_ros_endpoints()
        if executor is None:
            executor = SingleThreadedExecutor(self, name=node.fqn)
            node._private_executor = executor
        self._track_executor(executor)
        executor.add_node(node)
        return node

    def _register_node(self, node: Node, *, allow_duplicate: bool = False) -> None:
        if self._node_names.get(node.fqn):
            if not allow_duplicate:
                raise GraphsimError(
                    f"a node named {node.fqn} already exists; give each node a unique name or namespace"
                )
            node.get_logger().warn(f"there is more than one node named {node.fqn}; ROS allows it, but its tools "
                                   "cannot tell them apart")
        self._nodes.append(node)
        self._node_names[node.fqn] = self._node_names.get(node.fqn, 0) + 1
        if self.kernel.tracing:
            kinds.CREATE.emit(self.kernel, node.fqn, "node", "node")

    def _track_executor(self, executor: Executor) -> None:
        self._executors.setdefault(executor, None)

    def _forget_node(self, node: Node) -> None:
        self._nodes.remove(node)
        if not node.crashed:  # a crashed node gave its name up when it died
            self._node_names[node.fqn] -= 1

    def _node_died(self, node: Node) -> None:
        self._node_names[node.fqn] -= 1

    @property
    def nodes(self) -> list[Node]:
        return list(self._nodes)

    @property
    def executors(self) -> list[Executor]:
        """Every executor a node of this world was ever added to, in order."""
        return list(self._executors)

    def node(self, fqn: str) -> Node:
        """The node named fqn: the live one when a crashed one (since restarted) had the name too."""
        found = [n for n in self._nodes if n.fqn == fqn]
        if found:
            live = [n for n in found if not n.crashed]
            return (live or found)[-1]
        names = ", ".join(n.fqn for n in self._nodes) or "none"
        raise NotFoundError(f"no node {fqn!r}; nodes: {names}")

    # -- links ------------------------------------------------------------------------
    def set_link(
        self,
        link: Link | None = None,
        *,
        topic: str | None = None,
        publisher: str | None = None,
        subscriber: str | None = None,
        latency: float = 0.0,
        jitter: float = 0.0,
        loss: float = 0.0,
        bandwidth: float | None = None,
        retransmit: float | None = None,
    ) -> Link:
        """Model the connections matching topic / publisher node / subscriber node (globs).

        The most recent matching rule wins; existing connections follow at once.
        """
        if link is None:
            link = Link(latency=latency, jitter=jitter, loss=loss, bandwidth=bandwidth, retransmit=retransmit)
        self.add_link_rule(LinkRule(link, topic=topic, publisher=publisher, subscriber=subscriber))
        return link

    def add_link_rule(self, rule: LinkRule) -> LinkRule:
        """set_link with a rule made beforehand; keep it to remove it later (remove_link_rule)."""
        self.topics.add_link_rule(rule)
        self.services.requests.refresh_links()  # services share the rules (topic = service name)
        self.services.replies.refresh_links()
        return rule

    def remove_link_rule(self, rule: LinkRule) -> None:
        """Undo add_link_rule: the connections it matched follow the next matching rule at once."""
        self.topics.remove_link_rule(rule)
        self.services.requests.refresh_links()
        self.services.replies.refresh_links()

    # -- running ---------------------------------------------------------------------
    def call_at(self, t: float, fn: Callable[[], object]) -> None:
        """Run fn() at simulated time t (absolute seconds, >= now): a scripted action.

        It runs in the event loop, not on an executor, so it may not block; use a
        timer callback when you need graphsim.sleep.
        """
        t_ns = seconds_to_ns(t, what="call_at time")
        if t_ns < self.kernel.now:
            raise GraphsimError(f"call_at time {t} s is in the past (now {self.now} s); pass a later time")
        def fire(_: object) -> None:
            fn()

        self.kernel.call_at(t_ns, fire)

    def run(self, until: float) -> None:
        """Advance simulated time to `until` seconds (absolute); events at `until` itself wait."""
        if self._failure is not None:
            raise GraphsimError(
                f"this world stopped at t={self.now:.9f} s because of {type(self._failure).__name__}; "
                "build a new World to run again"
            )
        until_ns = seconds_to_ns(until, what="until")
        if until_ns <= self.kernel.now:  # refused before anything runs: the world stays usable
            raise InvalidArgumentError(
                f"until={until} s is not after the current time {self.now} s; pass an absolute time later than "
                "world.now (run(until=...) takes absolute simulated seconds)")
        try:
            self.kernel.run(until_ns)
        except BaseException as exc:
            self._failure = exc
            raise
        finally:
            self.kernel.flush_instruments()  # a streaming trace has every event so far in its file

    def _entity_runs(self) -> dict[tuple[str, str], int]:
        runs: dict[tuple[str, str], int] = {}
        for node in self._nodes:
            for e in itertools.chain.from_iterable(node.wait_set()):
                runs[(node.fqn, e.entity_id)] = e.runs
        for ex in self.executors:
            for task in ex.tasks:
                runs[(task.owner.fqn, task.entity_id)] = task.runs
        return runs

    def _stuck(self, t: int) -> None:
        """The kernel's budget for one instant ran out: find what loops (its callback runs most in a
        little more time at this instant), then stop the run naming it."""
        kernel = self.kernel
        if self._stuck_runs is None:
            self._stuck_runs = self._entity_runs()
            kernel.grant_events(min(kernel.budget, STUCK_LOOK_EVENTS))  # a short look at what keeps running
            return
        before, self._stuck_runs = self._stuck_runs, None
        after = self._entity_runs()
        delta = sorted(((n - before.get(key, 0), key) for key, n in after.items() if n > before.get(key, 0)),
                       key=lambda item: (-item[0], item[1]))
        where = f"at t={t / 1e9:.9f} s"
        if not delta:
            raise InstantLoopError(
                f"simulated time is stuck {where}: more than {kernel.budget} events at this one instant and no "
                "callback ran; a SimPy process or a scripted action reschedules itself without a delay")
        (count, (node, entity)) = delta[0]
        hint = ("a timer of period 0 is always ready (D1): give it a period > 0" if entity.startswith("timer")
                else "a callback keeps making itself ready at the same instant (a publish or a task each call)")
        raise InstantLoopError(
            f"simulated time is stuck {where}: {entity} of node {node} ran {count} times in the last "
            f"{min(kernel.budget, STUCK_LOOK_EVENTS)} events at this one instant (more than {kernel.budget} events "
            f"there); {hint}, or raise World(max_events_per_instant=...) if "
            "this instant really is that busy")

    def close(self) -> None:
        """End the world: unwind suspended callbacks and programs now (deterministically)."""
        self.kernel.close()

    # -- the log sink (rosout) ----------------------------------------------------------
    def log(self, severity: LoggingSeverity, name: str, text: str, *, echo: bool = True,
            console_format: str | None = None) -> None:
        """A log line: kept, traced, and printed if echo_logs() asked (and `echo`: a program's
        --disable-stdout-logs says no), in `console_format` (rcutils' RCUTILS_CONSOLE_OUTPUT_FORMAT; "" for
        rclpy's plain line; None: the one this process's environment had when the world was made)."""
        if self.kernel.closed:
            return  # code unwinding after the end of a run
        record = LogRecord(self.kernel.now, severity, name, text)
        self.logs.append(record)
        if self.kernel.tracing:
            kinds.LOG.emit(self.kernel, name, "rosout", severity.name, text)
        if echo and self._log_stream is not None:
            fmt = self._console_format if console_format is None else console_format
            print(record.line() if not fmt else record.formatted(fmt, _caller() if any(
                token in fmt for token in CALLER_TOKENS) else None), file=self._log_stream)

    def echo_logs(self, stream: IO[str] | None = None) -> None:
        """Print log lines as they happen, rclpy style (to stdout by default)."""
        self._log_stream = stream or sys.stdout

    # -- statistics ------------------------------------------------------------------
    def publishers(self) -> list[Publisher]:
        return [p for t in self.topics.topics.values() for p in t.publishers]

    def subscriptions(self) -> list[Subscription]:
        return [s for t in self.topics.topics.values() for s in t.subscriptions]

    def statistics(self) -> WorldStatistics:
        topics = self.topics.topics
        retired = self.topics.retired
        pubs = [*self.publishers(), *(e for e in retired if isinstance(e, Publisher))]
        subs = [*self.subscriptions(), *(e for e in retired if isinstance(e, Subscription))]
        return WorldStatistics(
            now_ns=self.kernel.now,
            topics={name: topics[name].statistics() for name in sorted(topics)},
            publishers=tuple(p.statistics() for p in pubs),
            subscriptions=tuple(s.statistics() for s in subs),
            nodes=tuple(n.statistics() for n in self._nodes),
            executors=tuple(e.statistics() for e in self._executors),
            services=tuple(s.statistics() for n in self._nodes for s in n._services),
            clients=tuple(c.statistics() for n in self._nodes for c in n._clients),
        )
