#!/usr/bin/env python3
"""Record stabilising CARE and DARE solutions from SLICOT SB02MD (slycot) and scipy.

Regenerate with:   pip install 'slycot==0.7.1' 'scipy==1.17.1' 'numpy==2.4.6'
                   python3 tests/reference/care_slicot.py
It writes tests/reference/data/care_slicot.json, read by tests/care_reference.rs. The
problems are rebuilt from seeds by tests/reference/rng.py (bit-identical to crates/testkit).
Each LQR case is solved by SB02MD on G = B R^-1 B' and cross-checked against
scipy.linalg.solve_continuous_are; a case is recorded only if the two agree to 1e-10 and
the residual is below 1e-10. The H-infinity cases (indefinite G) come from SB02MD alone.
"""

import json
import os
import sys

import numpy as np
import scipy
import scipy.linalg
import slycot

sys.path.insert(0, os.path.dirname(__file__))
import rng  # noqa: E402


def residual(a, g, q, x):
    r = a.T @ x + x @ a - x @ g @ x + q
    den = 2 * np.linalg.norm(a.T @ x) + np.linalg.norm(x @ g @ x) + np.linalg.norm(q)
    return np.linalg.norm(r) / den


def sb02md(a, g, q):
    n = a.shape[0]
    x, rcond, w, s, u, _ = slycot.sb02md(n, a.copy(), g.copy(), q.copy(), "C", scal="G", sort="S")
    return x, rcond


def main():
    cases = []
    for n, m in [(2, 1), (4, 1), (4, 2), (8, 2), (16, 2), (16, 4), (32, 8), (64, 16), (128, 32)]:
        for seed in (1, 2):
            seed_id = 10_000 * n + 100 * m + seed
            a, b, q, r = rng.lqr_problem(seed_id, n, m)
            g = b @ np.linalg.solve(r, b.T)
            g = 0.5 * (g + g.T)
            x, rcond = sb02md(a, g, q)
            xs = scipy.linalg.solve_continuous_are(a, b, q, r)
            agree = np.linalg.norm(x - xs) / np.linalg.norm(x)
            res = residual(a, g, q, x)
            if agree > 1e-10 or res > 1e-10:
                print(f"skip lqr n={n} seed={seed_id}: scipy vs SB02MD {agree:.1e}, residual {res:.1e}")
                continue
            cases.append({"kind": "lqr", "seed": seed_id, "n": n, "m": m, "x": x.tolist(),
                          "sb02md_rcond": rcond, "scipy_vs_sb02md": agree, "residual": res})
            print(f"lqr n={n:3d} m={m} seed={seed_id}: residual {res:.1e}, scipy agreement {agree:.1e}")
    for n in (3, 6, 12, 24, 48):
        for seed in range(1, 6):
            seed_id = 50_000 + 100 * n + seed
            a, g, q = rng.hinf_are_problem(seed_id, n)
            try:
                x, rcond = sb02md(a, g, q)
            except (slycot.exceptions.SlycotError, slycot.exceptions.SlycotArithmeticError) as e:
                # No stabilising solution: record the Hamiltonian's eigenvalue nearest the
                # imaginary axis (numpy) so the Rust test can expect the named error.
                h = np.block([[a, -g], [-q, -a.T]])
                ev = np.linalg.eigvals(h)
                near = ev[np.argmin(np.abs(ev.real))]
                msg = " ".join(str(e).split())
                cases.append({"kind": "hinf_none", "seed": seed_id, "n": n, "sb02md_error": msg,
                              "nearest_eigenvalue": [near.real, near.imag]})
                print(f"no solution hinf n={n} seed={seed_id}: {msg} (nearest {near:.3e})")
                continue
            res = residual(a, g, q, x)
            closed = np.linalg.eigvals(a - g @ x)
            if res > 1e-11 or closed.real.max() >= 0:
                print(f"skip hinf n={n} seed={seed_id}: residual {res:.1e}")
                continue
            cases.append({"kind": "hinf", "seed": seed_id, "n": n, "x": x.tolist(),
                          "sb02md_rcond": rcond, "residual": res})
            print(f"hinf n={n:3d} seed={seed_id}: residual {res:.1e}")
    for n, m in [(2, 1), (4, 2), (8, 2), (16, 4), (32, 8), (64, 16), (128, 32)]:
        seed_id = 70_000_000 + 10_000 * n + 100 * m
        a, b, q, r = rng.lqr_problem(seed_id, n, m)
        g = b @ np.linalg.solve(r, b.T)
        g = 0.5 * (g + g.T)
        # With HINV = 'D' and SORT = 'S' slycot 0.7.1 returns the anti-stabilising solution
        # (closed loop outside the unit circle); HINV = 'I' (the inverse symplectic matrix)
        # with SORT = 'S' gives the stabilising one, checked below.
        x, rcond, w, _, _, _ = slycot.sb02md(n, a.copy(), g.copy(), q.copy(), "D", hinv="I",
                                             scal="G", sort="S")
        xs = scipy.linalg.solve_discrete_are(a, b, q, r)
        agree = np.linalg.norm(x - xs) / np.linalg.norm(x)
        k = np.linalg.solve(r + b.T @ x @ b, b.T @ x @ a)
        res_m = a.T @ x @ a - x - a.T @ x @ b @ k + q
        res = np.linalg.norm(res_m) / (np.linalg.norm(a.T @ x @ a) + np.linalg.norm(x)
                                       + np.linalg.norm(a.T @ x @ b @ k) + np.linalg.norm(q))
        radius = np.abs(np.linalg.eigvals(a - b @ k)).max()
        if agree > 1e-10 or res > 1e-10 or radius >= 1:
            print(f"skip dare n={n} seed={seed_id}: scipy vs SB02MD {agree:.1e}, residual {res:.1e}")
            continue
        cases.append({"kind": "dare", "seed": seed_id, "n": n, "m": m, "x": x.tolist(),
                      "sb02md_rcond": rcond, "scipy_vs_sb02md": agree, "residual": res})
        print(f"dare n={n:3d} m={m} seed={seed_id}: residual {res:.1e}, scipy agreement {agree:.1e}")
    out = {
        "source": "SLICOT SB02MD via slycot %s (scal='G', sort='S'); LQR and DARE cases cross-checked with scipy %s"
                  % (slycot.__version__, scipy.__version__),
        "generator": "tests/reference/care_slicot.py",
        "cases": cases,
    }
    path = os.path.join(os.path.dirname(__file__), "data", "care_slicot.json")
    with open(path, "w") as f:
        json.dump(out, f, separators=(",", ":"))
    print(f"wrote {len(cases)} cases to {path}")


if __name__ == "__main__":
    main()
