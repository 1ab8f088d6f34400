"""graphsim.records.record: a frozen dataclass made at its first instance (`import graphsim` stays cheap)."""

import dataclasses
import pickle
import subprocess
import sys

import pytest

from graphsim.records import record


def make_class() -> type:
    @record
    class Sample:
        name: str
        count: int = 0
        tags: dict[str, int] = dataclasses.field(default_factory=dict)

        @property
        def doubled(self) -> int:
            return 2 * self.count

    return Sample


def test_a_record_is_a_frozen_dataclass_from_its_first_instance():
    Sample = make_class()
    assert not dataclasses.is_dataclass(Sample)  # nothing compiled at definition
    first = Sample("a", 2)
    assert dataclasses.is_dataclass(Sample)
    assert [f.name for f in dataclasses.fields(Sample)] == ["name", "count", "tags"]
    assert first == Sample("a", 2) != Sample("a", 3) and first.doubled == 4
    assert repr(first) == "make_class.<locals>.Sample(name='a', count=2, tags={})"
    assert Sample("b").tags is not Sample("b").tags  # default_factory per instance
    with pytest.raises(dataclasses.FrozenInstanceError):
        first.count = 3  # type: ignore[misc]
    assert dataclasses.replace(first, count=5).count == 5
    with pytest.raises(TypeError, match="missing 1 required positional argument: 'name'"):
        Sample()  # type: ignore[call-arg]


def test_validation_in_post_init_runs_at_the_first_instance_too():
    from graphsim.executor.costs import CostError, Uniform

    with pytest.raises(CostError, match="low <= high"):
        Uniform(0.3, 0.1)
    assert Uniform(0.1, 0.2) == Uniform(0.1, 0.2)


def test_a_record_unpickled_where_none_was_made_yet_is_whole():
    # a Dask worker unpickles results in a fresh process: no instance has made the class a dataclass there
    from graphsim.transport.events import QoSLivelinessChangedInfo

    data = pickle.dumps(QoSLivelinessChangedInfo(1, 0, 1, 0))
    code = ("import pickle, sys; info = pickle.loads(sys.stdin.buffer.read()); "
            "print(repr(info), info == type(info)(1, 0, 1, 0), hash(info) == hash(type(info)(1, 0, 1, 0)))")
    out = subprocess.run([sys.executable, "-c", code], input=data, capture_output=True, check=True).stdout.decode()
    assert out.strip() == ("QoSLivelinessChangedInfo(alive_count=1, not_alive_count=0, alive_count_change=1, "
                           "not_alive_count_change=0) True True")
