"""Layer 7: named scenarios: typed parameters, build, check, run.

A scenario is a module scenarios/<name>.py exposing `description`, `params`
(name -> Param), `until` (default seconds), `build(world, **params)` and
`check(result) -> {lesson: bool}`; optionally `explain(result) -> [str]`.
CLI names use dashes: slow-subscriber is scenarios/slow_subscriber.py.
"""

from __future__ import annotations

import importlib
import math
import pkgutil
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

from graphsim.errors import GraphsimError
from graphsim.faults import Fault, Faults, RandomFaults, parse_faults
from graphsim.observe.trace import Recorder, make_header
from graphsim.stats import WorldStatistics
from graphsim.world import World

Value = int | float | str | bool


class ScenarioError(GraphsimError, ValueError):
    """Unknown scenario or parameter, or a parameter value that cannot be used."""


@dataclass(frozen=True)
class Param:
    """A typed scenario parameter: its type is its default's type."""

    default: Value
    help: str = ""
    minimum: float | None = None
    maximum: float | None = None
    choices: tuple[str, ...] | None = None

    @property
    def type(self) -> type:
        return type(self.default)

    def parse(self, scenario: str, name: str, text: str) -> Value:
        kind = self.type
        try:
            if kind is bool:
                low = text.strip().lower()
                if low not in ("true", "false", "1", "0", "yes", "no"):
                    raise ValueError
                value: Value = low in ("true", "1", "yes")
            elif kind is int:
                value = int(text)
            elif kind is float:
                value = float(text)
            else:
                value = text
        except ValueError:
            raise ScenarioError(
                f"parameter {name} of {scenario} must be {kind.__name__}, got {text!r}; e.g. -p {name}={self.default}"
            ) from None
        return self.validate(scenario, name, value)

    def validate(self, scenario: str, name: str, given: Any) -> Value:
        kind = self.type
        if kind is float and type(given) is int:
            given = float(given)
        if type(given) is not kind:
            raise ScenarioError(
                f"parameter {name} of {scenario} must be {kind.__name__}, got {type(given).__name__} {given!r}"
            )
        value: Any = given  # now known to be of the parameter's type
        if isinstance(value, float) and not math.isfinite(value):
            raise ScenarioError(f"parameter {name} of {scenario} must be finite, got {value!r}")
        if self.minimum is not None and value < self.minimum:
            raise ScenarioError(f"parameter {name} of {scenario} must be >= {self.minimum:g}, got {value!r}")
        if self.maximum is not None and value > self.maximum:
            raise ScenarioError(f"parameter {name} of {scenario} must be <= {self.maximum:g}, got {value!r}")
        if self.choices is not None and value not in self.choices:
            raise ScenarioError(
                f"parameter {name} of {scenario} must be one of {', '.join(self.choices)}, got {value!r}"
            )
        checked: Value = value
        return checked


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    params: dict[str, Param]
    until: float
    build: Callable[..., Any]
    check: Callable[[ScenarioResult], dict[str, bool]]
    explain: Callable[[ScenarioResult], list[str]] | None
    module: ModuleType
    concept: str = "Other"

    def resolve_params(self, given: Mapping[str, Any]) -> dict[str, Value]:
        values: dict[str, Value] = {}
        for key in given:
            if key not in self.params:
                known = ", ".join(self.params) or "none"
                raise ScenarioError(f"scenario {self.name} has no parameter {key!r}; its parameters: {known}")
        for key, p in self.params.items():
            if key in given:
                raw = given[key]
                values[key] = p.parse(self.name, key, raw) if isinstance(raw, str) and p.type is not str \
                    else p.validate(self.name, key, raw)
            else:
                values[key] = p.default
        return values


@dataclass
class ScenarioResult:
    scenario: Scenario
    params: dict[str, Value]
    seed: int
    until: float
    world: World
    trace: Recorder | None
    built: Any
    statistics: WorldStatistics
    checks: dict[str, bool] = field(default_factory=dict)
    lints: list[str] = field(default_factory=list)  # graphsim.tools.lint's, when the command line asks
    faults: list[Fault] = field(default_factory=list)  # the faults given to run_scenario (random ones as drawn)
    schedule_seed: int | None = None

    @property
    def ok(self) -> bool:
        return all(self.checks.values())

    def digest(self) -> str | None:
        return self.trace.digest() if self.trace is not None else None

    def header(self) -> dict[str, Any]:
        extra: dict[str, Any] = {}
        if self.faults:
            extra["faults"] = [f.to_mapping() for f in self.faults]
        if self.schedule_seed is not None:
            extra["schedule_seed"] = self.schedule_seed
        return make_header(scenario=self.scenario.name, params=self.params, seed=self.seed, until=self.until,
                           **extra)

    def replay_command(self) -> str:
        """The one command line that runs this very run again."""
        import shlex

        words = ["graphsim", "run", self.scenario.name]
        for key, value in self.params.items():
            if value != self.scenario.params[key].default:
                words += ["-p", f"{key}={value}"]
        if self.seed:
            words += ["--seed", str(self.seed)]
        if self.until != self.scenario.until:
            words += ["--until", f"{self.until:g}"]
        for fault in self.faults:
            words += ["--fault", fault.words()]
        if self.schedule_seed is not None:
            words += ["--schedule-seed", str(self.schedule_seed)]
        return shlex.join(words)

    def write_trace(self, path: str | Path) -> None:
        if self.trace is None:
            raise GraphsimError("this run kept no trace; run with trace='full' to write one")
        self.trace.write_jsonl(path, self.header())


def _as_fault(item: Fault | RandomFaults | Mapping[str, Any] | str) -> Fault | RandomFaults:
    if isinstance(item, (Fault, RandomFaults)):
        return item
    if isinstance(item, str):
        return parse_faults([item])[0]
    if isinstance(item, Mapping):
        if item.get("kind") == "random":
            return RandomFaults.from_mapping(item, where="random faults")
        return Fault.from_mapping(item)
    raise ScenarioError(f"a fault must be words, a mapping or a Fault, got {type(item).__name__} {item!r}")


def _module_name(name: str) -> str:
    return name.replace("-", "_")


def scenario_names() -> list[str]:
    import scenarios

    found = [m.name for m in pkgutil.iter_modules(scenarios.__path__) if not m.name.startswith("_")]
    return sorted(n.replace("_", "-") for n in found)


# The chapter's concepts, in the order it teaches them, and the scenarios that show each.
CONCEPTS: dict[str, tuple[str, ...]] = {
    "Nodes": ("greeting", "node-isolation", "wrong-domain", "humanoid"),
    "Topics": ("no-subscriber", "one-to-many", "many-to-one", "slow-subscriber", "queue-size"),
    "Quality of service": ("qos-mismatch", "late-joiner", "sensor-data-loss", "emergency-stop"),
    "Services": ("add-two-ints", "server-gone", "sync-call-deadlock"),
    "Actions": ("fibonacci", "action-anatomy", "service-vs-action", "mid-goal-cancel", "cancel-rejected",
                "goal-preempt", "navigate"),
    "Executors and timers": ("executor-starvation", "timer-overrun"),
    "Parameters": ("parameter-tuning",),
    "Faults and testing": ("node-crash", "server-restart", "partition-heal", "lossy-reliable", "lossy-best-effort",
                           "network-degradation", "action-server-restart", "shared-state-race"),
}
CONCEPT_OF = {name: concept for concept, names in CONCEPTS.items() for name in names}


def load_scenario(name: str) -> Scenario:
    if not isinstance(name, str) or name not in scenario_names():
        names = ", ".join(scenario_names())
        raise ScenarioError(f"unknown scenario {name!r}; choose one of: {names}")
    module = importlib.import_module(f"scenarios.{_module_name(name)}")
    for attr in ("description", "params", "build", "check"):
        if not hasattr(module, attr):
            raise ScenarioError(f"scenario module {module.__name__} lacks {attr!r}; see graphsim/tools/scenario.py")
    return Scenario(
        name=name,
        description=module.description,
        params=dict(module.params),
        until=float(getattr(module, "until", 10.0)),
        build=module.build,
        check=module.check,
        explain=getattr(module, "explain", None),
        module=module,
        concept=CONCEPT_OF.get(name, "Other"),
    )


def build_scenario(scenario: str | Scenario, params: Mapping[str, Any] | None = None, *, seed: int = 0) -> World:
    """A scenario's World as built, before it runs (what the lints look at)."""
    sc = load_scenario(scenario) if isinstance(scenario, str) else scenario
    world = World(seed=seed)
    sc.build(world, **sc.resolve_params(params or {}))
    return world


def run_scenario(
    scenario: str | Scenario,
    params: Mapping[str, Any] | None = None,
    *,
    seed: int = 0,
    until: float | None = None,
    trace: str = "full",
    recorder: Recorder | None = None,
    trace_messages: bool = False,
    faults: Sequence[Fault | RandomFaults | Mapping[str, Any] | str] = (),
    schedule_seed: int | None = None,
) -> ScenarioResult:
    """Build and run a scenario; trace='full' keeps every event, 'stats' only counters; a `recorder` of
    your own (e.g. a streaming one) replaces the default. `faults` are added once it is built (random
    draws made then); `schedule_seed` explores another same-instant order (World's option)."""
    sc = load_scenario(scenario) if isinstance(scenario, str) else scenario
    values = sc.resolve_params(params or {})
    if trace not in ("full", "stats"):
        raise ScenarioError(f"trace must be 'full' or 'stats', got {trace!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ScenarioError(f"seed must be an int >= 0, got {seed!r}")
    horizon = sc.until if until is None else until
    if isinstance(horizon, bool) or not isinstance(horizon, (int, float)) or not math.isfinite(horizon) or horizon <= 0:
        raise ScenarioError(f"until must be seconds > 0, got {horizon!r}")
    if recorder is None and trace == "full":
        recorder = Recorder()
    world = World(seed=seed, instruments=[recorder] if recorder is not None else [], trace_messages=trace_messages,
                  schedule_seed=schedule_seed)
    built = sc.build(world, **values)
    given = [_as_fault(f) for f in faults]
    schedule = Faults.of(world) if given else None
    concrete: list[Fault] = []
    for item in given:
        drawn = item.draw(world) if isinstance(item, RandomFaults) else [item]
        for fault in drawn:
            assert schedule is not None
            schedule.add(fault)
            concrete.append(fault)
    world.run(until=float(horizon))
    result = ScenarioResult(sc, values, seed, float(horizon), world, recorder, built, world.statistics(),
                            faults=concrete, schedule_seed=schedule_seed)
    result.checks = dict(sc.check(result))
    return result
