"""One module per ``dse`` subcommand: parse, call the library, print.

Each module ``dse/commands/<name>.py`` gives ``HELP`` (the line in ``dse --help``),
``DESCRIPTION`` (the text of ``dse <name> --help``), ``add_arguments(parser)`` and
``run(args) -> exit status``; :func:`dse.cli.build_parser` registers them in the order of
``COMMANDS``.  A command loads the files it is given, calls the library for the work and
prints; the heavy libraries are imported inside ``run``, never by ``add_arguments``, so
``dse --help`` stays fast.  Exit status: 0 success, 1 a result that failed its check
(``check``, ``bench --strict``, a sweep with failed points, ``rtl``), 2 bad input.
"""

COMMANDS = ["simulate", "validate", "reproduce", "sweep", "export", "calibrate", "render", "bench", "report", "need", "optimize", "stress", "check", "diff", "rtl"]
