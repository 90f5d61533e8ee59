"""The kernel's exceptions: SimPy's ``Interrupt``, ``EmptySchedule`` and
``StopSimulation``, with SimPy's messages and ``str()``."""

from __future__ import annotations

from typing import Any

__all__ = ["Interrupt", "EmptySchedule", "StopSimulation"]


class Interrupt(Exception):
    """Thrown into a process by :meth:`Process.interrupt <dse.sim.events.Process.interrupt>`.

    ``Interrupt(cause)`` keeps *cause* (any object, None by default) as
    :attr:`cause`; ``str()`` is ``"Interrupt(<repr of cause>)"``, as in SimPy.
    """

    def __init__(self, cause: Any = None) -> None:
        super().__init__(cause)

    def __str__(self) -> str:
        return f"{self.__class__.__name__}({self.cause!r})"

    @property
    def cause(self) -> Any:
        """The value given to :meth:`Process.interrupt`."""
        return self.args[0]


class EmptySchedule(Exception):
    """Raised by :meth:`Environment.step <dse.sim.core.Environment.step>` when
    no event is scheduled."""


class StopSimulation(Exception):
    """Raised inside the event loop to end :meth:`Environment.run`; its
    ``args[0]`` is the value ``run()`` returns."""

    @classmethod
    def callback(cls, event: Any) -> None:
        """The callback ``run(until=event)`` puts on *event*: raise
        StopSimulation with the event's value if it succeeded, else the
        event's exception."""
        if event._ok:
            raise cls(event._value)
        raise event._value
