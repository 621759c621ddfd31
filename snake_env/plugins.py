"""Looking up plugin classes (shape families, tasks) by registered name or import path.

Both registries (:data:`snake_env.shapes.FAMILIES`, :data:`snake_env.tasks.TASKS`) accept
``"package.module:ClassName"`` besides a registered name, the convention of Gymnasium's
``"module:Id"``: the class is imported where the env is built, so it also works in
``SubprocVecEnv`` workers that never ran the code registering it.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping, Sequence
from typing import TypeVar

T = TypeVar("T", bound=type)


def lookup(spec: str, registry: Mapping[str, T], base: type, what: str) -> T:
    """The class named ``spec`` in ``registry``, or imported from ``"module:ClassName"``.

    Args:
        spec: a registered name or ``"package.module:ClassName"`` (dots after the colon reach
            nested attributes).
        registry: name -> class.
        base: the class it must subclass.
        what: the argument's name, for the error (``"shape"``, ``"task"``).

    Raises:
        ValueError: one line naming what was not found and what is available.
    """
    if not isinstance(spec, str):
        raise ValueError(f"{what} must be a string, got {type(spec).__name__}")
    if ":" not in spec:
        try:
            return registry[spec]
        except KeyError:
            raise ValueError(
                f"unknown {what} {spec!r}; choose from {sorted(registry)} "
                "or give an import path 'package.module:ClassName'"
            ) from None
    module_name, _, attr = spec.partition(":")
    try:
        obj: object = importlib.import_module(module_name)
    except ImportError as err:
        raise ValueError(f"{what} {spec!r}: cannot import {module_name!r} ({err})") from None
    for part in attr.split("."):
        obj = getattr(obj, part, None)
    if not (isinstance(obj, type) and issubclass(obj, base)):
        raise ValueError(f"{what} {spec!r}: {attr!r} is not a {base.__name__} subclass")
    return obj  # type: ignore[return-value]


def check_plugin(cls: object, base: type, registry: Mapping[str, type], overwrite: bool) -> str:
    """Validate ``cls`` for registration in ``registry``; return its ``name``.

    Raises:
        TypeError: ``cls`` is not a subclass of ``base``.
        ValueError: the name is empty or contains ':', or is taken (without ``overwrite``).
    """
    if not (isinstance(cls, type) and issubclass(cls, base)):
        raise TypeError(f"expected a {base.__name__} subclass, got {cls!r}")
    name = getattr(cls, "name", "")
    if not isinstance(name, str) or not name or ":" in name:
        raise ValueError(f"{cls.__qualname__}.name must be a non-empty string without ':'")
    known = registry.get(name)
    if known is not None and known is not cls and not overwrite:
        raise ValueError(
            f"{base.__name__} {name!r} is already registered "
            f"({known.__module__}.{known.__qualname__}); pass overwrite=True to replace it"
        )
    return name


class LiveNames(Sequence):
    """A read-only, tuple-like view of names that follows a registry as it grows.

    Args:
        names: returns the current names, in order.
    """

    def __init__(self, names: Callable[[], tuple[str, ...]]) -> None:
        self._names = names

    def __getitem__(self, index):  # type: ignore[override]
        return self._names()[index]

    def __len__(self) -> int:
        return len(self._names())

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Sequence) or isinstance(other, str):
            return NotImplemented
        return self._names() == tuple(other)

    def __hash__(self) -> int:
        return hash(self._names())

    def __repr__(self) -> str:
        return repr(self._names())
