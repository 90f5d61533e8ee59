"""The system control unit: starts the frame, after loading the volume when asked.

With ``host.load_volume`` the SCU first sends the volume over the host link
(``memory.copies`` copies of n^3 voxels) and only then starts the RDP.
"""

from __future__ import annotations

__all__ = ["Scu"]


class Scu:
    """Frame start (and optional volume load)."""

    name = "scu"

    def __init__(self, env, load_ps: int) -> None:
        self.env = env
        self.load_ps = load_ps
        self.start = env.event()
        self.busy_ps = 0

    def run(self):
        if self.load_ps:
            yield self.env.timeout(self.load_ps)
            self.busy_ps = self.load_ps
        self.start.succeed()
