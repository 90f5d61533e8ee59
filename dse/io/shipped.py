"""Where the shipped machine models, scenes and sweeps are: a checkout or an installed wheel.

In a source checkout they are the repository's ``models/`` and ``sweeps/``
folders.  An installed wheel carries the same files as package data,
``dse/models/`` and ``dse/sweeps/`` (pyproject.toml / setup.py map the two
folders there), so ``dse reproduce`` and ``dse bench`` need no checkout.

A relative path the user gives that starts with ``models/`` or ``sweeps/`` and
does not exist where it is asked for falls back to the shipped copy
(:func:`shipped_path`), so the README's commands work from any folder once
the package is installed.  A file that exists always wins.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["models_dir", "sweeps_dir", "rtl_results_dir", "shipped_path", "SHIPPED"]

_PKG = Path(__file__).resolve().parents[1]     # the dse package


def _find(name: str) -> Path:
    """The folder ``name`` (models, sweeps) of the installed wheel, else of the checkout."""
    packaged = _PKG / name                 # installed wheel: dse/models, dse/sweeps
    if packaged.is_dir():
        return packaged
    return _PKG.parent / name              # source checkout: the repository's folder


def models_dir() -> Path:
    """The machine models (``akashi92.yaml`` ...) with ``scenes/`` below."""
    return _find("models")


def sweeps_dir() -> Path:
    """The committed sweeps (``n-by-cycle.yaml``, ``bench/`` ...)."""
    return _find("sweeps")


def rtl_results_dir() -> Path:
    """The register-transfer twin's committed results (``reports/rtl/`` in a checkout,
    ``dse/rtl_results/`` in a wheel): n<N>.json and the resource fit, fit.json."""
    packaged = _PKG / "rtl_results"
    if packaged.is_dir():
        return packaged
    return _PKG.parent / "reports" / "rtl"


#: The top-level folder names with a shipped copy.
SHIPPED = {"models": models_dir, "sweeps": sweeps_dir}


def shipped_path(path: str | Path) -> Path:
    """``path`` itself when it exists; else, for ``models/...`` or ``sweeps/...``, the shipped
    file of that name when it exists; else ``path`` unchanged (its reader then says it is
    missing)."""
    p = Path(path)
    if p.exists() or p.is_absolute() or not p.parts or p.parts[0] not in SHIPPED:
        return p
    alt = SHIPPED[p.parts[0]]().joinpath(*p.parts[1:])
    return alt if alt.exists() else p
