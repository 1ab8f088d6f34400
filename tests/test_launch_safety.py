"""Launched programs cannot hang the simulation: blocking primitives wait in simulated time, and a program
stuck in pure Python is stopped by the wall-clock watchdog."""

from tests.compat_helpers import run_programs

QUEUES = """
import queue, threading, time
import rclpy

rclpy.init()
node = rclpy.create_node("worker")
log = node.get_logger()
q = queue.Queue()

def consumer():
    log.info(f"got {q.get(timeout=2.0)}")
    try:
        q.get(timeout=2.0)
    except queue.Empty:
        log.info("gave up")

t = threading.Thread(target=consumer)
t.start()
time.sleep(0.5)
q.put("x")
t.join()
sem = threading.Semaphore(0)
log.info(f"semaphore {sem.acquire(timeout=1.5)}")
cond = threading.Condition()
ready = []

def producer():
    time.sleep(0.3)
    with cond:
        ready.append(1)
        cond.notify()

threading.Thread(target=producer).start()
with cond:
    cond.wait_for(lambda: ready, timeout=5)
log.info("condition")
barrier = threading.Barrier(2)
threading.Thread(target=lambda: (time.sleep(1.0), barrier.wait())).start()
barrier.wait()
log.info("barrier")
sq = queue.SimpleQueue()
threading.Thread(target=lambda: (time.sleep(0.25), sq.put(5))).start()
log.info(f"simple {sq.get()}")
lifo = queue.LifoQueue()
lifo.put(1)
lifo.put(2)
log.info(f"lifo {lifo.get()}")
try:
    queue.PriorityQueue().get(timeout=0.5)
except queue.Empty:
    log.info("priority empty")
"""


def test_condition_semaphore_barrier_and_queues_wait_in_simulated_time(tmp_path):
    result, logs, out = run_programs(tmp_path, {"worker.py": QUEUES}, ["worker.py"], until=20)
    assert result.exit_code == 0, out
    assert [(round(t, 6), text) for t, _, text in logs] == [
        (0.5, "got x"), (2.5, "gave up"),  # q.get(timeout=2.0) gives up 2 simulated seconds later
        (4.0, "semaphore False"), (4.3, "condition"), (5.3, "barrier"), (5.55, "simple 5"),
        (5.55, "lifo 2"), (6.05, "priority empty")]


STUCK = """
import time
import rclpy

rclpy.init()
node = rclpy.create_node("busy")
node.get_logger().info("spinning on the clock")
start = time.time()
while time.time() < start + 1.0:  # the simulated clock never moves while this loops
    pass
"""

CATCHES_ONCE = """
try:
    while True:
        pass
except BaseException:
    pass  # swallows the watchdog's exception once: it is raised again
while True:
    pass
"""

STUBBORN = """
while True:
    try:
        while True:
            pass
    except BaseException:
        pass  # swallows it every time: only ending the process stops it
"""

TICKER = """
import rclpy
rclpy.init()
node = rclpy.create_node("ticker")
node.create_timer(0.5, lambda: node.get_logger().info("tick"))
rclpy.spin(node)
"""


def test_a_program_stuck_in_pure_python_stops_the_launch_naming_it(tmp_path):
    result, _, _ = run_programs(tmp_path, {"ticker.py": TICKER, "busy.py": STUCK}, ["ticker.py", "busy.py"],
                                   until=3, wall_timeout=0.5)
    assert result.exit_code == 124
    assert result.stuck is not None and result.stuck.startswith("program busy.py kept simulated time from moving")
    assert "busy.py:9 (<module>)" in result.stuck and "t=0.000000000 s" in result.stuck
    assert [p.status for p in result.programs] == ["stuck", "stuck"]


def test_a_program_that_catches_the_watchdog_once_is_stopped_anyway(tmp_path):
    result, _, _ = run_programs(tmp_path, {"once.py": CATCHES_ONCE}, ["once.py"], until=3, wall_timeout=0.3)
    assert result.exit_code == 124 and "once.py" in (result.stuck or "")


def test_the_cli_ends_a_program_that_swallows_every_stop(tmp_path):
    import subprocess
    import sys

    (tmp_path / "stubborn.py").write_text(STUBBORN)
    done = subprocess.run([sys.executable, "-m", "graphsim", "launch", "--until", "2", "--wall-timeout", "0.3",
                           "stubborn.py"], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert done.returncode == 124
    assert done.stderr.startswith("graphsim: launch stopped: program stubborn.py") and "ignored" in done.stderr


def test_the_cli_says_it_in_one_line_and_exits_124(tmp_path, capsys, monkeypatch):
    from graphsim.tools.cli import main

    (tmp_path / "busy.py").write_text(STUCK)
    monkeypatch.chdir(tmp_path)
    assert main(["launch", "--until", "2", "--wall-timeout", "0.3", "busy.py"]) == 124
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("graphsim: launch stopped: program busy.py")


BLOCKED_PUBLISHER = """
import rclpy
from rclpy._rclpy_pybind11 import RCLError
from rclpy.impl.implementation_singleton import rclpy_implementation
from rclpy.qos import HistoryPolicy, QoSProfile
from std_msgs.msg import Int32

assert rclpy_implementation.RCLError is RCLError
rclpy.init()
node = rclpy.create_node("flood")
pub = node.create_publisher(Int32, "t", QoSProfile(history=HistoryPolicy.KEEP_ALL))
for _ in range(10):
    rclpy.spin_once(node, timeout_sec=0.01)  # let the slow subscriber appear
sent = 0
try:
    while True:
        pub.publish(Int32(data=sent))
        sent += 1
except RCLError as exc:
    node.get_logger().info(f"after {sent}: {str(exc).split(' on ')[0]}")
"""

STUCK_SUBSCRIBER = """
import time
import rclpy
from rclpy.qos import HistoryPolicy, QoSProfile
from std_msgs.msg import Int32

rclpy.init()
node = rclpy.create_node("stuck")
node.create_subscription(Int32, "t", lambda m: time.sleep(100), QoSProfile(history=HistoryPolicy.KEEP_ALL))
rclpy.spin(node)
"""


def test_a_full_reliable_writer_raises_rclerror_in_a_program(tmp_path):  # ROS2-BEHAVIOUR A4
    _, logs, out = run_programs(tmp_path, {"flood.py": BLOCKED_PUBLISHER, "stuck.py": STUCK_SUBSCRIBER},
                                     ["stuck.py", "flood.py"], until=5)
    mine = [(round(t, 3), text) for t, name, text in logs if name == "flood"]
    # max_samples (5000) in the reader history and 5000 held back by the writer, then 0.1 s of blocking.
    assert mine == [(0.2, "after 10001: Failed to publish: cannot publish data")], out


SYNTAX_ERROR = "import rclpy\ndef broken(:\n    pass\n"
RANDOM_AND_INPUT = """
import random, sys, uuid
import rclpy

rclpy.init()
node = rclpy.create_node("dice")
node.get_logger().info(f"{random.randint(0, 10**6)} {uuid.uuid4().hex[:8]} {sys.stdin.read()!r}")
"""


def test_a_syntax_error_is_that_programs_failure(tmp_path):
    result, logs, out = run_programs(tmp_path, {"bad.py": SYNTAX_ERROR, "ticker.py": TICKER}, ["bad.py", "ticker.py"],
                                     until=1.1)
    assert [p.status for p in result.programs] == ["failed", "ended"]
    assert "program bad.py raised SyntaxError" in out and [text for _, _, text in logs] == ["tick", "tick"]


def test_random_uuid4_and_stdin_are_the_launchs(tmp_path):
    import random
    import uuid

    before, original_uuid4 = random.getstate(), uuid.uuid4
    lines = []
    for seed in (1, 1, 2):
        _, logs, _ = run_programs(tmp_path, {"dice.py": RANDOM_AND_INPUT}, ["dice.py"], until=1, seed=seed,
                                  stdin="hello")
        lines.append(logs[0][2])
    assert lines[0] == lines[1] != lines[2] and lines[0].endswith("'hello'")
    assert random.getstate() == before and uuid.uuid4 is original_uuid4  # both restored after the launch


INTERRUPTED = """
import rclpy
rclpy.init()
raise KeyboardInterrupt
"""
EXITS_3 = "import sys\nsys.exit(3)\n"
HARD_EXIT = "import os, time\ntime.sleep(0.5)\nos._exit(4)\nprint('never')\n"
LIVES_ON = """
import time
import rclpy
rclpy.init()
node = rclpy.create_node('other')
for i in range(3):
    time.sleep(0.4)
    node.get_logger().info(f'alive {i}')
"""
JOINS_ITS_SPIN_THREAD = """
import threading, time
import rclpy
rclpy.init()
node = rclpy.create_node('bg')
spinner = threading.Thread(target=rclpy.spin, args=(node,), daemon=True)
spinner.start()
try:
    while rclpy.ok():
        time.sleep(0.1)
finally:
    spinner.join()
    node.get_logger().info('joined')
"""
NEVER_ENDS = """
import time
try:
    while True:
        time.sleep(0.5)
finally:
    while True:
        time.sleep(1.0)
"""


def test_launched_programs_end_as_processes_do(tmp_path):
    from tests.compat_helpers import run_programs

    result, logs, out = run_programs(tmp_path, {"ki.py": INTERRUPTED, "ex3.py": EXITS_3, "hard.py": HARD_EXIT,
                                                "other.py": LIVES_ON, "bg.py": JOINS_ITS_SPIN_THREAD},
                                     ["ki.py", "ex3.py", "hard.py", "other.py", "bg.py"], until=2)
    codes = {p.name: (p.status, p.exit_code) for p in result.programs}
    assert codes == {"ki.py": ("failed", 130), "ex3.py": ("exited", 3), "hard.py": ("exited", 4),
                     "other.py": ("exited", 0), "bg.py": ("ended", 0)}
    assert "program ex3.py exited with code 3" in out and "program hard.py exited with code 4" in out
    assert "program ki.py was interrupted" in out and "never" not in out
    assert [text for _, _, text in logs] == ["alive 0", "alive 1", "alive 2", "joined"]  # os._exit ended one
    assert result.exit_code == 1


def test_a_program_that_will_not_end_is_named_after_the_grace_period(tmp_path):
    from graphsim.compat.launcher import END_GRACE_S
    from tests.compat_helpers import run_programs

    result, _, out = run_programs(tmp_path, {"stuck.py": NEVER_ENDS}, ["stuck.py"], until=1)
    assert [(p.status, p.exit_code) for p in result.programs] == [("killed", -15)]
    assert f"program stuck.py did not end within {END_GRACE_S:g} s of the launch's end" in out
    assert "stuck.py:8 in <module>" in out and result.exit_code == 1  # its endless finally: block


SET_ORDER = """
import rclpy
rclpy.init()
node = rclpy.create_node('s')
node.get_logger().info(' '.join({'alpha', 'beta', 'gamma', 'delta', 'epsilon', 'zeta'}))
"""


def test_the_cli_fixes_the_hash_seed_from_the_launch_seed(tmp_path):
    import os
    import subprocess
    import sys

    (tmp_path / "sets.py").write_text(SET_ORDER)
    outputs = set()
    for hash_seed in ("1", "2", "random"):  # whatever the caller's hash seed, one --seed gives one order
        env = dict(os.environ, PYTHONHASHSEED=hash_seed)
        done = subprocess.run([sys.executable, "-m", "graphsim", "launch", "--until", "1", "--seed", "5", "sets.py"],
                              cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60)
        assert done.returncode == 0, done.stderr
        outputs.add(done.stdout)
    assert len(outputs) == 1


COUNTER_MODULE = """
count = 0


def bump():
    global count
    count += 1
    return count
"""
BUMPS = """
import sys, time
import counter
import rclpy
rclpy.init()
node = rclpy.create_node(sys.argv[1])
for _ in range(3):
    node.get_logger().info(f'{counter.bump()}')
    time.sleep(0.1)
"""


def test_each_program_imports_its_own_copy_of_its_modules(tmp_path):
    import sys

    from tests.compat_helpers import run_programs

    (tmp_path / "counter.py").write_text(COUNTER_MODULE)
    _, logs, out = run_programs(tmp_path, {"bumps.py": BUMPS}, ["bumps.py a", "bumps.py b"], until=1)
    assert [(name, text) for _, name, text in logs] == [
        ("a", "1"), ("b", "1"), ("a", "2"), ("b", "2"), ("a", "3"), ("b", "3")], out  # two states, not one
    assert "counter" not in sys.modules  # the launch leaves none of them behind


SWALLOWS_THE_END = """
import rclpy
rclpy.init()
node = rclpy.create_node("stubborn")
node.create_timer(0.5, lambda: node.get_logger().info("tick"))
while True:
    try:
        rclpy.spin_once(node, timeout_sec=0.1)
    except Exception:
        pass  # after the launch's end every spin_once raises at once: a loop that never waits
"""


def test_a_program_that_loops_without_waiting_after_the_launchs_end_is_stopped(tmp_path):
    result, logs, _ = run_programs(tmp_path, {"stubborn.py": SWALLOWS_THE_END}, ["stubborn.py"], until=1.2,
                                   wall_timeout=0.3)
    assert [t for t, _, text in logs if text == "tick"] == [0.5, 1.0]
    assert result.exit_code == 124 and result.programs[0].status == "stuck"
    assert (result.stuck or "").startswith("program stubborn.py kept simulated time from moving")


def test_a_program_that_changes_a_qos_preset_in_place_does_not_change_later_runs(tmp_path):
    import io

    # rclpy's presets are module objects a program can change in place (ros2cli's echo changes the one it
    # gets); the launch's programs share them, but the next run in this process must not see the change
    from graphsim import qos_profile_sensor_data
    from graphsim.compat.launcher import launch
    from graphsim.qos import ReliabilityPolicy

    path = tmp_path / "meddler.py"
    path.write_text("from rclpy.qos import qos_profile_sensor_data, ReliabilityPolicy\n"
                    "qos_profile_sensor_data.depth = 1\n"
                    "qos_profile_sensor_data.reliability = ReliabilityPolicy.RELIABLE\n")
    assert launch([str(path)], until=1.0, stdout=io.StringIO()).exit_code == 0
    assert qos_profile_sensor_data.depth == 5
    assert qos_profile_sensor_data.reliability == ReliabilityPolicy.BEST_EFFORT
