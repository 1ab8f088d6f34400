"""Layer 2: queueing theory for a subscription: what D/D/1/K and M/M/1/K predict.

A KEEP_LAST(depth) subscription whose callback costs 1/mu seconds, fed at
lambda messages per second, is a single-server queue of capacity K = depth + 1
(the history, and the sample being worked on). These are the textbook results,
beside which graphsim's measurements are shown (graphsim explain, the queue
notebook) and tested (within sampling error on long runs).

- D/D/1/K (a timer's regular publishes, a fixed cost): nothing is lost while
  lambda <= mu; beyond, the callback keeps up with mu of every lambda, so the
  long-run drop fraction is 1 - mu/lambda, the history stays full (depth
  queued) and, as KEEP_LAST drops the oldest, a sample is taken depth arrivals
  after it came: latency depth/lambda.
- M/M/1/K (Poisson arrivals, exponential costs): the birth-death chain's
  stationary law p_n = p_0 rho^n (n = 0..K). A sample is dropped with
  probability p_K (the chain is the same whether the oldest or the newest is
  pushed out); the mean number in the system L and queued Lq follow, and by
  Little's law the mean wait in the history Wq = Lq / (lambda (1 - p_K)),
  which is graphsim's latency (publish to take).

    >>> round(mm1k(arrival_hz=10, service_hz=10, capacity=2).drop, 4)
    0.3333
    >>> dd1k(arrival_hz=20, service_hz=10, capacity=11).drop
    0.5
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from graphsim.errors import GraphsimError


class TheoryError(GraphsimError, ValueError):
    pass


@dataclass(frozen=True)
class QueuePrediction:
    model: str  # "D/D/1/K" or "M/M/1/K"
    arrival_hz: float
    service_hz: float
    capacity: int  # K: depth + 1
    drop: float  # the long-run fraction of arrivals dropped
    mean_in_system: float  # L: queued plus in service, time average
    mean_queued: float  # Lq: in the history, time average
    latency_s: float  # mean wait from arrival to take (Wq)

    @property
    def utilisation(self) -> float:
        return self.arrival_hz / self.service_hz


def _check(arrival_hz: float, service_hz: float, capacity: int) -> None:
    for name, value in (("arrival_hz", arrival_hz), ("service_hz", service_hz)):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
            raise TheoryError(f"{name} must be a finite rate > 0 (per second), got {value!r}")
    if isinstance(capacity, bool) or not isinstance(capacity, int) or capacity < 1:
        raise TheoryError(f"capacity must be an int >= 1 (depth + 1), got {capacity!r}")


def dd1k(*, arrival_hz: float, service_hz: float, capacity: int) -> QueuePrediction:
    """Regular arrivals and a fixed cost, KEEP_LAST(capacity - 1) semantics (the oldest is dropped)."""
    _check(arrival_hz, service_hz, capacity)
    depth = capacity - 1
    if arrival_hz <= service_hz:
        return QueuePrediction("D/D/1/K", arrival_hz, service_hz, capacity, 0.0, arrival_hz / service_hz, 0.0, 0.0)
    return QueuePrediction("D/D/1/K", arrival_hz, service_hz, capacity, 1.0 - service_hz / arrival_hz,
                           depth + 1.0, float(depth), depth / arrival_hz)


def mm1k(*, arrival_hz: float, service_hz: float, capacity: int) -> QueuePrediction:
    """Poisson arrivals and exponential costs, capacity K."""
    _check(arrival_hz, service_hz, capacity)
    rho = arrival_hz / service_hz
    k = capacity
    if abs(rho - 1.0) < 1e-9:
        probs = [1.0 / (k + 1)] * (k + 1)
    else:
        p0 = (1 - rho) / (1 - rho ** (k + 1))
        probs = [p0 * rho**n for n in range(k + 1)]
    drop = probs[k]
    mean_in_system = sum(n * p for n, p in enumerate(probs))
    mean_queued = mean_in_system - (1 - probs[0])
    latency = mean_queued / (arrival_hz * (1 - drop))
    return QueuePrediction("M/M/1/K", arrival_hz, service_hz, capacity, drop, mean_in_system, mean_queued, latency)
