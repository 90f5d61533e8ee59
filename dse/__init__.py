"""dse: a design-space explorer for volume-rendering hardware.

The first machine it models is the ray-casting computer of Akashi et al.
(Kyoto University, early 1990s).  See README.md and docs/ for the tiers,
conventions and design decisions.
"""

__version__ = "0.1.0"
