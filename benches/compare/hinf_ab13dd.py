#!/usr/bin/env python3
"""Time SLICOT AB13DD (via slycot) against the toolkit's `hinf_norm` on the same systems.

    pip install 'slycot==0.7.1' 'numpy==2.4.6'
    python3 benches/compare/hinf_ab13dd.py            # AB13DD, then `cargo bench --bench lti -- hinf_norm/`

Systems: testkit::stable_system(42 + n, n, 2, 2, with_d = true), rebuilt by
tests/reference/rng.py. AB13DD with tol = 1e-10 (python-control's default) and no
equilibration; the toolkit with its default relative tolerance 1e-10. Single-threaded
OpenBLAS. Median of 15 batches for AB13DD, criterion's estimate for the toolkit.
"""

import os
import re
import subprocess
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import slycot  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tests", "reference"))
import rng  # noqa: E402

sys.path.insert(0, os.path.dirname(__file__))
from common import median_time  # noqa: E402

SIZES = (4, 8, 16, 32, 64, 128)




def rust_times():
    root = os.path.join(os.path.dirname(__file__), "..", "..")
    out = subprocess.run(["cargo", "bench", "--bench", "lti", "--", "hinf_norm/"], cwd=root,
                         capture_output=True, text=True, check=True).stdout
    unit = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    return {int(m.group(1)): float(m.group(2)) * unit[m.group(3)]
            for m in re.finditer(r"hinf_norm/(\d+)\s+time:\s+\[\S+ \S+ (\S+) (\S+)", out)}


def main():
    print(f"slycot {slycot.__version__}, numpy {np.__version__}")
    slicot = {}
    for n in SIZES:
        a, b, c, d = rng.stable_system(42 + n, n, 2, 2, True)
        e = np.eye(n)
        slicot[n] = median_time(lambda: slycot.ab13dd("C", "I", "N", "D", n, 2, 2, a, e, b, c, d, 1e-10))
    if "--no-rust" in sys.argv:
        for n in SIZES:
            print(f"{n:>5} AB13DD {slicot[n] * 1e6:10.1f} us")
        return
    rust = rust_times()
    print(f"{'n':>5} {'hinf_norm':>12} {'AB13DD':>12} {'ratio':>7}")
    for n in SIZES:
        print(f"{n:>5} {rust[n] * 1e6:>9.1f} us {slicot[n] * 1e6:>9.1f} us {rust[n] / slicot[n]:>7.2f}")


if __name__ == "__main__":
    main()
