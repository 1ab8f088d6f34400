"""Layer 4: callback cost models: how long a callback occupies its worker.

A cost is seconds (a number), a callable(msg) -> seconds (msg is None for a
timer), or a seeded distribution below. graphsim's model: the cost elapses
first, then the callback body runs, so what the body publishes or logs is
stamped when the work is done.

    >>> Uniform(0.1, 0.2)
    Uniform(low=0.1, high=0.2)
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable
from typing import Any

from graphsim.errors import GraphsimError
from graphsim.kernel import MAX_SECONDS, NS_PER_S, seconds_to_ns
from graphsim.kernel_errors import InvalidArgumentTypeError
from graphsim.records import record


class CostError(GraphsimError, ValueError):
    pass


def _seconds_param(dist: str, name: str, value: Any, *, positive: bool = False) -> None:
    """A distribution's parameter: a finite number of seconds within simulated time's range."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise CostError(f"{dist} cost's {name} must be a number of seconds, got {type(value).__name__} {value!r}")
    if not math.isfinite(value) or value < 0 or (positive and value == 0) or value > MAX_SECONDS:
        bound = "> 0" if positive else ">= 0"
        raise CostError(f"{dist} cost's {name} must be finite seconds {bound} (at most {MAX_SECONDS}), got {value!r}")


class Distribution:
    """A seeded distribution of seconds; bound to the entity's own RNG stream."""

    def sampler(self, rng: random.Random) -> Callable[[], float]:
        raise NotImplementedError


@record
class Uniform(Distribution):
    low: float
    high: float

    def __post_init__(self) -> None:
        _seconds_param("Uniform", "low", self.low)
        _seconds_param("Uniform", "high", self.high)
        if not self.low <= self.high:
            raise CostError(f"Uniform cost needs 0 <= low <= high, got low={self.low}, high={self.high}")

    def sampler(self, rng: random.Random) -> Callable[[], float]:
        return lambda: rng.uniform(self.low, self.high)


@record
class Exponential(Distribution):
    mean: float

    def __post_init__(self) -> None:
        _seconds_param("Exponential", "mean", self.mean, positive=True)

    def sampler(self, rng: random.Random) -> Callable[[], float]:
        rate = 1 / self.mean
        return lambda: rng.expovariate(rate)


@record
class Normal(Distribution):
    """Normal, truncated at zero (a callback cannot take negative time)."""

    mean: float
    stddev: float

    def __post_init__(self) -> None:
        _seconds_param("Normal", "mean", self.mean)
        _seconds_param("Normal", "stddev", self.stddev)

    def sampler(self, rng: random.Random) -> Callable[[], float]:
        return lambda: max(0.0, rng.gauss(self.mean, self.stddev))


CostSpec = float | int | Callable[[Any], float] | Distribution | None


def compile_cost(cost: CostSpec, *, what: str, rng: Callable[[], random.Random]) -> int | Callable[[Any], int]:
    """An int of nanoseconds, or a callable(msg) -> nanoseconds that validates each value."""
    if cost is None:
        return 0
    if isinstance(cost, Distribution):
        draw = cost.sampler(rng())

        def sample(_msg: Any) -> int:
            # Exponential and Normal draws are unbounded: clamp to simulated time's range.
            return round(min(draw(), MAX_SECONDS) * NS_PER_S)

        sample.distribution = cost  # type: ignore[attr-defined]  # what the lints' queueing model reads
        return sample
    if isinstance(cost, (int, float)) and not isinstance(cost, bool):
        return seconds_to_ns(cost, what=f"cost of {what}")
    if callable(cost):
        fn = cost

        def checked(msg: Any) -> int:
            value = fn(msg)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0 \
                    or value > MAX_SECONDS:
                raise CostError(f"cost function of {what} returned {value!r}; it must return seconds >= 0")
            return round(value * NS_PER_S)

        return checked
    raise InvalidArgumentTypeError(
        f"cost of {what} must be seconds, a callable(msg) -> seconds or a graphsim distribution "
        f"(Uniform, Exponential, Normal), got {type(cost).__name__} {cost!r}"
    )
