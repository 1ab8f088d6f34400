"""Layer 7: lints: what is probably wrong with a graph, said before it runs (and after, with queueing).

From a graph (a World's, or a trace's `create` events): a topic with publishers and no subscriber or the
reverse, one topic with two types, a service with clients and no server, two nodes with one name,
incompatible QoS pairs (with rclpy's own words). From a World only: a timer whose fixed callback cost is
above its period (D1: its ticks will collapse). After a run, `queueing()` sets a model's predicted drop
rate beside the measured one for each KEEP_LAST subscription with a fixed or exponential cost: D/D/1/K
(fixed arrivals and costs, over the run's length T: of the lambda*T that arrive, mu*T are worked through and
K = depth + 1 are held, the one being worked on included; the rest are dropped) and M/M/1/K (exponential
costs: the steady-state blocking probability of a queue holding K).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from graphsim.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, check_compatibility
from graphsim.theory import mm1k
from graphsim.transport.topics import OFFERED_INCOMPATIBLE_WARNING


@dataclass(frozen=True)
class Lint:
    code: str  # a short stable name: no-subscriber, no-publisher, two-types, no-server, other-domain, ...
    where: str  # the topic, service, node or timer it is about
    text: str

    def line(self) -> str:
        return f"{self.code}: {self.text}"


def lint_graph(g: Any, node_creates: Iterable[str] = ()) -> list[Lint]:
    """Lints of a graph from graphsim.observe.graph (node_creates: every node creation, to find two with one
    name, which a graph's vertices cannot show)."""
    out: list[Lint] = []
    for name, data in g.nodes(data=True):
        kind = data["kind"]
        ins = [(a, e) for a, _, e in g.in_edges(name, data=True)]
        outs = [(b, e) for _, b, e in g.out_edges(name, data=True)]
        if kind == "topic":
            pubs, subs = [a for a, _ in ins], [b for b, _ in outs]
            if pubs and not subs:
                latched = all("TRANSIENT_LOCAL" in e.get("qos", "").split() for _, e in ins)
                out.append(Lint("no-subscriber", name, f"{name} has {_names(pubs)} publishing and no subscriber: " + (
                    "its TRANSIENT_LOCAL samples wait for a late-joining TRANSIENT_LOCAL subscription, if one comes"
                    if latched else "what it publishes goes nowhere")))
            if subs and not pubs:
                out.append(Lint("no-publisher", name, f"{name} has {_names(subs)} subscribed and no publisher: "
                                                      "its callback will never run"))
            types = sorted({e.get("type", data["type"]) for _, e in (*ins, *outs)})
            if len(types) > 1:
                out.append(Lint("two-types", name, f"{name} is used with {len(types)} types ({', '.join(types)}): "
                                                   "endpoints of different types never connect"))
            for pub, pe in ins:
                for sub, se in outs:
                    policy = _incompatible(pe.get("qos", ""), se.get("qos", ""))
                    if policy:
                        out.append(Lint("incompatible-qos", name, f"{pub} -> {sub} on {name}: "
                                        + OFFERED_INCOMPATIBLE_WARNING.format(topic=name, policy=policy)))
        elif kind == "service":
            clients = [a for a, e in ins if e["kind"] == "client"]
            servers = [b for b, e in outs if e["kind"] == "server"]
            if clients and not servers:
                out.append(Lint("no-server", name, f"{name} has {_names(clients)} as client(s) and no server: "
                                                   "its calls will wait for ever (wait_for_service would say so)"))
    for fqn, n in sorted(Counter(node_creates).items()):
        if n > 1:
            out.append(Lint("duplicate-node", fqn, f"{n} nodes are named {fqn}: ROS allows it, but its tools "
                                                   "cannot tell them apart"))
    return out


def lint_world(world: Any) -> list[Lint]:
    """The graph lints of a World, and its timers whose fixed cost is above their period."""
    from graphsim.observe.graph import to_networkx

    creates = [fqn for fqn, n in world.node_name_counts().items() for _ in range(n)]
    out = [item for item in lint_graph(to_networkx(world), creates) if not _contradicted(world, item)]
    out += _other_domains(world)
    for node in world.nodes:
        for timer in node.timers:
            cost, period = timer.cost, timer.timer_period_ns
            if cost.__class__ is int and period and cost > period:
                out.append(Lint("cost-above-period", f"{node.fqn}/{timer.entity_id}",
                                f"{node.fqn}'s timer every {period / 1e9:g} s costs {cost / 1e9:g} s a call: ticks "
                                "will be missed and collapse into late calls (D1)"))
    return out


def _other_domains(world: Any) -> list[Lint]:
    """A subscription (or client) whose topic (service) has publishers (servers) in other ROS domains only:
    in ROS, nodes of two domains never discover each other, so it hears nothing."""
    out: list[Lint] = []
    for graph, readers, writers, what, done in (
            (world.topics, "subscriptions", "publishers", "subscribes to", "publish(es)"),
            (world.services.requests, "publishers", "subscriptions", "calls", "serve(s)")):
        for name, topic in sorted(graph.topics.items()):
            for reader in getattr(topic, readers):
                mine = reader.owner.domain_id
                others = [w for w in getattr(topic, writers) if w.owner.domain_id != mine]
                if others and not any(w.owner.domain_id == mine for w in getattr(topic, writers)):
                    domains = ", ".join(str(d) for d in sorted({w.owner.domain_id for w in others}))
                    out.append(Lint("other-domain", name, f"{reader.owner.fqn} (ROS domain {mine}) {what} {name}, "
                                    f"which only {_names(sorted({w.owner.fqn for w in others}))} {done}, in ROS "
                                    f"domain {domains}: nodes of two domains never see each other; give them one "
                                    "ROS_DOMAIN_ID"))
    return out


def _contradicted(world: Any, item: Lint) -> bool:
    """After (or during) a run, a missing side that was there: the topic's subscribers received samples
    (their callbacks did run), or its publishers sent some (to someone), before the other side left."""
    topic = world.topics.topics.get(item.where)
    if topic is None:
        return False
    if item.code == "no-publisher":
        return any(sub.received for sub in topic.subscriptions)
    if item.code == "no-subscriber":
        return any(pub.sent_count for pub in topic.publishers)
    return False


def _names(names: list[str]) -> str:
    return ", ".join(sorted(set(names)))


def _qos_of(text: str) -> QoSProfile | None:
    """A profile from its short text ('KEEP_LAST(10) RELIABLE VOLATILE'), enough to check compatibility."""
    words = text.split()
    if len(words) < 3:
        return None
    try:
        return QoSProfile(depth=1, reliability=ReliabilityPolicy[words[1]], durability=DurabilityPolicy[words[2]])
    except KeyError:
        return None


def _incompatible(pub_qos: str, sub_qos: str) -> str:
    offered, requested = _qos_of(pub_qos), _qos_of(sub_qos)
    if offered is None or requested is None:
        return ""
    verdict = check_compatibility(offered, requested)
    return "" if verdict.compatible else verdict.policy


@dataclass(frozen=True)
class QueueModel:
    subscription: str  # node on topic
    model: str  # "D/D/1/K" or "M/M/1/K"
    arrival_hz: float
    service_hz: float
    capacity: int
    predicted: float  # drop fraction
    measured: float

    def line(self) -> str:
        return (f"{self.subscription}: predicted drop rate {self.predicted:.0%} ({self.model}, lambda "
                f"{self.arrival_hz:.3g}/s, mu {self.service_hz:.3g}/s, K {self.capacity}) vs measured "
                f"{self.measured:.0%}")


def queueing(world: Any, until_s: float) -> list[QueueModel]:
    """Predicted against measured drop rates of the World's KEEP_LAST subscriptions (after a run)."""
    out = []
    for sub in world.subscriptions():
        if not sub.keep_last or not sub.sent or until_s <= 0:
            continue
        cost = sub.cost
        dist = getattr(cost, "distribution", None)
        if cost.__class__ is int and cost > 0:
            model, mean_s = "D/D/1/K", cost / 1e9
        elif dist is not None and type(dist).__name__ == "Exponential":
            model, mean_s = "M/M/1/K", float(dist.mean)
        else:
            continue
        lam, mu = sub.sent / until_s, 1.0 / mean_s
        k = sub.qos_profile.depth + 1  # the queue, and the one being worked on
        if model == "D/D/1/K":  # over the run: what arrives, less what the callback gets through and K holds
            arrivals = lam * until_s
            predicted = max(0.0, arrivals - mu * until_s - k) / arrivals
        else:
            predicted = mm1k(arrival_hz=lam, service_hz=mu, capacity=k).drop
        measured = sub.dropped.get("queue_full", 0) / sub.sent
        out.append(QueueModel(f"{sub.owner.fqn} on {sub.topic_name}", model, lam, mu, k, predicted, measured))
    return out
