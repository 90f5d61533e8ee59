"""The machine units' fast paths (issue 16, speed) keep every event and every time.

The PVM's common case (access = cycle, no refresh) runs in its own loop with the
bookkeeping inlined, and the units compute the time after a timeout instead of
reading ``env.now``.  These tests pin the event count and the per-ray times of
small frames worked out by hand, and compare the PVM's common loop with its
general one on configurations where both apply.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from dse.api import ray_stream, resolve_geometry
from dse.config import load_machine
from dse.machine import machine_timing
from dse.machine.assemble import run_event
from dse.tiers.event import collect
from dse.machine.pvm import Pvm

MODELS = Path(__file__).resolve().parents[2] / "models"


def _inputs(model: str = "akashi92.yaml", **over):
    cfg = load_machine(MODELS / model, list(over.items()))
    return machine_timing(cfg), ray_stream(cfg, resolve_geometry(cfg, None))


def _everything(run) -> dict:
    """Every unit's counters, every FIFO's sums and maxima, and the per-ray log."""
    units = {name: [{k: v for k, v in vars(u).items() if isinstance(v, (int, type(None)))}
                    for u in group] for name, group in run.all_units.items()}
    fifos = {nm: [(f.put_sum, f.get_sum, f.max_len) for f in fs]
             for nm, fs in run.all_fifos.items()}
    return {"units": units, "fifos": fifos, "dispatch": run.log.dispatch_ps,
            "sent": run.log.sent_ps, "done": run.units[-1].done_ps,
            "ends": run.ends_ps, "events": run.events}


# By hand, akashi92 with n = 64 (64 nodes: one memory cycle per ray; 6 VCP levels):
# a ray's span set-up 100 ns at a row's start, test + set-up 50 ns in the RDP, 100 ns
# in the PVM, 35 ns LUT, 6 x 80 = 480 ns VCP, 50 ns SP.  Events: 6 process starts,
# the SCU's frame start and end (2), per ray 14 (RDP: set-up timeout and put; PVM:
# get, timeout, put; LUT: get, timeout, put; VCP: get, timeout, delay-line timeout,
# put; SP: get, timeout), one span set-up timeout per row, the RDP's scan_end and
# end (2), the PVM's end (1), the SP's stored and end (2).

def test_one_pixel_frame_worked_by_hand():
    run = run_event(*_inputs(**{"volume.n": 64, "screen.width": 1, "screen.height": 1}))
    got = _everything(run)
    assert got["dispatch"] == [100_000]                 # after the row's span set-up
    assert got["sent"] == [150_000]                     # + test and set-up
    assert got["done"] == [150_000 + 100_000 + 35_000 + 480_000 + 50_000]
    assert got["events"] == 6 + 2 + 14 * 1 + 1 + 2 + 1 + 2
    assert collect(run).frame_time_ps == 815_000


def test_two_by_two_frame_worked_by_hand():
    run = run_event(*_inputs(**{"volume.n": 64, "screen.width": 2, "screen.height": 2}))
    got = _everything(run)
    # Row 0: span set-up, two rays 50 ns apart; row 1 after its own span set-up.
    assert got["dispatch"] == [100_000, 150_000, 300_000, 350_000]
    assert got["sent"] == [150_000, 200_000, 350_000, 400_000]
    # The PVM is the bottleneck once it has rays: one ray out every 100 ns.
    assert got["done"] == [815_000, 915_000, 1_015_000, 1_115_000]
    assert got["events"] == 6 + 2 + 14 * 4 + 2 + 2 + 1 + 2
    # Each unit busy for its interval per ray (the RDP also for the 2 span set-ups).
    busy = {n: u[0]["busy_ps"] for n, u in got["units"].items()}
    assert busy == {"rdp": 4 * 50_000 + 2 * 100_000, "pvm": 4 * 100_000, "lut": 4 * 35_000,
                    "vcp": 4 * 80_000, "sp": 4 * 50_000}
    # Four rays fit every FIFO (depth 4): nobody waits for room downstream.
    assert {n: u[0]["blocked_ps"] for n, u in got["units"].items()} == dict.fromkeys(busy, 0)
    # Time rays spent in each FIFO (sum of leave - enter): rays 1 and 3 wait 50 ns for
    # the PVM (sent at 200 and 400 ns, taken at 250 and 450); downstream nobody waits.
    waits = {nm: f[0][1] - f[0][0] for nm, f in got["fifos"].items()}
    assert waits == {"rdp->pvm": 100_000, "pvm->lut": 0, "lut->vcp": 0, "vcp->sp": 0}


@pytest.mark.parametrize("model,over", [
    ("akashi92.yaml", {"screen.width": 48, "screen.height": 48}),
    ("akashi92.yaml", {"screen.width": 40, "screen.height": 40, "fifo.pvm_lut": 1,
                       "vcp.node_latency_ns": 250}),           # the PVM blocked downstream
    ("akashi92.yaml", {"screen.width": 40, "screen.height": 40, "volume.n": 128,
                       "vmu.nodes": 32}),                       # folded nodes: 4 cycles a ray
    ("akashi92-2pvm.yaml", {"screen.width": 40, "screen.height": 40}),
    ("akashi92.yaml", {"screen.width": 32, "screen.height": 32, "run.frames": 3,
                       "host.reload_per_frame": True, "volume.n": 64,
                       "host.link_mb_per_s": 1000}),           # read_done signals
])
def test_pvm_common_loop_equals_its_general_loop(monkeypatch, model, over):
    timing, stream = _inputs(model, **over)
    assert timing.pvm_offset_ps == 0 and not timing.refresh_on
    plain_runs = []
    real_plain = Pvm._run_plain

    def counting_plain(self):
        plain_runs.append(self)
        return real_plain(self)

    monkeypatch.setattr(Pvm, "_run_plain", counting_plain)
    fast = _everything(run_event(timing, stream))
    assert plain_runs, "the common loop was not used"
    monkeypatch.setattr(Pvm, "run", lambda self: self._run_general())
    general = _everything(run_event(timing, stream))
    assert fast == general
