"""Layer 3: node parameters (ROS2-BEHAVIOUR G1-G4).

Setting goes: type, read-only and range checks; then the on-set callbacks in
registration order (the first failure wins: value unchanged, no event); then
the value is stored and a ParameterEvent is published. set_parameters() sets
each parameter on its own and returns one result per parameter (it never
raises for a rejection); set_parameters_atomically() all or nothing, one event.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from enum import IntEnum
from typing import Any

from graphsim.errors import GraphsimError
from graphsim.kernel import InvalidArgumentError, InvalidArgumentTypeError
from graphsim.msgs import Message
from graphsim.msgs.rcl_interfaces import Parameter as ParameterMsg
from graphsim.msgs.rcl_interfaces import (
    ParameterDescriptor,
    ParameterEvent,
    ParameterValue,
    SetParametersResult,
)


class ParameterException(GraphsimError):
    pass


class ParameterNotDeclaredException(ParameterException):
    def __init__(self, name: str) -> None:
        super().__init__(f"parameter {name!r} is not declared; call declare_parameter({name!r}, default) first")


class ParameterAlreadyDeclaredException(ParameterException):
    def __init__(self, name: str) -> None:
        super().__init__(f"parameter {name!r} has already been declared")


class ParameterUninitializedException(ParameterException):
    def __init__(self, name: str) -> None:
        super().__init__(f"parameter {name!r} is declared without a value; set it, or declare it with a default")


class InvalidParameterTypeException(ParameterException, TypeError):
    pass


class InvalidParameterValueException(ParameterException, ValueError):
    pass


class ParameterImmutableException(ParameterException):
    pass


class Parameter:
    """rclpy's Parameter(name, type_=None, value=None); the type is inferred from the value."""

    class Type(IntEnum):
        NOT_SET = 0
        BOOL = 1
        INTEGER = 2
        DOUBLE = 3
        STRING = 4
        BYTE_ARRAY = 5
        BOOL_ARRAY = 6
        INTEGER_ARRAY = 7
        DOUBLE_ARRAY = 8
        STRING_ARRAY = 9

        @classmethod
        def from_parameter_value(cls, value: Any) -> Parameter.Type:
            T = cls
            if value is None:
                return T.NOT_SET
            if isinstance(value, bool):
                return T.BOOL
            if isinstance(value, int):
                return T.INTEGER
            if isinstance(value, float):
                return T.DOUBLE
            if isinstance(value, str):
                return T.STRING
            if isinstance(value, (bytes, bytearray)):
                return T.BYTE_ARRAY
            if isinstance(value, (list, tuple)) or hasattr(value, "tolist"):
                items = list(value)
                if all(isinstance(v, bytes) for v in items) and items:
                    return T.BYTE_ARRAY
                if all(isinstance(v, bool) for v in items) and items:
                    return T.BOOL_ARRAY
                if all(isinstance(v, int) and not isinstance(v, bool) for v in items) and items:
                    return T.INTEGER_ARRAY
                if all(isinstance(v, float) for v in items) and items:
                    return T.DOUBLE_ARRAY
                if all(isinstance(v, str) for v in items):
                    return T.STRING_ARRAY
            raise InvalidParameterTypeException(
                f"parameter value {value!r} has no parameter type; use bool, int, float, str, bytes or a list of one "
                "of those")

        def check(self, value: Any) -> bool:
            try:
                return Parameter.Type.from_parameter_value(value) == self or (self == Parameter.Type.NOT_SET)
            except InvalidParameterTypeException:
                return False

        def __str__(self) -> str:
            return f"Type.{self.name}"

    def __init__(self, name: str, type_: Parameter.Type | None = None, value: Any = None) -> None:
        if type_ is None:
            type_ = Parameter.Type.from_parameter_value(value)
        if not isinstance(type_, Parameter.Type):
            raise InvalidArgumentTypeError(f"type_ must be a Parameter.Type, got {type_!r}")
        if value is not None and not type_.check(value):
            raise InvalidArgumentError(f"type {type_} does not match the value {value!r} of parameter {name!r}")
        self._name = name
        self._type = type_
        self._value = list(value) if isinstance(value, tuple) else value

    @property
    def name(self) -> str:
        return self._name

    @property
    def type_(self) -> Parameter.Type:
        return self._type

    @property
    def value(self) -> Any:
        return self._value

    def get_parameter_value(self) -> Message:
        T = Parameter.Type
        pv = ParameterValue(type=int(self._type))
        field = {T.BOOL: "bool_value", T.INTEGER: "integer_value", T.DOUBLE: "double_value",
                 T.STRING: "string_value", T.BYTE_ARRAY: "byte_array_value", T.BOOL_ARRAY: "bool_array_value",
                 T.INTEGER_ARRAY: "integer_array_value", T.DOUBLE_ARRAY: "double_array_value",
                 T.STRING_ARRAY: "string_array_value"}.get(self._type)
        if field is not None:
            setattr(pv, field, self._value)
        return pv

    def to_parameter_msg(self) -> Message:
        return ParameterMsg(name=self._name, value=self.get_parameter_value())

    @classmethod
    def from_parameter_msg(cls, msg: Any) -> Parameter:
        return cls(msg.name, Parameter.Type(msg.value.type), value_of(msg.value))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Parameter) and (self._name, self._type, self._value) == (
            other._name, other._type, other._value)

    def __repr__(self) -> str:
        return f"Parameter(name={self._name!r}, type_={self._type}, value={self._value!r})"


def value_of(pv: Any) -> Any:
    """The Python value held by a ParameterValue message."""
    T = Parameter.Type
    t = T(pv.type)
    return {T.NOT_SET: None, T.BOOL: pv.bool_value, T.INTEGER: pv.integer_value, T.DOUBLE: pv.double_value,
            T.STRING: pv.string_value, T.BYTE_ARRAY: list(pv.byte_array_value),
            T.BOOL_ARRAY: list(pv.bool_array_value), T.INTEGER_ARRAY: list(pv.integer_array_value),
            T.DOUBLE_ARRAY: list(pv.double_array_value), T.STRING_ARRAY: list(pv.string_array_value)}[t]


def _result(ok: bool, reason: str = "") -> Message:
    result: Message = SetParametersResult(successful=ok, reason=reason)
    return result


class ParameterStore:
    """One node's declared parameters, descriptors, callbacks and events."""

    def __init__(self, node_fqn: str, *, overrides: dict[str, Any] | None = None, allow_undeclared: bool = False,
                 publish_event: Callable[[Message], None] | None = None, now: Callable[[], Any]) -> None:
        self._node_fqn = node_fqn
        self._values: dict[str, Parameter] = {}
        self._descriptors: dict[str, Any] = {}
        self.overrides = dict(overrides or {})
        self.allow_undeclared = allow_undeclared
        self._publish_event = publish_event
        self._now = now
        self._on_set: list[Callable[[list[Parameter]], Any]] = []
        self._pre_set: list[Callable[[list[Parameter]], list[Parameter]]] = []
        self._post_set: list[Callable[[list[Parameter]], None]] = []

    # -- declaring ----------------------------------------------------------------------
    def declare(self, name: str, value: Any = None, descriptor: Any = None, ignore_override: bool = False) -> Parameter:
        if not isinstance(name, str) or not name:
            raise InvalidParameterValueException(f"a parameter name must be a non-empty str, got {name!r}")
        if name in self._values:
            raise ParameterAlreadyDeclaredException(name)
        descriptor = descriptor if descriptor is not None else ParameterDescriptor()
        descriptor.name = name
        if isinstance(value, Parameter.Type):  # declare_parameter(name, Parameter.Type.INTEGER): typed, no value
            descriptor.type = int(value)
            value = None
        # Static typing (G1): the declared default fixes the type, and an override (-p, a parameter file)
        # must have it, as rclpy checks it: declare_parameter('rate', 1.0) with -p rate:=2 is refused.
        default = Parameter(name, value=value)
        if default.type_ != Parameter.Type.NOT_SET and not descriptor.dynamic_typing and descriptor.type == 0:
            descriptor.type = int(default.type_)
        if name in self.overrides and not ignore_override:
            value = self.overrides[name]
        param = Parameter(name, value=value)
        if param.type_ != Parameter.Type.NOT_SET and not descriptor.dynamic_typing and descriptor.type == 0:
            descriptor.type = int(param.type_)
        if descriptor.type and param.type_ not in (Parameter.Type.NOT_SET, Parameter.Type(descriptor.type)):
            raise InvalidParameterTypeException(
                f"parameter {name!r} declared as {Parameter.Type(descriptor.type)} with a value of "
                f"{param.type_}: {value!r}")
        problem = self._range_problem(param, descriptor)
        if problem:
            raise InvalidParameterValueException(problem)
        if param.type_ != Parameter.Type.NOT_SET:
            verdict = self._run_callbacks([param])
            if not verdict.successful:
                raise InvalidParameterValueException(f"parameter {name!r}: {verdict.reason}")
        self._values[name] = param
        self._descriptors[name] = descriptor
        self._event(new=[param])
        return param

    def undeclare(self, name: str) -> None:
        if name not in self._values:
            raise ParameterNotDeclaredException(name)
        if self._descriptors[name].read_only:
            raise ParameterImmutableException(f"parameter {name!r} is read-only and cannot be undeclared")
        param = self._values.pop(name)
        del self._descriptors[name]
        self._event(deleted=[param])

    # -- reading -------------------------------------------------------------------------
    def has(self, name: str) -> bool:
        return name in self._values

    def get(self, name: str) -> Parameter:
        if name in self._values:
            return self._values[name]
        if self.allow_undeclared:
            return Parameter(name, Parameter.Type.NOT_SET)
        raise ParameterNotDeclaredException(name)

    def names(self) -> list[str]:
        return sorted(self._values)

    def describe(self, name: str) -> Any:
        if name not in self._descriptors:
            if self.allow_undeclared:
                return ParameterDescriptor(name=name)
            raise ParameterNotDeclaredException(name)
        return self._descriptors[name]

    # -- setting -------------------------------------------------------------------------
    def set_each(self, params: Sequence[Parameter]) -> list[Message]:
        return [self._set([p]) for p in params]

    def set_atomically(self, params: Sequence[Parameter]) -> Message:
        return self._set(list(params))

    def _set(self, params: list[Parameter]) -> Message:
        for pre in self._pre_set:
            params = list(pre(params))
        for p in params:
            problem = self._check(p)
            if problem:
                return _result(False, problem)
        verdict = self._run_callbacks(params)
        if not verdict.successful:
            return verdict
        new: list[Parameter] = []
        changed: list[Parameter] = []
        deleted: list[Parameter] = []
        for p in params:
            if p.type_ == Parameter.Type.NOT_SET and p.name in self._values:
                deleted.append(self._values.pop(p.name))
                self._descriptors.pop(p.name, None)
                continue
            (changed if p.name in self._values else new).append(p)
            if p.name not in self._descriptors:
                self._descriptors[p.name] = ParameterDescriptor(name=p.name, type=int(p.type_))
            self._values[p.name] = p
        self._event(new=new, changed=changed, deleted=deleted)
        for post in self._post_set:
            post(params)
        return _result(True)

    def _check(self, p: Parameter) -> str:
        if p.name not in self._values and not self.allow_undeclared:
            return f"Parameter {p.name!r} is not declared"
        descriptor = self._descriptors.get(p.name)
        if descriptor is None:
            return ""
        if descriptor.read_only:
            return f"Trying to set a read-only parameter: {p.name}."
        if descriptor.type and not descriptor.dynamic_typing and p.type_ != Parameter.Type(descriptor.type):
            return f"Wrong parameter type, expected '{Parameter.Type(descriptor.type)}' got '{p.type_}'"
        return self._range_problem(p, descriptor)

    @staticmethod
    def _range_problem(p: Parameter, descriptor: Any) -> str:
        for ranges, kind in ((descriptor.integer_range, int), (descriptor.floating_point_range, float)):
            if not ranges or not isinstance(p.value, kind) or isinstance(p.value, bool):
                continue
            r = ranges[0]
            lo, hi, step = r.from_value, r.to_value, r.step
            ok = lo <= p.value <= hi
            if ok and step:
                k = (p.value - lo) / step
                ok = math.isclose(k, round(k)) or math.isclose(p.value, hi)
            if not ok:
                return (f"Parameter {p.name!r} value {p.value!r} is outside its range [{lo}, {hi}]"
                        + (f" with step {step}" if step else ""))
        return ""

    def _run_callbacks(self, params: list[Parameter]) -> Message:
        for callback in self._on_set:
            verdict = callback(params)
            if not getattr(verdict, "successful", False):
                reason = getattr(verdict, "reason", "") or "rejected by an on-set callback"
                return _result(False, reason)
        return _result(True)

    def _event(self, *, new: Sequence[Parameter] = (), changed: Sequence[Parameter] = (),
               deleted: Sequence[Parameter] = ()) -> None:
        if self._publish_event is None or not (new or changed or deleted):
            return
        self._publish_event(ParameterEvent(
            stamp=self._now(), node=self._node_fqn,
            new_parameters=[p.to_parameter_msg() for p in new],
            changed_parameters=[p.to_parameter_msg() for p in changed],
            deleted_parameters=[p.to_parameter_msg() for p in deleted]))

    # -- callbacks -----------------------------------------------------------------------
    def add_on_set(self, callback: Callable[[list[Parameter]], Any]) -> None:
        self._on_set.append(callback)

    def remove_on_set(self, callback: Callable[[list[Parameter]], Any]) -> None:
        if callback not in self._on_set:
            raise InvalidArgumentError("that on-set-parameters callback is not registered")
        self._on_set.remove(callback)

    def add_pre_set(self, callback: Callable[[list[Parameter]], list[Parameter]]) -> None:
        self._pre_set.append(callback)

    def add_post_set(self, callback: Callable[[list[Parameter]], None]) -> None:
        self._post_set.append(callback)

    def remove_pre_set(self, callback: Callable[[list[Parameter]], list[Parameter]]) -> None:
        if callback not in self._pre_set:
            raise InvalidArgumentError("that pre-set-parameters callback is not registered")
        self._pre_set.remove(callback)

    def remove_post_set(self, callback: Callable[[list[Parameter]], None]) -> None:
        if callback not in self._post_set:
            raise InvalidArgumentError("that post-set-parameters callback is not registered")
        self._post_set.remove(callback)

    def set_descriptor(self, name: str, descriptor: Any, alternative_value: Any = None) -> Message:
        """A new descriptor for a declared parameter (rclpy's Node.set_descriptor); its value if the type
        still fits, else `alternative_value`, which must fit."""
        if name not in self._values:
            raise ParameterNotDeclaredException(name)
        if self._descriptors[name].read_only:
            raise ParameterImmutableException(f"parameter {name!r} is read-only: its descriptor cannot change")
        current = self._values[name]
        if alternative_value is not None:
            current = Parameter.from_parameter_msg(ParameterMsg(name=name, value=alternative_value))
        if (descriptor.type and not descriptor.dynamic_typing
                and current.type_ not in (Parameter.Type.NOT_SET, Parameter.Type(descriptor.type))):
            raise InvalidParameterTypeException(
                f"parameter {name!r}: descriptor type {Parameter.Type(descriptor.type)} does not match its value "
                f"of {current.type_}; pass alternative_value")
        descriptor.name = name
        self._descriptors[name] = descriptor
        self._values[name] = current
        return current.get_parameter_value()
