"""Profile a bonded paper-scale step with ``perf``: run it, then name numba's JIT code.

    PLUGCAL_NUMBA_CACHE=$(mktemp -d) perf record -F 999 -o perf.data \\
        .venv/bin/python benchmarks/perf_map.py [--duration 0.1]
    PLUGCAL_NUMBA_CACHE=$(mktemp -d) perf record -F 499 -o perf.data \\
        .venv/bin/python benchmarks/perf_map.py --block B.npz --params P.yaml
    perf report -i perf.data --no-children --sort symbol

``perf`` cannot name JIT code by itself (numba's ``NUMBA_ENABLE_PROFILING`` registered
nothing on this machine). After the run this script writes ``/tmp/perf-<pid>.map``, the
file ``perf report`` reads for JIT symbols, from the addresses of every function the
engine's kernels were compiled into (an empty numba cache is needed, hence the
``PLUGCAL_NUMBA_CACHE`` above: code loaded from the cache carries no LLVM module to
list). Each symbol is ``dispatcher::llvm_name``; helpers that LLVM emitted once per
module (``NRT_incref``) are named after the first module that holds them, not their
caller. The run: the config's specimen bonded at the paper's optimum, the mould removed,
``--duration`` seconds simulated; or, with ``--block`` and ``--params`` (a ``plugcal
puncture`` parameter file), a whole puncture test on the config's protocol.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from paper_block import bonded_block, puncture  # noqa: E402

from plugcal.dem import bond, contact, engine, neighbours, walls  # noqa: E402


def jit_symbols():
    """``(address, name)`` of every compiled function of the engine's dispatchers."""
    found, seen = [], set()
    for module in (engine, bond, neighbours, contact, walls):
        for attr in dir(module):
            dispatcher = getattr(module, attr)
            for cres in getattr(dispatcher, "overloads", {}).values():
                lib = cres.library
                for library in [lib, *getattr(lib, "_linking_libraries", [])]:
                    ir_module = getattr(library, "_final_module", None)
                    if ir_module is None or (id(library), attr) in seen:
                        continue
                    seen.add((id(library), attr))
                    for fn in ir_module.functions:
                        if fn.is_declaration:
                            continue
                        address = library._codegen._engine.get_function_address(fn.name)
                        if address:
                            found.append((address, f"{attr}::{fn.name[:80]}"))
    return sorted(found)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(ROOT / "config/config.yaml"))
    ap.add_argument("--duration", type=float, default=0.1, help="simulated seconds")
    ap.add_argument("--block", help="specimen file: profile a whole puncture test of it")
    ap.add_argument("--params", help="the puncture test's parameter file (with --block)")
    args = ap.parse_args(argv)
    if args.block:
        result = puncture(args.config, args.block, args.params)["result"]
        print(f"peak {result['max_force_n']:.6f} N, {result['steps']} steps, "
              f"{result['wall_seconds']:.1f} s", file=sys.stderr)
    else:
        sim = bonded_block(config=args.config)
        sim.set_wall_active("mould", False)
        sim.run(duration=2e-3)
        t0, s0 = time.perf_counter(), sim.step
        sim.run(duration=args.duration)
        print(f"{(time.perf_counter() - t0) / (sim.step - s0) * 1e6:.0f} us per step over "
              f"{sim.step - s0} steps", file=sys.stderr)
    symbols = jit_symbols()
    if not symbols:
        sys.exit("no JIT code to name: the kernels came from the numba cache "
                 "(set PLUGCAL_NUMBA_CACHE to an empty directory)")
    with open(f"/tmp/perf-{os.getpid()}.map", "w") as fh:
        for k, (address, name) in enumerate(symbols):
            size = symbols[k + 1][0] - address if k + 1 < len(symbols) else 0x10000
            fh.write(f"{address:x} {size:x} {name}\n")
    print(f"{len(symbols)} JIT symbols written to /tmp/perf-{os.getpid()}.map", file=sys.stderr)


if __name__ == "__main__":
    main()
