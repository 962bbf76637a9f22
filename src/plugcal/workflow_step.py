"""Glue between Snakemake's ``snakemake`` object and :mod:`plugcal.pipeline`.

Each workflow script calls one function here. It sends all output to the rule's log
and turns a :class:`PlugcalError` into a one-line log message and a
non-zero exit instead of a traceback.
"""

from __future__ import annotations

import contextlib
import traceback
from pathlib import Path

from . import interrupts
from .errors import PlugcalError
from .io import atomic_write_text, output_policy


@contextlib.contextmanager
def logged(smk):
    log = smk.log[0] if len(smk.log) else None
    if log is None:
        yield print
        return
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    with open(log, "w", buffering=1) as fh, contextlib.redirect_stdout(fh), contextlib.redirect_stderr(fh), \
            interrupts.handling():
        def say(msg):
            print(msg, file=fh, flush=True)

        try:
            yield say
        except KeyboardInterrupt:
            # SIGTERM from Snakemake or the scheduler: the temporary output is gone already
            print("plugcal: interrupted", file=fh, flush=True)
            raise SystemExit(130) from None
        except PlugcalError as exc:
            print(f"plugcal: error: {exc}", file=fh, flush=True)
            raise SystemExit(1) from None
        except Exception:
            if interrupts.requested():
                print("plugcal: interrupted", file=fh, flush=True)
                raise SystemExit(130) from None
            # a defect, not bad input: keep the whole traceback in the job's log
            traceback.print_exc(file=fh)
            raise SystemExit(1) from None


def compile_kernels(smk):
    """Compile (or load from cache) every kernel once: a tiny bonded puncture."""
    with logged(smk) as say:
        from .specimen.warmup import warm_up

        seconds = warm_up()
        say(f"kernels ready in {seconds:.1f} s")
        atomic_write_text(smk.output[0], f"compiled in {seconds:.1f} s\n")


def generate_block(smk):
    with logged(smk) as say:
        from .io import atomic_write_json
        from .specimen.block import generate_block as gen
        from .specimen.setup import block_spec_from_config, materials_from_config

        cfg = smk.params.cfg
        materials, interactions = materials_from_config(cfg)
        block = gen(block_spec_from_config(cfg), int(smk.wildcards.seed), materials, interactions, log=say)
        block.save(smk.output.block)
        atomic_write_json(smk.output.stats, block.stats)


def dem_puncture(smk):
    with logged(smk) as say:
        from .io import read_yaml
        from .specimen.block import Block
        from .specimen.puncture import BondParams
        from .specimen.run import puncture_to_directory
        from .specimen.setup import materials_from_config, puncture_spec_from_config

        cfg = smk.params.cfg
        say(f"stage {smk.wildcards.stage}, run {smk.wildcards.run}")
        block = Block.load(smk.input.block)
        point = smk.params.point
        if point is None:
            point, where = read_yaml(smk.input.point), smk.input.point
        else:
            where = "params.point"
        params = BondParams.from_mapping(dict(point), where=where)
        say(f"parameters: {params}")
        materials, interactions = materials_from_config(cfg)
        # the run directory's manifest says 'puncture', as for the command line
        with output_policy("puncture"):
            res = puncture_to_directory(block, params, puncture_spec_from_config(cfg), materials,
                                        interactions, smk.output[0], snapshots=bool(smk.params.figures),
                                        figures=bool(smk.params.figures), log=say)
        say(f"max puncture force {res['max_force_n']:.4f} N; {res['bonds_broken']} of "
            f"{res['bonds_formed']} bonds broken; {res['wall_seconds']:.1f} s")


def step(smk):
    """Run the entry point of the rule that called (``smk.rule``): one function below per
    statistics or report rule, which :func:`plugcal.workflow_code.rule_code` traces."""
    if smk.rule not in STEPS:
        raise PlugcalError(f"no workflow entry point for rule {smk.rule!r}")
    entry = globals()[smk.rule]     # by name: the trace of one rule reaches its function only
    cfg = getattr(smk.params, "cfg", {})
    with logged(smk) as say:
        say(f"plugcal step: {smk.rule}")
        entry(cfg, smk.input, smk.output)
        say("done")


def screening_design(cfg, i, o):
    from .pipeline import screening_design as run

    run(cfg, o.design)


def collect_responses(cfg, i, o):
    from .pipeline import collect_responses as run

    run(i.design, list(i.runs), o[0])


def analyze_screening(cfg, i, o):
    from .pipeline import analyze_screening_stage

    analyze_screening_stage(cfg, i.responses, o.anova, o.pareto)


def ascent_design(cfg, i, o):
    from .pipeline import ascent_design as run

    run(cfg, i.anova, o.design, Path(o.points[0]).parent, o.path)


def select_best_step(cfg, i, o):
    from .pipeline import select_best_step as run

    run(cfg, i.path, i.responses, o[0])


def bbd_design(cfg, i, o):
    from .pipeline import bbd_design as run

    run(cfg, i.best, o.design, Path(o.points[0]).parent)


def fit_bbd(cfg, i, o):
    from .pipeline import fit_bbd_stage

    fit_bbd_stage(cfg, i.best, i.responses, o.model, o.features)


def optimise(cfg, i, o):
    from .pipeline import optimise_stage

    optimise_stage(cfg, i.model, o.optimum, o.contour, o.uncertainty, i.features)


def verify_design(cfg, i, o):
    from .pipeline import verify_design as run

    run(cfg, i.optimum, o.design, Path(o.points[0]).parent)


def verify_ttest(cfg, i, o):
    from .pipeline import verify_ttest_stage

    verify_ttest_stage(cfg, i.responses, o[0])


def collect_paper_points(cfg, i, o):
    from .pipeline import collect_paper_points as run

    run(list(i.runs), o.csv, o.summary, alpha=float(cfg["screening"]["alpha"]))


def render_paper_points(cfg, i, o):
    from .report.parity import render_paper_points_page
    from .specimen.puncture import SWITCHES

    switches = {k: v for k, v in cfg.get("puncture", {}).items() if k in SWITCHES}
    render_paper_points_page(i.csv, i.summary, o[0], switches=switches)


def paper_replay_audit(cfg, i, o):
    from .report.replay import replay_paper

    with output_policy("replay-paper"):
        replay_paper(Path(o.audit).parent)


def render_report(cfg, i, o):
    from .pipeline import render_report_stage

    render_report_stage(cfg, dict(i.items()), o[0])


#: the rules whose entry point is the function of their name (workflow/scripts/step.py);
#: names, not the functions, so that tracing one rule does not reach the others
STEPS = ("screening_design", "collect_responses", "analyze_screening", "ascent_design",
         "select_best_step", "bbd_design", "fit_bbd", "optimise", "verify_design", "verify_ttest",
         "collect_paper_points", "render_paper_points", "paper_replay_audit", "render_report")
