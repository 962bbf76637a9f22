"""Command-line entry point ``plugcal``.

Each sub-package registers its own commands (``register(subparsers)`` in its
``commands`` module) so that this file stays a thin dispatcher. Command modules keep
heavy imports (numba, statsmodels, matplotlib) inside their handlers, so ``plugcal
--help`` is fast.

Every :class:`~plugcal.errors.PlugcalError` becomes one line on stderr and exit status 2;
nothing is written for a failed command.
"""

from __future__ import annotations

import argparse
import sys

from .errors import PlugcalError

#: command modules, in the order their commands appear in ``plugcal --help``
COMMAND_MODULES = (
    "plugcal.stats.commands",
    "plugcal.dem.commands",
    "plugcal.specimen.commands",
    "plugcal.report.commands",
)


class _Parser(argparse.ArgumentParser):
    """argparse parser whose usage errors are one line, like every other error."""

    def error(self, message):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the full ``plugcal`` parser from the registered command modules."""
    import importlib

    from . import __version__

    parser = _Parser(prog="plugcal", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"plugcal {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the ``plugcal`` command line; return the process exit status."""
    try:
        parser = build_parser()          # imports the engine: its settings can fail
        args = parser.parse_args(argv)
        if not getattr(args, "func", None):
            parser.print_help()
            return 2
        result = args.func(args)
    except PlugcalError as exc:
        print(f"plugcal: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("plugcal: interrupted", file=sys.stderr)
        return 130
    return int(result or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
