"""DRAM refresh of the VMU banks: when a ray's memory cycles end.

The rule (docs/machine-model.md, "Memory refresh"):

* refresh k (k = 1, 2, ...) is requested at k * interval - phase, counted from
  t = 0 (phase = 0 in a normal run; ``MachineTiming.refresh_phase_ps``);
* a requested refresh starts as soon as the banks are idle: it waits for the
  memory cycle in progress (a cycle is never cut), and keeps the banks busy
  for ``refresh_ps``;
* a memory cycle does not start while a refresh is requested or running; a
  refresh requested at the very instant a cycle would start goes first;
* a ray's memory cycles are issued back to back.

The banks belong to the PVM and nothing else sees them, so refreshes are
worked out lazily, when the PVM next needs the banks: a refresh that came due
while the PVM was idle simply took place then.  This costs no kernel events.
"""

from __future__ import annotations

__all__ = ["Banks"]


class Banks:
    """Refresh state of the banks: the next refresh not yet done, and when the banks free up."""

    __slots__ = ("cycle_ps", "interval_ps", "refresh_ps", "phase_ps", "next_k", "free_ps",
                 "refreshes", "stall_ps")

    def __init__(self, cycle_ps: int, interval_ps: int, refresh_ps: int,
                 phase_ps: int = 0) -> None:
        if interval_ps < refresh_ps + max(cycle_ps, 1):
            # The config refuses this (memory.refresh_interval_ns); a cycle must fit.
            raise ValueError("refresh interval shorter than one refresh plus one cycle")
        self.cycle_ps = cycle_ps
        self.interval_ps = interval_ps
        self.refresh_ps = refresh_ps
        self.phase_ps = phase_ps
        self.next_k = 1          # index of the next refresh not yet started
        self.free_ps = 0         # end of the last memory cycle or refresh
        self.refreshes = 0       # refreshes started so far
        self.stall_ps = 0        # time rays waited for a refresh

    def serve(self, start_ps: int, cycles: int, slot_ps: int | None = None) -> int:
        """End of ``cycles`` memory cycles asked for at ``start_ps`` (the PVM took a ray);
        ``slot_ps``: the length of each (default the memory cycle; page-mode DRAM: one
        slot holding the ray's whole burst)."""
        c = self.cycle_ps if slot_ps is None else slot_ps
        P, R, ph = self.interval_ps, self.refresh_ps, self.phase_ps
        if not cycles or not c:
            return start_ps        # no memory access: refresh is not in the way
        t = start_ps if start_ps > self.free_ps else self.free_ps
        left = cycles
        while True:
            due = self.next_k * P - ph
            if due <= t:
                # A refresh is due before the next cycle could start: it goes first.
                begin = due if due > self.free_ps else self.free_ps
                self.free_ps = begin + R
                self.next_k += 1
                self.refreshes += 1
                if P >= R:
                    # Later refreshes that came due while the banks were idle ran on
                    # schedule, [kP, kP + R), without touching each other: skip to the last.
                    last = (t + ph) // P
                    if last >= self.next_k and self.next_k * P - ph >= self.free_ps:
                        self.refreshes += last - self.next_k + 1
                        self.free_ps = last * P - ph + R
                        self.next_k = last + 1
                if self.free_ps > t:
                    self.stall_ps += self.free_ps - t
                    t = self.free_ps
                continue
            # Cycles that start before the next request: t, t + c, ... < due.
            fit = -(-(due - t) // c)
            if fit >= left:
                t += left * c
                self.free_ps = t
                return t
            t += fit * c
            left -= fit
            self.free_ps = t
