#!/usr/bin/env python3
"""Time SLICOT's H-infinity synthesis against the toolkit's on the same plants.

    pip install 'control==0.10.2' 'slycot==0.7.1' 'numpy==2.4.6'
    python3 benches/compare/hinfsyn_sb10.py            # SLICOT, then `cargo bench --bench hinf`
    python3 benches/compare/hinfsyn_sb10.py --no-rust  # SLICOT only

Plants: testkit::hinf_plant(1000 n + 10, n, (m1, m2, p1, p2) = (2, 1, 2, 1)), rebuilt by
tests/reference/rng.py. SB10FD at gamma = 1.2 * the optimum (the optimum from
tests/reference/data/hinf_sb10.json, or computed here for n = 4 and 128 by the same
bisection); python-control's hinfsyn (SB10AD, job 3) once per size up to n = 32 (it took
minutes beyond). Single-threaded OpenBLAS; median of 15 batches for SB10FD.
"""

import json
import os
import re
import subprocess
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import control as ct  # noqa: E402
import numpy as np  # noqa: E402
import slycot  # noqa: E402

HERE = os.path.dirname(__file__)
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "reference"))
sys.path.insert(0, HERE)
import hinf_sb10  # noqa: E402
import rng  # noqa: E402
from common import median_time  # noqa: E402

SIZES = (4, 8, 16, 32, 64, 128)
DIMS = (2, 1, 2, 1)


def rust_times():
    root = os.path.join(HERE, "..", "..")
    out = subprocess.run(["cargo", "bench", "--bench", "hinf"], cwd=root, capture_output=True,
                         text=True, check=True).stdout
    unit = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    times = {}
    for m in re.finditer(r"(hinf_\w+)/(\d+)\s+time:\s+\[\S+ \S+ (\S+) (\S+)", out):
        times[(m.group(1), int(m.group(2)))] = float(m.group(3)) * unit[m.group(4)]
    return times


def main():
    print(f"slycot {slycot.__version__}, control {ct.__version__}, numpy {np.__version__}")
    data = json.load(open(os.path.join(HERE, "..", "..", "tests", "reference", "data",
                                       "hinf_sb10.json")))
    recorded = {r["seed"]: r["gamma_opt"] for r in data["random"]}
    fd, ad = {}, {}
    print(f"{'n':>5} {'gamma_opt':>12} {'SB10FD':>12} {'hinfsyn (SB10AD)':>18}")
    for n in SIZES:
        seed = 1000 * n + 10
        a, b, c, d = hinf_sb10.blocks_to_abcd(rng.hinf_plant(seed, n, DIMS, False))
        gopt = recorded.get(seed) or hinf_sb10.optimum(a, b, c, d, 1, 1)
        g = 1.2 * gopt
        fd[n] = median_time(lambda: slycot.sb10fd(n, 3, 3, 1, 1, g, a, b, c, d))
        col = ""
        if n <= 32:
            p = ct.ss(a, b, c, d)
            t = time.perf_counter()
            ct.hinfsyn(p, 1, 1)
            ad[n] = time.perf_counter() - t
            col = f"{ad[n] * 1e3:>15.1f} ms"
        print(f"{n:>5} {gopt:>12.6g} {fd[n] * 1e3:>9.3f} ms {col}", flush=True)
    if "--no-rust" in sys.argv:
        return
    r = rust_times()
    print(f"\n{'n':>5} {'fixed':>10} {'/SB10FD':>8} {'+verify':>10} {'full':>11} {'/SB10FD':>8}")
    for n in SIZES:
        f, v, u = r.get(("hinf_fixed", n)), r.get(("hinf_verify", n)), r.get(("hinf_full", n))
        if f is None or u is None:
            continue
        print(f"{n:>5} {f * 1e3:>7.3f} ms {f / fd[n]:>8.2f} {(v or 0) * 1e3:>7.2f} ms "
              f"{u * 1e3:>8.1f} ms {u / fd[n]:>8.2f}")


if __name__ == "__main__":
    main()
