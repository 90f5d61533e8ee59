"""What a design costs: memory chips, logic devices, energy a frame, power and price,
from the parts a machine names (``models/parts/``; docs/cost.md)."""

from .design import (COST_KEYS, NO_PARTS, RESULT_KEYS, PartMismatch, Parts, cost_fields,
                     design_cost, machine_parts)

__all__ = ["COST_KEYS", "NO_PARTS", "RESULT_KEYS", "PartMismatch", "Parts", "cost_fields",
           "design_cost", "machine_parts"]
