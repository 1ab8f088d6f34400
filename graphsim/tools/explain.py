"""Layer 7: every class of drop in a run, explained in plain words."""

from __future__ import annotations

from typing import Any

from graphsim.observe.trace import Recorder
from graphsim.qos import HistoryPolicy, check_compatibility
from graphsim.transport.actions import STATE_NAMES, ActionServer
from graphsim.transport.topics import Publisher, Subscription
from graphsim.world import World


def _s(ns: float) -> str:
    return f"{ns / 1e9:.3g} s"


def _history(sub: Subscription) -> str:
    q = sub.qos_profile
    return f"KEEP_LAST({q.depth})" if q.history == HistoryPolicy.KEEP_LAST else "KEEP_ALL"


def _interval(sub: Subscription) -> tuple[float, str]:
    """How often messages came to `sub`, from its publishers' own publish times: a 10 Hz timer's
    publisher gives 0.1 s exactly (not the run's length over the count)."""
    pubs = [c.pub for c in sub.connections if c.pub.published > 1]
    if not pubs:
        return 0.0, ""
    total = sum(p.published for p in pubs)
    span = max(p.last_ns for p in pubs) - min(p.first_ns for p in pubs)
    if len(pubs) == 1:
        return span / (total - 1), f"its publisher {pubs[0].owner.fqn} sent"
    return span / (total - 1), f"its {len(pubs)} publishers together sent"


def _backpressure(pub: Publisher) -> str | None:
    """A RELIABLE KEEP_ALL writer that had to wait for a slow reader (A4)."""
    if not pub.blocked:
        return None
    text = (f"{pub.owner.fqn}'s publishes on {pub.topic_name} waited {pub.blocked} time(s), "
            f"{_s(pub.blocked_ns)} in all, for room in its RELIABLE KEEP_ALL writer history: a subscriber fell "
            f"max_samples behind, so the publisher was slowed to its pace (back-pressure)")
    if pub.failed:
        text += f"; {pub.failed} publish(es) gave up after max_blocking_time and raised (rclpy: RCLError)"
    return text


def explain_drops(world: World, skip_topics: tuple[str, ...] = ()) -> list[str]:
    """One sentence per (endpoint, reason) with drops, in graph order (topics in skip_topics left out)."""
    out: list[str] = []
    retired = world.topics.retired
    subs = [e for e in (*world.subscriptions(), *(e for e in retired if isinstance(e, Subscription)))
            if e.topic_name not in skip_topics]
    pubs = [e for e in (*world.publishers(), *(e for e in retired if isinstance(e, Publisher)))
            if e.topic_name not in skip_topics]
    for sub in subs:
        node, topic = sub.owner.fqn, sub.topic_name
        for reason, n in sorted(sub.dropped.items()):
            if reason == "queue_full" and topic.endswith("/_action/status"):
                continue  # a state topic: see explain_state_topics
            if reason == "queue_full":
                took = sub.busy_ns / sub.runs if sub.runs else 0
                every, source = _interval(sub)
                if every and took >= every:
                    why = f"each callback took {_s(took)} while {source} one every {_s(every)}"
                else:
                    why = (f"more than {sub.qos_profile.depth} arrived at once, before its executor got to them "
                           "(a burst, not a slow callback)")
                out.append(
                    f"{node} lost {n} of {sub.sent} messages on {topic}: its {_history(sub)} history was full "
                    f"because {why}; the oldest were dropped"
                )
            elif reason == "lifespan_expired":
                out.append(
                    f"{node} discarded {n} of {sub.sent} messages on {topic} that outlived their publisher's "
                    f"lifespan before its callback could take them"
                )
            elif reason == "link_loss":
                out.append(
                    f"{n} of {sub.sent} messages to {node} on {topic} were lost on a lossy link: the subscription is "
                    f"BEST_EFFORT, so nothing was retransmitted (RELIABLE would have retried)"
                )
            elif reason == "resource_limit":
                out.append(
                    f"{node} refused {n} messages on {topic}: its KEEP_ALL history reached max_samples and, being "
                    f"BEST_EFFORT, it could not push back on the publisher"
                )
            elif reason == "node_crashed":
                out.append(f"{node} crashed, so {n} messages for it on {topic} were discarded")
            elif reason == "destroyed":
                out.append(f"{n} messages on {topic} were discarded because {node} destroyed its subscription "
                           "(or their writer was destroyed before it could resend them)")
            elif reason == "overwritten":
                out.append(
                    f"{n} of {sub.sent} messages to {node} on {topic} were gone before it had them: their "
                    "publisher's KEEP_LAST writer history had replaced them while they waited to be resent (a "
                    "lost transmission, or a full KEEP_ALL reader); a deeper writer history keeps more to resend")
        if sub.in_flight and not sub.keep_last and sub.reliable:
            out.append(
                f"{node} on {topic} was too slow for its RELIABLE KEEP_ALL publishers: {sub.in_flight} messages "
                f"were still backed up at the end (nothing dropped, but latency grew)"
            )
    for pub in pubs:
        node, topic = pub.owner.fqn, pub.topic_name
        pressure = _backpressure(pub)
        if pressure:
            out.append(pressure)
        for reason, n in sorted(pub.dropped.items()):
            if reason == "no_subscribers":
                out.append(
                    f"{node} published {n} messages on {topic} with no subscriber: publish() returned at once "
                    f"without error and each VOLATILE sample was gone"
                )
            elif reason == "incompatible_qos":
                policies = sorted({check_compatibility(pub.qos_profile, s.qos_profile).policy
                                   for s, r in pub.incompatible_readers if r == reason})
                subs_n = sum(1 for _, r in pub.incompatible_readers if r == reason)
                out.append(
                    f"{n} message copies from {node} on {topic} never reached {subs_n} subscription(s) with "
                    f"incompatible QoS (last incompatible policy: {', '.join(policies) or 'unknown'}); ROS only "
                    f"logs a warning when the endpoints discover each other"
                )
            elif reason == "incompatible_type":
                out.append(f"{n} message copies from {node} on {topic} never reached subscriptions of another type")
    return out


def explain_state_topics(world: World) -> list[str]:
    """Superseded samples of state topics (action status): no loss, so said after everything else."""
    out = []
    for sub in world.subscriptions():
        n = sub.dropped.get("queue_full", 0)
        if n and sub.topic_name.endswith("/_action/status"):
            out.append(f"{sub.topic_name} is a state topic: each status array replaces the last (KEEP_LAST(1)), "
                       f"so {sub.owner.fqn} read the newest of each burst; {n} of {sub.sent} were superseded, "
                       "nothing was lost")
    return out


def _why_pending(client: Any) -> str:
    """Why a client's calls were still unanswered at the end, in the words that point at the fix."""
    waiting = client.responses_waiting
    if waiting:
        holds = [h for future in client.pending_futures for task in future.awaited_by
                 if (h := getattr(task, "holds", None)) is not None and h[0] is client.callback_group]
        if holds and not client.callback_group.can_execute(client):
            holder = holds[0][1]
            return (f"{waiting} response(s) came and were never taken: the async callback of {holder.entity_id} "
                    "awaited them while it held the callback group the client needs to take them (C7); put the "
                    "client in another callback group (e.g. a ReentrantCallbackGroup)")
        return f"{waiting} response(s) came and were never taken (the client's node did not run it after that)"
    if not any(server.alive for server in client.servers):
        return "its server is gone, and ROS never tells a client that (E3)"
    return "the server had not answered them yet"


def explain_services(world: World) -> list[str]:
    """One sentence per service client that called: answers, round trips, what is still pending."""
    out: list[str] = []
    for node in world.nodes:
        for client in node.clients:
            st = client.statistics()
            if not st.sent:
                continue
            text = f"{st.node} called {st.service} {st.sent} time(s): {st.answered} answered"
            if st.round_trip_p50_ns is not None:
                text += f" (round trip p50 {_s(st.round_trip_p50_ns)}, p99 {_s(st.round_trip_p99_ns or 0)})"
            if st.timed_out:
                text += f"; {st.timed_out} gave up at graphsim's deadline (timeout_sec)"
            if st.pending:
                text += f"; {st.pending} still pending at the end: {_why_pending(client)}"
            late = client.responses_dropped.get("unmatched_response", 0)
            if late:
                text += (f"; {late} response(s) came after their request was given up (timeout_sec or "
                         "remove_pending_request) and were dropped")
            out.append(text)
        for srv in node.services:
            sst = srv.statistics()
            for reason, n in sst.dropped_by_reason.items():
                if reason == "queue_full":
                    out.append(f"{sst.node}'s request queue for {sst.service} overflowed: {n} requests dropped "
                               "(oldest first); services_default keeps 10")
                elif reason == "node_crashed":
                    text = (f"{sst.node} crashed with requests in hand: {n} requests or responses on {sst.service} "
                            "reached it (a dead node's endpoint lingers until its lease would end) and were dropped "
                            "(node_crashed), their clients not told")
                    live = sorted({s.owner_fqn for n2 in world.nodes for s in n2.services
                                   if s is not srv and s.srv_name == srv.srv_name and s.alive})
                    if live:
                        text += (f"; the ones sent while a live server of the name was up ({', '.join(live)}, "
                                 "restarted or another) reached that one too, which answered them")
                    out.append(text)
                elif reason == "destroyed":
                    out.append(f"{sst.node} destroyed its service with requests in hand: {n} requests or responses "
                               f"on {sst.service} were dropped (destroyed) and their clients were not told")
                else:
                    out.append(f"{n} requests or responses on {sst.service} were dropped ({reason})")
    return out


def explain_actions(world: World, trace: Recorder | None = None) -> list[str]:
    """Every goal's state timeline, e.g. ACCEPTED 0 s -> EXECUTING 0 s -> SUCCEEDED 4 s.

    From the trace when there is one (it has every goal); else from what the servers still
    remember (their most recent goals, see ActionServer.recent_goals).
    """
    out: list[str] = []
    if trace is not None:
        timelines: dict[tuple[str, str], list[str]] = {}
        for event in trace.events("goal"):
            action = event["entity"].split(":", 1)[1]
            timelines.setdefault((action, event["goal"]), []).append(f"{event['to']} {event['t'] / 1e9:.3f} s")
        return [f"goal {goal[:8]} on {action}: {' -> '.join(steps)}" for (action, goal), steps in timelines.items()]
    for node in world.nodes:
        for waitable in node.actions:
            if not isinstance(waitable, ActionServer):
                continue
            for handle in waitable.recent_goals:
                steps = " -> ".join(f"{STATE_NAMES[s]} {t / 1e9:.3f} s" for t, s in handle.history)
                out.append(f"goal {bytes(handle.goal_id.uuid).hex()[:8]} on {waitable.action_name}: {steps}")
    return out


def explain_run(world: World, trace: Recorder | None = None, skip_topics: tuple[str, ...] = ()) -> list[str]:
    return [*explain_drops(world, skip_topics), *explain_services(world), *explain_actions(world, trace),
            *explain_state_topics(world)]
