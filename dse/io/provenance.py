"""Where a result came from: tool version and the git revision of the source tree."""

from __future__ import annotations

import subprocess
from functools import lru_cache
from pathlib import Path

__all__ = ["git_revision"]


@lru_cache(maxsize=1)
def git_revision() -> str | None:
    """The git commit of the dse source tree (with "+dirty" when a tracked file is
    modified), or None when the package is not in a git checkout or git is missing.
    Asked once per process (the answer is cached)."""
    here = Path(__file__).resolve().parent
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True,
                             text=True, timeout=5)
        if rev.returncode != 0:
            return None
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=here, capture_output=True, text=True, timeout=5)
        return rev.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return None
