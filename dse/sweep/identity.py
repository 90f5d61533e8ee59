"""Canonical JSON and the hashes that identify points and sweeps.

A point's ``config_hash`` is the SHA-256 (hex) of the canonical JSON of::

    {"config": <resolved machine config>, "scene": <scene payload>,
     "fidelity": <tier name>, "outputs": <sorted outputs>, "seed": <sweep seed>}

Canonical JSON: keys sorted, no whitespace (separators "," and ":"), ASCII
only, floats in Python's shortest round-trip form, NaN refused.  Two points
with the same hash are the same question, so a store keeps one row per hash.
"""

from __future__ import annotations

import hashlib
import json
from typing import Any

__all__ = ["canonical_json", "sha256_hex", "point_hash", "point_seed"]


def canonical_json(obj: Any) -> str:
    """The one JSON text of ``obj`` used for hashing and storage."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=True,
                      allow_nan=False, default=str)


def sha256_hex(text: str) -> str:
    """SHA-256 of UTF-8 ``text``, as 64 hex digits."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def point_hash(config_json: str, scene_json: str, fidelity: str, outputs: tuple[str, ...],
               seed: int) -> str:
    """The config hash of one point (see the module docstring).

    ``config_json`` and ``scene_json`` are already canonical; they are spliced
    in as they are so that the big config is not serialised twice.
    """
    text = ('{"config":' + config_json + ',"fidelity":' + canonical_json(fidelity)
            + ',"outputs":' + canonical_json(sorted(outputs)) + ',"scene":' + scene_json
            + ',"seed":' + canonical_json(seed) + "}")
    return sha256_hex(text)


def point_seed(config_hash: str) -> int:
    """The point's own seed (for stochastic tiers): the hash's first 15 hex digits (60 bits).

    It depends on the point's question only, never on its index, so a point
    moved by an edited design, or run on another executor, keeps its seed.
    """
    return int(config_hash[:15], 16)
