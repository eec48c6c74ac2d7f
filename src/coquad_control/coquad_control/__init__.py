"""Central Tracking-LQR and PD controllers and the eq. 17 allocator."""

from coquad_control import registry


def __getattr__(name: str):
    """``CONTROLLERS``: the control laws the controller node offers (parameter
    ``controller``, the launcher's ``--controller``), read from ``registry`` when asked, so a
    law registered since is in it; listing them loads no design library."""
    if name == "CONTROLLERS":
        return registry.names()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
