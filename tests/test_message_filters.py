"""message_filters mirror: its filters alone (exact and approximate synchronizers, the cache, bounds), and a
sensor-fusion program run unmodified under the launcher."""

from pathlib import Path

import pytest

from graphsim.compat.message_filters import ApproximateTimeSynchronizer, Cache, SimpleFilter, TimeSynchronizer
from graphsim.msgs.sensor_msgs import Imu
from graphsim.timebase import Time
from tests.compat_helpers import run_programs

PROGRAMS = Path(__file__).parent / "programs" / "message_filters"
MS = 1_000_000


def stamped(ms):
    msg = Imu()
    msg.header.stamp = Time(nanoseconds=ms * MS).to_msg()
    return msg


def ms_of(*msgs):
    return tuple(Time.from_msg(m.header.stamp).nanoseconds // MS for m in msgs)


def test_time_synchronizer_pairs_equal_stamps_in_order_and_stays_bounded():
    a, b = SimpleFilter(), SimpleFilter()
    sync = TimeSynchronizer([a, b], 3)
    got = []
    sync.registerCallback(lambda x, y, tag: got.append((ms_of(x, y), tag)), "t")
    for ms in (10, 20, 30, 40, 50):
        a.signalMessage(stamped(ms))
    assert sorted(sync.queues[0]) == [30 * MS, 40 * MS, 50 * MS]  # queue_size stamps per input, oldest out
    b.signalMessage(stamped(20))  # gone from a's queue: never paired
    b.signalMessage(stamped(40))
    assert got == [((40, 40), "t")] and sorted(sync.queues[1]) == [20 * MS]


def test_approximate_synchronizer_takes_the_closest_set_within_slop():
    imu, rng = SimpleFilter(), SimpleFilter()
    sync = ApproximateTimeSynchronizer([imu, rng], queue_size=10, slop=0.05)
    got = []
    sync.registerCallback(lambda x, y: got.append(ms_of(x, y)))
    for ms in (100, 200, 300):
        imu.signalMessage(stamped(ms))
    rng.signalMessage(stamped(230))  # 200 is 30 ms away, 300 is 70: past slop
    rng.signalMessage(stamped(390))  # nothing within 50 ms: waits
    imu.signalMessage(stamped(400))  # 10 ms from 390
    assert got == [(200, 230), (400, 390)]
    assert sorted(sync.queues[0]) == [100 * MS, 300 * MS] and sync.queues[1] == {}


def test_slop_is_strict_and_queue_size_is_checked():
    a, b = SimpleFilter(), SimpleFilter()
    sync = ApproximateTimeSynchronizer([a, b], 5, slop=0.05)
    got = []
    sync.registerCallback(lambda x, y: got.append(ms_of(x, y)))
    a.signalMessage(stamped(0))
    b.signalMessage(stamped(50))  # exactly slop apart: not less than it
    assert got == []
    with pytest.raises(ValueError, match="queue_size must be a positive int"):
        TimeSynchronizer([a], 0)


def test_cache_keeps_the_newest_and_answers_by_time():
    source = SimpleFilter()
    cache = Cache(source, cache_size=3)
    for ms in (10, 20, 30, 40):
        source.signalMessage(stamped(ms))
    assert ms_of(*cache.cache_msgs) == (20, 30, 40)
    t = cache.getOldestTime()
    assert ms_of(cache.getElemAfterTime(Time(nanoseconds=25 * MS, clock_type=t.clock_type))) == (30,)
    assert ms_of(cache.getElemBeforeTime(Time(nanoseconds=25 * MS, clock_type=t.clock_type))) == (20,)
    assert ms_of(*cache.getInterval(t, cache.getLastestTime())) == (20, 30, 40)
    assert ms_of(cache.getLast()) == (40,)


def test_a_fusion_program_runs_unmodified(tmp_path):
    _, logs, _ = run_programs(tmp_path, {"sensors.py": f"@{PROGRAMS / 'sensors.py'}",
                                         "fusion.py": f"@{PROGRAMS / 'fusion.py'}"},
                              ["sensors.py", "fusion.py"], until=1.1)
    lines = [(t, text) for t, name, text in logs if name == "fusion"]
    assert lines == [(0.25, "fused imu@0.20 with range@0.23"), (0.5, "fused imu@0.50 with range@0.48"),
                     (0.75, "fused imu@0.70 with range@0.73"),
                     (1.0, "cache holds 3, newest at 0.90; exact pairs 9; on 6 imu stamps"),
                     (1.0, "fused imu@1.00 with range@0.98")]
