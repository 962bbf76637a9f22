"""Shared pieces of the LIGGGHTS reference decks (issue 3, item 5, case (a)).

Both ``make_pack.py`` (settling) and ``run_liggghts.py`` (timed run) build their
input decks from the functions below, so the two use exactly the same contact
model and material parameters.

Case (a) parameters (paper Table 1, ``config/paper/table1_material.yaml``):

* particles (atom type 1): R = 1 mm, rho = 395 kg/m^3, E = 1.25 MPa, nu = 0.43
* walls (atom type 2, stainless steel): E = 7.0e10 Pa, nu = 0.35
* particle-particle: e = 0.20, mu_s = 0.65, mu_r = 0.43
* particle-wall:     e = 0.21, mu_s = 0.44, mu_r = 0.13
* box interior 40 mm x 40 mm, floor z = 0, gravity -9.81 m/s^2 along z
* dt = 2e-5 s, neighbour skin 0.2 mm, ``neigh_modify delay 0``
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

# --- geometry -----------------------------------------------------------------------------
BOX_X = 0.04  # m, interior
BOX_Y = 0.04  # m, interior
RADIUS = 1.0e-3  # m
DENSITY = 395.0  # kg/m^3

# --- materials (type 1 = substrate particles, type 2 = stainless-steel walls) ------------------
YOUNG = (1.25e6, 7.0e10)  # Pa
POISSON = (0.43, 0.35)
# peratomtypepair matrices, row-major [11, 12, 21, 22]; the 22 entry (wall-wall) is never
# used and is set equal to the particle-wall value.
RESTITUTION = (0.20, 0.21, 0.21, 0.21)
FRICTION = (0.65, 0.44, 0.44, 0.44)
ROLLING_FRICTION = (0.43, 0.13, 0.13, 0.13)

GRAVITY = 9.81  # m/s^2, along -z
DT = 2.0e-5  # s
SKIN = 2.0e-4  # m

ROLLING_MODEL = "cdt"  # 'cdt' is available in Debian's LIGGGHTS 3.8.0 (epsd2 is the fallback)
MODEL = f"model hertz tangential history rolling_friction {ROLLING_MODEL}"

# LIGGGHTS seeds must be primes > 10000.
SEEDS = (15485863, 32452843, 49979687)

LIGGGHTS_BIN_CANDIDATES = ("liggghts", "lmp_auto", "lmp_serial", "lmp_mpi")


def liggghts_binary() -> str:
    for name in LIGGGHTS_BIN_CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    raise FileNotFoundError(
        "no LIGGGHTS binary found (tried %s); apt-get install -y liggghts" % ", ".join(LIGGGHTS_BIN_CANDIDATES)
    )


def liggghts_version(binary: str | None = None) -> str:
    """Version banner, e.g. 'LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd'."""
    binary = binary or liggghts_binary()
    out = subprocess.run(
        [binary, "-log", "none", "-echo", "none"],
        input="", capture_output=True, text=True, timeout=60,
    ).stdout
    m = re.search(r"LIGGGHTS \(Version (.*?)\)", out)
    return m.group(1) if m else out.strip().splitlines()[0] if out.strip() else "unknown"


def header_block() -> str:
    """atom style, units and the LIGGGHTS material-range overrides."""
    return "\n".join([
        "atom_style      granular",
        "atom_modify     map array",
        "boundary        f f f",
        "newton          off",
        "communicate     single vel yes",
        "units           si",
        # E = 1.25 MPa is below LIGGGHTS' SI sanity range [5e6, 1e9] on one side and the
        # steel 7e10 Pa above it on the other: both checks must be switched off explicitly.
        "soft_particles  yes",
        "hard_particles  yes",
    ]) + "\n"


def _fmt(values) -> str:
    return " ".join(repr(float(v)) for v in values)


def model_string(rolling: str | None = ROLLING_MODEL) -> str:
    """'model hertz tangential history [rolling_friction <rolling>]'."""
    base = "model hertz tangential history"
    return base if rolling in (None, "off") else f"{base} rolling_friction {rolling}"


def physics_block(rolling: str | None = ROLLING_MODEL, friction=FRICTION, rolling_friction=ROLLING_FRICTION) -> str:
    """Neighbour settings, materials, pair style, gravity, walls, integrator (after create_box/read_data).

    The defaults are case (a); make_pack.py overrides them for its frictionless compaction stage.
    """
    model = model_string(rolling)
    lines = [
        f"neighbor        {SKIN!r} bin",
        "neigh_modify    delay 0",
        "",
        f"fix m1 all property/global youngsModulus peratomtype {_fmt(YOUNG)}",
        f"fix m2 all property/global poissonsRatio peratomtype {_fmt(POISSON)}",
        f"fix m3 all property/global coefficientRestitution peratomtypepair 2 {_fmt(RESTITUTION)}",
        f"fix m4 all property/global coefficientFriction peratomtypepair 2 {_fmt(friction)}",
        f"fix m5 all property/global coefficientRollingFriction peratomtypepair 2 {_fmt(rolling_friction)}",
        "",
        f"pair_style      gran {model}",
        "pair_coeff      * *",
        f"timestep        {DT!r}",
        f"fix gravi all gravity {GRAVITY!r} vector 0.0 0.0 -1.0",
        "",
        # floor and four side walls, all of material type 2 (stainless steel)
        f"fix wz0 all wall/gran {model} primitive type 2 zplane 0.0",
        f"fix wx0 all wall/gran {model} primitive type 2 xplane 0.0",
        f"fix wx1 all wall/gran {model} primitive type 2 xplane {BOX_X!r}",
        f"fix wy0 all wall/gran {model} primitive type 2 yplane 0.0",
        f"fix wy1 all wall/gran {model} primitive type 2 yplane {BOX_Y!r}",
        "",
        "fix integr all nve/sphere",
    ]
    return "\n".join(lines) + "\n"


_LOOP_RE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def parse_loop_times(log_text: str) -> list[dict]:
    return [
        {"wall_s": float(m.group(1)), "procs": int(m.group(2)), "steps": int(m.group(3)), "atoms": int(m.group(4))}
        for m in _LOOP_RE.finditer(log_text)
    ]


def parse_thermo(log_text: str) -> list[list[dict]]:
    """All thermo tables of a log, each a list of {column: float} rows."""
    tables: list[list[dict]] = []
    lines = log_text.splitlines()
    i = 0
    while i < len(lines):
        toks = lines[i].split()
        if toks and toks[0] == "Step":
            cols = toks
            rows = []
            i += 1
            while i < len(lines):
                t = lines[i].split()
                if len(t) != len(cols):
                    if lines[i].startswith("Loop time"):
                        break
                    i += 1  # e.g. insertion progress messages
                    continue
                try:
                    rows.append(dict(zip(cols, map(float, t))))
                except ValueError:
                    break
                i += 1
            tables.append(rows)
        i += 1
    return tables


def run_deck(deck_text: str, workdir: Path, procs: int = 1, name: str = "in.deck", timeout: float = 3600) -> tuple[str, list[str]]:
    """Write the deck into *workdir* and run LIGGGHTS on it; returns (log text, command)."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / name).write_text(deck_text)
    binary = liggghts_binary()
    # Not "-screen none": LIGGGHTS 3.8.0 Region::reset_random() fprintf()s to a NULL screen and
    # segfaults; the screen output is captured (and discarded) instead.
    cmd = [binary, "-in", name, "-log", "log.liggghts", "-echo", "none"]
    if procs > 1:
        mpirun = shutil.which("mpirun")
        if mpirun is None:
            raise FileNotFoundError("mpirun not found (apt-get install -y openmpi-bin)")
        cmd = [mpirun, "--allow-run-as-root", "-np", str(procs), "--bind-to", "core"] + cmd
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=timeout)
    (workdir / "screen.txt").write_text(proc.stdout + proc.stderr)
    log_path = workdir / "log.liggghts"
    log = log_path.read_text() if log_path.exists() else ""
    if proc.returncode != 0 or "ERROR" in log:
        raise RuntimeError(
            f"LIGGGHTS failed (rc={proc.returncode}) in {workdir}:\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}\n{log[-2000:]}"
        )
    return log, cmd


def write_data_file(xyzr, path: Path, z_hi: float | None = None, ptype: int = 1) -> None:
    """LIGGGHTS data file for atom_style granular: 'id type diameter density x y z'.

    The box is the 40 x 40 mm interior in x and y (walls at its faces) and runs from the floor
    z = 0 to 3 mm above the highest sphere in z, so that a 2-process run is split along x or y.
    """
    import numpy as np

    xyzr = np.asarray(xyzr, dtype=float)
    top = float(np.max(xyzr[:, 2] + xyzr[:, 3]))
    z_hi = top + 3.0e-3 if z_hi is None else z_hi
    lines = [
        "LIGGGHTS data file, case (a) benchmark pack (generated by benchmarks/liggghts)",
        "",
        f"{len(xyzr)} atoms",
        "2 atom types",
        "",
        f"0.0 {BOX_X!r} xlo xhi",
        f"0.0 {BOX_Y!r} ylo yhi",
        f"0.0 {z_hi!r} zlo zhi",
        "",
        "Atoms",
        "",
    ]
    for k, (x, y, z, r) in enumerate(xyzr, start=1):
        lines.append(f"{k} {ptype} {2.0 * float(r):.17g} {DENSITY:.17g} {float(x):.17g} {float(y):.17g} {float(z):.17g}")
    Path(path).write_text("\n".join(lines) + "\n")


def unoptimized_model_warning(workdir: Path) -> bool:
    """True if LIGGGHTS warned that the contact model is not in its compiled whitelist."""
    p = Path(workdir) / "screen.txt"
    return p.exists() and "not located in any whitelist" in p.read_text()
