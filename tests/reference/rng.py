"""Bit-for-bit Python twin of crates/testkit: SplitMix64 and the seeded test problems.

Uniform numbers use exact arithmetic only (k / 2**52 - 1 for a 53-bit k), so the matrices
here are identical to the ones the Rust tests build from the same seed. Derived products
(C'C, FF') are formed in floating point on both sides and agree to rounding.
"""

import numpy as np

MASK = (1 << 64) - 1


class Rng:
    def __init__(self, seed):
        self.state = seed & MASK

    def next_u64(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        return z ^ (z >> 31)

    def uniform(self):
        k = self.next_u64() >> 11
        return float(k) * (1.0 / float(1 << 52)) - 1.0

    def mat(self, nrows, ncols):
        m = np.zeros((nrows, ncols))
        for j in range(ncols):
            for i in range(nrows):
                m[i, j] = self.uniform()
        return m


def lqr_problem(seed, n, m):
    """testkit::lqr_problem: A = rand(n,n)*2/sqrt(n) (spectral radius about 1.15, so some
    modes are unstable), B, Q = C'C + 0.1 I, R = FF' + I."""
    rng = Rng(seed)
    a = rng.mat(n, n) * (2.0 / np.sqrt(n))
    b = rng.mat(n, m)
    c = rng.mat(n, n)
    f = rng.mat(m, m)
    q = c.T @ c + 0.1 * np.eye(n)
    r = f @ f.T + np.eye(m)
    return a, b, q, r


def hinf_are_problem(seed, n):
    """testkit::hinf_are_problem: the X-Riccati equation of an H-infinity problem,
    A = rand(n,n)*2/sqrt(n) - 1.5 I (stable), B1, B2 n-by-2, G = B2 B2' - B1 B1' / gamma^2 (indefinite), Q = C1'C1, gamma = 2."""
    rng = Rng(seed)
    a = rng.mat(n, n) * (2.0 / np.sqrt(n)) - 1.5 * np.eye(n)
    b1 = rng.mat(n, 2)
    b2 = rng.mat(n, 2)
    c1 = rng.mat(2, n)
    gamma = 2.0
    g = b2 @ b2.T - (b1 @ b1.T) / (gamma * gamma)
    q = c1.T @ c1
    return a, g, q


def stable_system(seed, n, m, p, with_d):
    """testkit::stable_system: block-diagonal stable A with known poles (lightly damped
    pairs common), strictly block-upper coupling, permuted states; B, C, D uniform."""
    rng = Rng(seed)
    a = np.zeros((n, n))
    block_of = [0] * n
    k = 0
    nblock = 0
    while k < n:
        u = rng.uniform()
        if k + 1 < n and u < 0.4:
            omega = 0.1 + 9.9 * (rng.uniform() + 1.0) / 2.0
            t = rng.uniform()
            zeta = 1e-4 if t < -0.5 else (1e-2 if t < 0.0 else 0.05 + 0.95 * t)
            sigma = -zeta * omega
            a[k, k] = sigma
            a[k + 1, k + 1] = sigma
            a[k, k + 1] = omega
            a[k + 1, k] = -omega
            block_of[k] = nblock
            block_of[k + 1] = nblock
            k += 2
        else:
            a[k, k] = -(0.01 + 9.99 * (rng.uniform() + 1.0) / 2.0)
            block_of[k] = nblock
            k += 1
        nblock += 1
    for j in range(n):
        for i in range(n):
            if block_of[i] < block_of[j]:
                a[i, j] = 0.5 * rng.uniform()
    perm = list(range(n))
    for i in range(n - 1, 0, -1):
        j = rng.next_u64() % (i + 1)
        perm[i], perm[j] = perm[j], perm[i]
    a = a[np.ix_(perm, perm)]
    b = rng.mat(n, m)
    c = rng.mat(p, n)
    d = rng.mat(p, m) if with_d else np.zeros((p, m))
    return a, b, c, d


def hinf_plant(seed, n, dims, with_d11):
    """testkit::hinf_plant: A = rand(n,n)*2/sqrt(n) - I, B1, B2, C1, C2, D12, D21
    uniform, D11 = rand/2 or 0, D22 = 0. Returns [A, B1, B2, C1, C2, D11, D12, D21, D22]."""
    m1, m2, p1, p2 = dims
    rng = Rng(seed)
    a = rng.mat(n, n) * (2.0 / np.sqrt(n)) - np.eye(n)
    b1 = rng.mat(n, m1)
    b2 = rng.mat(n, m2)
    c1 = rng.mat(p1, n)
    c2 = rng.mat(p2, n)
    d12 = rng.mat(p1, m2)
    d21 = rng.mat(p2, m1)
    d11 = rng.mat(p1, m1) * 0.5 if with_d11 else np.zeros((p1, m1))
    return [a, b1, b2, c1, c2, d11, d12, d21, np.zeros((p2, m2))]
