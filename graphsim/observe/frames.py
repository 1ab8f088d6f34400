"""Layer 6: traces and statistics as pandas DataFrames (pandas is imported on first use: the `data` extra).

- `events_frame(source)`: one row per event of a Recorder, a trace file or event dicts, in trace order, with
  typed columns: seq and t (int64 ns), time_s (float seconds), kind, node and entity (categories), and one
  column per field name seen (nullable Int64 for integer fields, categories for reason and level, objects else);
- `WorldStatistics.to_dataframe()` (graphsim.stats): one row per entity, drops by reason in columns;
- `write_frame(df, path)`: .parquet (through pyarrow) or .csv.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from graphsim.errors import GraphsimError
from graphsim.observe.trace import events_of

_CATEGORIES = ("kind", "node", "entity", "reason", "level", "what")


class FrameError(GraphsimError, ValueError):
    pass


def _pandas() -> Any:
    try:
        import pandas
    except ImportError:
        raise FrameError("DataFrames need pandas: pip install 'graphsim[data]'") from None
    return pandas


def events_frame(source: Any) -> Any:
    """A trace's events as a DataFrame (see the module's docstring)."""
    pd = _pandas()
    columns: dict[str, list[Any]] = {key: [] for key in ("seq", "t", "kind", "node", "entity")}
    count = 0
    for i, event in enumerate(events_of(source)):
        event.setdefault("seq", i)
        for key, value in event.items():
            column = columns.get(key)
            if column is None:
                column = columns[key] = [None] * count  # a field first seen now: earlier rows lack it
            column.append(value)
        count += 1
        for column in columns.values():
            if len(column) < count:
                column.append(None)
    typed: dict[str, Any] = {}
    for key, values in columns.items():
        kinds = {type(v) for v in values if v is not None}
        if key in ("seq", "t"):
            typed[key] = pd.array(values, dtype="int64")
        elif key in _CATEGORIES:
            typed[key] = pd.Categorical(values)
        elif kinds == {int}:
            typed[key] = pd.array(values, dtype="Int64")
        elif kinds == {bool}:
            typed[key] = pd.array(values, dtype="boolean")
        elif kinds and kinds <= {int, float}:
            typed[key] = pd.array(values, dtype="Float64")
        elif kinds == {str}:
            typed[key] = pd.array(values, dtype="string")
        else:
            typed[key] = pd.array(values, dtype="object")
    df = pd.DataFrame(typed)
    df.insert(2, "time_s", df["t"].astype("float64") / 1e9)
    return df


def write_frame(df: Any, path: str | Path) -> None:
    """A DataFrame to .parquet (pyarrow) or .csv, by the file's suffix."""
    text = str(path)
    if text.endswith(".parquet"):
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise FrameError("writing Parquet needs pyarrow: pip install 'graphsim[data]', or write a .csv") from None
        df.to_parquet(text, index=False)
    elif text.endswith(".csv"):
        df.to_csv(text, index=False)
    else:
        raise FrameError(f"cannot tell the format of {text!r}: name a .parquet or .csv file")


def read_trace(path: str | Path) -> tuple[dict[str, Any], Any]:
    """A trace file's header and its events as a DataFrame."""
    from graphsim.observe.trace import TraceReader

    with TraceReader(path) as reader:
        header = reader.header
    return header, events_frame(path)
