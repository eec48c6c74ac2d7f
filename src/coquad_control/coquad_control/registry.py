"""The control laws by name: the ``controller`` parameter and the launcher's ``--controller``.

Each entry names its factory (``law.LawFactory``) as ``"module:attribute"``, imported only
when that law is built, so that listing the names loads no design library. A new law is one
module with its factory and one line in ``LAWS``; ``register`` adds one at run time (in the
process that builds it: a test, the in-process runner). The controller node builds whatever
``controller`` names through ``build`` and is not changed for a new law.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from coquad_control.controller_core import ControllerConfig
    from coquad_control.law import ControlLaw, LawFactory
    from coquad_model.model import VehicleModel

#: name -> factory ("module:attribute"); the first is the default controller
LAWS: dict[str, str | LawFactory] = {
    "tlqr": "coquad_control.linear_laws:build_tlqr",     # Tracking LQR, eq. 34
    "pd": "coquad_control.linear_laws:build_pd",         # PD, eq. 22-24
}


def names() -> tuple[str, ...]:
    """The registered law names, the default first."""
    return tuple(LAWS)


def register(name: str, factory: str | LawFactory) -> None:
    """Add the law ``name`` (a factory, or its ``"module:attribute"``); refuses a taken name."""
    if not name or not name.isidentifier():
        raise ValueError(f"controller law name: must be an identifier, got {name!r}")
    if name in LAWS:
        raise ValueError(f"controller law {name!r} is registered already")
    LAWS[name] = factory


def unregister(name: str) -> None:
    """Remove a law added by ``register`` (tests)."""
    del LAWS[name]


def factory(name: str) -> LawFactory:
    """The factory of ``name``; ``ValueError`` naming the registered ones if unknown."""
    try:
        entry = LAWS[name]
    except KeyError:
        raise ValueError(f"controller: must be one of {names()}, got {name!r}") from None
    if isinstance(entry, str):
        module, _, attribute = entry.partition(":")
        entry = getattr(import_module(module), attribute)
    return entry


def build(model: VehicleModel, config: ControllerConfig) -> ControlLaw:
    """The law ``config.controller`` names, designed for ``model`` (or raise, see LawFactory)."""
    return factory(config.controller)(model, config)
