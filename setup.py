"""Package layout only (the metadata is in pyproject.toml).

The shipped machine models, scenes and sweeps live at the repository's top level
(``models/``, ``sweeps/``); in the wheel they become package data under
``dse/models`` and ``dse/sweeps`` (found by :mod:`dse.io.shipped`), and the register-
transfer twin's committed results (``reports/rtl``) ``dse/rtl_results``, so an
installed ``dse`` needs no checkout.
"""

from pathlib import Path

from setuptools import find_packages, setup

DATA = {"dse.models": "models", "dse.sweeps": "sweeps", "dse.rtl_results": "reports/rtl"}


def _files(folder: str) -> list[str]:
    root = Path(__file__).resolve().parent / folder
    return sorted(str(p.relative_to(root)) for p in root.rglob("*")
                  if p.is_file() and p.suffix in (".yaml", ".yml", ".vti", ".md", ".json"))


setup(packages=find_packages(include=["dse", "dse.*"]) + list(DATA),
      package_dir=DATA,
      package_data={pkg: _files(folder) for pkg, folder in DATA.items()},
      include_package_data=False)
