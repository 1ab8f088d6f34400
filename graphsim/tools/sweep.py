"""Layer 7: sweeps: a scenario over a grid of parameters and seeds, one row per run.

    graphsim sweep slow-subscriber -p depth=1,5,10,50 -p cost_s=0.05:0.3:6 --seeds 0..19 -o results.parquet

or `graphsim.sweep("slow-subscriber", {"depth": [1, 5, 10]}, seeds=range(20))` from Python (a DataFrame).
Every run is its own World (scenario, parameters, seed), so rows are the same whatever runs them: in this
process, in `workers` processes (backend "local"), or on a Dask cluster (backend "dask": a LocalCluster
of `workers` processes, or the scheduler at `scheduler`). Rows come back in grid order (parameters as
given, the first varying slowest, seeds innermost). A row: run, scenario, each parameter, seed, until, ok,
failed (the failed checks' names), one `check: <name>` column per check, published, sent, received, taken,
dropped and `dropped_<reason>` summed over topics, the worst subscription latency p50/p99 in ms, the trace
digest, and `wall_s` only with `timings` (wall time is not a result: it differs run to run).
"""

from __future__ import annotations

import itertools
import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

from graphsim.errors import GraphsimError
from graphsim.tools.scenario import Value, load_scenario, run_scenario


class SweepError(GraphsimError, ValueError):
    """A sweep that cannot run as asked: the message names the option and the fix."""


MAX_RUNS = 1_000_000


def parse_values(scenario: str, name: str, text: str) -> list[Value]:
    """`a,b,c` (each parsed as the parameter's type) or, for numbers, `lo:hi:n` (n evenly spaced, both ends)."""
    sc = load_scenario(scenario)
    if name not in sc.params:
        known = ", ".join(sc.params) or "none"
        raise SweepError(f"scenario {scenario} has no parameter {name!r}; its parameters: {known}")
    param = sc.params[name]
    if text.count(":") == 2 and param.type in (int, float):
        lo_text, hi_text, n_text = text.split(":")
        try:
            lo, hi, n = float(lo_text), float(hi_text), int(n_text)
        except ValueError:
            raise SweepError(f"-p {name}={text}: a range is lo:hi:n, e.g. {name}=0.05:0.3:6") from None
        if not 1 <= n <= MAX_RUNS or not (math.isfinite(lo) and math.isfinite(hi)):
            raise SweepError(f"-p {name}={text}: a range needs finite ends and 1 <= n <= {MAX_RUNS}, e.g. "
                             f"{name}=0.05:0.3:6")
        raw = [lo + (hi - lo) * i / (n - 1) for i in range(n)] if n > 1 else [lo]
        if param.type is int:
            values = sorted({round(v) for v in raw})
            return [param.validate(scenario, name, v) for v in values]
        return [param.validate(scenario, name, round(v, 12)) for v in raw]
    items = [t.strip() for t in text.split(",")]
    if len(items) > MAX_RUNS:
        raise SweepError(f"-p {name}: more than {MAX_RUNS} values")
    if not all(items):
        raise SweepError(f"-p {name}={text}: an empty value; list values as {name}=a,b,c")
    return [param.parse(scenario, name, item) for item in items]


def parse_seeds(text: str) -> list[int]:
    """`0..19` (both ends), `3`, or `1,4,9`."""
    try:
        if ".." in text:
            lo, hi = (int(x) for x in text.split("..", 1))
            bounds = range(lo, hi + 1)
        else:
            bounds = range(0)
            listed = [int(x) for x in text.split(",")]
    except ValueError:
        raise SweepError(f"--seeds {text}: write a range 0..19, a seed 3, or a list 1,4,9") from None
    if len(bounds) > MAX_RUNS:
        raise SweepError(f"--seeds {text}: more than {MAX_RUNS} seeds; narrow the range")
    seeds = list(bounds) if ".." in text else listed
    if not seeds or any(s < 0 for s in seeds):
        raise SweepError(f"--seeds {text}: seeds are ints >= 0 and the range may not be empty")
    return seeds


def grid(scenario: str, params: Mapping[str, Sequence[Any] | str], seeds: Iterable[int]) -> list[dict[str, Any]]:
    """The runs of a sweep, in order: each with its index, parameters and seed (validated now)."""
    sc = load_scenario(scenario)
    axes: list[tuple[str, list[Value]]] = []
    for name, values in params.items():
        if isinstance(values, str):
            axes.append((name, parse_values(scenario, name, values)))
        else:
            if name not in sc.params:
                raise SweepError(f"scenario {scenario} has no parameter {name!r}; its parameters: "
                                 f"{', '.join(sc.params) or 'none'}")
            listed = list(values)
            if not listed:
                raise SweepError(f"parameter {name} has no values to sweep")
            axes.append((name, [sc.params[name].validate(scenario, name, v) for v in listed]))
    seed_list = list(seeds)
    for s in seed_list:
        if isinstance(s, bool) or not isinstance(s, int) or s < 0:
            raise SweepError(f"seeds must be ints >= 0, got {s!r}")
    if not seed_list:
        raise SweepError("a sweep needs at least one seed")
    total = math.prod(len(v) for _, v in axes) * len(seed_list)
    if total > MAX_RUNS:
        raise SweepError(f"this sweep has {total} runs, more than {MAX_RUNS}; narrow a parameter or the seeds")
    runs = []
    for i, (combo, seed) in enumerate(itertools.product(itertools.product(*(v for _, v in axes)), seed_list)):
        runs.append({"run": i, "params": dict(zip((n for n, _ in axes), combo, strict=True)), "seed": seed})
    return runs


class _Discard:
    """A stream that keeps nothing: a Recorder writing to it computes the digest in O(1) memory."""

    def write(self, text: str) -> int:
        return len(text)


def run_one(scenario: str, job: dict[str, Any], until: float | None, timings: bool) -> dict[str, Any]:
    """One run's row (it runs wherever the backend sends it: nothing but its arguments goes in)."""
    from graphsim.observe.trace import Recorder

    started = time.perf_counter()
    recorder = Recorder(keep=False, stream=_Discard())  # type: ignore[arg-type]
    result = run_scenario(scenario, job["params"], seed=job["seed"], until=until, recorder=recorder)
    stats = result.statistics
    row: dict[str, Any] = {"run": job["run"], "scenario": scenario, **result.params, "seed": job["seed"],
                           "until": result.until, "ok": result.ok,
                           "failed": "; ".join(name for name, ok in result.checks.items() if not ok)}
    for name, ok in result.checks.items():
        row[f"check: {name}"] = ok
    totals = {"published": 0, "sent": 0, "received": 0, "taken": 0, "dropped": 0}
    reasons: dict[str, int] = {}
    for t in stats.topics.values():
        for key in totals:
            totals[key] += getattr(t, key)
        for reason, count in t.dropped_by_reason.items():
            reasons[reason] = reasons.get(reason, 0) + count
    row.update(totals)
    for reason in sorted(reasons):
        row[f"dropped_{reason}"] = reasons[reason]
    p50 = [s.latency_p50_ns for s in stats.subscriptions if s.latency_p50_ns is not None]
    p99 = [s.latency_p99_ns for s in stats.subscriptions if s.latency_p99_ns is not None]
    row["latency_p50_ms"] = max(p50) / 1e6 if p50 else None
    row["latency_p99_ms"] = max(p99) / 1e6 if p99 else None
    row["digest"] = recorder.digest()
    if timings:
        row["wall_s"] = time.perf_counter() - started
    return row


def _progress(total: int, enabled: bool | None) -> tuple[Callable[[], None], Callable[[], None]]:
    """(advance, close) of a rich progress bar on stderr, for long sweeps on a terminal."""
    if enabled is None:
        enabled = total >= 20 and sys.stderr.isatty()
    if not enabled:
        return (lambda: None), (lambda: None)
    try:
        from rich.progress import Progress
    except ImportError:
        return (lambda: None), (lambda: None)
    bar = Progress(transient=True)
    bar.start()
    task = bar.add_task("sweep", total=total)
    return (lambda: bar.advance(task)), bar.stop


def sweep(scenario: str, params: Mapping[str, Sequence[Any] | str] | None = None, *, seeds: Iterable[int] = (0,),
          until: float | None = None, workers: int = 1, backend: str = "local", scheduler: str | None = None,
          timings: bool = False, progress: bool | None = None) -> Any:
    """Run the grid (see the module's docstring): a pandas DataFrame, one row per run, in grid order."""
    import pandas as pd

    if backend not in ("local", "dask"):
        raise SweepError(f"backend must be local or dask, got {backend!r}")
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= 1024:
        raise SweepError(f"workers must be an int from 1 to 1024, got {workers!r}")
    if scheduler is not None and backend != "dask":
        raise SweepError("--scheduler is the Dask scheduler's address: use it with --backend dask")
    load_scenario(scenario)
    jobs = grid(scenario, params or {}, seeds)
    advance, close = _progress(len(jobs), progress)
    rows: list[dict[str, Any]] = [{} for _ in jobs]
    try:
        if backend == "dask":
            rows = _on_dask(scenario, jobs, until, timings, workers, scheduler, advance)
        elif workers == 1:
            for job in jobs:
                rows[job["run"]] = run_one(scenario, job, until, timings)
                advance()
        else:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor, as_completed

            context = multiprocessing.get_context("spawn")  # fresh interpreters: nothing inherited
            with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
                futures = [pool.submit(run_one, scenario, job, until, timings) for job in jobs]
                for future in as_completed(futures):
                    row = future.result()
                    rows[row["run"]] = row
                    advance()
    finally:
        close()
    df = pd.DataFrame.from_records(rows)
    drop_columns = sorted(c for c in df.columns if c.startswith("dropped_"))
    df[drop_columns] = df[drop_columns].fillna(0).astype("int64")
    # A reason first seen in a later row lands at the end: put every dropped_<reason> after dropped.
    rest = [c for c in df.columns if c not in drop_columns]
    at = rest.index("dropped") + 1
    return df[rest[:at] + drop_columns + rest[at:]]


def _on_dask(scenario: str, jobs: list[dict[str, Any]], until: float | None, timings: bool, workers: int,
             scheduler: str | None, advance: Callable[[], None]) -> list[dict[str, Any]]:
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise SweepError("the Dask backend needs dask.distributed: pip install 'graphsim[dask]'") from None
    cluster = None
    if scheduler is None:
        # Workers are processes of one thread each: a run holds its World's greenlets to itself.
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=40)
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout=10)
        except OSError as exc:
            raise SweepError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
    rows: list[dict[str, Any]] = [{} for _ in jobs]
    try:
        futures = client.map(run_one, [scenario] * len(jobs), jobs, [until] * len(jobs), [timings] * len(jobs),
                             pure=False)
        for future in as_completed(futures):
            row = future.result()
            rows[row["run"]] = row
            advance()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return rows


def summary(df: Any, params: Sequence[str]) -> list[str]:
    """A table per parameter combination: runs, checks passed, mean taken, dropped and worst p99."""
    keys = list(params)
    rows = [["runs", *keys, "ok", "taken", "dropped", "p99 ms"]]
    groups = df.groupby(keys, sort=False) if keys else [((), df)]
    for key, part in groups:
        values = key if isinstance(key, tuple) else (key,)
        p99 = part["latency_p99_ms"].dropna()
        rows.append([str(len(part)), *(f"{v:g}" if isinstance(v, float) else str(v) for v in values),
                     f"{int(part['ok'].sum())}/{len(part)}", f"{part['taken'].mean():.1f}",
                     f"{part['dropped'].mean():.1f}", f"{p99.max():.1f}" if len(p99) else "-"])
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in rows]


def default_workers() -> int:
    return max(1, os.cpu_count() or 1)
