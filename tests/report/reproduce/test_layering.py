"""The reproduction's layers: the report reads the result dict, never the computation."""

import ast
import json
from pathlib import Path

import dse.report.reproduce.compose as report
import dse.report.reproduce.run as rep

PACKAGE = Path(rep.__file__).resolve().parents[2]        # dse/


def _imports(path: Path) -> set[str]:
    """Every module a file imports, resolved to dotted names below ``dse``."""
    pkg = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts[:-1])
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = pkg.split(".")[:len(pkg.split(".")) - (node.level - 1)] if node.level else []
            mod = ".".join(base + ([node.module] if node.module else []))
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names)
    return out


def test_no_report_module_imports_the_reproduce_computation():
    for path in sorted((PACKAGE / "report").rglob("*.py")):
        if path != PACKAGE / "report" / "reproduce" / "run.py":
            assert "dse.report.reproduce.run" not in _imports(path), path.name


def test_the_paper_constants_live_below_both():
    here = PACKAGE / "report" / "reproduce"
    assert "dse.report.reproduce.paper" in _imports(here / "compose.py")
    assert "dse.report.reproduce.paper" in _imports(here / "run.py")
    from dse.report.reproduce.paper import PAPER_FRAME_S
    assert PAPER_FRAME_S == 25e-3 and rep.CYCLES_NS[2] == 100


def test_the_papers_frame_time_and_pixel_count_are_written_once():
    """No module of the reports writes 25 ms or 250,000 pixels as a number of its own."""
    found = []
    for path in sorted((PACKAGE / "report").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            v = getattr(node, "value", None) if isinstance(node, ast.Constant) else None
            if (type(v) is float and v in (25e-3, 25.0)) or (type(v) is int and v == 250_000):
                found.append(str(path.relative_to(PACKAGE)))
    assert found == ["report/reproduce/paper.py"] * 2


def test_a_step_and_a_section_added_through_the_hooks_reach_the_report(monkeypatch):
    from dse.config.load import load_machine
    from dse.report.document import to_markdown
    seen = {}

    def step(base, variant, say):
        seen["n"] = variant(volume__n=64).volume.n
        return {"answer": base.volume.n}

    def section(doc, r, fmt):
        doc.h2("Hooked section")
        doc.p(f"answer {r['hooked']['answer']}")

    monkeypatch.setattr(rep, "STEPS", [("hooked", step)])
    # the built-in parts are tested elsewhere (tests/report/reproduce/test_report.py)
    monkeypatch.setattr(rep, "_both", lambda cfg: {})
    monkeypatch.setattr(rep, "_grid", lambda variant, say: ([], [], [], []))
    monkeypatch.setattr(rep, "_scenes", lambda variant, say: ([], []))
    monkeypatch.setattr(rep, "_interpolation", lambda variant, say: [])
    monkeypatch.setattr(rep, "_trace", lambda variant, say: None)
    monkeypatch.setattr(report, "SECTIONS", [section])
    r = rep.compute_reproduction(load_machine(None), study=False)
    assert seen["n"] == 64 and r["hooked"] == {"answer": 512}
    assert json.loads(json.dumps({k: v for k, v in r.items() if not k.startswith("_")}))[
        "hooked"] == {"answer": 512}
    md = to_markdown(report.reproduction_document(r))
    assert "## Hooked section" in md and "answer 512" in md
