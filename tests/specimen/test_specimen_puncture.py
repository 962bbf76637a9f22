"""The virtual puncture test on a small block: protocol, trends, determinism, errors."""

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from plugcal.errors import PlugcalError
from plugcal.specimen.puncture import BondParams, ConeSpec, PunctureSpec, run_puncture

BASE = BondParams(contact_radius=1.6e-3, normal_stiffness=7.3e6, tangential_stiffness=6.775e6,
                  critical_normal_stress=2600.0, critical_tangential_stress=2600.0,
                  bond_radius=1.813e-3)
SPEC = PunctureSpec(dt=1e-5, depth_fraction=0.3, trigger_force=0.05, output_interval=2e-3,
                    max_overlap_fraction=5.0,
                    cone=ConeSpec(included_angle=60.0, base_diameter=0.004, shank_height=0.004))


@pytest.fixture(scope="module")
def base_run(small_block, materials):
    return run_puncture(small_block, BASE, SPEC, *materials)


def test_protocol_stroke_trigger_and_maxima(base_run, small_block):
    res, curve, samples = base_run["result"], base_run["curve"], base_run["samples"]
    # displacement is counted from the first interval whose mean force reaches the trigger
    first = curve.index[curve["force_n"] >= SPEC.trigger_force][0]
    assert curve.loc[first, "displacement_m"] == pytest.approx(0.0, abs=1e-12)
    assert curve["displacement_m"].max() >= SPEC.depth_fraction * small_block.top - 1e-9
    assert res["stroke_m"] == pytest.approx(SPEC.depth_fraction * small_block.top)
    # the cone moves at 30 mm/s
    v = np.diff(curve["cone_apex_z_m"]) / np.diff(curve["t_s"])
    np.testing.assert_allclose(v, -SPEC.speed, rtol=1e-6)
    # smoothing cannot raise the maximum above the unsmoothed one; the 10 Hz samples
    # are a subset of the dense signal
    assert 0 < res["max_force_n"] <= res["max_force_unsmoothed_n"] + 1e-12
    assert res["max_force_sampled_10hz_n"] <= res["max_force_unsmoothed_n"] + 1e-12
    assert np.all(np.isin(samples["t_s"].round(9), curve["t_s"].round(9)))
    np.testing.assert_allclose(np.diff(samples["t_s"]), SPEC.sample_interval, rtol=1e-6)
    # bonds form on every pair closer than twice the contact radius
    d = np.linalg.norm(small_block.x[:, None] - small_block.x[None], axis=-1)
    assert res["bonds_formed"] == int(np.triu(d < 2 * BASE.contact_radius, 1).sum())


def test_lost_particle_count_is_tracked(base_run):
    # particles leaving the (wide) domain are counted per output; none may be lost before
    # the maximum, or the maximum would be that of a block whose bonds were cut by removal
    res, lost = base_run["result"], base_run["curve"]["particles_lost"].to_numpy()
    assert np.all(np.diff(lost) >= 0) and lost[-1] == res["lost_particles"]
    assert res["lost_particles_at_max"] == 0
    assert 0 <= res["bonds_broken_at_max"] <= res["bonds_broken"]


def test_deterministic(base_run, small_block, materials):
    """The same run twice: the same curve (and ``on_record`` sees every force record)."""
    seen = []
    again = run_puncture(small_block, BASE, SPEC, *materials,
                         on_record=lambda sim: seen.append((sim.time, sim.records[-1].time)))
    np.testing.assert_array_equal(again["curve"]["force_n"], base_run["curve"]["force_n"])
    np.testing.assert_array_equal([t for t, _ in seen], again["curve"]["t_s"])
    assert all(t == r for t, r in seen)


@pytest.mark.parametrize("field", ["normal_stiffness", "bond_radius", "critical_normal_stress"])
def test_stiffer_or_stronger_bonds_raise_the_force(field, base_run, small_block, materials):
    weak = dataclasses.replace(BASE, **{field: getattr(BASE, field) / 3})
    res = run_puncture(small_block, weak, SPEC, *materials)["result"]
    assert res["max_force_n"] < base_run["result"]["max_force_n"]


def test_cone_that_misses_the_block(small_block, materials):
    spec = dataclasses.replace(SPEC, cone=dataclasses.replace(SPEC.cone, offset=(0.05, 0.0)))
    with pytest.raises(PlugcalError, match="misses the block"):
        run_puncture(small_block, BASE, spec, *materials)


@pytest.mark.parametrize("key, value, match", [
    ("bond_radius", -1.0, "outside the physical range"),
    ("normal_stiffness", 7.3, "outside the physical range"),
    ("normal_stiffness", "stiff", "not a number"),
])
def test_bad_parameters(key, value, match):
    data = {**dataclasses.asdict(BASE), key: value}
    with pytest.raises(PlugcalError, match=match):
        BondParams.from_mapping(data)
    with pytest.raises(PlugcalError, match="unknown key"):
        BondParams.from_mapping({**dataclasses.asdict(BASE), "colour": 1})


def test_cli_puncture_and_error_paths(small_block, tmp_path):
    block = small_block.save(tmp_path / "block.npz")
    params = tmp_path / "p.yaml"
    params.write_text(yaml.safe_dump(dataclasses.asdict(BASE)))
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text(yaml.safe_dump({"puncture": {**{k: v for k, v in dataclasses.asdict(SPEC).items() if k != "cone"},
                                                "cone": {"included_angle": 60.0, "base_diameter": 0.004, "shank_height": 0.004}}}))
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "plugcal", "puncture", "--block", str(block), "--params", str(params),
           "--config", str(cfg), "--out", str(out)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    res = json.loads((out / "result.json").read_text())
    assert res["max_force_n"] > 0
    for name in ("force_displacement.csv", "samples_10hz.csv", "final_state.npz"):
        assert (out / name).is_file()
    # a corrupt block file: one line, exit 2, no output directory
    bad = tmp_path / "bad.npz"
    bad.write_text("garbage")
    out2 = tmp_path / "run2"
    bad_cmd = [str(bad) if c == str(block) else str(out2) if c == str(out) else c for c in cmd]
    done = subprocess.run(bad_cmd, capture_output=True, text=True)
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "not a valid block file" in done.stderr
    assert not out2.exists()


def test_protocol_defaults_are_the_engine_defaults():
    # the puncture protocol mirrors the engine's numerical options; a default changed in
    # one place only would make `plugcal puncture` and a scene file disagree
    from plugcal.dem import Options

    spec, options = PunctureSpec(), Options()
    assert spec.dt_bond_fraction == options.auto_dt_bond_fraction
    assert spec.dt_rayleigh_fraction == options.auto_dt_rayleigh_fraction
    assert spec.clamp_normal_force == options.clamp_normal_force
    assert spec.max_contact_stability == options.max_contact_stability


@pytest.mark.parametrize("fraction", [0.0, 1.0])
@pytest.mark.parametrize("key", ["dt_bond_fraction", "dt_rayleigh_fraction"])
def test_time_step_fraction_outside_zero_one_is_refused(key, fraction):
    spec = dataclasses.replace(SPEC, dt="auto", **{key: fraction})
    with pytest.raises(PlugcalError, match=f"puncture.{key} must be in"):
        spec.validate()


def test_auto_step_reruns_smaller_when_the_stability_monitor_stops_it(small_block, materials):
    from plugcal.dem.simulation import UnstableStepError
    from plugcal.specimen.puncture import RESTART_DT_FACTOR

    auto = dataclasses.replace(SPEC, dt="auto")
    first = run_puncture(small_block, BASE, auto, *materials)["result"]
    assert first["dt_restarts"] == [] and 0 < first["max_contact_stability"] < 1.0
    # a limit the auto step reaches, but 0.8 of that step does not: exactly one rerun
    limit = 0.9 * first["max_contact_stability"]
    guarded = run_puncture(small_block, BASE, dataclasses.replace(auto, max_contact_stability=limit),
                           *materials)["result"]
    (restart,) = guarded["dt_restarts"]
    assert restart["dt_s"] == first["dt_s"] and restart["contact_stability"] > limit
    assert guarded["dt_s"] == pytest.approx(RESTART_DT_FACTOR * first["dt_s"], rel=1e-12)
    assert guarded["max_contact_stability"] <= limit
    # a fixed step is never changed behind the user's back
    fixed = dataclasses.replace(SPEC, dt=first["dt_s"], max_contact_stability=limit)
    with pytest.raises(UnstableStepError, match="unstable time step"):
        run_puncture(small_block, BASE, fixed, *materials)


# --- model switches (docs/edem-parity.md) ---------------------------------------------------
def test_puncture_defaults_are_the_schemas():
    """One home per default: every ``puncture:`` default of the workflow schema is the
    :class:`PunctureSpec` default (the CLI and the workflow run a point under one protocol)."""
    from pathlib import Path

    schema = yaml.safe_load((Path(__file__).resolve().parents[2] / "workflow" / "schemas"
                             / "config.schema.yaml").read_text())
    props = schema["properties"]["puncture"]["properties"]
    spec = PunctureSpec()
    for key, prop in props.items():
        if key == "cone":
            for ck, cp in prop["properties"].items():
                assert list(getattr(spec.cone, ck)) == cp["default"] if ck == "offset" else \
                    getattr(spec.cone, ck) == cp["default"], ck
            continue
        assert "default" in prop, key
        assert getattr(spec, key) == prop["default"], key
    from plugcal.specimen.puncture import SWITCHES

    for key, allowed in SWITCHES.items():
        assert props[key]["enum"] == list(allowed), key
        assert getattr(spec, key) == allowed[0], key   # plugcal's own reading is the default


def test_unknown_switch_value_names_the_allowed_values():
    with pytest.raises(PlugcalError, match=r"puncture\.support must be one of \['free', 'tray'\]"):
        dataclasses.replace(SPEC, support="clamped").validate()


def test_shared_network_and_contact_lifetime(small_block, materials, base_run):
    """``bond_network: shared`` bonds the pairs within 2 x formation_contact_radius (a
    brute-force count), whatever X1; ``bond_lifetime: contact`` then breaks every bond
    whose centre distance passes 2 X1: at X1 just above the formation radius no intact
    bond is longer than 2 X1 at the end, while under ``stress`` some are."""
    from scipy.spatial.distance import pdist

    expected = int((pdist(small_block.x) < 2.1e-3).sum())
    assert expected < base_run["result"]["bonds_formed"]       # 2 x 1.6 mm bonds more pairs
    out = {}
    for x1 in (1.06e-3, 2.0e-3):
        for lifetime in ("stress", "contact"):
            spec = dataclasses.replace(SPEC, bond_network="shared", bond_lifetime=lifetime,
                                       formation_contact_radius=1.05e-3)
            run = run_puncture(small_block, dataclasses.replace(BASE, contact_radius=x1), spec,
                               *materials)
            assert run["result"]["bonds_formed"] == expected
            sim = run["simulation"]
            i, j, intact = sim.bonds()
            d = np.linalg.norm(sim.positions()[i] - sim.positions()[j], axis=1)
            out[x1, lifetime] = (int((d[intact] > 2 * x1).sum()), run["result"]["bonds_broken"])
    assert out[1.06e-3, "stress"][0] > 0 and out[1.06e-3, "contact"][0] == 0
    assert out[1.06e-3, "contact"][1] > out[1.06e-3, "stress"][1]
    assert out[2.0e-3, "contact"] == out[2.0e-3, "stress"]     # nothing stretches to 4 mm


def test_tray_support_friction_reading_and_peak_series(small_block, materials, base_run):
    """``support: tray`` keeps the mould walls in place (they carry load during the
    stroke; free-standing they are gone), ``dynamic_friction: ignored`` runs without
    rolling resistance, and ``peak_series`` picks which recorded maximum is the peak."""
    spec = dataclasses.replace(SPEC, support="tray", dynamic_friction="ignored", peak_series="sampled")
    run = run_puncture(small_block, BASE, spec, *materials)
    sim, res = run["simulation"], run["result"]
    assert abs(sim.wall_force("mould")).sum() > 0
    assert abs(base_run["simulation"].wall_force("mould")).sum() == 0
    assert all(it.rolling_friction == 0 for it in sim.scene.interactions)
    assert any(it.rolling_friction > 0 for it in base_run["simulation"].scene.interactions)
    assert res["max_force_n"] == res["max_force_sampled_10hz_n"] != res["max_force_smoothed_n"]
    base = base_run["result"]
    assert base["max_force_n"] == base["max_force_smoothed_n"]
    assert res["max_force_smoothed_n"] != base["max_force_smoothed_n"]
