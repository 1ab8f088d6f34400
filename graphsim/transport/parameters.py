"""Layer 3: node parameters (ROS2-BEHAVIOUR G1-G4).

Setting goes: type, read-only and range checks; then the on-set callbacks in
registration order (the first failure wins: value unchanged, no event); then
the value is stored and a ParameterEvent is published. set_parameters() sets
each parameter on its own and returns one result per parameter (it never
raises for a rejection); set_parameters_atomically() all or nothing, one event.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, ItemsView, Iterator, KeysView, Sequence, ValuesView
from enum import IntEnum
from typing import Any

from graphsim.errors import GraphsimError
from graphsim.kernel_errors import InvalidArgumentError, InvalidArgumentTypeError
from graphsim.msgs import Message
from graphsim.msgs.rcl_interfaces import (
    ListParametersResult,
    ParameterDescriptor,
    ParameterEvent,
    ParameterValue,
    SetParametersResult,
)
from graphsim.msgs.rcl_interfaces import Parameter as ParameterMsg


# rclpy's parameter exceptions, with its constructors and its texts ("WHAT: NAMES"): programs print them.
class ParameterException(GraphsimError):
    def __init__(self, error_msg: str, parameters: str | list[str]) -> None:
        super().__init__(f"{error_msg}: {parameters}")


class ParameterNotDeclaredException(ParameterException):
    def __init__(self, parameters: str | list[str]) -> None:
        super().__init__("Invalid access to undeclared parameter(s)", parameters)


class ParameterAlreadyDeclaredException(ParameterException):
    def __init__(self, parameters: str | list[str]) -> None:
        super().__init__("Parameter(s) already declared", parameters)


class InvalidParameterException(ParameterException):
    def __init__(self, parameter_name: str) -> None:
        super().__init__("Invalid parameter name", parameter_name)


class ParameterUninitializedException(ParameterException):
    def __init__(self, parameter_name: str) -> None:
        super().__init__(f"The parameter '{parameter_name}' is not initialized", parameter_name)


class InvalidParameterTypeException(ParameterException, TypeError):
    def __init__(self, desired_parameter: Parameter, expected_type: Parameter.Type) -> None:
        got = Parameter.Type.from_parameter_value(desired_parameter.value).name
        super().__init__(f"Trying to set parameter '{desired_parameter.name}' to '{desired_parameter.value}' of "
                         f"type '{got}', expecting type '{expected_type}'", desired_parameter.name)


class InvalidParameterValueException(ParameterException, ValueError):
    def __init__(self, parameter: str, value: Any, reason: str) -> None:
        super().__init__(f"Invalid parameter value ({value}) for parameter. Reason: {reason}", parameter)


class ParameterImmutableException(ParameterException):
    def __init__(self, parameter_name: str) -> None:
        super().__init__("Attempted to modify read-only parameter", parameter_name)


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
            raise TypeError(f"The given value is not one of the allowed types '{value}'.")  # rclpy's words

        def check(self, value: Any) -> bool:
            try:
                return Parameter.Type.from_parameter_value(value) == self
            except TypeError:
                return False

        def __str__(self) -> str:
            return f"Type.{self.name}"

    def __init__(self, name: str, type_: Parameter.Type | None = None, value: Any = None) -> None:
        if type_ is None:
            type_ = Parameter.Type.from_parameter_value(value)
        if not isinstance(type_, Parameter.Type):
            raise InvalidArgumentTypeError(f"type_ must be a Parameter.Type, got {type_!r}")
        if isinstance(value, ParameterValue):
            value = value_of(value)
        if not type_.check(value):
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


PARAM_REL_TOL = 1e-6  # rclpy's Node.PARAM_REL_TOL: a double on a range's end or step, within this


class ParameterStore:
    """One node's declared parameters, descriptors, callbacks and events, with rclpy's rules.

    A declared parameter has a descriptor; statically typed ones (the default) keep the type of their
    default value, dynamically typed ones take any. Setting runs, in order: the pre-set callbacks (they may
    rewrite the list), the undeclared check (ParameterNotDeclaredException unless undeclared parameters are
    allowed), the descriptors (read-only, type, range), the on-set callbacks (G2), then stores, publishes one
    ParameterEvent (G4) and runs the post-set callbacks. A NOT_SET value undeclares a dynamic parameter.
    """

    def __init__(self, node_fqn: str, *, overrides: dict[str, Any] | None = None, allow_undeclared: bool = False,
                 publish_event: Callable[[Message], None] | None = None, now: Callable[[], Any]) -> None:
        self._node_fqn = node_fqn
        self._values: dict[str, Parameter] = {}  # in declaration order, as rclpy lists them
        self._descriptors: dict[str, Any] = {}
        self.overrides = dict(overrides or {})
        self.allow_undeclared = allow_undeclared
        self.publish_event = publish_event  # set by the node once its /parameter_events publisher exists
        self._now = now
        # The callbacks, in the order they run (rclpy's Node keeps these lists, and programs read them).
        self.on_set_callbacks: list[Callable[[list[Parameter]], Any]] = []
        self.pre_set_callbacks: list[Callable[[list[Parameter]], list[Parameter]]] = []
        self.post_set_callbacks: list[Callable[[list[Parameter]], None]] = []

    # -- declaring ----------------------------------------------------------------------
    def declare(self, name: str, value: Any = None, descriptor: Any = None, ignore_override: bool = False) -> Parameter:
        """declare_parameter(name, value, descriptor): only a name (no value, no descriptor) declares a
        dynamically typed parameter without a value, which rclpy warns is deprecated."""
        spec: tuple[Any, ...] = (name,) if value is None and descriptor is None else (
            name, value, descriptor if descriptor is not None else ParameterDescriptor())
        return self.declare_many("", [spec], ignore_override)[0]

    def declare_many(self, namespace: str, specs: Sequence[tuple[Any, ...]],
                     ignore_override: bool = False) -> list[Parameter]:
        """declare_parameters(namespace, [(name,), (name, type), (name, value, descriptor)]): all checked first."""
        params: list[Parameter] = []
        descriptors: dict[str, Any] = {}
        for index, spec in enumerate(specs):
            if not isinstance(spec, tuple) or not 1 <= len(spec) <= 3:
                raise TypeError(f"parameter tuple at index {index} is {spec!r}; expecting (name,), (name, type) "
                                "or (name, value, descriptor)")
            name = spec[0]
            if not isinstance(name, str):
                raise TypeError(f"parameter name at index {index} must be a str, got {name!r}")
            name = f"{namespace}.{name}" if namespace else name
            if not name:
                raise InvalidParameterException(name)
            second = spec[1] if len(spec) > 1 else None
            descriptor = spec[2] if len(spec) > 2 else ParameterDescriptor()
            if not isinstance(descriptor, ParameterDescriptor):
                raise TypeError(f"the descriptor of parameter {name!r} must be a ParameterDescriptor, got "
                                f"{type(descriptor).__name__}")
            value = None
            if len(spec) == 1:
                warnings.warn(f"declaring parameter {name!r} with only its name is deprecated: give a default "
                              "value, a Parameter.Type, or a descriptor with dynamic_typing=True", UserWarning,
                              stacklevel=4)
                descriptor.dynamic_typing = True
            if isinstance(second, Parameter.Type):
                if second == Parameter.Type.NOT_SET:
                    raise ValueError(f"cannot declare parameter {name!r} statically typed as NOT_SET; give "
                                     "it a real type")
                if descriptor.dynamic_typing:
                    raise ValueError(f"parameter {name!r}: a type together with dynamic_typing=True is not "
                                     "allowed; drop one of them")
                descriptor.type = int(second)
            else:
                value = value_of(second) if isinstance(second, ParameterValue) else second
                if not descriptor.dynamic_typing:
                    descriptor.type = (second.type if isinstance(second, ParameterValue)
                                       else int(Parameter.Type.from_parameter_value(value)))
                    if descriptor.type == Parameter.Type.NOT_SET:
                        raise ValueError(f"cannot declare statically typed parameter {name!r} without a default "
                                         "value: give a value, a Parameter.Type, or dynamic_typing=True")
            if not ignore_override and name in self.overrides:
                value = self.overrides[name]
            params.append(Parameter(name, value=value))
            descriptors[name] = descriptor
        declared = [p.name for p in params if p.name in self._values]
        if declared:
            raise ParameterAlreadyDeclaredException(declared)
        for param in params:
            verdict = self._apply([param], descriptors, allow_not_set=True)
            if not verdict.successful:
                if verdict.reason.startswith("Wrong parameter type"):
                    raise InvalidParameterTypeException(param, Parameter.Type(descriptors[param.name].type))
                raise InvalidParameterValueException(param.name, param.value, verdict.reason)
        return [self._values[p.name] for p in params]

    def undeclare(self, name: str) -> None:
        if name not in self._values:
            raise ParameterNotDeclaredException(name)
        if self._descriptors[name].read_only:
            raise ParameterImmutableException(name)
        param = self._values.pop(name)
        del self._descriptors[name]
        if self.trace is not None:
            self.trace("deleted", param)

    # -- reading -------------------------------------------------------------------------
    def has(self, name: str) -> bool:
        return name in self._values

    def get(self, name: str) -> Parameter:
        param = self._values.get(name)
        if param is not None:
            if param.type_ != Parameter.Type.NOT_SET or self._descriptors[name].dynamic_typing:
                return param
            raise ParameterUninitializedException(name)  # statically typed, never given a value
        if self.allow_undeclared:
            return Parameter(name, Parameter.Type.NOT_SET)
        raise ParameterNotDeclaredException(name)

    def get_or(self, name: str, alternative: Parameter | None = None) -> Parameter:
        """The parameter, or `alternative` (a NOT_SET one if None) if undeclared or without a value."""
        param = self._values.get(name)
        if param is None or param.type_ == Parameter.Type.NOT_SET:
            return alternative if alternative is not None else Parameter(name, Parameter.Type.NOT_SET)
        return param

    def names(self) -> list[str]:
        return list(self._values)

    # rclpy's Node keeps its parameters in a dict, `node._parameters`, that programs read: the same reads here
    # (get() stays the node's get_parameter, whose errors say what is wrong).
    def __getitem__(self, name: str) -> Parameter:
        return self._values[name]

    def __contains__(self, name: object) -> bool:
        return name in self._values

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def keys(self) -> KeysView[str]:
        return self._values.keys()

    def values(self) -> ValuesView[Parameter]:
        return self._values.values()

    def items(self) -> ItemsView[str, Parameter]:
        return self._values.items()

    def type_of(self, name: str) -> Parameter.Type:
        """A declared parameter's type (NOT_SET without a value); NOT_SET for an undeclared one when
        undeclared parameters are allowed, else ParameterNotDeclaredException."""
        param = self._values.get(name)
        if param is not None:
            return param.type_
        if self.allow_undeclared:
            return Parameter.Type.NOT_SET
        raise ParameterNotDeclaredException(name)

    def by_prefix(self, prefix: str) -> dict[str, Parameter]:
        """The parameters under `prefix.` (all of them for ""), by their names less the prefix."""
        start = f"{prefix}." if prefix else ""
        return {n[len(start):]: p for n, p in self._values.items() if n.startswith(start)}

    def describe(self, name: str) -> Any:
        if name not in self._descriptors:
            if self.allow_undeclared:
                return ParameterDescriptor()
            raise ParameterNotDeclaredException(name)
        return self._descriptors[name]

    def list_names(self, prefixes: list[str], depth: int) -> Message:
        """rclpy's list_parameters: names under `prefixes` (all if none) at most `depth` levels deep
        (0: any depth), and the prefixes of the names found."""
        if not isinstance(prefixes, list) or not all(isinstance(p, str) for p in prefixes):
            raise TypeError(f"prefixes must be a list of str, got {prefixes!r}")
        if isinstance(depth, bool) or not isinstance(depth, int):
            raise TypeError(f"depth must be an int, got {depth!r}")
        if depth < 0:
            raise ValueError(f"depth must be 0 (any depth) or more, got {depth}")

        def shallow(name: str) -> bool:
            return depth == 0 or name.count(".") < depth

        result = ListParametersResult()
        for name in self._values:
            if prefixes or depth:
                wanted = (not prefixes and shallow(name)) or any(
                    name == prefix or (name.startswith(prefix + ".") and shallow(name[len(prefix) + 1:]))
                    for prefix in prefixes)
                if not wanted:
                    continue
            result.names.append(name)
            prefix = name.rpartition(".")[0]
            if prefix and prefix not in result.prefixes:
                result.prefixes.append(prefix)
        return result

    # -- setting -------------------------------------------------------------------------
    def set_each(self, params: Sequence[Parameter]) -> list[Message]:
        return [self._set([p]) for p in params]

    def set_atomically(self, params: Sequence[Parameter]) -> Message:
        return self._set(list(params))

    def _set(self, params: list[Parameter]) -> Message:
        if self.pre_set_callbacks:
            rewritten: list[Parameter] = []
            for pre in self.pre_set_callbacks:
                rewritten.extend(pre(params))
            params = rewritten
            if not params:
                return _result(False, "parameter list cannot be empty, this might be due to "
                                      "pre_set_parameters_callback modifying the original parameters list.")
        if not all(isinstance(p, Parameter) for p in params):
            raise TypeError(f"set_parameters takes Parameter objects, got {params!r}")
        undeclared = [p.name for p in params if p.name not in self._values]
        if undeclared and not self.allow_undeclared:
            raise ParameterNotDeclaredException(undeclared)
        return self._apply(params, None, allow_not_set=False)

    def _apply(self, params: list[Parameter], descriptors: dict[str, Any] | None, *, allow_not_set: bool) -> Message:
        """Check against the descriptors (new ones when declaring), run the on-set callbacks, store, publish."""
        for p in params:
            descriptor = descriptors[p.name] if descriptors is not None else self._descriptors.get(p.name)
            if descriptor is not None:
                problem = self._check(p, descriptor, read_only_matters=descriptors is None)
                if problem:
                    return _result(False, problem)
        verdict = self._run_callbacks(params)
        if not verdict.successful:
            return verdict
        new: list[Parameter] = []
        changed: list[Parameter] = []
        deleted: list[Parameter] = []
        for p in params:
            if not allow_not_set and p.type_ == Parameter.Type.NOT_SET:
                deleted.append(p)
                self._values.pop(p.name, None)
                self._descriptors.pop(p.name, None)
                continue
            if descriptors is not None:
                self._descriptors[p.name] = descriptors[p.name]
            elif p.name not in self._descriptors:
                self._descriptors[p.name] = ParameterDescriptor(name=p.name, type=int(p.type_), dynamic_typing=True)
            (new if self.get_or(p.name).type_ == Parameter.Type.NOT_SET else changed).append(p)
            self._values[p.name] = p
        self._event(new=new, changed=changed, deleted=deleted)
        for post in self.post_set_callbacks:
            post(params)
        return _result(True)

    def _check(self, p: Parameter, descriptor: Any, *, read_only_matters: bool) -> str:
        descriptor.name = p.name
        if read_only_matters and descriptor.read_only:
            return f"Trying to set a read-only parameter: {p.name}."
        if descriptor.dynamic_typing:
            descriptor.type = int(p.type_)
        elif p.name in self._values and p.type_ == Parameter.Type.NOT_SET:
            return "Static parameter cannot be undeclared"
        elif p.type_ != Parameter.Type.NOT_SET and int(p.type_) != descriptor.type:
            return f"Wrong parameter type, expected '{Parameter.Type(descriptor.type)}' got '{p.type_}'"
        return self._range_problem(p, descriptor)

    @staticmethod
    def _range_problem(p: Parameter, descriptor: Any) -> str:
        # Either end of a range is always allowed; between them, a value must sit on a step (rclpy's rule).
        for ranges, kind in ((descriptor.integer_range, Parameter.Type.INTEGER),
                             (descriptor.floating_point_range, Parameter.Type.DOUBLE)):
            if not ranges or p.type_ != kind:
                continue
            r = ranges[0]
            lo, hi, step = min(r.from_value, r.to_value), max(r.from_value, r.to_value), r.step
            # The reasons read as rclpy's do: a program or `ros2 param set` prints them.
            bounds = f"Min: {lo}, Max: {hi}, value: {p.value}"
            if kind == Parameter.Type.INTEGER:
                if p.value in (lo, hi):
                    return ""
                if not lo < p.value < hi:
                    return f"Parameter {p.name} out of range. {bounds}"
                if step != 0 and (p.value - lo) % step != 0:
                    return (f"The parameter value for {p.name} is not a valid step. "
                            f"Min: {lo}, max: {hi}, value: {p.value}, step: {step}")
            else:
                if math.isclose(p.value, lo, rel_tol=PARAM_REL_TOL) or math.isclose(p.value, hi, rel_tol=PARAM_REL_TOL):
                    return ""
                if not lo < p.value < hi:
                    return f"Parameter {p.name} out of range {bounds}"  # no full stop here in rclpy
                if step != 0 and not math.isclose(lo + round((p.value - lo) / step) * step, p.value,
                                                  rel_tol=PARAM_REL_TOL):
                    return (f"The parameter value for {p.name} is not close enough to a valid step. "
                            f"Min: {lo}, max: {hi}, value: {p.value}, step: {step}")
        return ""

    def _run_callbacks(self, params: list[Parameter]) -> Message:
        for callback in self.on_set_callbacks:
            verdict = callback(params)
            if not getattr(verdict, "successful", False):
                # A result's own reason, empty too, as rclpy returns it; anything else did not say why.
                reason = verdict.reason if hasattr(verdict, "reason") else "rejected by an on-set callback"
                return _result(False, reason)
        return _result(True)

    # Set by the node when its world traces: (change, parameter) for every declare, set and delete.
    trace: Callable[[str, Parameter], None] | None = None

    def _event(self, *, new: Sequence[Parameter] = (), changed: Sequence[Parameter] = (),
               deleted: Sequence[Parameter] = ()) -> None:
        if self.trace is not None:
            for change, params in (("new", new), ("changed", changed), ("deleted", deleted)):
                for p in params:
                    self.trace(change, p)
        if self.publish_event is None or not (new or changed or deleted):
            return
        self.publish_event(ParameterEvent(
            stamp=self._now(), node=self._node_fqn,
            new_parameters=[p.to_parameter_msg() for p in new],
            changed_parameters=[p.to_parameter_msg() for p in changed],
            deleted_parameters=[p.to_parameter_msg() for p in deleted]))

    # -- callbacks -----------------------------------------------------------------------
    def add_on_set(self, callback: Callable[[list[Parameter]], Any]) -> None:
        self.on_set_callbacks.append(callback)

    def remove_on_set(self, callback: Callable[[list[Parameter]], Any]) -> None:
        if callback not in self.on_set_callbacks:
            raise InvalidArgumentError("that on-set-parameters callback is not registered")
        self.on_set_callbacks.remove(callback)

    def add_pre_set(self, callback: Callable[[list[Parameter]], list[Parameter]]) -> None:
        self.pre_set_callbacks.append(callback)

    def add_post_set(self, callback: Callable[[list[Parameter]], None]) -> None:
        self.post_set_callbacks.append(callback)

    def remove_pre_set(self, callback: Callable[[list[Parameter]], list[Parameter]]) -> None:
        if callback not in self.pre_set_callbacks:
            raise InvalidArgumentError("that pre-set-parameters callback is not registered")
        self.pre_set_callbacks.remove(callback)

    def remove_post_set(self, callback: Callable[[list[Parameter]], None]) -> None:
        if callback not in self.post_set_callbacks:
            raise InvalidArgumentError("that post-set-parameters callback is not registered")
        self.post_set_callbacks.remove(callback)

    def set_descriptor(self, name: str, descriptor: Any, alternative_value: Any = None) -> Message:
        """A new descriptor for a declared parameter (rclpy's Node.set_descriptor): the value stays if it
        fits, else `alternative_value` (a ParameterValue) must."""
        if name not in self._values:
            if not self.allow_undeclared:
                raise ParameterNotDeclaredException(name)
            return self.get(name).get_parameter_value()
        if self._descriptors[name].read_only:
            raise ParameterImmutableException(name)
        current = self.get(name)
        candidates = [current]
        if alternative_value is not None:
            candidates.append(Parameter.from_parameter_msg(ParameterMsg(name=name, value=alternative_value)))
        problem = ""
        for candidate in candidates:
            problem = self._check(candidate, descriptor, read_only_matters=False)
            if not problem:
                self._values[name] = candidate
                break
        else:
            raise InvalidParameterValueException(name, candidates[-1].value, problem)
        self._descriptors[name] = descriptor
        return self.get(name).get_parameter_value()


def parameter_services_of(store: ParameterStore) -> list[tuple[str, Any, Callable[[Any, Any], Any]]]:
    """The parameter services every rclpy node offers (G5) for `store`: (name under ~/, type, callback).

    As rclpy's: one unknown (or, for get, uninitialized) name empties the answer.
    """
    from graphsim.msgs import rcl_interfaces as rcl

    def describe(req: Any, res: Any) -> Any:
        res.descriptors = [store.describe(n) for n in req.names] if all(map(store.has, req.names)) else []
        return res

    def get(req: Any, res: Any) -> Any:
        try:
            res.values = [store.get(n).get_parameter_value() for n in req.names]
        except (ParameterNotDeclaredException, ParameterUninitializedException):
            res.values = []
        return res

    def get_types(req: Any, res: Any) -> Any:
        res.types = [int(store.type_of(n)) for n in req.names] if all(map(store.has, req.names)) else []
        return res

    def list_(req: Any, res: Any) -> Any:
        res.result = store.list_names(list(req.prefixes), req.depth)
        return res

    def set_one(params: list[Parameter]) -> Any:
        try:
            return store.set_atomically(params)
        except ParameterNotDeclaredException as exc:
            return rcl.SetParametersResult(successful=False, reason=str(exc))

    def set_(req: Any, res: Any) -> Any:
        res.results = [set_one([Parameter.from_parameter_msg(p)]) for p in req.parameters]
        return res

    def set_atomically(req: Any, res: Any) -> Any:
        res.result = set_one([Parameter.from_parameter_msg(p) for p in req.parameters])
        return res

    return [
        ("describe_parameters", rcl.DescribeParameters, describe),
        ("get_parameters", rcl.GetParameters, get),
        ("get_parameter_types", rcl.GetParameterTypes, get_types),
        ("list_parameters", rcl.ListParameters, list_),
        ("set_parameters", rcl.SetParameters, set_),
        ("set_parameters_atomically", rcl.SetParametersAtomically, set_atomically),
    ]
