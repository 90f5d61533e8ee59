"""The house's layers: a module imports, at its top, only rooms below its own.

Imports inside functions are how a low room reaches a high one on purpose (a validator
that hands a sweep file to the sweep package, the CLI loading a command when it runs);
they are not checked here.  docs/design.md draws the same order.
"""

from __future__ import annotations

import ast
from pathlib import Path

import dse

#: The rooms of dse, lowest first (a top-level module is a room of its own).
LAYERS = ("errors", "sim", "config", "geometry", "machine", "tiers", "cost", "render", "io", "api",
          "sweep", "optimize", "expect", "rtl", "report", "calibrate", "bench", "commands",
          "cli", "stress", "__main__")

PKG = Path(dse.__file__).resolve().parent


def _room(module: str) -> str:
    """The room of ``dse.x.y`` (``x``), or ``""`` for the package ``dse`` itself."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _top_level_imports(path: Path, module: str) -> set[str]:
    """The dse modules ``path`` imports at module level (its body, not inside a def)."""
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    out = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target == "dse" or target.startswith("dse."):
                out.add(target)
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("dse.")}
    return out


def _modules():
    for path in sorted(PKG.rglob("*.py")):
        parts = list(path.relative_to(PKG.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield path, ".".join(parts)


def test_every_room_is_in_the_layer_order():
    rooms = {_room(module) for _, module in _modules()} - {""}
    assert rooms == set(LAYERS), sorted(rooms ^ set(LAYERS))


def test_modules_import_only_rooms_below_their_own_at_the_top():
    rank = {name: i for i, name in enumerate(LAYERS)}
    wrong = []
    for path, module in _modules():
        own = _room(module)
        if not own:
            continue
        for target in _top_level_imports(path, module):
            room = _room(target)
            if room and room != own and rank[room] > rank[own]:
                wrong.append(f"{module} imports {target}")
    assert not wrong, "\n".join(wrong)


def test_the_package_itself_imports_nothing_at_the_top():
    assert _top_level_imports(PKG / "__init__.py", "dse") == set()
