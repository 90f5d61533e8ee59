"""SimPy's two helper functions (``simpy.util``), on the dse.sim kernel."""

from __future__ import annotations

from typing import Generator

from .core import Environment
from .events import Event, Process

__all__ = ["start_delayed", "subscribe_at"]


def start_delayed(env: Environment, generator: Generator, delay: int) -> Process:
    """A process that starts a process for *generator* after *delay* (> 0);
    its value is that process.  ValueError if ``delay <= 0``."""
    if delay <= 0:
        raise ValueError(f"delay(={delay}) must be > 0.")

    def starter():
        yield env.timeout(delay)
        return env.process(generator)

    return env.process(starter())


def subscribe_at(event: Event) -> None:
    """Interrupt the active process with ``(event, value)`` when *event* is
    processed (if the process is alive then).  RuntimeError if *event*
    has already been processed."""
    env = event.env
    subscriber = env.active_process
    if subscriber is None:
        raise RuntimeError("subscribe_at() must be called from a process")

    def signaller(signaller: Event, receiver: Process):
        result = yield signaller
        if receiver.is_alive:
            receiver.interrupt((signaller, result))

    if event.callbacks is not None:
        env.process(signaller(event, subscriber))
    else:
        raise RuntimeError(f"{event} has already terminated.")
