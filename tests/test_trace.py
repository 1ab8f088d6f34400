import json
import os
import subprocess
import sys

import pytest
from hypothesis import given
from hypothesis import strategies as st

from graphsim import GraphsimError, World
from graphsim.msgs.std_msgs import Int32
from graphsim.observe.trace import Recorder, canonical_line, digest_of_events, read_jsonl
from graphsim.tools.scenario import run_scenario


def test_jsonl_header_and_events(tmp_path):
    r = run_scenario("greeting", {"depth": 3}, seed=5, until=2.5)
    path = tmp_path / "t.jsonl"
    r.write_trace(path)
    header, events = read_jsonl(path)
    assert header == {"format": 1, "graphsim": "0.1.0", "scenario": "greeting", "params": {"depth": 3, "rate_hz": 1.0},
                      "seed": 5, "until": 2.5}
    assert [e["seq"] for e in events] == list(range(len(events)))
    assert all(isinstance(e["t"], int) and {"kind", "node", "entity"} <= e.keys() for e in events)
    assert digest_of_events(events) == r.digest()
    kinds = {e["kind"] for e in events}
    assert {"create", "match", "publish", "deliver", "take", "callback_start", "callback_end", "log"} <= kinds


def test_streamed_trace_has_the_same_digest(tmp_path):
    def build(world):
        pub = world.create_node("a").create_publisher(Int32, "t", 2)
        world.create_node("b").create_subscription(Int32, "t", lambda m: None, 2, cost=0.3)
        world.create_node("a2").create_timer(0.1, lambda: pub.publish(Int32()))

    kept = Recorder()
    w = World(instruments=[kept])
    build(w)
    w.run(until=3.0)
    with open(tmp_path / "s.jsonl", "w") as f:
        streamed = Recorder(keep=False, stream=f)
        w2 = World(instruments=[streamed])
        build(w2)
        w2.run(until=3.0)
    assert streamed.digest() == kept.digest() and len(streamed) == len(kept)
    with pytest.raises(GraphsimError, match="keep=False"):
        streamed.events()


def test_bad_trace_files(tmp_path):
    (tmp_path / "empty.jsonl").write_text("")
    (tmp_path / "junk.jsonl").write_text("{not json\n")
    (tmp_path / "other.jsonl").write_text('{"format": 99}\n')
    for name, msg in [("empty", "is empty"), ("junk", "not JSON Lines"), ("other", "no format-1 header"),
                      ("missing", "cannot read trace")]:
        with pytest.raises(GraphsimError, match=msg):
            read_jsonl(tmp_path / f"{name}.jsonl")


@pytest.mark.parametrize("hashseed, scenario", [("0", "late-joiner"), ("12345", "late-joiner"),
                                               ("777", "mid-goal-cancel"), ("3", "server-gone")])
def test_digest_is_independent_of_pythonhashseed(hashseed, scenario):
    expected = run_scenario(scenario, seed=4).digest()
    env = dict(os.environ, PYTHONHASHSEED=hashseed)
    out = subprocess.run([sys.executable, "-m", "graphsim", "run", scenario, "--seed", "4", "--json"],
                         capture_output=True, text=True, env=env, check=True).stdout
    assert json.loads(out)["trace_digest"] == expected


def test_rng_streams_are_named_and_independent():
    a = World(seed=9)
    b = World(seed=9)
    b.rng("some other entity").random()  # drawing from another stream changes nothing here
    assert a.rng("link x").random() == b.rng("link x").random()
    assert World(seed=10).rng("link x").random() != World(seed=9).rng("link x").random()

_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=3), inner, max_size=3),
    max_leaves=6,
)


@given(seq=st.integers(0, 10**9), t=st.integers(0, 10**15), kind=st.text(), node=st.text(), entity=st.text(),
       fields=st.dictionaries(st.text(max_size=8), _values, max_size=5))
def test_canonical_line_is_compact_sorted_json(seq, t, kind, node, entity, fields):
    flat = tuple(x for item in fields.items() for x in item)
    expected = {"seq": seq, "t": t, "kind": kind, "node": node, "entity": entity, **fields}
    line = canonical_line(seq, (t, kind, node, entity, flat))
    assert line == json.dumps(expected, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
