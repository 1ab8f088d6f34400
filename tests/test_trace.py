import json
import os
import subprocess
import sys

import pytest
from hypothesis import given
from hypothesis import strategies as st

from graphsim import GraphsimError, World
from graphsim.eventkinds import EventKind, lines_text
from graphsim.kernel import Kernel
from graphsim.msgs.std_msgs import Int32
from graphsim.observe.trace import Recorder, canonical_line, digest_of_events, read_jsonl
from graphsim.tools.scenario import run_scenario


def test_jsonl_header_and_events(tmp_path):
    r = run_scenario("greeting", {"depth": 3}, seed=5, until=2.5)
    path = tmp_path / "t.jsonl"
    r.write_trace(path)
    header, events = read_jsonl(path)
    assert header == {"format": 3, "graphsim": "0.1.0", "scenario": "greeting", "params": {"depth": 3, "rate_hz": 1.0},
                      "seed": 5, "until": 2.5}
    last = json.loads(path.read_text().splitlines()[-1])
    assert last == {"end": {"events": len(events), "digest": r.digest()}}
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
    w.run(until=30.0)
    with open(tmp_path / "s.jsonl", "w") as f:
        streamed = Recorder(keep=False, stream=f)
        w2 = World(instruments=[streamed])
        build(w2)
        w2.run(until=30.0)
    assert streamed.digest() == kept.digest() and len(streamed) == len(kept)
    with pytest.raises(GraphsimError, match="keep=False"):
        streamed.events()
    # The kept trace's text in batches (how digest() and write_jsonl() read it) is its lines, in order.
    batches = list(kept.texts())
    assert len(batches) > 1 and sum(n for _, n in batches) == len(kept)
    assert "".join(text for text, _ in batches) == "".join(line + "\n" for line in kept.lines())
    assert (tmp_path / "s.jsonl").read_text() == "".join(text for text, _ in batches)


HEADER = '{"format": 2, "graphsim": "0.1.0", "scenario": "greeting", "params": {}, "seed": 0, "until": 1.0}'
EVENT = '{"entity":"node","kind":"create","node":"/a","seq":0,"t":0,"what":"node"}'


@pytest.mark.parametrize("text, message", [
    ("", "is empty"),
    ("{not json\n", "line 1 is not JSON"),
    ('{"format": 99}\n', "is trace format 99; this graphsim reads formats 1, 2, 3; upgrade graphsim"),
    ('[1, 2]\n', "line 1 is not a trace header"),
    ('{"format": 2, "scenario": "g", "params": {}, "seed": "0", "until": 1}\n', "header field 'seed' must be int"),
    ('{"format": 2, "scenario": 3, "params": {}, "seed": 0, "until": 1}\n', "'scenario' must be str or null"),
    ('{"format": true, "seed": 0}\n', "format must be an int"),
    (HEADER + "\n[1]\n", "line 2 is not an event object"),
    (HEADER + "\n" + "[" * 100_000 + "\n", "line 2 is nested too deeply"),
    (HEADER + '\n{"seq": 0, "t": "0", "kind": "k", "node": "n", "entity": "e"}\n',
     "line 2: event field 't' must be int"),
    (HEADER + "\n" + EVENT + "\n", "truncated at line 3: it has no end line"),
    (HEADER + "\n" + EVENT, "truncated at line 2 (it ends mid-line)"),
    (HEADER + "\n" + EVENT + '\n{"end": {"events": 5, "digest": "x"}}\n', "line 3: the end line says"),
    (HEADER + '\n{"end": {"events": 0, "digest": "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"}}\n'
     + EVENT + "\n", "lines after its end line"),
])
def test_malformed_traces_get_one_line_naming_the_line(tmp_path, text, message):
    path = tmp_path / "bad.jsonl"
    path.write_text(text)
    with pytest.raises(GraphsimError, match=message.replace("(", r"\(").replace(")", r"\)").replace("[", r"\[")):
        read_jsonl(path)


def test_a_missing_trace_and_dev_zero(tmp_path):
    with pytest.raises(GraphsimError, match="cannot read trace"):
        read_jsonl(tmp_path / "missing.jsonl")
    if os.path.exists("/dev/zero"):
        with pytest.raises(GraphsimError, match="line 1 is longer than"):
            read_jsonl("/dev/zero")


def test_format_1_traces_are_still_read(tmp_path):
    path = tmp_path / "old.jsonl"
    path.write_text(HEADER.replace('"format": 2', '"format": 1') + "\n" + EVENT + "\n")
    header, events = read_jsonl(path)
    assert header["format"] == 1 and events[0]["kind"] == "create"


def test_a_streaming_recorder_writes_header_and_end_line(tmp_path):
    path = tmp_path / "s.jsonl"
    with open(path, "w") as f:
        rec = Recorder(keep=False, stream=f, header={"scenario": None, "params": {}, "seed": 1, "until": 1.0})
        world = World(seed=1, instruments=[rec])
        world.create_node("a").create_timer(0.1, lambda: None)
        world.run(until=1.0)
        rec.finish()
    header, events = read_jsonl(path)
    assert header["seed"] == 1 and len(events) == len(rec) > 0


def test_a_failed_write_leaves_the_batch_to_write_again():
    import io

    class Flaky(io.StringIO):
        fail = True

        def write(self, text):
            if self.fail:
                self.fail = False
                raise OSError(28, "No space left on device")
            return super().write(text)

    out = Flaky()
    rec = Recorder(keep=False, stream=out)
    world = World(seed=1, instruments=[rec])
    world.create_node("a").create_timer(0.1, lambda: None)
    with pytest.raises(OSError, match="No space"):
        world.run(until=1.0)
    n = len(rec)
    rec.flush()  # the disk has room again: the same lines, numbered from 0, none lost or doubled
    lines = out.getvalue().splitlines()
    assert len(lines) == n and [json.loads(line)["seq"] for line in lines] == list(range(n))


def test_writing_a_trace_is_atomic_and_refuses_inputs(tmp_path):
    from graphsim.observe.trace import write_trace_file

    target = tmp_path / "t.jsonl"
    header = {"scenario": "x", "params": {}, "seed": 0, "until": 1.0}

    def lines():
        yield EVENT
        raise RuntimeError("the run died mid-write")

    with pytest.raises(RuntimeError):
        write_trace_file(target, header, lines())
    assert list(tmp_path.iterdir()) == []  # nothing half-written is left, under any name
    program = tmp_path / "prog.py"
    program.write_text("print('hi')\n")
    with pytest.raises(GraphsimError, match="refusing to write the trace over"):
        write_trace_file(program, header, [EVENT], protect=[program])
    assert program.read_text() == "print('hi')\n"
    with pytest.raises(GraphsimError, match="needs a file name"):
        write_trace_file("", header, [EVENT])
    with pytest.raises(GraphsimError, match="is a directory"):
        write_trace_file(tmp_path, header, [EVENT])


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


_RESERVED_KEYS = ("seq", "t", "kind", "node", "entity")
_names = st.text(max_size=8).filter(lambda k: k not in _RESERVED_KEYS)
_identifiers = st.from_regex(r"[a-z_][a-z0-9_]{0,7}", fullmatch=True).filter(lambda k: k not in _RESERVED_KEYS)


@given(seq=st.integers(0, 10**9), t=st.integers(0, 10**15), kind=st.text(), node=st.text(), entity=st.text(),
       fields=st.dictionaries(_names, _values, max_size=5) | st.dictionaries(_identifiers, _values, max_size=5))
def test_canonical_line_is_compact_sorted_json(seq, t, kind, node, entity, fields):
    # Identifier names take the compiled writers, others the dict: both must be json.dumps exactly.
    flat = tuple(x for item in fields.items() for x in item)
    expected = {"seq": seq, "t": t, "kind": kind, "node": node, "entity": entity, **fields}
    line = canonical_line(seq, (t, kind, node, entity, flat))
    assert line == json.dumps(expected, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    # The pieces write() appends (what the compiled build streams) are that line too, and again from the
    # texts it keeps for the node and entity.
    layout = EventKind.of(kind, tuple(fields))
    record = [t, layout, node, entity, *fields.values()]
    for _ in range(2):
        out: list[str] = []
        layout.write(out, seq, ["before", *record], 1)
        assert "".join(out) == line
    assert lines_text([record, record], seq) == f"{line}\n{canonical_line(seq + 1, (t, kind, node, entity, flat))}\n"


def test_the_texts_kept_per_node_and_entity_are_bounded():
    # A graph with more entities than a kind keeps texts for still gets exact lines, and memory stays bounded.
    layout = EventKind("bounded_test_kind", ("pub", "n"))
    records = [[5, layout, "/node", f"sub:/t{j}", j, 2 * j] for j in range(16384 + 50)]
    out: list[str] = []
    for seq, record in enumerate(records):
        layout.write(out, seq, record, 0)
        out.append("\n")
    expected = [canonical_line(s, (5, "bounded_test_kind", "/node", f"sub:/t{s}", ("pub", s, "n", 2 * s)))
                for s in range(len(records))]
    assert "".join(out) == lines_text(records, 0) == "".join(line + "\n" for line in expected)
    assert sum(len(by_entity) for by_entity in layout._heads.values()) == 16384


def test_a_reserved_field_name_is_refused():
    from graphsim.errors import GraphsimInternalError

    with pytest.raises(GraphsimInternalError, match="trace field 'seq' is reserved"):
        canonical_line(0, (0, "k", "n", "e", ("seq", 3)))


def test_each_queue_full_drop_names_the_sample_that_evicted_it():  # the drop ledger
    from graphsim.tools.scenario import run_scenario

    result = run_scenario("slow-subscriber", {"depth": 2})
    drops = [e for e in result.trace.events() if e["kind"] == "drop" and e.get("reason") == "queue_full"]
    delivers = [e for e in result.trace.events() if e["kind"] == "deliver"]
    assert drops
    for drop in drops:
        assert drop["by_n"] > drop["n"] and drop["by_pub"] == drop["pub"]  # a newer sample of the same writer
        # the evicting sample is delivered at the same instant, right after the drop
        assert any(d["t"] == drop["t"] and d["n"] == drop["by_n"] for d in delivers)


def test_a_timeline_draws_publishes_takes_drops_and_busy_callbacks():
    from graphsim.observe.timeline import timeline
    from graphsim.tools.scenario import run_scenario

    result = run_scenario("slow-subscriber")
    lines = timeline(result.trace.events(), round(result.until * 1e9), width=100)
    pub, sub, busy = (line.split("  ")[-1] for line in lines[1:4])
    assert lines[1].startswith("/talker pub /chatter") and lines[2].startswith("/listener sub /chatter")
    assert set(pub) == {"P"} and len(pub) == len(sub) == len(busy) <= 100
    first_drop = sub.index("x")
    assert "x" not in sub[:first_drop] and first_drop > 3  # the queue of 10 fills first (about 1.7 s)
    assert set(busy) == {"#"}  # a 0.25 s callback per 0.1 s message: always busy
    assert "x dropped" in lines[-1] and lines[-2].strip().startswith("one column = ")


def _checked_recorder(seen: set) -> Recorder:
    """A Recorder whose sink checks each record against its declared kind before keeping it."""
    from graphsim.eventkinds import EventKind

    recorder = Recorder()
    keep = recorder.sink

    def sink(record):
        kind = record[1]
        assert isinstance(kind, EventKind) and len(record) == 4 + kind.size, record
        assert isinstance(record[0], int) and isinstance(record[2], str) and isinstance(record[3], str), record
        seen.add((kind.name, kind.fields))
        keep(record)

    recorder.sink = sink
    return recorder


def test_every_record_has_the_fields_its_kind_declares():
    """The hot sites build records inline ([t, KIND, node, entity, *values]): each must match its declaration."""
    from graphsim import eventkinds
    from graphsim.tools.scenario import run_scenario, scenario_names

    seen: set = set()
    for name in scenario_names():
        run_scenario(name, recorder=_checked_recorder(seen), trace_messages=name == "slow-subscriber")
    declared = {(k.name, k.fields) for k in vars(eventkinds).values() if isinstance(k, eventkinds.EventKind)}
    # The scenarios exercise most declarations (the rest have tests of their own); none is undeclared but
    # qos_event, whose fields are its QoS status's.
    assert {key for key in seen if key not in declared} <= {key for key in seen if key[0] == "qos_event"}
    assert len(seen & declared) >= 20


def test_a_kinds_emitter_takes_exactly_its_fields():
    from graphsim.eventkinds import DELIVER, EventKind

    kernel = Kernel()
    got = []
    kernel.sink = got.append
    DELIVER.emit(kernel, "/n", "sub:/t", 3, 7)
    assert got == [[0, DELIVER, "/n", "sub:/t", 3, 7]]
    assert DELIVER.line(5, got[0], 0) == '{"entity":"sub:/t","kind":"deliver","n":7,"node":"/n","pub":3,"seq":5,"t":0}'
    with pytest.raises(TypeError):
        DELIVER.emit(kernel, "/n", "sub:/t", 3)
    assert EventKind.of("deliver", ("pub", "n")) is DELIVER


def test_events_of_some_kinds_are_those_events_decoded_alone():
    trace = run_scenario("fibonacci").trace
    every = trace.events()
    assert trace.events("goal", "take") == [e for e in every if e["kind"] in ("goal", "take")]
    assert trace.events("goal") and trace.events("no such kind") == []
