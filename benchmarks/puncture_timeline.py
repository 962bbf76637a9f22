"""Where one puncture run spends its time along the stroke.

    .venv/bin/python benchmarks/puncture_timeline.py --block b.npz --params p.yaml [--config config/config.yaml]

Runs ``plugcal puncture``'s test (no files written) and, at every force record (each
``puncture.output_interval`` of simulated time), notes the wall clock, the neighbour-list
rebuilds, the bond columns still swept, the contacts and the particles lost. Prints one
Markdown row per 0.1 s of simulated time: wall time, µs per step, rebuilds per 1000
steps and the state at the end of the window.
"""

from __future__ import annotations

import argparse
import time

from paper_block import puncture


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--block", required=True)
    ap.add_argument("--params", required=True)
    ap.add_argument("--config", default="config/config.yaml")
    ap.add_argument("--window", type=float, default=0.1, help="simulated seconds per row")
    args = ap.parse_args(argv)
    rows = []

    def noting(sim):
        rows.append((time.perf_counter(), sim.time, sim.step, sim.rebuilds, sim._nb,
                     int(sim.contacts), sim.lost_particles))

    out = puncture(args.config, args.block, args.params, on_record=noting)
    r = out["result"]
    print(f"peak {r['max_force_n']:.4f} N at {r['displacement_at_max_m'] * 1e3:.2f} mm, trigger at "
          f"t = {r['trigger_time_s']:.3f} s, {r['steps']} steps, {r['wall_seconds']:.1f} s wall")
    print("| simulated t [s] | wall [s] | µs/step | rebuilds per 1000 steps | bonds swept | contacts | particles lost |")
    print("|---|---|---|---|---|---|---|")
    k = 0
    while k < len(rows) - 1:
        e = k
        while e < len(rows) - 1 and rows[e][1] - rows[k][1] < args.window - 1e-12:
            e += 1
        wall, steps = rows[e][0] - rows[k][0], rows[e][2] - rows[k][2]
        print(f"| {rows[k][1]:.2f}–{rows[e][1]:.2f} | {wall:.1f} | {wall / steps * 1e6:.0f} | "
              f"{(rows[e][3] - rows[k][3]) / steps * 1000:.1f} | {rows[e][4]} | {rows[e][5]} | {rows[e][6]} |")
        k = e


if __name__ == "__main__":
    main()
