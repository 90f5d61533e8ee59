"""The interactive front in headless Chromium: hover, click and filter respond, no errors.

The page is a real ``dse report`` of a real ``dse optimize`` folder (a search on a
sweep's store), so both views are on it: the search's front and the sweep's.
"""

from __future__ import annotations

#: What the page does, step by step, as one JavaScript function returning a record.
STEPS = r"""
(() => {
  const out = {};
  const views = Array.from(document.querySelectorAll("div.iv-front"));
  out.views = views.length;
  const v = views[0];
  const dots = Array.from(v.querySelectorAll("svg circle.dot"));
  const front = Array.from(v.querySelectorAll("svg circle.dot.front"));
  out.dots = dots.length; out.front = front.length;
  out.rows = v.querySelectorAll("tbody tr").length;
  const tip = v.querySelector(".ivtip");
  const dot = front[0];
  dot.dispatchEvent(new MouseEvent("mouseenter", {bubbles: false}));
  out.tipShown = getComputedStyle(tip).display;
  out.tipText = tip.textContent;
  dot.dispatchEvent(new MouseEvent("mouseleave", {bubbles: false}));
  out.tipHidden = getComputedStyle(tip).display;
  dot.dispatchEvent(new MouseEvent("click", {bubbles: true}));
  const i = dot.getAttribute("data-i");
  const sel = v.querySelector("tbody tr.sel");
  out.selectedRow = sel ? sel.getAttribute("data-i") : null;
  out.selectedDot = i;
  // Clicking a row that is not selected selects its dot (and only it).
  const row = Array.from(v.querySelectorAll("tbody tr")).find(r => !r.classList.contains("sel"));
  if (row) { row.dispatchEvent(new MouseEvent("click", {bubbles: true}));
             const sd = v.querySelectorAll("svg circle.dot.sel");
             out.rowClickDot = sd.length;
             out.rowClickSame = sd.length === 1 && sd[0].getAttribute("data-i") ===
                                row.getAttribute("data-i"); }
  out.statusBefore = v.querySelector(".ivstatus").textContent;
  const limit = v.querySelector("input.ivlimit");
  limit.value = "0.01";
  limit.dispatchEvent(new Event("input"));
  out.statusAfter = v.querySelector(".ivstatus").textContent;
  const cb = v.querySelector("input.ivfeasible");
  out.hasFeasible = !!cb;
  out.feasibleAtFirst = cb ? cb.checked : null;
  if (cb) { cb.checked = false; cb.dispatchEvent(new Event("change")); }
  out.statusAll = v.querySelector(".ivstatus").textContent;
  return out;
})()
"""



def test_the_interactive_front_responds_to_hover_click_and_filter(tmp_path, write_search,
                                                                  small_search, chromium):
    # small_search: 12 evaluations of 24 designs, most of them meeting the constraint.
    from dse.optimize import run_search
    from dse.report.exploration.build import report_sweep
    run_search(write_search(tmp_path, small_search), tmp_path / "s", jobs=1, progress=False)
    report_sweep(tmp_path / "s", tmp_path / "r", timeline=False)
    page = tmp_path / "r" / "index.html"
    assert page.stat().st_size < 2 * 2 ** 20
    got = chromium.evaluate(page, STEPS)
    assert got["errors"] == []
    assert all(u.split(":", 1)[0] in ("file", "data") for u in got["requests"])
    s = got["value"]
    assert s["views"] == 2                      # the search's front and the sweep's
    assert s["dots"] == 12 and s["front"] >= 2 and s["rows"] == s["front"]
    assert s["tipShown"] == "block" and s["tipHidden"] == "none"
    assert s["tipText"].startswith("point ") and "vmu.nodes = " in s["tipText"]
    assert s["selectedRow"] == s["selectedDot"]
    # Limiting the first measure (the search's first objective) leaves fewer points.
    before = int(s["statusBefore"].split(" of ")[0])
    after = int(s["statusAfter"].split(" of ")[0])
    # At first only the designs meeting the search's constraint pass (history.json's count).
    import json
    hist = json.loads((tmp_path / "s" / "history.json").read_text())["workloads"][0]
    feasible = sum(e["feasible"] for e in hist["evaluations"])
    assert s["hasFeasible"] and s["feasibleAtFirst"] is True and 0 < feasible < 12
    assert before == feasible and after < before
    assert int(s["statusAll"].split(" of ")[0]) >= after
    assert s["rowClickDot"] == 1 and s["rowClickSame"]
