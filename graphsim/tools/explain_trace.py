"""Layer 7: what any trace says happened, from its events alone (`graphsim explain TRACE`).

The same account `graphsim run` gives for a scenario, for a trace of anything (a launch, a scenario run
elsewhere): per topic and per subscription the counts in DDS's words, the largest queue and latencies
(publish -> take), and in plain words each kind of loss, crashes, timed-out requests and goal timelines.
It streams the file: memory stays bounded (publish times are kept for the most recent samples only).
"""

from __future__ import annotations

import re
from collections import OrderedDict, deque
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from graphsim.names import INFRASTRUCTURE_TOPICS
from graphsim.stats import LatencySketch

_PUBLISH_TIMES_KEPT = 200_000  # samples whose publish time is remembered for latencies


@dataclass
class _Sub:
    node: str
    topic: str
    qos: str
    received: int = 0
    taken: int = 0
    queued: int = 0
    high_water: int = 0
    dropped: dict[str, int] = field(default_factory=dict)
    latencies: LatencySketch = field(default_factory=LatencySketch)


@dataclass
class _Topic:
    type: str
    publishers: int = 0
    subscriptions: int = 0
    published: int = 0
    dropped: dict[str, int] = field(default_factory=dict)


@dataclass
class _Client:
    node: str
    service: str
    sent: int = 0
    answered: int = 0
    timed_out: int = 0
    waiting: deque[int] = field(default_factory=deque)  # request times not yet answered, oldest first
    round_trips: LatencySketch = field(default_factory=LatencySketch)


@dataclass
class TraceAccount:
    topics: dict[str, _Topic]
    subscriptions: list[_Sub]
    story: list[str]
    until_ns: int
    clients: list[_Client] = field(default_factory=list)


def account(events: Iterable[dict[str, Any]], skip_topics: tuple[str, ...] = INFRASTRUCTURE_TOPICS
            ) -> TraceAccount:
    topics: dict[str, _Topic] = {}
    subs: dict[tuple[str, str], _Sub] = {}
    clients: dict[tuple[str, str], _Client] = {}
    published_at: OrderedDict[tuple[int, int], int] = OrderedDict()
    crashes: list[str] = []
    timeouts: dict[tuple[str, str], int] = {}
    goals: dict[str, list[tuple[int, str]]] = {}
    goal_where: dict[str, str] = {}
    incompatible: dict[tuple[str, str, str], int] = {}
    pub_drops: dict[tuple[str, str, str], int] = {}
    last_t = 0
    for e in events:
        kind, node, entity, t = e.get("kind"), e.get("node", ""), e.get("entity", ""), e.get("t", 0)
        last_t = max(last_t, t)
        name = entity.split(":", 1)[1] if ":" in entity else entity
        if kind == "create" and e.get("what") == "client":
            clients[(node, entity)] = _Client(node, name)
        elif (node, entity) in clients and kind in ("publish", "take"):
            c = clients[(node, entity)]
            if kind == "publish":  # a request
                c.sent += 1
                c.waiting.append(t)
                if len(c.waiting) > _PUBLISH_TIMES_KEPT:
                    c.waiting.popleft()
            else:  # a response taken: round trips matched in order (the trace does not name the request)
                c.answered += 1
                if c.waiting:
                    c.round_trips.add(t - c.waiting.popleft())
        elif kind == "create" and e.get("what") in ("publisher", "subscription"):
            if name in skip_topics:
                continue
            topic = topics.setdefault(name, _Topic(e.get("type", "?")))
            if e["what"] == "publisher":
                topic.publishers += 1
            else:
                topic.subscriptions += 1
                subs[(node, entity)] = _Sub(node, name, e.get("qos", ""))
        elif kind == "publish" and name in topics:
            topics[name].published += 1
            published_at[(e["pub"], e["n"])] = t
            if len(published_at) > _PUBLISH_TIMES_KEPT:
                published_at.popitem(last=False)
        elif kind == "deliver" and (node, entity) in subs:
            s = subs[(node, entity)]
            s.received += 1
            s.queued += 1
            s.high_water = max(s.high_water, s.queued)
        elif kind == "take" and (node, entity) in subs:
            s = subs[(node, entity)]
            s.taken += 1
            s.queued = max(0, s.queued - 1)
            sent_at = published_at.get((int(e.get("pub", -1)), int(e.get("n", -1))))
            if sent_at is not None:
                s.latencies.add(t - sent_at)
        elif kind == "drop":
            reason = e.get("reason", "?")
            if (node, entity) in subs:
                s = subs[(node, entity)]
                s.dropped[reason] = s.dropped.get(reason, 0) + 1
                if reason == "queue_full":
                    s.queued = max(0, s.queued - 1)  # the oldest went out of the history
                topics[s.topic].dropped[reason] = topics[s.topic].dropped.get(reason, 0) + 1
            elif name in topics:
                topics[name].dropped[reason] = topics[name].dropped.get(reason, 0) + 1
                pub_drops[(node, name, reason)] = pub_drops.get((node, name, reason), 0) + 1
        elif kind == "incompatible":
            key = (node, name, e.get("policy", "?"))
            incompatible[key] = incompatible.get(key, 0) + 1
        elif kind == "node_crashed" and entity == "node":
            crashes.append(f"{node} crashed at t={t / 1e9:g} s: {e.get('error', 'killed')}")
        elif kind == "request_timeout":
            timeouts[(node, name)] = timeouts.get((node, name), 0) + 1
            if (node, entity) in clients:
                clients[(node, entity)].timed_out += 1
                if clients[(node, entity)].waiting:
                    clients[(node, entity)].waiting.popleft()
        elif kind == "goal":
            goals.setdefault(e["goal"], []).append((t, e.get("to", "?")))
            goal_where[e["goal"]] = name
    story = []
    for s in subs.values():
        for reason, n in sorted(s.dropped.items()):
            story.append(_sub_drop(s, reason, n))
    for (node, where, reason), n in sorted(pub_drops.items()):
        if reason == "no_subscribers":
            story.append(f"{node} published {n} messages on {where} with no subscriber: each VOLATILE one was gone")
        elif reason not in ("incompatible_qos",):
            story.append(f"{n} messages from {node} on {where} were dropped ({reason})")
    for (node, where, policy), _ in sorted(incompatible.items()):
        story.append(f"{node}'s subscription on {where} never connected to a publisher: incompatible QoS "
                     f"(last incompatible policy: {policy}); ROS only logs a warning")
    story += crashes
    story += [f"{node} gave up {n} request(s) to {service} at graphsim's deadline (the server never answered)"
              for (node, service), n in sorted(timeouts.items())]
    for goal, steps in goals.items():
        story.append(f"goal {goal[:8]} on {goal_where[goal]}: "
                     + " -> ".join(f"{state} {t / 1e9:.3f} s" for t, state in steps))
    return TraceAccount(topics, list(subs.values()), story, last_t, list(clients.values()))


def _sub_drop(s: _Sub, reason: str, n: int) -> str:
    sent = s.received + sum(v for k, v in s.dropped.items() if k != "queue_full")
    depth = re.match(r"KEEP_LAST\((\d+)\)", s.qos)
    if reason == "queue_full" and s.topic.endswith("/_action/status"):
        return (f"{s.topic} is a state topic: each status array replaces the last, so {s.node} read the newest "
                f"({n} superseded, nothing lost)")
    if reason == "queue_full":
        history = f"KEEP_LAST({depth.group(1)})" if depth else "KEEP_LAST"
        return (f"{s.node} lost {n} of {sent} messages on {s.topic}: its {history} history was full when new ones "
                "came (its callback was slower than they arrived, or a burst); the oldest were dropped")
    words = {"link_loss": "were lost on a lossy link (BEST_EFFORT: nothing was resent)",
             "lifespan_expired": "outlived their publisher's lifespan before the callback took them",
             "node_crashed": "were discarded because its node had crashed",
             "resource_limit": "were refused by its full KEEP_ALL history (BEST_EFFORT cannot push back)",
             "overwritten": "were replaced in their writer's history before they could be resent",
             "destroyed": "were discarded when it (or their writer) was destroyed"}
    return f"{n} of {sent} messages to {s.node} on {s.topic} {words.get(reason, f'were dropped ({reason})')}"
