#!/usr/bin/env python3
"""Time SLICOT SB02MD (via slycot) on the CARE problems of benches/riccati.rs.

    pip install 'slycot==0.7.1' 'numpy==2.4.6' 'scipy==1.17.1'
    python3 benches/compare/care_sb02md.py

times SB02MD here, then runs `cargo bench --bench riccati -- care` (the toolkit on the same
problems) and prints the ratios. `--no-rust` skips the cargo part.

Problems: testkit::lqr_problem(1, n, max(1, n // 4)), rebuilt by tests/reference/rng.py.
SB02MD is given G = B R^-1 B' (formed outside the timed region), as the toolkit's `care`
forms it inside. Single-threaded BLAS (OPENBLAS_NUM_THREADS=1) for a like-for-like run.
"""

import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import scipy.linalg  # noqa: E402
import slycot  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tests", "reference"))
import rng  # noqa: E402

sys.path.insert(0, os.path.dirname(__file__))
from common import median_time  # noqa: E402




def rust_times():
    """Median times (seconds) of the criterion `care/N` benches."""
    import re
    import subprocess

    root = os.path.join(os.path.dirname(__file__), "..", "..")
    out = subprocess.run(["cargo", "bench", "--bench", "riccati", "--", "care/"], cwd=root,
                         capture_output=True, text=True, check=True).stdout
    unit = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    times = {}
    for m in re.finditer(r"care/(\d+)\s+time:\s+\[\S+ \S+ (\S+) (\S+)", out):
        times[int(m.group(1))] = float(m.group(2)) * unit[m.group(3)]
    return times


def main():
    print(f"slycot {slycot.__version__}, numpy {np.__version__}, scipy {scipy.__version__}")
    slicot = {}
    print(f"{'n':>5} {'SB02MD scal=N':>15} {'SB02MD scal=G':>15} {'scipy care':>12}")
    for n in (4, 8, 16, 32, 64, 128):
        a, b, q, r = rng.lqr_problem(1, n, max(1, n // 4))
        g = b @ np.linalg.solve(r, b.T)
        g = 0.5 * (g + g.T)
        t_n = median_time(lambda: slycot.sb02md(n, a, g, q, "C", scal="N", sort="S"))
        t_g = median_time(lambda: slycot.sb02md(n, a, g, q, "C", scal="G", sort="S"))
        t_s = median_time(lambda: scipy.linalg.solve_continuous_are(a, b, q, r))
        slicot[n] = min(t_n, t_g)
        print(f"{n:>5} {t_n * 1e6:>12.1f} us {t_g * 1e6:>12.1f} us {t_s * 1e6:>9.1f} us")
    print(f"\n{'n':>5} {'LAPACK dgees (scipy schur)':>28}   # the schur/N bench's matrices")
    for n in (4, 8, 16, 32, 64, 128):
        a = rng.Rng(n).mat(n, n)
        print(f"{n:>5} {median_time(lambda: scipy.linalg.schur(a)) * 1e6:>25.1f} us")
    if "--no-rust" in sys.argv:
        return
    rust = rust_times()
    print(f"\n{'n':>5} {'toolkit care':>14} {'SB02MD':>14} {'ratio':>7}")
    for n in sorted(rust):
        print(f"{n:>5} {rust[n] * 1e6:>11.1f} us {slicot[n] * 1e6:>11.1f} us {rust[n] / slicot[n]:>7.2f}")


if __name__ == "__main__":
    main()
