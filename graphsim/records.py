"""Layer 0: `record`, a frozen dataclass whose methods are made when its first instance is.

On Python 3.11, @dataclass(frozen=True) compiles six methods per class at definition (about 1.5 ms each
class on a slow machine): the report, status and model classes graphsim defines cost `import graphsim` a
third of its time that way, though most programs make few of them or none. A record is the same frozen
dataclass, made a dataclass by its first instance: its first constructor call, or its first unpickling
(a process that only receives instances, as a Dask worker does). Until then the class is only its
annotations, and dataclasses.fields() and is_dataclass() on the class say so.
"""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar, dataclass_transform

T = TypeVar("T", bound=type)


@dataclass_transform(frozen_default=True, field_specifiers=(dataclasses.field,))
def record(cls: T) -> T:
    def realize() -> None:
        if vars(cls).get("__init__") is first_init:
            del cls.__init__  # type: ignore[misc]  # stubs out first: dataclass() keeps methods a class defines
            del cls.__setstate__  # type: ignore[attr-defined]
            dataclasses.dataclass(frozen=True)(cls)

    def first_init(self: Any, *args: Any, **kwargs: Any) -> None:
        realize()
        cls.__init__(self, *args, **kwargs)  # type: ignore[misc]

    def first_setstate(self: Any, state: dict[str, Any]) -> None:  # pickle's way in: no __init__ runs
        realize()
        self.__dict__.update(state)

    cls.__init__ = first_init  # type: ignore[misc]
    cls.__setstate__ = first_setstate  # type: ignore[attr-defined]
    return cls
