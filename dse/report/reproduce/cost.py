"""The reproduction's "What the machine would cost": chips, watts, joules a frame, price.

:func:`compute_cost` (a step of :data:`dse.report.reproduce.run.STEPS`, key ``cost``)
times the paper's machine at n = 128, 256 and 512 on the standard view with parts of its
time and of today (the triplicated memory on SRAM, the skewed memory on one copy, the
page-mode DRAM of ``models/akashi92-dram.yaml``), and a front of frame time against
price at n = 512 over three SRAMs (each at its own cycle) and three node counts, all with
the twin's ECP5 for the logic.  Every figure is the result's (:mod:`dse.cost`; the rules
in docs/cost.md).  :func:`cost_section` writes the section from that data only."""

from __future__ import annotations

from ..document import Document
from ..figures import cost_figure
from .sections import fmt_ms

__all__ = ["compute_cost", "cost_section", "DESIGNS", "FRONT_PARTS", "FRONT_NODES"]

#: (label, machine keys) of each design in the table, costed at every n of SIZES.
DESIGNS = (
    ("triplicated SRAM, 1991 (HM628128-10)", {"memory__part": "hm628128-10"}),
    ("triplicated SRAM, today (IS61WV12816DBLL-10) + ECP5 logic",
     {"memory__part": "is61wv12816dbll-10", "logic__part": "lfe5u-85f"}),
    ("skewed, one copy, 1991 SRAM (HM628128-10)",
     {"memory__part": "hm628128-10", "memory__organisation": "skewed", "memory__copies": 1}),
    ("skewed, one copy, today's SRAM + ECP5 logic and shifters",
     {"memory__part": "is61wv12816dbll-10", "logic__part": "lfe5u-85f",
      "memory__organisation": "skewed", "memory__copies": 1}),
    ("page-mode DRAM, 1990 (TMS44C256-10)",
     {"memory__part": "tms44c256-10", "memory__kind": "page_dram", "memory__cycle_ns": 190,
      "memory__access_ns": 100, "memory__page_hit_ns": 55}),
    ("page-mode DRAM, today (DDR4 MT40A512M16) + ECP5 logic",
     {"memory__part": "mt40a512m16-075e", "logic__part": "lfe5u-85f",
      "memory__kind": "page_dram", "memory__cycle_ns": 190, "memory__access_ns": 100,
      "memory__page_hit_ns": 55}),
)
SIZES = (128, 256, 512)
#: (part, its cycle in ns) of the front's SRAMs, and the front's node counts (n = 512).
FRONT_PARTS = (("hm628128-10", 100.0), ("lh52256c-70", 70.0), ("is61wv12816dbll-10", 10.0))
FRONT_NODES = (512, 128, 32)
_KEEP = ("frame_time_s", "bottleneck", "memory_reads", "energy_j", "power_w")


def _point(cfg) -> dict:
    """The cost fields of ``cfg`` on the standard view (the cheapest exact tier)."""
    from ...api import simulate
    from ...cost.rules import shifter_luts
    j = simulate(cfg, fidelity="auto").to_json()
    out = {k: j[k] for k in _KEEP}
    out.update({k: j["cost"][k] for k in ("memory_chips", "logic_devices", "price_usd",
                                          "price_year", "memory_banks")})
    out["tier"] = j["fidelity"]
    out["shifter_luts"] = shifter_luts(cfg)
    return out


def compute_cost(base, variant, say) -> dict:
    """``{"table": [...], "front": [...]}``: each design of :data:`DESIGNS` at each n of
    SIZES, and the front's points (see the module docstring)."""
    table, front = [], []
    for label, keys in DESIGNS:
        for n in SIZES:
            say(f"what it costs: {label}, n = {n} ...")
            table.append({"design": label, "n": n, **_point(variant(volume__n=n, **keys))})
    for part, cycle in FRONT_PARTS:
        for nodes in FRONT_NODES:
            say(f"what it costs: front, {part}, {nodes} nodes ...")
            cfg = variant(volume__n=512, memory__part=part, memory__cycle_ns=cycle,
                          logic__part="lfe5u-85f")
            cfg = cfg.model_copy(update={"vmu": cfg.vmu.model_copy(update={"nodes": nodes})})
            front.append({"part": part, "cycle_ns": cycle, "nodes": nodes, **_point(cfg)})
    return {"table": table, "front": front}


def _money(v) -> str:
    """A price in whole dollars, or a dash."""
    return "-" if v is None else f"${v:,.0f}"


def cost_section(doc: Document, r: dict, fmt: str) -> None:
    """The section: the table of designs by n, the rules in a paragraph, the front."""
    data = r.get("cost")
    if not data:
        return
    doc.h2("What the machine would cost")
    doc.p("The paper's machine on the standard view (culling on), built of real chips: every "
          "bank of every copy is ceil(voxel bits / pins) chips side by side times "
          "ceil(voxels in the bank / words a chip) rows; energy a frame is the bank reads x "
          "the chips a read x the chip's active power x its cycle, plus every chip's standby "
          "power and every FPGA's typical power over the frame; price is chips and FPGAs at "
          "their part files' prices (docs/cost.md works each rule by hand; each part's "
          "figures name their data sheet or say they are assumptions). The logic is costed "
          "only on the ECP5 the register-transfer twin targets (its fitted resources, the "
          "largest ratio to the device's rounded up); the paper's own boards are not. The "
          "triplicated memory's nodes cycle in lockstep, every plane of every ray; the skewed "
          "memory's and page-mode DRAM's models read only the voxels stored in front of the "
          "eye, ray by ray, so they count fewer reads for the same view.")
    doc.table(("design", "n", "chips", "FPGAs", "W", "mJ/frame", "price", "frame"),
              [(x["design"], str(x["n"]), f"{x['memory_chips']:,}",
                "-" if x["logic_devices"] is None else str(x["logic_devices"]),
                f"{x['power_w']:.1f}", f"{x['energy_j'] * 1e3:.2f}",
                f"{_money(x['price_usd'])} ({x['price_year']})", fmt_ms(x["frame_time_s"]))
               for x in data["table"]],
              align=("l", "r", "r", "r", "r", "r", "r", "r"))
    by = {(x["design"], x["n"]): x for x in data["table"]}
    tri, skew = DESIGNS[0][0], DESIGNS[2][0]
    n = max(x["n"] for x in data["table"])
    if (tri, n) in by and (skew, n) in by:
        t, s = by[(tri, n)], by[(skew, n)]
        doc.p(f"At n = {n} the triplicated memory is {t['memory_chips']:,} chips in "
              f"{t['memory_banks']:,} banks; the skewed memory keeps one copy, "
              f"{s['memory_chips']:,} chips, and pays with its barrel shifters, "
              f"{s['shifter_luts']:,} LUTs (voxel bits x modules x ceil(log2 modules), "
              "costed with the logic where the logic is on ECP5s; docs/cost.md), and with "
              f"bank conflicts on oblique rays: {fmt_ms(s['frame_time_s'])} a frame against "
              f"{fmt_ms(t['frame_time_s'])}.")
    pts = data["front"]
    times = [p["frame_time_s"] * 1e3 for p in pts]
    doc.figure(cost_figure(
        times, {"price_usd": [p["price_usd"] for p in pts]}, {"price_usd": "price (US$)"},
        [p["bottleneck"] for p in pts], "cost-front",
        "Frame time against price at n = 512: three SRAMs, each at its own cycle "
        "(100, 70 and 10 ns), on 512, 128 and 32 nodes, the logic on ECP5s; circled: the "
        "Pareto front.", fmt))
