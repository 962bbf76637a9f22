"""The calibration report: the paper's Tables 3–8 beside ours, figures, assumptions,
verification and provenance, as one self-contained HTML file."""

from __future__ import annotations

import io
import json
import platform
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from ..io import read_json
from ..paper_data import block_model_counts
from ..specimen.puncture import RESTART_DT_FACTOR, PunctureSpec
from ..specimen.setup import puncture_spec_from_config
from ..stats.paper import COLUMNS
from .html import Page

DISPLAY = {"X1": (1e3, "mm"), "X2": (1e-6, "x10^6 N/m^3"), "X3": (1e-6, "x10^6 N/m^3"),
           "X4": (1.0, "Pa"), "X5": (1.0, "Pa"), "X6": (1e3, "mm")}


def display_unit(name, default_unit="") -> tuple[float, str]:
    """``(multiplier from SI, unit)`` a factor is shown in; factors ``DISPLAY`` does not
    know are shown as they are, in ``default_unit``."""
    return DISPLAY.get(name, (1.0, default_unit))


def surface_axes(names) -> tuple[dict, dict]:
    """``(display_scale, units)`` for :func:`figures.response_surfaces`, which *divides*
    SI values by its scale (the paper table's convention), while ``DISPLAY`` multiplies."""
    return {k: 1.0 / display_unit(k)[0] for k in names}, {k: display_unit(k)[1] for k in names}


def _display(frame: pd.DataFrame, names) -> pd.DataFrame:
    """Copy with factor columns converted to display units, the unit in the column name."""
    out = frame.copy()
    for n in names:
        if n in out:
            s, u = display_unit(n)
            out = out.rename(columns={n: f"{n} [{u}]"})
            out[f"{n} [{u}]"] = out[f"{n} [{u}]"] * s
    return out


def solutions_table(solutions: pd.DataFrame, factors) -> pd.DataFrame:
    """The optimiser's ranked solutions for the report: factor columns ``X1`` as ``X1
    (coded)``, ``X1_natural`` (SI) as ``X1 [mm]`` in display units, each where it was."""
    out = solutions.copy()
    for f in factors:
        scale, unit = display_unit(f)
        if f"{f}_natural" in out:
            out[f"{f}_natural"] = out[f"{f}_natural"] * scale
        out = out.rename(columns={f: f"{f} (coded)", f"{f}_natural": f"{f} [{unit}]"})
    return out


def _paper_display(frame: pd.DataFrame) -> pd.DataFrame:
    """A paper table (SI factor columns such as ``x6_bond_radius_m``) in the units of ours."""
    renamed = frame.rename(columns={v: k for k, v in COLUMNS.items()})
    return _display(renamed, [k for k in COLUMNS if k in renamed])


def _png_curves(run_dirs, title) -> bytes:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    for d in run_dirs:
        c = pd.read_csv(Path(d) / "force_displacement.csv")
        c = c[c["displacement_m"] >= 0]
        ax.plot(c["displacement_m"] * 1e3, c["force_smoothed_n"], lw=0.8, label=Path(d).name)
    ax.set_xlabel("displacement after trigger [mm]")
    ax.set_ylabel("cone force (smoothed) [N]")
    ax.set_title(title)
    if len(run_dirs) <= 6:
        ax.legend(fontsize=7)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def _git_commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                              timeout=10).stdout.strip() or "unknown"
    except Exception:
        return "unknown"


def _versions() -> pd.DataFrame:
    from importlib import metadata

    rows = [{"package": "python", "version": platform.python_version()}]
    for pkg in ("plugcal", "snakemake", "numba", "numpy", "pandas", "scipy", "statsmodels", "matplotlib"):
        try:
            rows.append({"package": pkg, "version": metadata.version(pkg)})
        except metadata.PackageNotFoundError:
            rows.append({"package": pkg, "version": "not installed"})
    return pd.DataFrame(rows)


def _benchmarks(run_dirs) -> pd.DataFrame:
    rows = []
    for d in run_dirs:
        d = Path(d)
        stage, run = d.parent.parent.name, d.name
        tsv = Path("results/benchmarks/dem_puncture") / stage / f"{run}.tsv"
        res = read_json(d / "result.json")
        row = {"stage": stage, "run": run, "particles": res["particles"], "steps": res["steps"],
               "dt_s": res["dt_s"], "restarts": len(res.get("dt_restarts", [])),
               "max_contact_stability": res.get("max_contact_stability", np.nan),
               "dem_wall_s": res["wall_seconds"],
               "particle_steps_per_s": res["particle_steps_per_second"]}
        if tsv.is_file():
            b = pd.read_csv(tsv, sep="\t")
            row["job_wall_s (benchmark)"] = float(b["s"].iloc[0])
            row["max_rss_mb"] = float(b["max_rss"].iloc[0]) if "max_rss" in b else np.nan
        rows.append(row)
    return pd.DataFrame(rows)


def _time_step_row(spec, used, restarts) -> dict:
    """The assumptions-table row of the time step: the rule of the :class:`PunctureSpec`
    ``spec``, the steps the DEM jobs used [s] and how many of them were rerun smaller."""
    span = f"{min(used):.3g}–{max(used):.3g} s over {len(used)} DEM runs" if used else "no runs"
    guard = (f"stability monitor at omega*dt = {spec.max_contact_stability:g} (Hertz stiffness at the current overlap)"
             if spec.max_contact_stability > 0 else "stability monitor off")
    if spec.dt != "auto":
        return {"item": "time step", "value": f"{float(spec.dt):g} s", "why": f"fixed in the config ({span}); {guard}"}
    rule = (f"min({spec.dt_rayleigh_fraction:g} x Rayleigh time, {spec.dt_bond_fraction:g} x the bond network's exact "
            f"stability limit 2/omega_max); {guard}, a run it stops is rerun at {RESTART_DT_FACTOR:g} x dt "
            f"({restarts} of {len(used)} were)")
    default = PunctureSpec()
    if (spec.dt_rayleigh_fraction, spec.dt_bond_fraction, spec.max_contact_stability) == (
            default.dt_rayleigh_fraction, default.dt_bond_fraction, default.max_contact_stability):
        why = (f"{rule}. The defaults: a contact squeezed by the cone stiffens with its overlap, which the Rayleigh time "
               "does not see; at 0.2 of it such contacts went unstable late in the stroke at some design points and the "
               "peak force was up to 52 % low (docs/puncture.md)")
    else:
        why = f"{rule}; not plugcal's defaults, whose evidence is in docs/puncture.md"
    return {"item": "time step", "value": f"auto per design point: {span}", "why": why}


def render_calibration_report(cfg: dict, inputs: dict, out_path) -> Path:
    """Write ``reports/calibration_report.html`` from the workflow's stage outputs."""
    from ..stats.paper import load_paper_tables, paper_optimum_point
    from ..stats.quadratic import QuadraticResult
    from . import figures

    paper = load_paper_tables()
    counts = block_model_counts(paper.paper_dir)  # the paper's block model: particles, bonds
    names = [f["name"] for f in cfg["factors"]]
    target = float(cfg["target_force"])
    page = Page("plugcal calibration report",
                subtitle="DEM bonding parameters of a plug-seedling substrate block, after Bai et al. (2023)")

    runs = inputs["runs"] if isinstance(inputs["runs"], list) else [inputs["runs"]]
    timings = _benchmarks(runs)
    tt = read_json(inputs["ttest"])
    opt = read_json(inputs["optimum"])
    best = read_json(inputs["best"])
    model = read_json(inputs["model"])
    chosen = opt["chosen"]["natural"]
    one = tt["one_sample"]
    alpha = float(cfg["screening"]["alpha"])  # the workflow's one significance level
    verdict = "does not reject" if one["sig_two_tailed"] > alpha else "rejects"
    page.note(f"Verification mean {tt['mean_n']:.3f} N against the target {target:.3f} N "
              f"(relative error {tt['relative_error_percent']:.2f} %); the one-sample t-test "
              f"{verdict} equality at α = {alpha:g} (p = {one['sig_two_tailed']:.3f}).")

    # ---------------------------------------------------------------- summary
    sec = page.section("Calibrated parameters")
    base = {f["name"]: 0.5 * (f["low"] + f["high"]) for f in cfg["factors"]}
    paper_point = paper_optimum_point(cfg, paper)
    rows = []
    for f in cfg["factors"]:
        n = f["name"]
        s, u = display_unit(n, f["unit"])
        ours = chosen.get(n, base[n])
        rows.append({"factor": n, "parameter": f["key"], "unit": u, "ours": ours * s,
                     "paper": paper_point[f["key"]] * s,
                     "source (ours)": "optimum" if n in chosen else "mid-level"})
    sec.table(pd.DataFrame(rows), caption="Ours beside the paper's optimum (its X2, X3, X6; the other factors at the mid-level of its Table 2).")

    # ---------------------------------------------------------------- assumptions
    sec = page.section("Assumptions the paper left open")
    b, p = cfg["block"], cfg["puncture"]
    c = p["cone"]
    sec.table(pd.DataFrame([
        {"item": "block geometry", "value": f"inverted square frustum {b['top_side']*1e3:g} / {b['bottom_side']*1e3:g} mm, {b['height']*1e3:g} mm high",
         "why": f"105-cell tray cell; {counts['particles']} spheres of 1 mm fill it at a plausible packing fraction (the paper gives no size)"},
        {"item": "block filling", "value": f"random loose cloud poured under gravity, friction x{b['fill_friction_factor']:g} during the fill, struck off at the rim",
         "why": "reaches the paper's particle count; Table 1 friction applies in every puncture"},
        {"item": "cone indenter", "value": f"{c['included_angle']:g} deg included angle, {c['base_diameter']*1e3:g} mm base, {c['shank_height']*1e3:g} mm shank",
         "why": "the paper gives no probe geometry"},
        {"item": "force protocol", "value": f"cone reaction averaged per {p['output_interval']*1e3:g} ms, smoothed over {p['smoothing_stroke']*1e3:g} mm of stroke; max over the forward stroke",
         "why": "DEM force noise would otherwise inflate the maximum; raw and 10 Hz-sampled maxima are reported too"},
        _time_step_row(puncture_spec_from_config(cfg), timings["dt_s"].tolist() if len(timings) else [],
                       int(timings["restarts"].sum()) if len(timings) else 0),
        {"item": "bond model switches", "value": f"normal stress {p['normal_stress']}, bond damping {p['bond_damping_ratio']:g}, normal-force clamp {p['clamp_normal_force']}",
         "why": "EDEM-parity defaults (see docs/validation.md)"},
        {"item": "'dynamic friction' of Table 1", "value": "EDEM rolling friction (standard, constant torque)", "why": "EDEM pairs have e, μs, μr only"},
        {"item": "stroke", "value": f"{p['depth_fraction']:g} x the block's measured height, counted from the {p['trigger_force']:g} N trigger", "why": "paper"},
    ]))

    # ---------------------------------------------------------------- specimen
    sec = page.section("Specimen (Fig. 3)")
    stats = [read_json(s) for s in inputs["blocks"]] if isinstance(inputs["blocks"], list) else [read_json(inputs["blocks"])]
    srows = []
    for s in stats:
        row = {"seed": s["seed"], "particles": s["particles"], "packing_fraction": s["packing_fraction"],
               "mean_coordination": s["mean_coordination"]}
        row.update({f"bonds at Rc={k} mm": v for k, v in s["bonds_by_contact_radius_mm"].items()})
        srows.append(row)
    srows.append({"seed": "paper", "particles": counts["particles"], "packing_fraction": np.nan,
                  "mean_coordination": np.nan, "bonds at Rc=1.6 mm": counts["bonds"]})
    sec.table(pd.DataFrame(srows), caption="Specimens: count, packing fraction, coordination and the bonds that form per contact radius, "
                                           f"beside the paper's {counts['particles']} particles / {counts['bonds']} bonds.")
    for d in runs:
        for png, cap in (("block.png", "Block and its bond network (Fig. 3 analogue)"),
                         ("cut.png", "Mid-plane cut after the puncture, broken bonds red (Fig. 5 analogue)"),
                         ("stages.png", "Puncture stages a–c (Fig. 5 a–d analogue)")):
            if (Path(d) / png).is_file():
                sec.figure((Path(d) / png).read_bytes(), caption=f"{cap}: {d}", width="48%")

    # ---------------------------------------------------------------- Table 3
    sec = page.section("Table 3: two-level factorial design and responses")
    scr = pd.read_csv(inputs["screening"])
    t3 = paper.table3.rename(columns={v: k for k, v in COLUMNS.items()})
    # match design points by value, rounded (floating-point SI values never compare exactly)
    key = [f"_{n}" for n in names]
    left = scr.assign(**{f"_{n}": scr[n].map(lambda v: float(f"{v:.6g}")) for n in names})
    right = t3.assign(**{f"_{n}": t3[n].map(lambda v: float(f"{v:.6g}")) for n in names})
    merged = left.merge(right[key + ["max_force_n"]].rename(columns={"max_force_n": "paper_max_force_n"}),
                        on=key, how="left").drop(columns=key)
    merged["ratio_ours_to_paper"] = merged["max_force_n"] / merged["paper_max_force_n"]
    extra = [c for c in ("bonds_broken_at_max", "lost_particles_at_max", "dt_s") if c in merged]
    show = _display(merged[["run"] + names + ["max_force_n", "paper_max_force_n", "ratio_ours_to_paper",
                                              "bonds_formed", "bonds_broken"] + extra], names)
    sec.table(show, caption="Our DEM response (max puncture force, N) beside the paper's EDEM value at the same design point; "
                            "bonds broken and particles lost up to the force maximum, and the time step of each run.")
    ok = merged["paper_max_force_n"].notna()
    if ok.sum() >= 3:
        r = float(np.corrcoef(merged.loc[ok, "max_force_n"], merged.loc[ok, "paper_max_force_n"])[0, 1])
        sec.text(f"Pearson correlation with the paper's responses over {int(ok.sum())} points: r = {r:.3f}; "
                 f"median ratio ours/paper {merged.loc[ok, 'ratio_ours_to_paper'].median():.3f}.")
    screening_runs = [d for d in runs if "/screening/" in str(d)]
    sec.figure(_png_curves(screening_runs, "Screening runs (Fig. 2b analogue)"), caption="Force–displacement curves of the screening runs.")

    # ---------------------------------------------------------------- Table 4
    sec = page.section("Table 4: screening ANOVA (Minitab convention)")
    an = read_json(inputs["anova"])
    sec.table(pd.DataFrame(an["anova"]), caption="Ours: main-effects model in coded units, adjusted SS.")
    sec.table(pd.DataFrame(an["coefficients"]), caption="Ours: effects and coded coefficients.")
    sec.table(paper.table4, caption="Paper Table 4 as printed.")
    sec.text(f"Significant here (α = {an['alpha']}): {', '.join(an['significant']) or 'none'}; ranking by |T|: {', '.join(an['ranking'])}. "
             f"The paper found X2, X6 (p < 0.01) and X3 (p < 0.05).")
    sec.figure(Path(inputs["pareto"]).read_bytes(), caption="Pareto chart of standardised effects.", width="60%")

    # ---------------------------------------------------------------- Table 5
    sec = page.section("Table 5: steepest ascent")
    asc = pd.read_csv(inputs["ascent"])
    asc["relative_error_percent"] = 100 * (asc["max_force_n"] - target).abs() / target
    sec.table(_display(asc[["run"] + names + ["max_force_n", "relative_error_percent"]], names),
              caption=f"Ours: path on {', '.join(best['moving'])}; best step {best['best']['step'] if 'step' in best['best'] else best['best']}.")
    sec.table(_paper_display(paper.table5), caption="Paper Table 5.")
    sec.figure(figures.ascent_path_chart(list(asc["run"]), list(asc["relative_error_percent"]),
                                         best=best["best"].get("step"), responses=list(asc["max_force_n"]),
                                         target=target, response_label="max force [N]"),
               caption="Relative error along the path.", width="60%")
    path = read_json(inputs["path"])
    if path.get("notes"):
        sec.note(" ".join(path["notes"]))

    # ---------------------------------------------------------------- Table 6/7
    sec = page.section("Tables 6 and 7: Box–Behnken levels, design and responses")
    lv = best["bbd"]["levels"]
    scale = np.array([display_unit(n)[0] for n in lv["names"]])
    t6 = pd.DataFrame({"factor": lv["names"], "unit": [display_unit(n)[1] for n in lv["names"]],
                       "low (-1)": np.asarray(lv["low"]) * scale, "high (+1)": np.asarray(lv["high"]) * scale})
    t6["centre (0)"] = 0.5 * (t6["low (-1)"] + t6["high (+1)"])
    sec.table(t6, caption=f"Ours; {best['bbd'].get('note', '')}")
    sec.table(_paper_display(paper.table6), caption="Paper Table 6.")
    bbd = pd.read_csv(inputs["bbd"])
    sec.table(_display(bbd, names), caption="Ours: Box–Behnken runs.")
    sec.table(paper.table7, caption="Paper Table 7.")

    # ---------------------------------------------------------------- Table 8
    sec = page.section("Table 8: quadratic model ANOVA (Design-Expert convention)")
    sec.table(pd.DataFrame(model["anova"]), caption="Ours: Type III partial SS, coded factors.")
    sec.table(pd.DataFrame([model["fit_statistics"]]), caption="Ours: fit statistics.")
    sec.table(paper.table8, caption="Paper Table 8 as printed (see the replay audit for its inconsistencies).")
    sec.pre("Coded:  " + model["coded_equation"]["text"] + "\nActual: " + (model["actual_equation"] or {}).get("text", ""))
    if model.get("notes"):
        sec.note(" ".join(model["notes"]))
    fit = QuadraticResult.from_dict(model)  # the model fit_bbd wrote, not a second fit
    scale, units = surface_axes(lv["names"])
    for label, png in figures.response_surfaces(fit, display_scale=scale, units=units, kind="surface"):
        sec.figure(png, caption=f"Response surface {label} (Fig. 4 analogue).", width="32%")

    # ---------------------------------------------------------------- optimum
    sec = page.section("Optimisation to the target force")

    def shown(k, v):
        scale, unit = display_unit(k)
        return f"{v * scale:.4g} {unit}"

    sec.table(pd.DataFrame([{"factor": k, "coded": opt["chosen"]["coded"][k], "natural (SI)": v,
                             "natural": shown(k, v)} for k, v in chosen.items()]),
              formats={"natural (SI)": ".6g"},
              caption=f"Chosen by rule '{opt['chosen']['rule']}': predicted {opt['chosen']['predicted']:.4f} N, D = {opt['chosen']['desirability']:.3f}.")
    sec.table(solutions_table(pd.DataFrame(opt["solutions"]).head(10), list(chosen)),
              caption="Ranked solutions (multi-start Nelder–Mead, deduplicated).")
    sec.figure(Path(inputs["level_set"]).read_bytes(), caption="The level set ŷ = target in coded units: every point on it is a D = 1 solution.", width="70%")
    if opt.get("notes"):
        sec.note(" ".join(opt["notes"]))

    # ---------------------------------------------------------------- verification
    sec = page.section("Verification (Fig. 5e analogue)")
    ver = pd.read_csv(inputs["verify"])
    sec.table(ver[["run", "block_seed", "max_force_n", "max_force_unsmoothed_n", "max_force_sampled_10hz_n"]],
              caption="Three DEM runs at the optimum, each on a specimen of a new seed.")
    pv = paper.published["verification"]
    sec.table(pd.DataFrame([one]), caption=f"One-sample t-test against the measured {target:g} N (SPSS fields). "
                                           f"Paper: mean {pv['mean_n']:g} N, error {pv['relative_error_percent']:g} %, P = {pv['p_value']:g}.")
    if "independent" in tt:
        sec.table(pd.DataFrame(tt["independent"]["rows"]) if "rows" in tt["independent"] else pd.DataFrame([tt["independent"]]),
                  caption="Independent-samples test against the physical replicates.")
    sec.figure(figures.verification_chart(list(ver["max_force_n"]), target), caption="Simulated replicates beside the measured mean.", width="50%")
    verify_runs = [d for d in runs if "/verify/" in str(d)]
    sec.figure(_png_curves(verify_runs, "Verification runs"), caption="Force–displacement curves at the optimum.")

    # ---------------------------------------------------------------- the paper's optimum
    sec = page.section("Our DEM at the paper's optimum")
    po = read_json(Path(inputs["paper_optimum"]) / "result.json")
    sec.table(pd.DataFrame([{
        "max_force_n": po["max_force_n"], "max_force_unsmoothed_n": po["max_force_unsmoothed_n"],
        "max_force_sampled_10hz_n": po["max_force_sampled_10hz_n"],
        f"ratio to the measured {target:g} N": po["max_force_n"] / target,
        "paper's EDEM at it [N]": paper.published["verification"]["mean_n"],
        "bonds_formed": po["bonds_formed"], "bonds_broken": po["bonds_broken"], "block_seed": po["block_seed"],
        "dt_s": po["dt_s"]}]),
        caption="The paper's calibrated set (table 'Calibrated parameters', column 'paper') punctured once on "
                "the base specimen: what our model makes of it, beside the paper's own EDEM mean of three "
                "runs. Not an input to the calibration.")
    sec.figure(_png_curves([inputs["paper_optimum"]], "At the paper's optimum"),
               caption="Force–displacement curve at the paper's optimum.", width="60%")

    # ---------------------------------------------------------------- replay + provenance
    sec = page.section("Paper replay audit")
    audit = pd.read_csv(inputs["audit"])
    verdict_col = "verdict" if "verdict" in audit else audit.columns[-1]
    sec.text(f"{len(audit)} published numbers recomputed from the paper's own data; "
             f"{int((audit[verdict_col].astype(str) == 'agrees').sum())} agree to the printed precision. "
             "Disagreements (highlighted) are explained in results/paper_replay/replay.html.")
    bad = audit[verdict_col].astype(str) == "disagrees"
    sec.table(audit[bad], caption="Published numbers that do not agree with the paper's own data.")

    sec = page.section("Provenance")
    sec.table(timings, caption=(
        "Time step and wall time per DEM job (result.json and Snakemake benchmark files). "
        "restarts: times the stability monitor stopped the run and it was rerun from the "
        f"start at {RESTART_DT_FACTOR:g} x dt (dt_s is the step that completed); "
        "max_contact_stability: the largest omega*dt of any contact in the run (the monitor's "
        "limit is options.max_contact_stability); dem_wall_s: the puncture itself, every "
        "attempt; job_wall_s: the whole job, loading and writing included."))
    sec.table(_versions(), caption=f"Software; git commit {_git_commit()}; machine {platform.node()} ({platform.machine()}).")
    sec.pre(yaml.safe_dump(json.loads(json.dumps(cfg)), sort_keys=False))
    return page.write(out_path)
