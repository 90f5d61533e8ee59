"""Part files with round numbers (not shipped), and a small machine built of them."""

from __future__ import annotations

import textwrap

import pytest

#: A 1024-word x 8-bit SRAM: 100 ns, 0.5 W cycling, 0.01 W standing by, $10 (2000).
SRAM = """
schema_version: 1
name: {name}
kind: {kind}
capacity_bits: 8192
width_bits: 8
cycle_ns: {cycle}
active_power_w: 0.5
standby_power_w: 0.01
price_usd: 10.0
year: 2000
sources:
  capacity_bits: "assumption: a round number for a test"
  width_bits: "assumption: a round number for a test"
  cycle_ns: "assumption: a round number for a test"
  active_power_w: "assumption: a round number for a test"
  standby_power_w: "assumption: a round number for a test"
  price_usd: "assumption: a round number for a test"
"""
#: An FPGA of 1000 LUTs and flip-flops, 10 block RAMs and DSPs, 2 W typical, $100 (2010).
FPGA = """
schema_version: 1
name: {name}
kind: fpga
luts: 1000
ffs: 1000
brams: 10
dsps: 10
static_power_w: 0.1
typical_power_w: 2.0
price_usd: 100.0
year: 2010
sources:
  luts: "assumption: test"
  ffs: "assumption: test"
  brams: "assumption: test"
  dsps: "assumption: test"
  static_power_w: "assumption: test"
  typical_power_w: "assumption: test"
  price_usd: "assumption: test"
"""


@pytest.fixture
def sram_text():
    """:data:`SRAM`, the round-number SRAM part's text ({name}, {kind}, {cycle} to fill)."""
    return SRAM


@pytest.fixture
def parts(tmp_path):
    """{name: path} of four part files in tmp_path/parts: ``sram100`` (as :data:`SRAM`),
    ``sram50`` (its 50 ns twin), ``dram100`` (the same figures as a DRAM) and ``fpga``."""
    folder = tmp_path / "parts"
    folder.mkdir()
    out = {}
    for name, text in (("sram100", SRAM.format(name="sram100", kind="sram", cycle=100)),
                       ("sram50", SRAM.format(name="sram50", kind="sram", cycle=50)),
                       ("dram100", SRAM.format(name="dram100", kind="dram", cycle=100)),
                       ("fpga", FPGA.format(name="fpga"))):
        path = folder / f"{name}.yaml"
        path.write_text(textwrap.dedent(text))
        out[name] = path
    return out


@pytest.fixture
def small_machine(tmp_path, parts):
    """``small_machine(**sections)``: a machine file of n = 16 on a 16 x 16 screen, culling
    off (every one of the 256 pixels a ray), 100 ns memory on ``parts/sram100.yaml``
    (relative to the machine file), with extra YAML ``sections`` text; returns its path."""
    def make(extra: str = "", name: str = "m"):
        text = textwrap.dedent(f"""\
            schema_version: 1
            name: {name}
            volume: {{n: 16}}
            screen: {{width: 16, height: 16}}
            rdp: {{culling: false}}
            """) + textwrap.dedent(extra)
        if "memory:" not in text:
            text += "memory: {cycle_ns: 100, part: parts/sram100.yaml}\n"
        path = tmp_path / f"{name}.yaml"
        path.write_text(text)
        return path
    return make
