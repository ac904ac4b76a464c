"""Immutable records, without code generation at import time.

``@dataclass(frozen=True)`` compiles four to six methods for every class when its module is
imported (about 0.5 ms a class on the machines cgtutor is measured on); the 22 dataclasses that
``cgtutor check slides#diffus`` imports cost 7–17 ms of its start-up that way, more than the
check itself. :class:`Record` gives the same value semantics from a handful of generic methods:

- the fields are the class's annotations, the bases' first, in order; a class attribute is the
  field's default (immutable values only: lists, dicts and sets are refused, as by dataclasses);
- ``__init__`` takes them positionally or by keyword, then runs ``__post_init__`` if the class
  has one (which may normalise fields with ``object.__setattr__``, as with dataclasses);
- instances are immutable (assigning raises :class:`FrozenRecordError`, an AttributeError);
  ``==`` and ``hash`` compare the field values of records of exactly the same class; ``repr`` is
  a dataclass's (``Scalar(value=0.5, exact=Fraction(1, 2))``);
- they pickle and copy like any object; :func:`replace` returns a copy with some fields changed.

Type checkers see frozen dataclasses (:func:`typing.dataclass_transform`).

Example
-------
>>> class Point(Record):
...     x: int
...     y: int = 0
>>> p = Point(1)
>>> p, p == Point(1, 0), replace(p, y=2)
(Point(x=1, y=0), True, Point(x=1, y=2))
>>> p.x = 3
Traceback (most recent call last):
...
cgtutor.records.FrozenRecordError: cannot assign to field 'x' of a Point (records are immutable)
"""

from __future__ import annotations

from typing import Any, ClassVar, TypeVar, dataclass_transform

R = TypeVar("R", bound="Record")

_MUTABLE_DEFAULTS = (list, dict, set, bytearray)
#: Where a record keeps its hash once computed (not a field: a name no field may take).
_HASH = "_record_hash"


class FrozenRecordError(AttributeError):
    """Assignment to a field of a :class:`Record`."""


def _is_classvar(annotation: object) -> bool:
    text = annotation if isinstance(annotation, str) else getattr(annotation, "__name__", "")
    return isinstance(text, str) and text.split("[", 1)[0] in ("ClassVar", "typing.ClassVar")


@dataclass_transform(frozen_default=True)
class Record:
    """Base class of an immutable record; see the module docstring."""

    __slots__ = ()
    #: The fields in order, those without a default, and whether ``__post_init__`` exists.
    _fields: ClassVar[tuple[str, ...]] = ()
    _field_set: ClassVar[frozenset[str]] = frozenset()
    _required: ClassVar[frozenset[str]] = frozenset()
    _has_post_init: ClassVar[bool] = False

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        own = cls.__dict__.get("__annotations__", {})
        fields = list(cls._fields)
        fields += [n for n, a in own.items() if not _is_classvar(a) and n not in fields]
        seen_default = False
        for name in fields:
            has_default = hasattr(cls, name)
            if has_default and isinstance(getattr(cls, name), _MUTABLE_DEFAULTS):
                raise TypeError(f"{cls.__name__}.{name}: a mutable default is shared; use None")
            if seen_default and not has_default:
                raise TypeError(
                    f"{cls.__name__}: field {name!r} has no default, an earlier one has"
                )
            seen_default = seen_default or has_default
        if _HASH in fields:
            raise TypeError(f"{cls.__name__}: {_HASH!r} is reserved")
        cls._fields = tuple(fields)
        cls._field_set = frozenset(fields)
        cls._required = frozenset(n for n in fields if not hasattr(cls, n))
        cls._has_post_init = hasattr(cls, "__post_init__")

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        fields = self._fields
        if len(args) > len(fields):
            raise TypeError(
                f"{type(self).__name__}() takes {len(fields)} arguments, {len(args)} were given"
            )
        values = self.__dict__
        values.update(zip(fields, args))
        if kwargs:
            for name in kwargs:
                if name not in self._field_set:
                    raise TypeError(f"{type(self).__name__}() has no field {name!r}")
                if name in values:
                    raise TypeError(f"{type(self).__name__}() got two values for {name!r}")
            values.update(kwargs)
        if len(values) < len(fields):
            missing = [n for n in fields if n in self._required and n not in values]
            if missing:
                raise TypeError(f"{type(self).__name__}() is missing {', '.join(missing)}")
        if self._has_post_init:
            self.__post_init__()  # type: ignore[attr-defined]

    def _values(self) -> tuple[Any, ...]:
        return tuple([getattr(self, n) for n in self._fields])

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        return self._values() == other._values()

    def __hash__(self) -> int:
        # kept after the first time (a record is immutable, and one such as a lighting scene
        # keys caches on every call: its hash of many Fractions was much of their cost); not
        # pickled, since str hashes differ between processes (see __getstate__)
        d = self.__dict__
        h = d.get(_HASH)
        if h is None:
            h = d[_HASH] = hash(self._values())
        return h

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state.pop(_HASH, None)
        return state

    def __repr__(self) -> str:
        inner = ", ".join(f"{n}={getattr(self, n)!r}" for n in self._fields)
        return f"{type(self).__qualname__}({inner})"

    def __setattr__(self, name: str, value: Any) -> None:
        raise FrozenRecordError(
            f"cannot assign to field {name!r} of a {type(self).__name__} (records are immutable)"
        )

    def __delattr__(self, name: str) -> None:
        raise FrozenRecordError(
            f"cannot delete field {name!r} of a {type(self).__name__} (records are immutable)"
        )


def replace(record: R, **changes: Any) -> R:
    """A copy of ``record`` with ``changes`` (``__post_init__`` runs again, as for
    :func:`dataclasses.replace`)."""
    unknown = set(changes) - record._field_set
    if unknown:
        raise TypeError(f"{type(record).__name__} has no field {', '.join(sorted(unknown))}")
    values = {n: getattr(record, n) for n in record._fields}
    values.update(changes)
    return type(record)(**values)


def as_dict(record: Record) -> dict[str, Any]:
    """The fields and their values, in order."""
    return {n: getattr(record, n) for n in record._fields}
