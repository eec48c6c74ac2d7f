"""The controller's side of the step protocol (docs/interfaces.md, "The step protocol"). Pure.

State k is controlled with the reference computed from state k-1 (guidance stays off the
critical path, and lockstep runs stay deterministic). ``ReferenceMatcher`` pairs each state
with its reference:

* the reference of step k-1 is stored: use it;
* step 0: ``None`` (there is no state before it; the controller commands zero thrust and
  the vehicle stays on the ground), even if reference 0 is already here: it was computed
  from state 0 itself, and using it would depend on which message won the race;
* reference k-1 was lost but a newer one is here: use the newest;
* otherwise, in lockstep (``wait``), the state waits (``pending``) until a reference of step
  >= k-1 arrives (``add_reference`` returns the pair) or the caller gives up (``time_out``:
  the newest). After a time-out the reference source counts as *lost*: the next states take
  the newest reference at once (``None`` if there never was one: zero thrust), so a dead or
  absent guidance costs one time-out, not one per step, until a reference arrives;
* in real time (``wait`` false) the state never waits: it takes the newest reference at once
  (``None`` if there never was one), counted in ``stale``. Guidance then stays off the
  critical path in real time too: a reference a period late costs the step a reference one
  period older, not its command a period late (a missed period).
Nothing here depends on discovery (who publishes what), which lags: lockstep runs stay
bit-identical.

Only one state waits at a time: a newer state overtakes it, and the caller first calls
``time_out`` for the waiting one (the controller node does, as its timer would).
"""

from __future__ import annotations

from typing import Any

#: references kept by step (a few periods of jitter)
BUFFER_SIZE = 32


class ReferenceMatcher:
    """Pairs states with references by step (see module). States and references are opaque to
    it (the controller node passes messages and lists of floats)."""

    def __init__(self, buffer_size: int = BUFFER_SIZE, wait: bool = True) -> None:
        self._size = buffer_size
        self.wait = wait               # lockstep: a state waits for its reference
        self._refs: dict[int, Any] = {}
        self.newest: Any = None        # newest reference received, or None
        self.newest_step = -1
        self.pending: Any = None       # the state waiting for its reference, or None
        self.pending_step = -1
        self.timeouts = 0              # states given up on (``time_out`` with one pending)
        self.lost = False              # timed out, and no reference since
        self.stale = 0                 # real time: states controlled without their k-1

    def add_reference(self, step: int, ref: Any) -> tuple[Any, Any] | None:
        """Store the reference of ``step``; return ``(state, ref)`` if it releases the pending
        state (its own reference k-1 if stored by now, else this newer one), else None."""
        refs = self._refs
        refs[step] = ref
        if len(refs) > self._size:
            del refs[min(refs)]
        self.newest, self.newest_step = ref, step
        self.lost = False
        state = self.pending
        if state is not None and step >= self.pending_step - 1:
            self.pending = None
            return state, refs.get(self.pending_step - 1, ref)
        return None

    def add_state(self, step: int, state: Any) -> tuple[Any, Any] | None:
        """``(state, ref)`` to control now (``ref`` None: no reference yet), or None: the state
        is pending. Call ``time_out`` first if a state is pending."""
        if self.pending is not None:
            raise RuntimeError("a state is pending: call time_out() before add_state()")
        if step == 0:
            return state, None
        ref = self._refs.get(step - 1)
        if ref is not None:
            return state, ref
        if self.lost:
            return state, self.newest      # the source is gone: the newest, or None
        if self.newest is not None and self.newest_step >= step - 1:
            return state, self.newest      # k-1 was lost; the newest is newer
        if not self.wait:
            self.stale += 1
            return state, self.newest      # real time: the newest, now
        self.pending, self.pending_step = state, step
        return None

    def time_out(self) -> tuple[Any, Any] | None:
        """Stop waiting: ``(pending state, newest reference)``, counted, or None if no state
        is pending."""
        state = self.pending
        if state is None:
            return None
        self.pending = None
        self.timeouts += 1
        self.lost = True
        return state, self.newest
