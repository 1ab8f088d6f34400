"""Layer 7: the `graphsim` command line.

Bad input gets one line on stderr and exit status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import sys
import traceback
from collections.abc import Sequence
from typing import Any, NoReturn

from graphsim._version import __version__
from graphsim.errors import GraphsimError
from graphsim.kernel import seconds_to_ns


class UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{self.prog}: {message} (see {self.prog} --help)")


def _float_seconds(text: str, example: str, *, zero_ok: bool) -> float:
    """A finite number of seconds, > 0 (or >= 0 when zero_ok), or argparse's one-line error."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be seconds, e.g. {example}, got {text!r}") from None
    if not math.isfinite(value) or value < 0 or (value == 0 and not zero_ok):
        raise argparse.ArgumentTypeError(f"must be seconds {'>=' if zero_ok else '>'} 0, got {text!r}")
    return value


def _seconds(text: str) -> float:
    return _float_seconds(text, "10 or 2.5", zero_ok=False)


def _instant(text: str) -> float:
    """A simulated time: seconds >= 0."""
    return _float_seconds(text, "0 or 2.5", zero_ok=True)


def _seconds_or_off(text: str) -> float | None:
    """Seconds > 0, or 0 for 'never'."""
    return _float_seconds(text, "60, or 0 for never", zero_ok=True) or None


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0, got {text!r}")
    return value


def _param(text: str) -> tuple[str, str]:
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"must be key=value, got {text!r}")
    key, value = text.split("=", 1)
    return key.strip(), value.strip()


def _count(text: str) -> int:
    value = _seed(text)
    if not 1 <= value <= 1_000_000:
        raise argparse.ArgumentTypeError(f"must be a count from 1 to 1000000, got {text!r}")
    return value


FAULT_HELP = ("a fault: KIND key=value ..., e.g. \"crash node=/server at=2 restart=0.5\", \"partition a=/x b=/y at=1 "
              "for=2\", \"loss topic=/t at=1 for=3 p=0.1 r=0.3\", \"delay topic=/t at=1 for=1 latency=0.2\", "
              "\"pause node=/n at=1 for=0.5\", \"slow service=/s at=1 for=2 extra=0.5\", \"random count=3 from=1 "
              "to=5\" (repeatable; see graphsim.faults; default: none)")


def _fault_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--fault", action="append", default=[], metavar="\"KIND key=value ...\"", help=FAULT_HELP)
    parser.add_argument("--fault-file", default=None, metavar="FILE.toml",
                        help="faults from a TOML file: [[fault]] tables of kind, at, for and options (default: none)")


def _faults(args: argparse.Namespace) -> list[Any]:
    from graphsim.faults import load_fault_file, parse_faults

    found = parse_faults(args.fault)
    if args.fault_file:
        found += load_fault_file(args.fault_file)
    return found


def _parser() -> _Parser:
    p = _Parser(prog="graphsim", description="Simulate ROS 2 graphs in simulated time.")
    p.add_argument("--version", action="version", version=f"graphsim {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    listing = sub.add_parser("list", help="list the scenarios, or show one scenario's parameters")
    listing.add_argument("name", nargs="?", help="a scenario to describe")
    run = sub.add_parser("run", help="run a scenario and explain what happened")
    run.add_argument("name", help="a scenario (see graphsim list)")
    run.add_argument("-p", "--param", action="append", type=_param, default=[], metavar="KEY=VALUE",
                     help="set a parameter (see graphsim list NAME); repeatable")
    run.add_argument("--seed", type=_seed, default=0, help="the seed of every random stream (default 0)")
    run.add_argument("--until", type=_seconds, default=None, metavar="SECONDS",
                     help="simulated seconds to run (default: the scenario's own)")
    run.add_argument("--trace", default=None, metavar="FILE.jsonl", help="write the trace as JSON Lines")
    run.add_argument("--json", action="store_true", help="print one JSON object")
    run.add_argument("--trace-messages", action="store_true",
                     help="the trace keeps each published message and its size (for ros2 topic echo, bw, delay)")
    run.add_argument("--plot", default=None, metavar="FILE.png|svg",
                     help="draw the run's overview (timeline, queues, callbacks, latency CDF); see graphsim plot")
    run.add_argument("--mcap", default=None, metavar="FILE.mcap",
                     help="write the run as MCAP for Foxglove: every topic's messages in CDR, graphsim's channels")
    _fault_options(run)
    run.add_argument("--schedule-seed", type=_seed, default=None, metavar="N",
                     help="explore another order of same-instant events (see graphsim explore)")
    run.add_argument("--check-determinism", action="store_true",
                     help="run twice more in fresh processes (other hash seeds) and compare the traces")
    run.add_argument("--timeline", action="store_true",
                     help="draw each publisher's and subscription's events across simulated time (terminal width)")
    graph = sub.add_parser("graph", help="show the computational graph of a scenario or of a trace (a launch's too)")
    graph.add_argument("name", metavar="SOURCE", help="a scenario name, or a trace file written by run or launch")
    graph.add_argument("-p", "--param", action="append", type=_param, default=[], metavar="KEY=VALUE",
                       help="a scenario parameter (default: the scenario's own)")
    graph.add_argument("--format", choices=("text", "dot", "mermaid", "json", "png", "svg"), default="text",
                       help="text, dot, mermaid, node-link json, or a drawing (png, svg; needs --output) "
                            "(default text)")
    graph.add_argument("--expand", action="store_true",
                       help="show each action's hidden services and topics (default: one action vertex)")
    graph.add_argument("--output", default=None, metavar="FILE", help="where a png or svg drawing goes")
    graph.add_argument("--at", type=_instant, default=None, metavar="SECONDS",
                       help="for a trace: the graph at that simulated time (default: everything the run made)")
    graph.add_argument("--until", type=_seconds, default=None, metavar="SECONDS",
                       help="how long to run a scenario first (default: the scenario's own)")
    launch = sub.add_parser("launch", help="run unmodified rclpy programs together in simulated time",
                            description="Run each quoted command as its own simulated process, all from t=0; at "
                                        "--until the launch ends them as Ctrl-C would. Exit 0 when every program "
                                        "ended cleanly, 1 when one failed, 124 when the watchdog stopped it.")
    launch.add_argument("programs", nargs="+", metavar='"prog.py args" | x_launch.py [name:=value]',
                        help="a Python file and its arguments (--ros-args ... included), quoted as one word (a "
                             "standard program as PACKAGE/EXECUTABLE too, e.g. turtlesim/turtlesim_node, as ros2 run "
                             "runs it, or a ros2 command: \"ros2 run PKG EXE\", \"ros2 topic echo /chatter\", ...); "
                             "or a ROS 2 launch file (Python, XML or YAML) and its launch arguments, or \"ros2 launch "
                             "PKG FILE\"")
    launch.add_argument("--package", action="append", type=_param, default=[], metavar="NAME=DIR",
                        help="a launch file's package folder (default: a folder of that name beside the launch "
                             "file or above it)")
    launch.add_argument("--mcap", default=None, metavar="FILE.mcap",
                        help="write the launch as MCAP for Foxglove (every topic in CDR; default: none)")
    _fault_options(launch)
    launch.add_argument("--check-determinism", action="store_true",
                        help="launch twice more in fresh processes (hash seeds 1 and 2, not pinned from --seed) "
                             "and compare the traces (default: not)")
    launch.add_argument("--until", type=_seconds, default=10.0, metavar="SECONDS",
                        help="simulated seconds to run before the launch's end (default 10)")
    launch.add_argument("--seed", type=_seed, default=0,
                        help="the seed of every random stream: links, costs, the programs' random and uuid4, and "
                             "the interpreter's hash seed (default 0)")
    launch.add_argument("--trace", default=None, metavar="FILE.jsonl",
                        help="write the trace as JSON Lines (default: none)")
    launch.add_argument("--stdin", default=None, metavar="FILE",
                        help="what the programs read from standard input (default: nothing, end of file at once)")
    launch.add_argument("--trace-messages", action="store_true",
                        help="the trace keeps each published message and its size (default: not; for ros2 topic "
                             "echo, bw and delay)")
    launch.add_argument("--quiet", action="store_true",
                        help="print only the programs' own output, not the summary at the end (default: the "
                             "summary: topics, subscribers, clients and what happened)")
    launch.add_argument("--wall-timeout", type=_seconds_or_off, default=60.0, metavar="SECONDS",
                        help="stop the launch (exit 124) when a program stuck in pure Python keeps simulated time "
                             "from moving for this many wall seconds; 0 never does (default 60)")
    ros2 = sub.add_parser("ros2", help="ros2cli's introspection verbs over a scenario or a trace",
                          description="node list|info NODE, topic list|info TOPIC, service list|type SERVICE, "
                                      "action list|info ACTION, interface show|proto TYPE, interface "
                                      "list|packages, interface package PKG; in ros2cli's formats")
    ros2.add_argument("name", metavar="SOURCE", help="a scenario name, or a trace file written by run or launch")
    ros2.add_argument("verb", choices=("node", "topic", "service", "action", "interface", "param"))
    ros2.add_argument("sub", metavar="COMMAND", help="list, info, type, show, proto, packages, package, hz, get "
                                                     "or dump")
    ros2.add_argument("target", nargs="?", metavar="NAME", help="the node, topic, service, action, type or package")
    ros2.add_argument("extra", nargs="?", metavar="PARAMETER", help="param get: the parameter's name")
    ros2.add_argument("-p", "--param", action="append", type=_param, default=[], metavar="KEY=VALUE",
                      help="a scenario parameter (default: the scenario's own)")
    ros2.add_argument("--at", type=_instant, default=None, metavar="SECONDS",
                      help="the graph at that simulated time (default: a scenario at its end, a trace all of it)")
    ros2.add_argument("-t", "--show-types", action="store_true", help="list: add each one's type")
    ros2.add_argument("--once", action="store_true", help="topic echo: only the first message")
    ros2.add_argument("-w", "--window", type=int, default=10_000, metavar="N",
                      help="topic hz: over the last N intervals (default 10000, as ros2 topic hz)")
    ros2.add_argument("--field", default=None, metavar="F", help="topic echo: only this field (a.b.c)")
    ros2.add_argument("-v", "--verbose", action="store_true", help="topic info: every endpoint and its QoS")
    ros2.add_argument("-a", "--all", "--include-hidden-topics", "--include-hidden-services", "--include-hidden",
                      dest="include_hidden", action="store_true",
                      help="include hidden names (a token starting with '_'), as ros2cli's --include-hidden-*")
    explain = sub.add_parser("explain", help="what a trace (of a launch or a run) says happened")
    explain.add_argument("file", metavar="TRACE")
    explain.add_argument("--timeline", action="store_true", help="also draw its timeline (see run --timeline)")
    lint = sub.add_parser("lint", help="what is probably wrong with a scenario's graph or a trace's (exit 1 if any)")
    lint.add_argument("name", metavar="SOURCE", help="a scenario name, or a trace file written by run or launch")
    lint.add_argument("-p", "--param", action="append", type=_param, default=[], metavar="KEY=VALUE",
                      help="a scenario parameter (default: the scenario's own)")
    replay = sub.add_parser("replay", help="re-run a trace's scenario or programs and compare (exit 0 identical, "
                                           "1 diverged)")
    replay.add_argument("file")
    replay.add_argument("programs", nargs="*", metavar='"prog.py args"',
                        help="for a launch's trace: the programs to run (a trace never runs code by itself)")
    replay.add_argument("--programs-from-trace", action="store_true",
                        help="run the command lines the trace lists, once each file's sha256 matches the recorded one")
    bag = sub.add_parser("bag-play", help="play a recorded bag (MCAP or rosbag2) into your programs in simulated time")
    bag.add_argument("bag", metavar="BAG", help="an .mcap file, or a rosbag2 folder or .db3")
    bag.add_argument("programs", nargs="+", metavar='"prog.py args"', help="the programs to play it into")
    bag.add_argument("--until", type=_seconds, default=10.0, metavar="SECONDS", help="simulated seconds (10)")
    bag.add_argument("--seed", type=_seed, default=0, help="the seed of every random stream (default 0)")
    bag.add_argument("--rate", type=_seconds, default=1.0, metavar="R", help="play R times as fast (default 1)")
    bag.add_argument("--start", type=_instant, default=0.0, metavar="SECONDS",
                     help="when the bag's first message is published (default 0)")
    bag.add_argument("--trace", default=None, metavar="FILE.jsonl", help="write the trace (default: none)")
    bag.add_argument("--quiet", action="store_true", help="print only the programs' output (default: and a summary)")
    plot = sub.add_parser("plot", help="draw a figure of a trace (matplotlib): timeline, queue, gantt, latency, goals")
    plot.add_argument("file", metavar="TRACE")
    plot.add_argument("--kind", default="overview",
                      choices=("overview", "timeline", "queue", "gantt", "latency", "goals"),
                      help="the figure (default overview: timeline, queues, callbacks and latency CDF)")
    plot.add_argument("-o", "--output", required=True, metavar="FILE.png|svg", help="where the figure goes")
    explore = sub.add_parser("explore", help="run a scenario under N shuffled same-instant schedules; report the "
                             "seeds whose checks fail")
    explore.add_argument("name", help="a scenario (see graphsim list)")
    explore.add_argument("--seeds", type=_count, default=20, metavar="N", help="schedules to try: 0..N-1 (20)")
    explore.add_argument("-p", "--param", action="append", type=_param, default=[], metavar="KEY=VALUE",
                         help="a scenario parameter (repeatable)")
    explore.add_argument("--seed", type=_seed, default=0, help="the random streams' seed, the same for every run")
    explore.add_argument("--until", type=_seconds, default=None, metavar="SECONDS", help="simulated seconds")
    _fault_options(explore)
    sweep = sub.add_parser("sweep", help="run a scenario over a grid of parameters and seeds: one row per run")
    sweep.add_argument("name", help="a scenario (see graphsim list)")
    sweep.add_argument("-p", "--param", action="append", type=_param, default=[], metavar="KEY=V1,V2|LO:HI:N",
                       help="values of a parameter: a list, or n evenly spaced from lo to hi (repeatable)")
    sweep.add_argument("--seeds", default="0", metavar="0..19", help="seeds: a range, one, or a list (default 0)")
    sweep.add_argument("--until", type=_seconds, default=None, metavar="SECONDS", help="simulated seconds per run")
    sweep.add_argument("--workers", type=_count, default=1, metavar="N", help="processes (default 1: this one)")
    sweep.add_argument("--backend", choices=("local", "dask"), default="local",
                       help="local processes, or dask.distributed (a LocalCluster unless --scheduler)")
    sweep.add_argument("--scheduler", default=None, metavar="ADDRESS", help="a Dask scheduler, e.g. tcp://host:8786")
    sweep.add_argument("-o", "--output", default=None, metavar="FILE.parquet|csv",
                       help="write every row (default: print a summary per parameter combination)")
    sweep.add_argument("--timings", action="store_true", help="add each run's wall seconds (wall_s)")
    diff = sub.add_parser("diff", help="where two traces part, in ROS words, and the counts that differ "
                          "(exit 0 identical, 1 different)")
    diff.add_argument("a", metavar="A.jsonl")
    diff.add_argument("b", metavar="B.jsonl")
    bench = sub.add_parser("bench", help="measure graphsim's speed against a hand-written SimPy model")
    bench.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    bench.add_argument("--quick", action="store_true",
                       help="small workloads (seconds): a smoke test, not numbers to quote")
    return p


# Exit statuses: 0 ok, 1 a check failed or a run diverged, 2 bad input (one line), 70 a bug in graphsim
# (EX_SOFTWARE, with its traceback).
EXIT_USAGE = 2
EXIT_BUG = 70


def main(argv: Sequence[str] | None = None) -> int:
    try:
        args = _parser().parse_args(argv)
        args.argv = list(sys.argv[1:] if argv is None else argv)
        if argv is None:
            _fix_hash_seed(args)
        return _dispatch(args)
    except UsageError as exc:
        print(str(exc), file=sys.stderr)
        return EXIT_USAGE
    except GraphsimError as exc:  # bad input, said by graphsim itself: one line
        text = str(exc)
        print(f"graphsim: error: {text.splitlines()[0] if text else type(exc).__name__}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:
        # The reader went away (graphsim list | head -1): end quietly, as a filter should.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except OSError as exc:  # a file named on the command line that cannot be read or written
        if exc.filename is None:
            raise
        print(f"graphsim: error: {exc.strerror or exc}: {exc.filename}", file=sys.stderr)
        return EXIT_USAGE
    except Exception:
        traceback.print_exc()
        print(f"graphsim {__version__}: this is a bug in graphsim, not in your input; please report it with the "
              "traceback above", file=sys.stderr)
        return EXIT_BUG


def _fix_hash_seed(args: argparse.Namespace) -> None:
    """Launched programs run in this interpreter, so the order in which they iterate sets of strings
    follows its hash seed: a launch (or its replay) re-executes itself once with PYTHONHASHSEED taken from
    --seed, so one seed gives one run."""
    if args.command == "launch":
        seed = args.seed
    elif args.command == "replay":
        from graphsim.observe.trace import TraceReader

        try:
            with TraceReader(args.file) as reader:
                if not reader.header.get("programs"):
                    return  # a scenario's trace: graphsim's own code iterates no sets
                seed = int(reader.header["seed"])
        except (OSError, GraphsimError, KeyError, ValueError, TypeError):
            return  # replay itself says what is wrong with the file
    else:
        return
    want = str(seed % 2**32)
    if os.environ.get("PYTHONHASHSEED") == want or os.environ.get("GRAPHSIM_KEEP_HASH_SEED"):
        return
    sys.stdout.flush()
    sys.stderr.flush()
    env = dict(os.environ, PYTHONHASHSEED=want)
    os.execve(sys.executable, [sys.executable, "-m", "graphsim", *sys.argv[1:]], env)


def _dispatch(args: argparse.Namespace) -> int:
    from graphsim.tools import scenario as sc

    if args.command == "list":
        if args.name:
            s = sc.load_scenario(args.name)
            print(f"{s.name}: {s.description.strip()}")
            print(f"runs {s.until:g} simulated seconds unless --until says otherwise\n")
            rows = [["parameter", "type", "default", "allowed", "meaning"]]
            for key, p in s.params.items():
                allowed = ", ".join(p.choices) if p.choices else " ".join(
                    x for x in (f">= {p.minimum:g}" if p.minimum is not None else "",
                                f"<= {p.maximum:g}" if p.maximum is not None else "") if x) or "any"
                rows.append([key, p.type.__name__, str(p.default), allowed, p.help])
            print(_table(rows))
            return 0
        known = sc.scenario_names()
        grouped = {concept: [n for n in names if n in known] for concept, names in sc.CONCEPTS.items()}
        grouped["Other"] = [n for n in known if n not in sc.CONCEPT_OF]
        for concept, names in grouped.items():  # in the chapter's order
            if not names:
                continue
            print(f"{concept}:")
            for name in names:
                print(f"  {name:<20} {sc.load_scenario(name).description.strip().splitlines()[0]}")
        return 0
    if args.command == "run":
        return _run(args)
    if args.command == "graph":
        return _graph(args)
    if args.command == "lint":
        return _lint(args)
    if args.command == "explain":
        return _explain(args)
    if args.command == "ros2":
        return _ros2(args)
    if args.command == "replay":
        from graphsim.tools.replay import replay

        return replay(args.file, args.programs, programs_from_header=args.programs_from_trace)
    if args.command == "launch":
        return _launch(args)
    if args.command == "explore":
        return _explore(args)
    if args.command == "bag-play":
        from graphsim.observe.trace import check_trace_path
        from graphsim.tools.bag_play import bag_play

        if args.trace is not None:
            check_trace_path(args.trace, protect=[args.bag])
        result = bag_play(args.bag, args.programs, rate=args.rate, start=args.start, until=args.until, seed=args.seed,
                          hard_exit=True)
        if not args.quiet and result.statistics is not None:
            for line in launch_summary(result):
                print(line)
            print("played: " + (", ".join(f"{t} {n}" for t, n in sorted(result.played.items())) or "nothing"))
        if args.trace:
            result.write_trace(args.trace)
        return int(result.exit_code)
    if args.command == "plot":
        from graphsim import plots

        if not args.output.endswith((".png", ".svg")):
            raise GraphsimError(f"-o {args.output}: name a .png or .svg file")
        plots.save(plots.plot(args.file, args.kind), args.output)
        print(f"{args.kind} of {args.file} drawn to {args.output}")
        return 0
    if args.command == "sweep":
        return _sweep(args)
    if args.command == "diff":
        from graphsim.tools.diff import diff

        return diff(args.a, args.b)
    if args.command == "bench":
        from graphsim.tools.bench import format_report, run_bench

        report = run_bench(quick=args.quick, progress=lambda text: print(f"bench: {text}", file=sys.stderr))
        print(json.dumps(report, sort_keys=True) if args.json else format_report(report))
        return 0
    raise AssertionError(args.command)


def _run(args: argparse.Namespace) -> int:
    from graphsim.tools.explain import explain_run
    from graphsim.tools.scenario import run_scenario

    if args.trace is not None:
        from graphsim.observe.trace import check_trace_path

        check_trace_path(args.trace)  # before the run, not after it
    from graphsim.tools.lint import lint_world, queueing

    if args.check_determinism:
        return _check_determinism(args)
    if args.mcap is not None and not args.mcap.endswith(".mcap"):
        raise GraphsimError(f"--mcap {args.mcap}: name a .mcap file")
    result = run_scenario(args.name, dict(args.param), seed=args.seed, until=args.until,
                          trace_messages=args.trace_messages or bool(args.mcap), faults=_faults(args),
                          schedule_seed=args.schedule_seed)
    if args.plot is not None and not args.plot.endswith((".png", ".svg")):
        raise GraphsimError(f"--plot {args.plot}: name a .png or .svg file")
    if args.trace:
        result.write_trace(args.trace)
    if args.mcap:
        from graphsim.tools.mcap_export import write_mcap

        write_mcap(args.mcap, result.trace, {**result.header(), "digest": result.digest()})
    if args.plot:
        from graphsim import plots

        assert result.trace is not None
        plots.save(plots.overview(result.trace), args.plot)
    story = explain_run(result.world, result.trace)
    if result.scenario.explain is not None:
        story += result.scenario.explain(result)
    result.lints = [item.line() for item in lint_world(result.world)]
    story += [model.line() for model in queueing(result.world, result.until)]
    if args.json:
        print(json.dumps(_run_json(result, story), sort_keys=True))
    else:
        _print_human(result, story)
        if args.timeline:
            import shutil

            from graphsim.observe.timeline import timeline

            assert result.trace is not None
            print()
            for line in timeline(result.trace.events(), round(result.until * 1e9),
                                 width=shutil.get_terminal_size((100, 24)).columns):
                print(line)
    return 0 if result.ok else 1  # a failed check fails the command


def _sweep(args: argparse.Namespace) -> int:
    from graphsim.tools.sweep import parse_seeds, summary, sweep

    params: dict[str, str] = {}
    for key, value in args.param:
        if key in params:
            raise GraphsimError(f"-p {key} given twice; list its values once: -p {key}=a,b,c")
        params[key] = value
    try:
        import pandas  # noqa: F401
    except ImportError:
        raise GraphsimError("graphsim sweep needs pandas: pip install 'graphsim[data]'") from None
    df = sweep(args.name, params, seeds=parse_seeds(args.seeds), until=args.until, workers=args.workers,
               backend=args.backend, scheduler=args.scheduler, timings=args.timings)
    if args.output:
        from graphsim.observe.frames import write_frame

        write_frame(df, args.output)
        print(f"{len(df)} runs of {args.name} written to {args.output}")
    for line in summary(df, list(params)):
        print(line)
    return 0


def _explore(args: argparse.Namespace) -> int:
    from graphsim import testing
    from graphsim.tools.scenario import run_scenario

    faults = _faults(args)
    failing = []
    testing.reset()  # the always/sometimes counts of these runs only
    for k in range(args.seeds):
        result = run_scenario(args.name, dict(args.param), seed=args.seed, until=args.until, trace="stats",
                              faults=faults, schedule_seed=k)
        bad = [name for name, ok in result.checks.items() if not ok]
        if bad:
            failing.append(k)
            print(f"schedule {k}: FAILED {'; '.join(bad)}")
            print(f"  replay: {result.replay_command()}")
    print(f"{args.name}: {len(failing)} of {args.seeds} schedules fail its checks"
          + (f" (schedule seeds {', '.join(map(str, failing))})" if failing else
             "; none of these orders of same-instant events breaks it"))
    for line in testing.report():  # the always/sometimes of the scenario's code, over every schedule
        print(f"  {line}")
    return 1 if failing or testing.failures() else 0


def _check_determinism(args: argparse.Namespace) -> int:
    """The command again, twice, in fresh interpreters with different hash seeds: the same trace?"""
    import subprocess
    import tempfile

    from graphsim.observe.trace import TraceReader
    from graphsim.tools.diff import diff_traces

    argv = [a for a in args.argv if a != "--check-determinism"]
    with tempfile.TemporaryDirectory(prefix="graphsim-determinism-") as tmp:
        digests = []
        paths = []
        for i, hash_seed in enumerate(("1", "2")):
            path = os.path.join(tmp, f"run{i}.jsonl")
            env = dict(os.environ, PYTHONHASHSEED=hash_seed, GRAPHSIM_KEEP_HASH_SEED="1")
            done = subprocess.run([sys.executable, "-m", "graphsim", *_without_trace(argv), "--trace", path],
                                  env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if not os.path.exists(path):
                raise GraphsimError(f"the run with PYTHONHASHSEED={hash_seed} wrote no trace (exit "
                                    f"{done.returncode}): {done.stderr.strip().splitlines()[-1:] or ''}")
            with TraceReader(path) as reader:
                for _ in reader:
                    pass
                digests.append((reader.end or {}).get("digest"))
            paths.append(path)
        if digests[0] == digests[1]:
            print(f"deterministic: two fresh runs (PYTHONHASHSEED 1 and 2) gave digest {digests[0]}")
            return 0
        print("NOT deterministic: two fresh runs (PYTHONHASHSEED 1 and 2) gave different traces")
        for line in diff_traces(paths[0], paths[1]).lines():
            print(f"  {line}")
        return 1


def _without_trace(argv: list[str]) -> list[str]:
    out, skip = [], False
    for a in argv:
        if skip:
            skip = False
            continue
        if a == "--trace":
            skip = True
            continue
        if a.startswith("--trace="):
            continue
        out.append(a)
    return out


def _run_json(result: Any, story: list[str]) -> dict[str, Any]:
    stats = result.statistics
    return {
        "scenario": result.scenario.name,
        "seed": result.seed,
        "until": result.until,
        "params": result.params,
        "trace_digest": result.digest(),
        "checks": result.checks,
        "ok": result.ok,
        "topics": {
            name: {
                "type": t.type,
                "published": t.published,
                "sent": t.sent,
                "received": t.received,
                "taken": t.taken,
                "dropped": t.dropped,
                "dropped_by_reason": t.dropped_by_reason,
            }
            for name, t in stats.topics.items()
        },
        "subscriptions": [
            {"node": s.node, "topic": s.topic, "sent": s.sent, "received": s.received, "taken": s.taken,
             "dropped": s.dropped, "dropped_by_reason": s.dropped_by_reason,
             "queued": s.queued, "in_flight": s.in_flight, "high_water": s.high_water,
             "latency_p50_ns": s.latency_p50_ns, "latency_p99_ns": s.latency_p99_ns}
            for s in stats.subscriptions
        ],
        "clients": [
            {"node": c.node, "service": c.service, "sent": c.sent, "answered": c.answered, "pending": c.pending,
             "timed_out": c.timed_out, "round_trip_p50_ns": c.round_trip_p50_ns,
             "round_trip_p99_ns": c.round_trip_p99_ns}
            for c in stats.clients
        ],
        "explanations": story,
        "lints": result.lints,
        "faults": [{"t": t, "what": what, "detail": detail} for t, what, detail in _faults_applied(result)],
        "schedule_seed": result.schedule_seed,
        "replay": result.replay_command(),
    }


def _faults_applied(result: Any) -> list[tuple[float, str, str]]:
    from graphsim.faults import existing_faults

    schedule = existing_faults(result.world)
    return list(schedule.applied) if schedule is not None else []


def _table(rows: list[list[str]]) -> str:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in rows)


def _ms(ns: int | None) -> str:
    return "-" if ns is None else f"{ns / 1e6:.1f}"


# What the numbers mean, for a reader who has not met them (printed under every `run`).
_READING = (
    "latency p50/p99 is how old a message is when its callback takes it (publish to take): half are younger than",
    "p50, one in a hundred older than p99; a deeper queue under load means older data, not fresher.",
    "The checks are the scenario's lesson, each tested on this very run. The trace digest is a sha256 over every",
    "event: the same digest is the same run (graphsim replay re-runs a trace and compares).",
)


def _print_human(result: Any, story: list[str]) -> None:
    params = ", ".join(f"{k}={v}" for k, v in result.params.items())
    schedule = f", schedule seed {result.schedule_seed}" if result.schedule_seed is not None else ""
    print(f"{result.scenario.name} (seed {result.seed}{schedule}, until {result.until:g} s; {params})")
    print(result.scenario.description.strip().splitlines()[0])
    print()
    if result.lints:
        print("Lints:")
        for line in result.lints:
            print(f"  - {line}")
        print()
    _print_account(result.statistics, story)
    applied = _faults_applied(result)
    if applied:
        print("\nFaults:")
        for t, what, detail in applied:
            print(f"  t={t:.6f} s  {what:<10} {detail}")
    print("\nChecks:")
    for name, ok in result.checks.items():
        print(f"  [{'ok' if ok else 'FAILED'}] {name}")
    if not result.ok:
        print(f"  replay this run: {result.replay_command()}")
    print(f"\ntrace digest {result.digest()}")
    print("\nReading this: " + " ".join(_READING))


def launch_summary(result: Any) -> list[str]:
    """What a launch did, as lines of its `launch` logger (as ros2 launch reports), so that a reader of log
    lines reads it as more of them: the programs' ends, each topic, subscriber and client, what happened."""
    from graphsim.names import INFRASTRUCTURE_TOPICS

    stats = result.statistics
    sec, nsec = divmod(round(result.ended_at * 1e9), 1_000_000_000)
    head = f"[INFO] [{sec}.{nsec:09d}] [launch]: "
    lines = [f"summary (seed {result.seed}): " + ", ".join(f"{p.name} {p.status} ({p.exit_code})"
                                                           for p in result.programs)]
    for name, t in stats.topics.items():
        if name in INFRASTRUCTURE_TOPICS:
            continue
        reasons = ", ".join(f"{k} {v}" for k, v in t.dropped_by_reason.items())
        lines.append(f"topic {name} ({t.type}): {t.publishers} publisher(s), {t.subscriptions} subscription(s); "
                     f"published {t.published}, received {t.received}, taken {t.taken}, dropped {t.dropped}"
                     + (f" ({reasons})" if reasons else ""))
    for s in stats.subscriptions:
        if s.topic in INFRASTRUCTURE_TOPICS:
            continue
        lines.append(f"subscription {s.node} on {s.topic}: sent {s.sent}, taken {s.taken}, dropped {s.dropped}, "
                     f"queued {s.queued}, max queue {s.high_water}, latency p50/p99 "
                     f"{_ms(s.latency_p50_ns)}/{_ms(s.latency_p99_ns)} ms")
    for c in stats.clients:
        lines.append(f"client {c.node} of {c.service}: sent {c.sent}, answered {c.answered}, pending {c.pending}, "
                     f"timed out {c.timed_out}, round trip p50/p99 {_ms(c.round_trip_p50_ns)}/"
                     f"{_ms(c.round_trip_p99_ns)} ms")
    lines += [f"what happened: {line}" for line in result.story]
    lines.append(f"trace digest {result.trace.digest()}")
    return [head + line for line in lines]


def _print_account(stats: Any, story: list[str]) -> None:
    """The topic, subscriber and client tables, then what happened."""
    rows = [["topic", "type", "pubs", "subs", "published", "received", "taken", "dropped", "reasons"]]
    for name, t in stats.topics.items():
        reasons = " ".join(f"{k}={v}" for k, v in t.dropped_by_reason.items()) or "-"
        rows.append([name, t.type, str(t.publishers), str(t.subscriptions), str(t.published),
                     str(t.received), str(t.taken), str(t.dropped), reasons])
    print(_table(rows) if len(rows) > 1 else "(no topics)")
    if stats.subscriptions:
        print()
        rows = [["subscriber", "topic", "sent", "received", "taken", "dropped", "queued", "in flight", "max queue",
                 "latency p50/p99 ms"]]
        for s in stats.subscriptions:
            rows.append([s.node, s.topic, str(s.sent), str(s.received), str(s.taken), str(s.dropped), str(s.queued),
                         str(s.in_flight), str(s.high_water), f"{_ms(s.latency_p50_ns)}/{_ms(s.latency_p99_ns)}"])
        print(_table(rows))
    _print_clients([(c.node, c.service, c.sent, c.answered, c.pending, c.timed_out, c.round_trip_p50_ns,
                     c.round_trip_p99_ns) for c in stats.clients])
    if story:
        print("\nWhat happened:")
        for line in story:
            print(f"  - {line}")


def _print_clients(clients: list[tuple[str, str, int, int, int, int, int | None, int | None]]) -> None:
    """The service clients' table: (node, service, sent, answered, pending, timed out, p50 ns, p99 ns) each."""
    if not clients:
        return
    rows = [["client", "service", "sent", "answered", "pending", "timed out", "round trip p50/p99 ms"]]
    for node, service, *counts, p50, p99 in clients:
        rows.append([node, service, *map(str, counts), f"{_ms(p50)}/{_ms(p99)}"])
    print()
    print(_table(rows))


def _ros2(args: argparse.Namespace) -> int:
    from graphsim.tools import ros2

    verb, command, target = args.verb, args.sub, args.target
    events = _events_of(args)
    if verb == "interface":
        if command == "list":
            found = ros2.interfaces()
            lines = [line for kind, title in (("msg", "Messages:"), ("srv", "Services:"), ("action", "Actions:"))
                     for line in (title, *(f"    {p}/{n}" for p, names in found.items() for n in names
                                           if n.startswith(kind + "/")))]
        elif command == "packages":
            lines = list(ros2.interfaces())
        elif command in ("show", "proto", "package") and target:
            if command == "package":
                try:
                    lines = [f"{target}/{name}" for name in ros2.interfaces([target])[target]]
                except LookupError as exc:
                    raise GraphsimError(str(exc)) from None
            else:
                lines = ros2.interface_show(target) if command == "show" else [f'"{ros2.interface_proto(target)}"']
        else:
            raise GraphsimError("use: graphsim ros2 SOURCE interface show|proto pkg/msg/Name, interface list, "
                                "interface packages, interface package PKG")
    elif verb == "param":
        params = ros2.parameters_from_events(events)
        if command == "list":
            lines = ros2.param_list(params, target)
        elif command == "get":
            lines = ros2.param_get(params, _need(target, "node"), _need(args.extra, "parameter"))
        elif command == "dump":
            lines = ros2.param_dump(params, _need(target, "node"))
        else:
            raise GraphsimError(f"graphsim ros2 has no 'param {command}'; use param list, param get, param dump")
    elif (verb, command) == ("topic", "hz"):
        if args.window < 1:
            raise GraphsimError(f"--window must be at least 1 interval, got {args.window}")
        lines = ros2.topic_hz(events, _need(target, "topic"), window=args.window)
    elif (verb, command) == ("topic", "echo"):
        lines = ros2.topic_echo(events, _need(target, "topic"), once=args.once, field=args.field)
    elif (verb, command) == ("topic", "bw"):
        lines = ros2.topic_bw(events, _need(target, "topic"))
    elif (verb, command) == ("topic", "delay"):
        lines = ros2.topic_delay(events, _need(target, "topic"))
    else:
        from graphsim.observe.graph import from_trace_events

        g = from_trace_events(events, expand=True)
        table: dict[tuple[str, str], Any] = {
            ("node", "list"): lambda: ros2.node_list(g, args.include_hidden),
            ("node", "info"): lambda: ros2.node_info(g, _need(target, "node"), args.include_hidden),
            ("topic", "list"): lambda: ros2.topic_list(g, args.show_types, args.include_hidden),
            ("topic", "info"): lambda: ros2.topic_info(g, _need(target, "topic"), args.verbose),
            ("service", "list"): lambda: ros2.service_list(g, args.show_types, args.include_hidden),
            ("service", "type"): lambda: ros2.service_type(g, _need(target, "service")),
            ("action", "list"): lambda: ros2.action_list(g, args.show_types),
            ("action", "info"): lambda: ros2.action_info(g, _need(target, "action"), args.show_types),
        }
        if (verb, command) not in table:
            known = ", ".join(f"{v} {c}" for v, c in table if v == verb)
            raise GraphsimError(f"graphsim ros2 has no '{verb} {command}'; use {known}")
        lines = table[(verb, command)]()
    for line in lines:
        print(line)
    return 0


def _need(target: str | None, what: str) -> str:
    if not target:
        raise GraphsimError(f"name the {what}: e.g. graphsim ros2 SOURCE {what} info /name")
    return target


def _trace_file(args: argparse.Namespace) -> str | None:
    """SOURCE as a trace file, or None when it names a scenario (-p is for scenarios only)."""
    from graphsim.tools import scenario as sc

    if not os.path.isfile(args.name) or args.name in sc.scenario_names():
        return None
    if args.param:
        raise GraphsimError(f"-p sets a scenario's parameters; {args.name} is a trace, which has its own")
    return str(args.name)


def _events_of(args: argparse.Namespace) -> list[dict[str, Any]]:
    """A trace's events up to --at (all without it), or those of a scenario run to --at (else its end)."""
    from graphsim.tools import scenario as sc

    at_ns = None if args.at is None else seconds_to_ns(args.at, what="--at")
    path = _trace_file(args)
    if path is not None:
        from graphsim.observe.trace import TraceReader

        with TraceReader(path, strict_end=False) as reader:
            return [event for _, _, event in reader if at_ns is None or event["t"] <= at_ns]
    until = None if args.at is None else max(args.at, 1e-9)  # --at 0: the graph as built, its first instant
    result = sc.run_scenario(args.name, dict(args.param), until=until, trace_messages=True)
    assert result.trace is not None
    return [event for event in result.trace.events() if at_ns is None or event["t"] <= at_ns]


def _explain(args: argparse.Namespace) -> int:
    import shutil

    from graphsim.observe.timeline import timeline
    from graphsim.observe.trace import TraceReader
    from graphsim.tools.explain_trace import account

    with TraceReader(args.file, strict_end=False) as reader:
        header = reader.header
        result = account(event for _, _, event in reader)
    what = header.get("scenario") or ", ".join(
        p["command"] if isinstance(p, dict) else str(p) for p in header.get("programs") or []) or "a run"
    print(f"{args.file}: {what} (seed {header.get('seed')}, until {header.get('until')} s)\n")
    rows = [["topic", "type", "pubs", "subs", "published", "dropped", "reasons"]]
    for name, t in result.topics.items():
        reasons = " ".join(f"{k}={v}" for k, v in t.dropped.items()) or "-"
        rows.append([name, t.type, str(t.publishers), str(t.subscriptions), str(t.published),
                     str(sum(t.dropped.values())), reasons])
    print(_table(rows) if len(rows) > 1 else "(no topics)")
    if result.subscriptions:
        print()
        rows = [["subscriber", "topic", "received", "taken", "dropped", "max queue", "latency p50/p99 ms"]]
        for s in result.subscriptions:
            rows.append([s.node, s.topic, str(s.received), str(s.taken), str(sum(s.dropped.values())),
                         str(s.high_water), f"{_ms(s.latencies.quantile(50))}/{_ms(s.latencies.quantile(99))}"])
        print(_table(rows))
    _print_clients([(c.node, c.service, c.sent, c.answered, c.sent - c.answered - c.timed_out, c.timed_out,
                     c.round_trips.quantile(50), c.round_trips.quantile(99)) for c in result.clients])
    if result.story:
        print("\nWhat happened:")
        for line in result.story:
            print(f"  - {line}")
    if args.timeline:
        print()
        with TraceReader(args.file, strict_end=False) as reader:
            until_ns = round(float(header.get("until") or result.until_ns / 1e9) * 1e9)
            for line in timeline((event for _, _, event in reader), until_ns,
                                 width=shutil.get_terminal_size((100, 24)).columns):
                print(line)
    return 0


def _lint(args: argparse.Namespace) -> int:
    from graphsim.observe.graph import from_trace_events
    from graphsim.tools import scenario as sc
    from graphsim.tools.lint import lint_graph, lint_world

    path = _trace_file(args)
    if path is not None:
        from graphsim.observe.trace import TraceReader

        with TraceReader(path, strict_end=False) as reader:
            events = [event for _, _, event in reader if event.get("kind") == "create"]
        creates = [e["node"] for e in events if e.get("what") == "node"]
        lints = lint_graph(from_trace_events(events), creates)
    else:
        world = sc.build_scenario(args.name, dict(args.param))  # as it stands before it runs
        lints = lint_world(world)
        world.close()
    for item in lints:
        print(item.line())
    if not lints:
        print(f"{args.name}: nothing to say")
    return 1 if lints else 0


def _graph(args: argparse.Namespace) -> int:
    from graphsim.observe.graph import from_trace_events, render, to_networkx
    from graphsim.tools import scenario as sc

    path = _trace_file(args)
    if path is not None:
        from graphsim.observe.trace import TraceReader

        at_ns = None if args.at is None else seconds_to_ns(args.at, what="--at")
        with TraceReader(path, strict_end=False) as reader:
            graph = from_trace_events((event for _, _, event in reader), expand=args.expand, at_ns=at_ns)
    else:
        if args.at is not None:
            raise GraphsimError("--at picks an instant of a trace; for a scenario use --until")
        result = sc.run_scenario(args.name, dict(args.param), until=args.until, trace="stats")
        graph = to_networkx(result.world, expand=args.expand)
    print(render(graph, args.format, output=args.output))
    return 0


class _OutputToAGoneReader:
    """The launch's standard output, for its programs: once the reader has gone (`graphsim launch ... | head`),
    what they print goes nowhere, as a filter's output does, instead of failing the program that printed
    with BrokenPipeError; the launch runs to its end (bounded as ever) and exits as it would have."""

    def __init__(self, stream: Any) -> None:
        self._stream = stream
        self.gone = False

    def write(self, text: str) -> int:
        if not self.gone:
            try:
                return int(self._stream.write(text))
            except BrokenPipeError:
                self._went()
        return len(text)

    def flush(self) -> None:
        if not self.gone:
            try:
                self._stream.flush()
            except BrokenPipeError:
                self._went()

    def _went(self) -> None:
        self.gone = True
        with contextlib.suppress(OSError, ValueError):  # later flushes of the real stream (at exit) succeed
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self._stream.fileno())

    def __getattr__(self, name: str) -> Any:  # isatty(), fileno(), encoding, ... of the real stream
        return getattr(self._stream, name)


def _launch(args: argparse.Namespace) -> int:
    from graphsim.compat.launcher import launch
    from graphsim.compat.launchfile import is_launch_file, launch_file, ros2_launch

    args.programs = ros2_launch(args.programs, dict(args.package)) or args.programs  # `ros2 launch PKG FILE`
    if args.trace is not None:
        from graphsim.observe.trace import check_trace_path

        check_trace_path(args.trace)  # before the run, not after it
    if args.check_determinism:
        return _check_determinism(args)
    stdin = ""
    if args.stdin is not None:
        with open(args.stdin, encoding="utf-8") as f:
            stdin = f.read()
    if args.mcap is not None and not args.mcap.endswith(".mcap"):
        raise GraphsimError(f"--mcap {args.mcap}: name a .mcap file")
    options: dict[str, Any] = dict(until=args.until, seed=args.seed, wall_timeout=args.wall_timeout, hard_exit=True,
                                   stdin=stdin, trace_messages=args.trace_messages or bool(args.mcap),
                                   faults=_faults(args), stdout=_OutputToAGoneReader(sys.stdout))
    if is_launch_file(args.programs[0]):
        result = launch_file(args.programs[0], args.programs[1:], packages=dict(args.package), **options)
    else:
        if args.package:
            raise GraphsimError("--package is for launch files; these are programs")
        result = launch(args.programs, **options)
    if result.stuck is not None:
        print(f"graphsim: launch stopped: {result.stuck}", file=sys.stderr)
    elif not args.quiet and result.statistics is not None:
        for line in launch_summary(result):
            print(line)
    if args.trace:
        result.write_trace(args.trace)
    if args.mcap:
        from graphsim.tools.mcap_export import write_mcap

        write_mcap(args.mcap, result.trace, {**result.header(), "digest": result.trace.digest()})
    return result.exit_code
