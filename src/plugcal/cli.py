"""Command-line entry point ``plugcal``.

Each sub-package registers its own commands (``register(subparsers)`` in its
``commands`` module) so that this file stays a thin dispatcher. Command modules keep
heavy imports (numba, statsmodels, matplotlib) inside their handlers, so ``plugcal
--help`` is fast.

Every :class:`~plugcal.errors.PlugcalError` becomes one line on stderr and exit status 2;
nothing is written for a failed command. An interrupt (SIGINT, SIGTERM) ends with
``plugcal: interrupted`` and exit status 130. ``--out`` never replaces what plugcal did
not write (:func:`plugcal.io.check_output_dir`).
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
        # the same prefix as every other error, with the subcommand named
        sub = self.prog.partition(" ")[2]
        self.exit(2, f"plugcal: error: {sub + ': ' if sub else ''}{message}\n")


def add_force_option(parser) -> None:
    """``--force``: the one way to write into an ``--out`` that plugcal would refuse."""
    parser.add_argument("--force", action="store_true",
                        help="write into an existing --out that is not a previous output of this "
                        "command; only files plugcal wrote there are replaced")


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


def command_name(args) -> str:
    """The command as typed, e.g. ``dem run`` or ``analyze screening`` (recorded in the
    manifest of its output directory)."""
    words = [args.command, getattr(args, "dem_command", None), getattr(args, "analysis", None)]
    return " ".join(w for w in words if w)


def main(argv: list[str] | None = None) -> int:
    """Run the ``plugcal`` command line; return the process exit status.

    Bad input: one line ``plugcal: error: ...`` and 2. SIGINT or SIGTERM: ``plugcal:
    interrupted`` and 130, after the run's temporary output is removed.
    """
    from . import interrupts
    from .io import output_policy

    with interrupts.handling():
        try:
            parser = build_parser()          # imports the engine: its settings can fail
            args = parser.parse_args(argv)
            if not getattr(args, "func", None):
                parser.print_help()
                return 2
            with output_policy(command_name(args), getattr(args, "force", False)):
                result = args.func(args)
        except PlugcalError as exc:
            if interrupts.requested():
                return _interrupted()
            print(f"plugcal: error: {exc}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            return _interrupted()
        except Exception:
            # a signal raised inside numba's dispatcher surfaces as SystemError: still an
            # interrupt, not a defect
            if interrupts.requested():
                return _interrupted()
            raise
    return int(result or 0)


def _interrupted() -> int:
    print("plugcal: interrupted", file=sys.stderr)
    return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
