"""Small builders shared by the tests."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.msgs.std_msgs import Int32
from graphsim.observe.trace import Recorder


def traced_world(seed: int = 0, **kw: Any) -> tuple[World, Recorder]:
    rec = Recorder()
    return World(seed=seed, instruments=[rec], **kw), rec


def publish_at(world: World, pub: Any, times_and_values: list[tuple[float, int]]) -> None:
    for t, v in times_and_values:
        world.call_at(t, lambda v=v: pub.publish(Int32(data=v)))


def block_node_until(world: World, node: Any, start: float, seconds: float) -> None:
    """Keep `node`'s single-threaded executor busy from `start` for `seconds` (one-shot)."""
    from graphsim import sleep

    def busy() -> None:
        timer.cancel()
        sleep(seconds)

    timer = node.create_timer(start, busy)


def count_copies(monkeypatch: Any, msg_type: type) -> list[int]:
    """How many snapshots of msg_type are made from now on (copies[0]): its _copy, counted."""
    from graphsim.msgs import compile_copies

    copies = [0]
    original = compile_copies(msg_type)._copy  # type: ignore[attr-defined]  # generated first, then wrapped

    def counted(self: Any) -> Any:
        copies[0] += 1
        return original(self)

    monkeypatch.setattr(msg_type, "_copy", counted)
    if msg_type.__dict__.get("_view") is original:  # a type without mutable fields: its views are copies
        monkeypatch.setattr(msg_type, "_view", counted)
    return copies


def count_reads(monkeypatch: Any, msg_type: type, field: str) -> list[int]:
    """How many times views of msg_type copy `field` from their snapshot on a first read (reads[0])."""
    reads = [0]
    bit, copier = msg_type._lazy[field]  # type: ignore[attr-defined]

    def counted(value: Any) -> Any:
        reads[0] += 1
        return copier(value)

    monkeypatch.setattr(msg_type, "_lazy", {**msg_type._lazy, field: (bit, counted)})  # type: ignore[attr-defined]
    return reads
