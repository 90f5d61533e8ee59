"""``python -m dse.stress``: the same as ``dse stress``."""

import sys

from ..cli import main

sys.exit(main(["stress", *sys.argv[1:]]))
