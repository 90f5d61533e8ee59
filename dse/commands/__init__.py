"""One module per ``dse`` subcommand; each has ``register(subparsers)``.

``COMMANDS`` lists them in ``--help`` order.  A command module parses and
prints only; it calls library functions for the work.
"""

COMMANDS = ["simulate", "validate", "reproduce", "sweep", "export", "calibrate", "render", "bench", "report", "need", "optimize", "stress", "check", "diff"]
