"""The register-transfer twin of the machine, in Amaranth HDL (``docs/rtl.md``).

One module per unit, mirroring ``dse/machine/``: ``rdp`` (fixed-point ray set-up and box
test, pipelined, ahead of a sequencer that spends the config's clocks), ``pvm`` (VMU nodes
with X/Y/Z plane banks), ``lut`` (c/alpha tables with Delta-d banks), ``vcp`` (the
binary compositing tree), ``sp`` (the screen memory), joined by valid/ready streams
through ``fifo`` on one clock in ``top`` (``layouts``: the streams' payloads; ``hold``:
the one-ray hold of the PVM and the LUT, with wait states; ``pace``: the interval gate and
delay registers of the LUT and the VCP; ``counters``: the units' busy, starved and
blocked clocks and the FIFOs' occupancy).  ``clocks`` turns the config's unit times into
clocks of ``rtl.clock_ns`` (refusing what is not whole or below the structure's minimum);
``params`` turns a machine config, scene and volume into the integers the hardware holds;
``sim`` runs one frame in Amaranth's simulator and reads the counters; ``model`` runs the
event model of the same config in the twin's clock; ``regimes`` the committed regimes;
``synth`` runs Yosys and nextpnr; ``fit`` fits the measured resources to the cost laws;
``run`` is ``dse rtl`` as a library call (:func:`dse.rtl.run.run_twin`).  Amaranth is an
optional extra: ``pip install -e '.[rtl]'``; :func:`require_amaranth` says so when it is
missing.  Importing this package does not import Amaranth.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["require_amaranth", "INSTALL_HINT", "SCENES_DIR"]

def _scenes_dir() -> Path:
    """The shipped scenes' folder (a checkout's models/scenes or the wheel's copy)."""
    from ..io.shipped import models_dir
    return models_dir() / "scenes"


#: The scenes shipped with the project (the twin's default: rtl-blobs.yaml).
SCENES_DIR = _scenes_dir()

#: The command that installs the twin's tools (Amaranth, Yosys and nextpnr for WebAssembly).
INSTALL_HINT = "pip install -e '.[rtl]'"


def require_amaranth() -> None:
    """Raise InputError (exit 2) naming the install command (:data:`INSTALL_HINT`) when
    Amaranth or its Verilog back end cannot be imported; None otherwise."""
    from ..errors import InputError
    try:
        import amaranth  # noqa: F401
        from amaranth.back import verilog  # noqa: F401
    except ImportError as e:
        raise InputError(f"needs Amaranth HDL ({e})", source="dse rtl",
                         fix=f"install the extra: {INSTALL_HINT}") from None
