"""Layer 2: message types: typed, slotted classes built from ROS field specs.

A type is declared as rclpy generates it, from field names and ROS types:

    >>> Point = define_message("demo/msg/Point", {"x": "float64", "y": "float64"})
    >>> Point(x=1.0)
    demo.msg.Point(x=1.0, y=0.0)

Assignments are checked (wrong type -> MessageFieldError naming the field and
the expected type) and every instance has a CDR size estimate that the link
bandwidth model uses.

Samples are snapshots: publish() keeps msg._copy(), and a subscriber that
shares a sample with others gets snapshot._view(), a message whose sequences,
arrays and nested messages stay in the snapshot until their first read copies
them (copy on read; graphsim.transport.topics says who gets what).
"""

from __future__ import annotations

import keyword
import math
import re
import struct
from array import array
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, ClassVar

from graphsim.errors import InterfaceTypeError, MessageFieldError, UnknownFieldError
from graphsim.kernel_errors import NotFoundError

_INT_RANGES = {
    "int8": (-(2**7), 2**7 - 1),
    "uint8": (0, 2**8 - 1),
    "char": (0, 2**8 - 1),
    "int16": (-(2**15), 2**15 - 1),
    "uint16": (0, 2**16 - 1),
    "int32": (-(2**31), 2**31 - 1),
    "uint32": (0, 2**32 - 1),
    "int64": (-(2**63), 2**63 - 1),
    "uint64": (0, 2**64 - 1),
}
_SIZES = {"bool": 1, "int8": 1, "uint8": 1, "byte": 1, "char": 1, "int16": 2, "uint16": 2,
          "int32": 4, "uint32": 4, "int64": 8, "uint64": 8, "float32": 4, "float64": 8}
_SEQ = re.compile(r"^sequence<(.+?)(?:, ?\d+)?>$")
# rclpy keeps unbounded numeric sequences in array.array with these type codes.
_TYPECODES = {"int8": "b", "uint8": "B", "int16": "h", "uint16": "H", "int32": "i", "uint32": "I", "int64": "q",
              "uint64": "Q", "float32": "f", "float64": "d"}
_ARRAY = re.compile(r"^(.+)\[(\d*)\]$")
_DTYPES = {"int8": "int8", "uint8": "uint8", "int16": "int16", "uint16": "uint16", "int32": "int32",
           "uint32": "uint32", "int64": "int64", "uint64": "uint64", "float32": "float32", "float64": "float64"}

_REGISTRY: dict[str, type[Message]] = {}


def rebuild(type_name: str, values: dict[str, Any]) -> Message:
    """Unpickle a message: graphsim's own packages are imported on demand."""
    return lookup_type(type_name)(**values)


def to_plain(value: Any) -> Any:
    """A message as JSON-ready data (what a trace with messages holds): dicts of fields, lists, numbers,
    strings; bytes and arrays become lists of numbers."""
    if isinstance(value, Message):
        return {f: to_plain(getattr(value, f)) for f in value._fields_and_field_types}
    if isinstance(value, bytes):
        return list(value) if len(value) != 1 else value[0]
    if isinstance(value, (list, tuple, array)) or hasattr(value, "tolist"):
        items = value.tolist() if hasattr(value, "tolist") else list(value)
        return [to_plain(v) for v in items]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)  # JSON has no NaN or infinity
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    slots = getattr(type(value), "__slots__", None)
    if slots:  # graphsim's own carriers (a service's envelope): their fields
        return {s: to_plain(getattr(value, s)) for s in slots if hasattr(value, s)}
    return repr(value)


def import_package_of(type_name: str) -> None:
    """Define the types of `type_name`'s package if it is one of graphsim's own (they load on demand)."""
    import importlib

    package = type_name.split("/")[0]
    if package.isidentifier():
        try:
            importlib.import_module(f"graphsim.msgs.{package}")
        except ImportError:
            pass  # not one of graphsim's: it must have been defined in this process


def lookup_type(name: str) -> type[Message]:
    """A registered message type by its full name, e.g. 'std_msgs/msg/String' (graphsim's own interface
    packages are imported on demand)."""
    found = _REGISTRY.get(name)
    if found is None and isinstance(name, str) and name.count("/") == 2:
        import_package_of(name)
        found = _REGISTRY.get(name)
    if found is None:
        raise NotFoundError(f"unknown message type {name!r}; define it with define_message() first")
    return found


_IDL_WORDS = {"bool": "boolean", "byte": "octet", "char": "uint8", "float32": "float", "float64": "double"}
_TYPE_WORD = re.compile(r"[A-Za-z_][\w/]*")


def idl_spelling(type_text: str) -> str:
    """One field type as rosidl's generated Python names it: primitives in IDL words, messages without /msg/,
    a bounded string as string<N>."""
    bounded = re.fullmatch(r"(w?string)<=(\d+)", type_text)
    if bounded:
        return f"{bounded[1]}<{bounded[2]}>"

    def word(m: re.Match[str]) -> str:
        w = m.group(0)
        if w == "sequence":
            return w
        return _IDL_WORDS.get(w, w.replace("/msg/", "/"))

    return _TYPE_WORD.sub(word, type_text)


def element_type(ros: str) -> str | None:
    """The item type of a sequence or array field type ('sequence<pkg/msg/T, 3>' -> 'pkg/msg/T'), None for a
    single value."""
    m = _SEQ.match(ros) or _ARRAY.match(ros)
    return m.group(1) if m else None


def is_string_type(ros: str) -> bool:
    """string or wstring, bounded (string<=N) or not."""
    return ros in ("string", "wstring") or ros.startswith(("string<", "wstring<"))


def field_types(msg_type: type[Message]) -> dict[str, str]:
    """Field name -> type in graphsim's (the .msg file's) words: 'float64[9]', 'geometry_msgs/msg/Vector3'."""
    return dict(msg_type._fields_and_field_types)


class Message:
    """Base of every message type. Subclasses come from define_message()."""

    __slots__ = ()
    _type: ClassVar[str] = ""
    _fields_and_field_types: ClassVar[dict[str, str]] = {}
    _checks: ClassVar[dict[str, Callable[[Any], Any]]] = {}
    _defaults: ClassVar[dict[str, Callable[[], Any]]] = {}
    # Copy on read. A type with mutable fields (sequences, arrays, nested messages) has two more slots:
    # `_unset`, a bit per such field a taker's view has not copied yet, and `_src`, the snapshot those
    # fields are read from (see _view). Here, the values of every message that is all its own.
    _lazy: ClassVar[dict[str, tuple[int, Callable[[Any], Any]]]] = {}  # field -> (its bit, how a view copies it)
    _views_share_source: ClassVar[bool] = False  # True: views read their snapshot later: never hand it out
    _unset: int = 0
    _src: Any = None

    def __init__(self, /, **kwargs: Any) -> None:  # positional-only: a field may be named `self`
        cls = _message_type(type(self))
        if "__init__" not in cls.__dict__:  # the first of its type: generate its own, then use that
            compile_init(cls)
            cls.__init__(self, **kwargs)
            return
        self._init_generic(kwargs)

    def _init_generic(self, kwargs: dict[str, Any]) -> None:
        """__init__ for a type that defines its own (and calls this one): every field checked or defaulted."""
        checks = self._checks
        unknown = {name: value for name, value in kwargs.items() if name not in checks}
        if unknown:
            _unknown_fields(self, unknown)
        put = object.__setattr__  # the checks run here, so skip __setattr__'s second lookup
        for name, make in self._defaults.items():
            put(self, name, checks[name](kwargs[name]) if name in kwargs else make())
        if self._lazy:
            put(self, "_unset", 0)

    @classmethod
    def _trusted(cls, **fields: Any) -> Any:
        """A message from values graphsim built itself and knows are valid: no checks (hot paths)."""
        msg = cls.__new__(cls)
        put = object.__setattr__
        for name, make in cls._defaults.items():
            put(msg, name, fields[name] if name in fields else make())
        if cls._lazy:
            put(msg, "_unset", 0)
        return msg

    def __setattr__(self, name: str, value: Any) -> None:
        check = self._checks.get(name)
        if check is None:
            raise AttributeError(f"{self._type} has no field {name!r}")
        object.__setattr__(self, name, check(value))
        if self._unset:  # a view's field, assigned before it was ever read: the view's own from now on
            lazy = self._lazy.get(name)
            if lazy is not None:
                self._settle(lazy[0])

    def _settle(self, bit: int) -> None:
        unset = self._unset & ~bit
        object.__setattr__(self, "_unset", unset)
        if not unset:
            object.__setattr__(self, "_src", None)  # nothing more to read from the snapshot: let it go

    def __reduce__(self) -> tuple[Any, ...]:
        # Rebuilt by type name: the class's module ('std_msgs.msg') exists only inside the rclpy mirror.
        return rebuild, (self._type, {f: getattr(self, f) for f in self._fields_and_field_types})

    @classmethod
    def get_fields_and_field_types(cls) -> dict[str, str]:
        """Field name -> type as rclpy spells it, in IDL words ('double[9]', 'geometry_msgs/Vector3',
        'sequence<octet>'); graphsim's own spelling is field_types(cls)."""
        return {name: idl_spelling(text) for name, text in cls._fields_and_field_types.items()}

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        for f in self._fields_and_field_types:
            a, b = getattr(self, f), getattr(other, f)
            if hasattr(a, "dtype") or hasattr(b, "dtype"):  # numpy arrays compare element by element
                if len(a) != len(b) or any(x != y for x, y in zip(a, b, strict=True)):
                    return False
            elif a != b:
                return False
        return True

    __hash__ = None  # type: ignore[assignment]  # mutable, like rclpy's messages

    if TYPE_CHECKING:  # fields are generated per type, so to a type checker every field is Any

        def __getattr__(self, name: str) -> Any: ...

    def __repr__(self) -> str:
        body = ", ".join(f"{f}={getattr(self, f)!r}" for f in self._fields_and_field_types)
        return f"{self._type.replace('/', '.')}({body})"

    def serialized_size(self) -> int:
        """The CDR size in bytes, as rmw sends it: the 4-byte encapsulation header, then the fields
        aligned from the start of the data (computed, not encoded; graphsim.msgs.cdr encodes)."""
        return 4 + _size_of(self, 0)

    def _copy(self) -> Any:
        """A deep copy that shares only immutable values: the snapshot publish() keeps (rclpy serializes
        at publish); a view's fields it has not copied yet stay uncopied in the copy too, read from the
        same snapshot. Generated per type on its first use (compile_copies)."""
        cls = type(self)
        if not cls._fields_and_field_types:
            return self  # a message type without fields has nothing to copy
        return compile_copies(cls)._copy(self)

    def _exact_copy(self) -> Any:
        """copy.copy and copy.deepcopy: a copy keeping every value as it is (see compile_copies)."""
        cls = type(self)
        if not cls._fields_and_field_types:
            return self
        return compile_copies(cls)._exact_copy(self)

    def _view(self) -> Any:
        """What a taker of this snapshot receives: a message of its own whose immutable fields are the
        snapshot's and whose mutable ones are copied from the snapshot when first read (or never, for a
        callback that does not read them). Only for a snapshot that nobody changes any more. A type
        without mutable fields has no view: its _view is its _copy."""
        cls = type(self)
        if not cls._fields_and_field_types:
            return self
        return compile_copies(cls)._view(self)

    def __copy__(self) -> Any:
        return self._exact_copy()

    def __deepcopy__(self, memo: dict[int, Any]) -> Any:
        return self._exact_copy()


def _as_declared(ros: str, value: Any) -> Any:
    """A default from interface text: `float64 w 1` means 1.0."""
    if ros in ("float32", "float64") and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if ros == "byte" and isinstance(value, int):
        return bytes([value])  # `byte b 50`: rclpy's byte is a bytes of length 1
    inner = _SEQ.match(ros) or _ARRAY.match(ros)
    if inner and isinstance(value, list):
        return [_as_declared(inner.group(1), v) for v in value]
    return value


def set_defaults(cls: type[Message], defaults: dict[str, Any]) -> None:
    """Give fields of a defined type defaults other than zero/empty (as interface text declares them for a
    service's or an action's messages), checked as values are; a constructor generated from the old ones
    is dropped, to be generated again on the next construction."""
    for name, value in defaults.items():
        ros = cls._fields_and_field_types[name]
        cls._defaults[name] = constant_factory(cls._checks[name](_as_declared(ros, value)))
    if getattr(vars(cls).get("__init__"), "_generated", False):
        delattr(cls, "__init__")


def constant_factory(value: Any) -> Callable[[], Any]:
    """A default-value factory; sequences are copied so instances never share them."""
    if isinstance(value, (list, array)):
        return lambda: value[:]
    return lambda: value


def _align(offset: int, n: int) -> int:
    return offset + (-offset % n)


def _size_of(msg: Message, offset: int) -> int:
    for name, ros in msg._fields_and_field_types.items():
        offset = _size_value(getattr(msg, name), ros, offset)
    return offset


def _size_value(value: Any, ros: str, offset: int) -> int:
    if ros in _SIZES:
        n = _SIZES[ros]
        return _align(offset, n) + n
    if is_string_type(ros):
        return _align(offset, 4) + 4 + len(str(value).encode()) + 1
    seq = _SEQ.match(ros)
    arr = _ARRAY.match(ros)
    if seq or (arr and not arr.group(2)):
        inner = seq.group(1) if seq else arr.group(1)  # type: ignore[union-attr]
        return _size_items(value, inner, _align(offset, 4) + 4)
    if arr:
        return _size_items(value, arr.group(1), offset)
    return _size_of(value, offset)


def _size_items(items: Any, ros: str, offset: int) -> int:
    if ros in _SIZES:  # fixed-size items follow the first one's alignment: no loop over a frame's pixels
        n = _SIZES[ros]
        return _align(offset, n) + n * len(items) if len(items) else offset
    for item in items:
        offset = _size_value(item, ros, offset)
    return offset


def _copy_expr(field: str, ros: str, method: str = "_copy") -> str:
    """How the generated _copy() (or _exact_copy()) copies one field: immutable values are shared, containers
    copied, messages by the same method."""
    get = f"self.{field}"
    seq = _SEQ.match(ros)
    arr = _ARRAY.match(ros)
    if seq or arr:
        inner = seq.group(1) if seq else arr.group(1)  # type: ignore[union-attr]
        if arr and arr.group(2) and inner in _TYPECODES:
            return f"{get}.copy()"  # a numpy array (a slice would be a view of the same memory)
        if _is_primitive(inner):
            return f"{get}[:]"  # a list or an array.array of immutable items: a slice copies it
        return f"[x.{method}() for x in {get}]"
    if _is_primitive(ros):
        return get
    return f"{get}.{method}()"


def _first_read(self: Message, name: str) -> Any:
    """The __getattr__ of a type with mutable fields, so only for a field a view has not copied yet
    (every other read finds its slot): copy it now from the snapshot, which nobody can change, and
    keep it. (Only those types have one: a __getattr__ slows every attribute read of its type.)"""
    lazy = self._lazy.get(name)
    if lazy is None or not self._unset & lazy[0]:
        if name == "_src":
            return None  # a message that is all its own reads from no snapshot (code may list __slots__)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}", name=name, obj=self)
    value = lazy[1](getattr(self._src, name))
    object.__setattr__(self, name, value)
    self._settle(lazy[0])
    return value


def _view_copier(ros: str) -> Callable[[Any], Any]:
    """How a view copies one of its mutable fields from the snapshot, on its first read: containers of
    immutable items are copied, messages (alone or in a list) get views of their own."""
    seq = _SEQ.match(ros)
    arr = _ARRAY.match(ros)
    if seq or arr:
        inner = seq.group(1) if seq else arr.group(1)  # type: ignore[union-attr]
        if arr and arr.group(2) and inner in _TYPECODES:
            return lambda v: v.copy()  # numpy
        if _is_primitive(inner):
            return lambda v: v[:]
        return lambda v: [x._view() for x in v]
    return lambda v: v._view()


def _is_primitive(ros: str) -> bool:
    return ros in _SIZES or is_string_type(ros)


def _mutable_fields(type_name: str, fields: dict[str, str]) -> dict[str, tuple[int, Callable[[Any], Any]]]:
    """A bit per field that a view copies on its first read, and how it copies it.

    Only field names that are Python identifiers are accepted (they are the class's __slots__ and
    reach the source compile_copies generates, so that code cannot be anything else).
    """
    for name in fields:
        if not name.isidentifier() or keyword.iskeyword(name) or name in ("_src", "_unset") or name.startswith("__"):
            raise MessageFieldError(f"{type_name} field name {name!r} is not an identifier of its own; "
                                    "use e.g. 'my_field'")
    mutable = [(name, ros) for name, ros in fields.items() if not _is_primitive(ros)]
    return {name: (1 << i, _view_copier(ros)) for i, (name, ros) in enumerate(mutable)}


def _message_type(cls: type[Message]) -> type[Message]:
    """The message type itself for a user's subclass of it (the class that declares the fields)."""
    return next(k for k in cls.__mro__ if "_fields_and_field_types" in k.__dict__)


def _immutable_default(make: Callable[[], Any]) -> tuple[bool, Any]:
    """(True, the value) when a default factory gives one shared immutable value (a number, a string)."""
    value = make()
    return (type(value) in (bool, int, float, str, bytes) and make() is value), value


def compile_init(cls: type[Message]) -> None:
    """Give a message type its own __init__ (on its first construction): a keyword parameter per field,
    each one checked if given, else its default (a constant, when immutable); no loop over fields and no
    lookups by name. Unknown keywords are refused as the generic one refuses them, before any field is set."""
    namespace: dict[str, Any] = {"__put": object.__setattr__, "__M": _MISSING, "__unknown_fields": _unknown_fields}
    params, body = [], []
    for i, (name, make) in enumerate(cls._defaults.items()):
        namespace[f"__c{i}"] = cls._checks[name]
        constant, value = _immutable_default(make)
        namespace[f"__d{i}"] = value if constant else make
        default = f"__d{i}" if constant else f"__d{i}()"
        params.append(f"{name}=__M")
        body.append(f"    __put(__self, {name!r}, {default} if {name} is __M else __c{i}({name}))\n")
    if cls._lazy:
        body.append("    __put(__self, '_unset', 0)\n")
    signature = ", ".join(["__self", "/", *(["*", *params] if params else []), "**__more"])
    source = (f"def __init__({signature}):\n"
              "    if __more:\n        __unknown_fields(__self, __more)\n" + "".join(body))
    exec(compile(source, f"<graphsim __init__ of {cls._type}>", "exec"), namespace)
    init = namespace["__init__"]
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    init._generated = True  # what set_defaults may drop (never a type's own __init__)
    cls.__init__ = init  # type: ignore[method-assign]


_MISSING: Any = type("Missing", (), {"__repr__": lambda self: "<not given>"})()


def _unknown_fields(msg: Message, names: dict[str, Any]) -> None:
    fields = ", ".join(msg._fields_and_field_types) or "none"
    raise UnknownFieldError(f"{msg._type} has no field {next(iter(names))!r}; its fields are: {fields}")


def compile_copies(cls: type[Message]) -> type[Message]:
    """Give cls its generated _copy and _view (once; on first use, so importing a package of types
    compiles nothing): one statement per field, no loop and no lookups by name at run time. For a
    user's subclass, its message type's: a copy is of the topic's type, as rclpy deserializes one.

    _copy and _view make samples, which cross the wire: a float32 field arrives as the nearest float32, as
    rclpy deserializes it. _exact_copy (copy.copy, copy.deepcopy) keeps the double a message holds, as in
    rclpy."""
    cls = _message_type(cls)
    if "_copy" in cls.__dict__:
        return cls
    lazy = cls._lazy
    fields = cls._fields_and_field_types
    # A copy is filled in as an instance of a twin class with the same slots and no checking
    # __setattr__ (plain stores, which the interpreter specialises), then made a cls: twice as fast
    # as a call to each slot's descriptor, from two fields on.
    twin = type(cls.__name__, (Message,), {"__slots__": cls.__slots__, "__setattr__": object.__setattr__})

    def copier(fn: str, wire: bool) -> str:
        body = []
        for name, ros in fields.items():
            if name in lazy:  # what a view has not copied yet stays the snapshot's to copy
                value = _copy_expr(name, ros, "_copy" if wire else "_exact_copy")
                body.append(f"    if not unset & {lazy[name][0]}:\n        new.{name} = {value}\n")
            else:
                body.append(f"    new.{name} = {_wire_value(name, ros) if wire else f'self.{name}'}\n")
        head = f"def {fn}(self):\n    new = make(twin)\n" + ("    unset = self._unset\n" if lazy else "")
        tail = "    new._unset = unset\n    if unset:\n        new._src = self._src\n" if lazy else ""
        return head + "".join(body) + tail + "    new.__class__ = cls\n    return new\n"

    source = copier("_copy", wire=True)
    if lazy or "float32" in fields.values():  # else an exact copy is the same as a sample's
        source += copier("_exact_copy", wire=False)
    if lazy:
        view_body = "".join(f"    new.{name} = {_wire_value(name, ros)}\n" for name, ros in fields.items()
                            if name not in lazy)
        source += ("def _view(self):\n    new = make(twin)\n" + view_body
                   + f"    new._unset = {sum(bit for bit, _ in lazy.values())}\n    new._src = self\n"
                   + "    new.__class__ = cls\n    return new\n")
    namespace: dict[str, Any] = {"make": object.__new__, "cls": cls, "twin": twin, "f32": nearest_float32}
    exec(compile(source, f"<graphsim copies of {cls._type}>", "exec"), namespace)
    cls._copy = namespace["_copy"]  # type: ignore[method-assign]
    cls._view = namespace.get("_view", namespace["_copy"])  # type: ignore[method-assign]
    cls._exact_copy = namespace.get("_exact_copy", namespace["_copy"])  # type: ignore[method-assign]
    return cls


_FLOAT32 = struct.Struct("<f")


def nearest_float32(value: float) -> float:
    """The float32 nearest value (what a float32 field carries across the wire); past its range, infinity."""
    try:
        result: float = _FLOAT32.unpack(_FLOAT32.pack(value))[0]
    except OverflowError:
        return math.copysign(math.inf, value)
    return result


def _wire_value(name: str, ros: str) -> str:
    return f"f32(self.{name})" if ros == "float32" else f"self.{name}"


def _fixed_numeric_array(inner: str, size: int, item_check: Callable[[Any], Any],
                         fail: Callable[[str, Any], MessageFieldError]
                         ) -> tuple[Callable[[Any], Any], Callable[[], Any]]:
    """A fixed-size numeric array is a numpy array, as rclpy makes it (numpy is imported on first use)."""
    dtype = _DTYPES[inner]

    def check_fixed(v: Any) -> Any:
        import numpy

        if isinstance(v, numpy.ndarray):
            if v.shape != (size,):
                raise fail(f"a numpy array of {size} {dtype}", v)
            if v.dtype != numpy.dtype(dtype):  # Jazzy's setter converts it; each item as the field takes it
                return numpy.array([item_check(x) for x in v.tolist()], dtype=dtype)
            return v
        if isinstance(v, str) or not hasattr(v, "__iter__"):
            raise fail(f"a sequence of exactly {size} {inner}", v)
        items = list(v)
        if len(items) != size:
            raise fail(f"a sequence of exactly {size} {inner}", v)
        return numpy.array([item_check(x) for x in items], dtype=dtype)

    def zeros() -> Any:
        import numpy

        return numpy.zeros(size, dtype=dtype)

    return check_fixed, zeros


# What Jazzy's messages take in a numeric field. Its generated setters check nothing unless
# ROS_PYTHON_CHECK_FIELDS=1, and publish converts each value in C: an int or a numpy number goes into a float
# field, a numpy integer into an integer field. graphsim takes those too, as the field's own Python type (what a
# subscriber receives), and refuses, where the mistake is made, what that conversion would refuse (a float in an
# integer field, a string) or get silently wrong (True in a float field, 2**40 in an int32: see check_int).
def _as_int(v: Any, fail: Callable[..., MessageFieldError]) -> int:
    if isinstance(v, bool) or not hasattr(type(v), "__index__"):
        fix = f"; write {int(v)!r}" if isinstance(v, float) and v.is_integer() else ""
        raise fail("of type 'int'", v, fix)
    try:
        return int(v.__index__())
    except TypeError:  # a numpy array of more than one item has __index__ too
        raise fail("of type 'int'", v) from None


def _as_float(v: Any, fail: Callable[..., MessageFieldError]) -> float:
    if isinstance(v, float):
        return v
    if isinstance(v, (bool, str, bytes, bytearray)) or not hasattr(type(v), "__float__"):
        raise fail("of type 'float'", v)
    try:
        return float(v)
    except (OverflowError, ValueError, TypeError):
        raise fail("a number a float can hold", v) from None


def _checker(msg_type: str, field: str, ros: str) -> tuple[Callable[[Any], Any], Callable[[], Any]]:
    """(validate-and-normalise, default factory) for one field."""

    def fail(expected: str, value: Any, fix: str = "") -> MessageFieldError:
        shown = " ".join(repr(value).split())  # one line, even for a numpy array
        if len(shown) > 80:  # a huge value: its start says enough
            shown = shown[:60] + "..."
        return MessageFieldError(
            f"The '{field}' field of {msg_type} must be {expected}, got {type(value).__name__} {shown}{fix}"
        )

    if ros == "bool":
        def check_bool(v: Any) -> bool:
            if not isinstance(v, bool):
                raise fail("of type 'bool'", v)
            return v
        return check_bool, lambda: False
    if ros == "byte":
        def check_byte(v: Any) -> bytes:  # rclpy's byte is a bytes of length 1, b'\x00' by default
            if not isinstance(v, bytes) or len(v) != 1:
                raise fail("of type 'bytes' with length 1", v)
            return v
        return check_byte, lambda: b"\x00"
    if ros in _INT_RANGES:
        lo, hi = _INT_RANGES[ros]

        def check_int(v: Any) -> int:
            i: int = v if type(v) is int else _as_int(v, fail)
            if not lo <= i <= hi:  # rclpy's C conversion would wrap it round silently
                raise fail(f"an integer in [{lo}, {hi}] ({ros})", i)
            return i
        return check_int, lambda: 0
    if ros in ("float32", "float64"):
        def check_float(v: Any) -> float:
            return v if type(v) is float else _as_float(v, fail)
        return check_float, lambda: 0.0
    if is_string_type(ros):
        bound = int(ros.partition("<=")[2]) if "<=" in ros else None

        def check_str(v: Any) -> str:
            if not isinstance(v, str):
                raise fail("of type 'str'", v)
            if bound is not None and len(v) > bound:
                raise fail(f"a str of at most {bound} characters ({ros})", v,
                           f" of {len(v)} characters; shorten it")
            return v
        return check_str, lambda: ""
    seq = _SEQ.match(ros)
    arr = _ARRAY.match(ros)
    if seq or arr:
        inner = seq.group(1) if seq else arr.group(1)  # type: ignore[union-attr]
        size = int(arr.group(2)) if arr and arr.group(2) else None
        item_check, item_default = _checker(msg_type, field + "[]", inner)
        if size is not None and inner in _TYPECODES:
            return _fixed_numeric_array(inner, size, item_check, fail)
        code = _TYPECODES.get(inner) if size is None else None
        if code is not None:
            kind = "f" if inner.startswith("float") else "u" if inner.startswith("uint") else "i"
            def check_array(v: Any) -> array[Any]:
                if code == "B" and isinstance(v, (bytes, bytearray)):
                    return array(code, v)  # uint8[] takes bytes, as in rclpy
                if isinstance(v, (str, bytes)) or not hasattr(v, "__iter__"):
                    raise fail(f"a sequence of {inner}", v)
                dt = getattr(v, "dtype", None)
                if dt is not None and getattr(v, "ndim", 0) == 1:  # a numpy array: its bytes, when they fit
                    out = array(code)
                    if dt.kind == kind and dt.itemsize == out.itemsize and dt.isnative:
                        out.frombytes(v.tobytes())
                        return out
                    v = v.tolist()
                return array(code, [item_check(x) for x in v])
            return check_array, lambda: array(code)

        def check_seq(v: Any) -> list[Any]:
            if inner == "byte" and isinstance(v, (bytes, bytearray)):
                v = [bytes([b]) for b in v]  # a byte sequence takes a bytes object, as in rclpy
            if isinstance(v, (str, bytes)) or not hasattr(v, "__iter__"):
                raise fail(f"a sequence of {inner}", v)
            items = [item_check(x) for x in v]
            if size is not None and len(items) != size:
                raise fail(f"a sequence of exactly {size} {inner}", v)
            return items
        return check_seq, (lambda: [item_default() for _ in range(size)]) if size else list
    nested = lookup_type(ros if ros.count("/") == 2 else ros.replace("/", "/msg/", 1))

    def check_nested(v: Any) -> Message:
        if not isinstance(v, nested):
            raise fail(f"of type '{nested._type}'", v)
        return v
    return check_nested, nested


def define_message(
    type_name: str,
    fields: dict[str, str],
    *,
    module: str | None = None,
    constants: dict[str, Any] | None = None,
    defaults: dict[str, Any] | None = None,
) -> type[Message]:
    """Create (and register) a message class named like 'pkg/msg/Name'.

    `defaults` gives fields a default other than zero/empty (e.g. a quaternion's w = 1.0).
    """
    pkg, kind, short = type_name.split("/")
    checks: dict[str, Callable[[Any], Any]] = {}
    factories: dict[str, Callable[[], Any]] = {}
    for name, ros in fields.items():
        checks[name], factories[name] = _checker(type_name, name, ros)
        if defaults and name in defaults:
            factories[name] = constant_factory(checks[name](_as_declared(ros, defaults[name])))
    lazy = _mutable_fields(type_name, fields)  # copied on a view's first read
    cls = type(
        short,
        (Message,),
        {
            "__slots__": (*fields, "_src", "_unset") if lazy else tuple(fields),
            "__module__": module or f"{pkg}.{kind}",
            "__qualname__": short,
            "_type": type_name,
            "_fields_and_field_types": dict(fields),
            "_checks": checks,
            "_defaults": factories,
            "_lazy": lazy,
            "_views_share_source": bool(lazy),
            **({"__getattr__": _first_read} if lazy else {}),
            **(constants or {}),
        },
    )
    _REGISTRY[type_name] = cls
    return cls


class ServiceType:
    """A service type: .Request, .Response and .Event message classes (rclpy's srv module shape)."""

    _type: str
    Request: type[Message]
    Response: type[Message]
    Event: type[Message]


def define_service(type_name: str, request: dict[str, str], response: dict[str, str], *,
                   request_constants: dict[str, Any] | None = None,
                   response_constants: dict[str, Any] | None = None) -> type[ServiceType]:
    """Create a service type named like 'pkg/srv/Name'."""
    from graphsim.msgs import service_msgs  # noqa: F401  (the events' ServiceEventInfo)

    pkg, _, short = type_name.split("/")
    req = define_message(f"{type_name}_Request", request, module=f"{pkg}.srv", constants=request_constants)
    res = define_message(f"{type_name}_Response", response, module=f"{pkg}.srv", constants=response_constants)
    # Service introspection publishes these: the event's metadata, and the request or response (CONTENTS).
    event = define_message(f"{type_name}_Event", {
        "info": "service_msgs/msg/ServiceEventInfo", "request": f"sequence<{type_name}_Request, 1>",
        "response": f"sequence<{type_name}_Response, 1>"}, module=f"{pkg}.srv")
    return type(short, (ServiceType,), {"_type": type_name, "Request": req, "Response": res, "Event": event,
                                        "__module__": f"{pkg}.srv", "__qualname__": short})


class ActionType:
    """An action type: .Goal, .Result, .Feedback and the internal messages (.Impl)."""

    _type: str
    Goal: type[Message]
    Result: type[Message]
    Feedback: type[Message]
    Impl: Any


def define_action(type_name: str, goal: dict[str, str], result: dict[str, str],
                  feedback: dict[str, str]) -> type[ActionType]:
    """Create an action type named like 'pkg/action/Name', with its send-goal and get-result services."""
    from graphsim.msgs import action_msgs

    pkg, _, short = type_name.split("/")
    mod = f"{pkg}.action"
    g = define_message(f"{type_name}_Goal", goal, module=mod)
    r = define_message(f"{type_name}_Result", result, module=mod)
    f = define_message(f"{type_name}_Feedback", feedback, module=mod)
    uuid = "unique_identifier_msgs/msg/UUID"
    send_goal = define_service(f"{type_name}_SendGoal", {"goal_id": uuid, "goal": g._type},
                               {"accepted": "bool", "stamp": "builtin_interfaces/msg/Time"})
    get_result = define_service(f"{type_name}_GetResult", {"goal_id": uuid}, {"status": "int8", "result": r._type})
    feedback_message = define_message(f"{type_name}_FeedbackMessage", {"goal_id": uuid, "feedback": f._type},
                                      module=mod)
    impl = type("Impl", (), {"SendGoalService": send_goal, "GetResultService": get_result,
                             "FeedbackMessage": feedback_message,
                             "CancelGoalService": action_msgs.CancelGoal,
                             "GoalStatusMessage": action_msgs.GoalStatusArray})
    return type(short, (ActionType,), {"_type": type_name, "Goal": g, "Result": r, "Feedback": f, "Impl": impl,
                                       "__module__": mod, "__qualname__": short})


def interface_kind(obj: Any) -> str:
    """'message', 'service' or 'action' for a ROS interface type; for anything else, what it is (for an
    error that says so)."""
    if not isinstance(obj, type):
        return f"a {type(obj).__name__}, not a type"
    if issubclass(obj, Message):
        return "message"

    def messages(*names: str) -> bool:
        return all(isinstance(part := getattr(obj, name, None), type) and issubclass(part, Message)
                   for name in names)

    if messages("Goal", "Result", "Feedback"):
        return "action"
    if messages("Request", "Response"):
        return "service"
    return "a class that is no message, service or action type"


def check_interface(obj: Any, wanted: str, what: str) -> None:
    """Refuse `obj` unless it is a `wanted` ('message', 'service' or 'action') type: InterfaceTypeError
    naming `what` needed it, what `obj` is, and what takes that kind."""
    kind = interface_kind(obj)
    if kind == wanted:
        return
    example = {"message": "std_msgs.msg.String", "service": "example_interfaces.srv.AddTwoInts",
               "action": "example_interfaces.action.Fibonacci"}[wanted]
    use = {"message": "a publisher or subscription", "service": "create_service or create_client",
           "action": "an ActionServer or ActionClient"}
    is_a = f"{'an' if kind == 'action' else 'a'} {kind} type (it goes to {use[kind]})" if kind in use else kind
    article = "an" if wanted == "action" else "a"
    raise InterfaceTypeError(f"{what} needs {article} {wanted} type such as {example}; {obj!r} is {is_a}")


def type_name_of(msg_type: Any) -> str:
    """'std_msgs/msg/String' for a registered type (or the class name)."""
    return getattr(msg_type, "_type", "") or msg_type.__name__
