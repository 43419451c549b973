"""The registry of optimisation objectives by name, without OMPL: what ``plan(objective=...)``
and ``--objective`` accept is known before OMPL is imported (a :class:`PlanRequest` is plain
data); the factories themselves are OMPL's side (:mod:`garsa_ompl.base.objectives`)."""

from __future__ import annotations

from typing import Any, Protocol

from ..errors import ParameterError

#: Default weight of length against narrowness (per metre): 10 m of extra length cost as much
#: as one metre where c = xi * 10**-0.1 = 0.79 xi.
DEFAULT_LENGTH_WEIGHT = 0.1
#: The objectives every installation has (their factories come with base.objectives).
BUILT_IN = ("dwc", "length")


class ObjectiveFactory(Protocol):
    """Makes an ``ob.OptimizationObjective`` for space information ``si`` over ``field``:
    ``xi`` (m), ``length_weight`` (per m), ``unit`` (metres per state coordinate); ``extra``
    holds ``discount`` and ``clearance`` per field node, which a factory may ignore."""

    def __call__(self, si: Any, field: Any, xi: float, length_weight: float,
                 unit: float, **extra: Any) -> Any: ...


#: name -> factory; the built-in names are there from the start, their factories set when
#: base.objectives is imported
_OBJECTIVES: dict[str, ObjectiveFactory | None] = dict.fromkeys(BUILT_IN)


def register_objective(name: str, factory: ObjectiveFactory, *,
                       replace: bool = False) -> None:
    """Make ``factory`` the objective ``name`` of ``plan(objective=name)`` and
    ``--objective name``; an existing name is refused unless ``replace``."""
    if not isinstance(name, str) or not name.isidentifier():
        raise ParameterError(f"an objective's name must be an identifier, got {name!r}")
    if not callable(factory):
        raise ParameterError(f"objective {name!r}: the factory must be callable")
    if name in _OBJECTIVES and not replace:
        raise ParameterError(f"objective {name!r} is registered already (replace=True)")
    _OBJECTIVES[name] = factory


def unregister_objective(name: str) -> None:
    """Forget objective ``name`` (the built-in "dwc" and "length" stay)."""
    if name in BUILT_IN:
        raise ParameterError(f"objective {name!r} is built in")
    _OBJECTIVES.pop(name, None)


def objective_names() -> tuple[str, ...]:
    """The registered objectives' names, the built-in ones first."""
    return tuple(_OBJECTIVES)


def check_objective(name: object) -> str:
    """``name`` if an objective is registered under it, else a ParameterError."""
    if not isinstance(name, str) or name not in _OBJECTIVES:
        raise ParameterError(f"unknown objective {name!r}; choose one of "
                             f"{', '.join(_OBJECTIVES)}")
    return name


def set_factory(name: str, factory: ObjectiveFactory) -> None:
    """Set a built-in objective's factory (base.objectives does, on import)."""
    _OBJECTIVES[name] = factory


def factory_of(name: str) -> ObjectiveFactory:
    """The factory registered under ``name`` (checked; base.objectives, which asks, has set
    the built-in ones)."""
    factory = _OBJECTIVES[check_objective(name)]
    assert factory is not None, "base.objectives sets the built-in factories on import"
    return factory
