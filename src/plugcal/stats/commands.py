"""Command-line commands of ``plugcal.stats`` (registered by :mod:`plugcal.cli`).

``plugcal analyze screening DATA.csv --factors A,B,... --response COL [--alpha A]
[--levels "A=low:high,..."] --out DIR``
    Minitab-style main-effects ANOVA of a two-level design.
``plugcal analyze rsm DATA.csv --factors A,B,C --response COL [--target T]
[--levels ...] --out DIR``
    Design-Expert-style quadratic model; with ``--target`` the desirability optimum.
``plugcal replay-paper --out DIR``
    Recompute the paper's Tables 4 and 8, Eq. 2, the optimum and the t-test; write an audit.

Each writes its output directory atomically. Heavy imports stay inside the handlers so
``plugcal --help`` stays fast.
"""

from __future__ import annotations

import math


def register(subparsers) -> None:
    """Add this package's commands to the ``plugcal`` parser."""
    from ..cli import add_force_option

    analyze = subparsers.add_parser("analyze", help="analyse your own DOE table (screening ANOVA or RSM)")
    sub = analyze.add_subparsers(dest="analysis", metavar="ANALYSIS", parser_class=type(analyze))

    def common(p):
        p.add_argument("data", metavar="DATA.csv", help="one row per run; factor and response columns")
        p.add_argument("--factors", required=True, help="comma-separated factor columns, e.g. A,B,C")
        p.add_argument("--response", required=True, help="response column")
        p.add_argument("--alpha", type=float, default=0.05, help="significance level (default 0.05)")
        p.add_argument(
            "--levels",
            help='natural units: "A=low:high,B=low:high" (low = coded -1, high = +1); without it the '
            "factor columns must be coded",
        )
        p.add_argument("--out", required=True, metavar="DIR", help="output directory (written atomically)")
        add_force_option(p)

    scr = sub.add_parser("screening", help="Minitab-style ANOVA of a two-level (fractional) factorial")
    common(scr)
    scr.set_defaults(func=_run_screening)

    rsm = sub.add_parser("rsm", help="Design-Expert-style quadratic response surface (+ optimum to a target)")
    common(rsm)
    rsm.add_argument("--target", type=float, help="optimise the fitted surface to this response value")
    rsm.add_argument("--model", choices=("quadratic", "2fi", "linear"), default="quadratic", help="model order (default quadratic)")
    rsm.add_argument("--seed", type=int, default=0, help="seed of the multi-start optimiser (default 0)")
    rsm.add_argument(
        "--nearest-to",
        dest="nearest_to",
        help='choose the D = 1 solution nearest to this point, "A=value,B=value" (natural units with '
        "--levels, else coded); default: nearest to the design centre",
    )
    rsm.set_defaults(func=_run_rsm)
    analyze.set_defaults(func=lambda args: (analyze.print_help(), 2)[1])

    rp = subparsers.add_parser("replay-paper", help="recompute the paper's published statistics and write an audit")
    rp.add_argument("--out", required=True, metavar="DIR", help="output directory (audit.csv, replay.json, replay.html)")
    rp.add_argument("--paper-dir", dest="paper_dir", help="transcribed paper tables (default config/paper)")
    add_force_option(rp)
    rp.set_defaults(func=_run_replay)


def _load(args):
    from ..doe.coding import parse_levels_spec
    from ..errors import PlugcalError
    from ..io import check_output_dir
    from .datafile import parse_factor_list, read_doe_csv

    if not 0.0 < args.alpha < 1.0:
        raise PlugcalError(f"--alpha must be between 0 and 1, got {args.alpha}")
    target = getattr(args, "target", None)
    if target is not None and not math.isfinite(target):
        raise PlugcalError(f"--target must be a finite number, got {target}")
    check_output_dir(args.out, f"analyze {args.analysis}", args.force)
    factors = parse_factor_list(args.factors)
    levels = parse_levels_spec(args.levels, factors) if args.levels is not None else None
    data = read_doe_csv(args.data, factors, args.response)
    return factors, levels, data


def _run_screening(args) -> int:
    from ..io import atomic_directory, atomic_write_csv, atomic_write_json, atomic_write_text
    from ..report.pages import screening_page
    from .screening import screening_anova

    factors, levels, data = _load(args)
    result = screening_anova(data, factors, args.response, alpha=args.alpha, levels=levels)
    doc = result.to_dict()
    doc["input"] = {"data": str(args.data), "levels_given": levels is not None}
    html = screening_page(result, title=f"Screening analysis of {args.data}")
    with atomic_directory(args.out) as tmp:
        atomic_write_json(tmp / "analysis.json", doc)
        atomic_write_text(tmp / "analysis.html", html)
        atomic_write_csv(tmp / "anova.csv", result.anova)
        atomic_write_csv(tmp / "coefficients.csv", result.coefficients)
    print(f"wrote {args.out}/analysis.json and analysis.html")
    return 0


def _parse_point(text, factors):
    from ..errors import PlugcalError

    out = {}
    for item in text.split(","):
        name, sep, value = item.partition("=")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise PlugcalError(f"--nearest-to: malformed item {item.strip()!r} (expected NAME=VALUE)") from None
        if not sep:
            raise PlugcalError(f"--nearest-to: malformed item {item.strip()!r} (expected NAME=VALUE)")
    missing = [f for f in factors if f not in out]
    if missing:
        raise PlugcalError(f"--nearest-to: no value for {', '.join(missing)}")
    return out


def _run_rsm(args) -> int:
    from ..io import atomic_directory, atomic_write_csv, atomic_write_json, atomic_write_text
    from .optimize import optimize_to_target
    from ..report.pages import rsm_page
    from .quadratic import fit_quadratic

    factors, levels, data = _load(args)
    model = fit_quadratic(data, factors, args.response, levels=levels, alpha=args.alpha, order=args.model)
    opt = None
    if args.target is not None:
        kwargs = {}
        if args.nearest_to:
            kwargs = {
                "rule": "nearest_to",
                "nearest_to": _parse_point(args.nearest_to, factors),
                "nearest_to_units": "natural" if levels is not None else "coded",
            }
        opt = optimize_to_target(model, args.target, seed=args.seed, **kwargs)
    doc = model.to_dict()
    doc["optimization"] = None if opt is None else opt.to_dict()
    doc["input"] = {"data": str(args.data), "levels_given": levels is not None}
    html = rsm_page(model, opt, title=f"Response-surface analysis of {args.data}")
    with atomic_directory(args.out) as tmp:
        atomic_write_json(tmp / "analysis.json", doc)
        atomic_write_text(tmp / "analysis.html", html)
        atomic_write_csv(tmp / "anova.csv", model.anova)
        atomic_write_csv(tmp / "coefficients.csv", model.coefficients)
        if opt is not None:
            atomic_write_csv(tmp / "solutions.csv", opt.solutions)
            atomic_write_csv(tmp / "level_set.csv", opt.level_set)
    print(f"wrote {args.out}/analysis.json and analysis.html")
    return 0


def _run_replay(args) -> int:
    from ..io import check_output_dir
    from ..report.replay import replay_paper

    check_output_dir(args.out, "replay-paper", args.force)
    summary = replay_paper(args.out, paper_dir=args.paper_dir)
    print(
        f"wrote {args.out}/audit.csv, replay.json, replay.html: "
        f"{summary['n_agree']} published numbers agree, {summary['n_disagree']} do not"
    )
    return 0
