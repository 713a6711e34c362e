//! Real Schur decomposition A = Q·T·Qᵀ.
//!
//! Method: Householder reduction to upper Hessenberg form (faer's blocked
//! `hessenberg_in_place`), then the Francis implicit double-shift QR iteration with the
//! deflation criterion of Ahues & Tisseur, exceptional shifts every 10 iterations without
//! deflation, and 2×2 blocks standardised by [`lanv2`](crate::kernels::lanv2) — the algorithm of
//! LAPACK's dlahqr (Golub & Van Loan, *Matrix Computations*, 4th ed., §7.5).
//!
//! T is upper quasi-triangular: 1×1 blocks hold the real eigenvalues and standardised 2×2
//! blocks `[a b; c a]` with `b·c < 0` hold the complex pairs `a ± i·sqrt(−b·c)`.

use crate::kernels::{lanv2, larfg, Sq};
use crate::{check, Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::{c64, Mat, MatRef, Par};

/// A real Schur decomposition `A = Q·T·Qᵀ` with Q orthogonal and T upper quasi-triangular.
#[derive(Clone, Debug)]
pub struct Schur {
    /// The quasi-triangular Schur factor T.
    pub t: Mat<f64>,
    /// The orthogonal Schur vectors Q.
    pub q: Mat<f64>,
}

/// Computes the real Schur decomposition `A = Q·T·Qᵀ` of a square matrix.
///
/// # Errors
/// [`Error::NotSquare`], [`Error::NonFinite`], and [`Error::SchurNoConvergence`] if a block
/// fails to deflate within `30·max(10, n)` QR iterations (LAPACK's bound; not seen in practice).
///
/// # Example
/// ```
/// let a = faer::mat![[0.0, 1.0], [-2.0, -3.0]];
/// let s = riccati::schur(a.as_ref()).unwrap();
/// let mut ev: Vec<f64> = s.eigenvalues().iter().map(|l| l.re).collect();
/// ev.sort_by(f64::total_cmp);
/// assert!((ev[0] + 2.0).abs() < 1e-14 && (ev[1] + 1.0).abs() < 1e-14);
/// ```
pub fn schur(a: MatRef<'_, f64>) -> Result<Schur> {
    check::square("A", a)?;
    check::finite("A", a)?;
    let (t, q) = schur_sq(Sq::from_mat(a), "A")?;
    Ok(Schur {
        t: t.to_mat(),
        q: q.to_mat(),
    })
}

impl Schur {
    /// The eigenvalues in the order of the diagonal blocks of T (complex pairs with the
    /// positive imaginary part first).
    pub fn eigenvalues(&self) -> Vec<c64> {
        eigenvalues_of(&Sq::from_mat(self.t.as_ref()))
    }

    /// The diagonal blocks of T as `(first row, size)` with size 1 or 2.
    pub fn blocks(&self) -> Vec<(usize, usize)> {
        blocks_of(&Sq::from_mat(self.t.as_ref()))
    }
}

/// Blocks of a quasi-triangular matrix: `(start, size)`.
pub(crate) fn blocks_of(t: &Sq) -> Vec<(usize, usize)> {
    let n = t.n;
    let mut out = Vec::with_capacity(n);
    let mut k = 0;
    while k < n {
        let size = if k + 1 < n && t.get(k + 1, k) != 0.0 {
            2
        } else {
            1
        };
        out.push((k, size));
        k += size;
    }
    out
}

/// Eigenvalues of a standardised quasi-triangular matrix, block by block.
pub(crate) fn eigenvalues_of(t: &Sq) -> Vec<c64> {
    let mut ev = Vec::with_capacity(t.n);
    for (k, size) in blocks_of(t) {
        if size == 1 {
            ev.push(c64::new(t.get(k, k), 0.0));
        } else {
            let (a, b, c, d) = (
                t.get(k, k),
                t.get(k, k + 1),
                t.get(k + 1, k),
                t.get(k + 1, k + 1),
            );
            let re = 0.5 * (a + d);
            // Standardised blocks have a = d and b·c < 0; use the general formula anyway.
            let disc = 0.25 * (a - d) * (a - d) + b * c;
            if disc < 0.0 {
                let im = (-disc).sqrt();
                ev.push(c64::new(re, im));
                ev.push(c64::new(re, -im));
            } else {
                let s = disc.sqrt();
                ev.push(c64::new(re + s, 0.0));
                ev.push(c64::new(re - s, 0.0));
            }
        }
    }
    ev
}

/// Schur decomposition on a column-major buffer: returns (T, Q).
pub(crate) fn schur_sq(mut h: Sq, name: &'static str) -> Result<(Sq, Sq)> {
    let n = h.n;
    let mut z = hessenberg(&mut h);
    lahqr(&mut h, &mut z).map_err(|(index, iterations)| Error::SchurNoConvergence {
        name,
        index,
        iterations,
    })?;
    Ok((h, z)).map(|(t, q)| {
        debug_assert_eq!(t.n, n);
        (t, q)
    })
}

/// Reduces `h` to upper Hessenberg form in place and returns the orthogonal Q with
/// A = Q·H·Qᵀ (faer's blocked Householder reduction; Q accumulated from the block reflectors).
fn hessenberg(h: &mut Sq) -> Sq {
    let n = h.n;
    if n <= 2 {
        return Sq::identity(n);
    }
    let mut a = h.to_mat();
    let bs = faer::linalg::qr::no_pivoting::factor::recommended_block_size::<f64>(n - 1, n - 1);
    let mut householder = Mat::<f64>::zeros(bs, n - 1);
    let req = faer::linalg::evd::hessenberg::hessenberg_in_place_scratch::<f64>(
        n,
        bs,
        Par::Seq,
        Default::default(),
    )
    .or(
        faer::linalg::householder::apply_block_householder_sequence_on_the_right_in_place_scratch::<
            f64,
        >(n - 1, bs, n - 1),
    );
    let mut buf = MemBuffer::new(req);
    let stack = MemStack::new(&mut buf);
    faer::linalg::evd::hessenberg::hessenberg_in_place(
        a.as_mut(),
        householder.as_mut(),
        Par::Seq,
        stack,
        Default::default(),
    );
    let mut q = Mat::<f64>::identity(n, n);
    faer::linalg::householder::apply_block_householder_sequence_on_the_right_in_place_with_conj(
        a.as_ref().submatrix(1, 0, n - 1, n - 1),
        householder.as_ref(),
        faer::Conj::No,
        q.as_mut().submatrix_mut(1, 1, n - 1, n - 1),
        Par::Seq,
        stack,
    );
    for j in 0..n {
        for i in 0..n {
            h.set(i, j, if i > j + 1 { 0.0 } else { a[(i, j)] });
        }
    }
    Sq::from_mat(q.as_ref())
}

/// Francis double-shift QR on an upper Hessenberg `h`, accumulating into `z` (LAPACK dlahqr
/// with WANTT = WANTZ = true, ILO = 1, IHI = N). On failure returns (row, iterations).
pub(crate) fn lahqr(h: &mut Sq, z: &mut Sq) -> core::result::Result<(), (usize, usize)> {
    let n = h.n;
    if n == 0 {
        return Ok(());
    }
    if n == 1 {
        return Ok(());
    }
    let ld = n;
    let ulp = f64::EPSILON;
    let safmin = f64::MIN_POSITIVE;
    let smlnum = safmin * (n as f64 / ulp);
    let itmax = 30 * n.max(10);
    const KEXSH: usize = 10;
    const DAT1: f64 = 0.75;
    const DAT2: f64 = -0.4375;

    let mut kdefl = 0usize;
    let mut i = n - 1;
    loop {
        // Active block is rows/cols l..=i; find l by deflation.
        let mut l = 0usize;
        let mut converged = false;
        for _its in 0..=itmax {
            // Look for a single small subdiagonal element.
            let mut k = i;
            while k > l {
                let hkk1 = h.d[k + (k - 1) * ld].abs();
                if hkk1 <= smlnum {
                    break;
                }
                let mut tst = h.d[(k - 1) + (k - 1) * ld].abs() + h.d[k + k * ld].abs();
                if tst == 0.0 {
                    if k >= 2 {
                        tst += h.d[(k - 1) + (k - 2) * ld].abs();
                    }
                    if k + 1 < n {
                        tst += h.d[(k + 1) + k * ld].abs();
                    }
                }
                // Ahues & Tisseur (LAWN 122, 1997) conservative small-subdiagonal test.
                if hkk1 <= ulp * tst {
                    let hk1k = h.d[(k - 1) + k * ld].abs();
                    let ab = hkk1.max(hk1k);
                    let ba = hkk1.min(hk1k);
                    let hkk = h.d[k + k * ld];
                    let dd = (h.d[(k - 1) + (k - 1) * ld] - hkk).abs();
                    let aa = hkk.abs().max(dd);
                    let bb = hkk.abs().min(dd);
                    let s = aa + ab;
                    if ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s))) {
                        break;
                    }
                }
                k -= 1;
            }
            l = k;
            if l > 0 {
                h.d[l + (l - 1) * ld] = 0.0;
            }
            if l + 1 >= i {
                converged = true;
                break;
            }
            kdefl += 1;

            // Shifts.
            let (mut h11, mut h12, mut h21, mut h22);
            if kdefl % (2 * KEXSH) == 0 {
                let s = h.d[i + (i - 1) * ld].abs() + h.d[(i - 1) + (i - 2) * ld].abs();
                h11 = DAT1 * s + h.d[i + i * ld];
                h12 = DAT2 * s;
                h21 = s;
                h22 = h11;
            } else if kdefl % KEXSH == 0 {
                let s = h.d[(l + 1) + l * ld].abs() + h.d[(l + 2) + (l + 1) * ld].abs();
                h11 = DAT1 * s + h.d[l + l * ld];
                h12 = DAT2 * s;
                h21 = s;
                h22 = h11;
            } else {
                h11 = h.d[(i - 1) + (i - 1) * ld];
                h21 = h.d[i + (i - 1) * ld];
                h12 = h.d[(i - 1) + i * ld];
                h22 = h.d[i + i * ld];
            }
            let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
            let (rt1r, rt1i, rt2r, rt2i);
            if s == 0.0 {
                rt1r = 0.0;
                rt1i = 0.0;
                rt2r = 0.0;
                rt2i = 0.0;
            } else {
                h11 /= s;
                h21 /= s;
                h12 /= s;
                h22 /= s;
                let tr = (h11 + h22) / 2.0;
                let det = (h11 - tr) * (h22 - tr) - h12 * h21;
                let rtdisc = det.abs().sqrt();
                if det >= 0.0 {
                    rt1r = tr * s;
                    rt2r = rt1r;
                    rt1i = rtdisc * s;
                    rt2i = -rt1i;
                } else {
                    let a = tr + rtdisc;
                    let b = tr - rtdisc;
                    // Use the real shift closer to h22 twice.
                    let r = if (a - h22).abs() <= (b - h22).abs() {
                        a * s
                    } else {
                        b * s
                    };
                    rt1r = r;
                    rt2r = r;
                    rt1i = 0.0;
                    rt2i = 0.0;
                }
            }

            // Look for two consecutive small subdiagonal elements.
            let mut m = i - 2;
            let mut v = [0.0f64; 3];
            loop {
                let hmm = h.d[m + m * ld];
                let h21s0 = h.d[(m + 1) + m * ld];
                let s = (hmm - rt2r).abs() + rt2i.abs() + h21s0.abs();
                let h21s = h21s0 / s;
                v[0] = h21s * h.d[m + (m + 1) * ld] + (hmm - rt1r) * ((hmm - rt2r) / s)
                    - rt1i * (rt2i / s);
                v[1] = h21s * (hmm + h.d[(m + 1) + (m + 1) * ld] - rt1r - rt2r);
                v[2] = h21s * h.d[(m + 2) + (m + 1) * ld];
                let s = v[0].abs() + v[1].abs() + v[2].abs();
                v[0] /= s;
                v[1] /= s;
                v[2] /= s;
                if m == l {
                    break;
                }
                let h00 = h.d[m + (m - 1) * ld].abs() * (v[1].abs() + v[2].abs());
                let h01 = v[0].abs()
                    * (h.d[(m - 1) + (m - 1) * ld].abs()
                        + hmm.abs()
                        + h.d[(m + 1) + (m + 1) * ld].abs());
                if h00 <= ulp * h01 {
                    break;
                }
                m -= 1;
            }

            // Double-shift QR sweep from m to i.
            for k in m..i {
                let nr = 3.min(i - k + 1);
                if k > m {
                    for r in 0..nr {
                        v[r] = h.d[(k + r) + (k - 1) * ld];
                    }
                }
                let (beta, t1) = {
                    let (head, tail) = v.split_at_mut(1);
                    larfg(head[0], &mut tail[..nr - 1])
                };
                v[0] = beta;
                if k > m {
                    h.d[k + (k - 1) * ld] = v[0];
                    h.d[(k + 1) + (k - 1) * ld] = 0.0;
                    if k + 1 < i {
                        h.d[(k + 2) + (k - 1) * ld] = 0.0;
                    }
                } else if m > l {
                    // Instead of H(k,k-1) = −H(k,k-1), which fails when v2, v3 underflow.
                    h.d[k + (k - 1) * ld] *= 1.0 - t1;
                }
                let v2 = v[1];
                let t2 = t1 * v2;
                if nr == 3 {
                    let v3 = v[2];
                    let t3 = t1 * v3;
                    apply_rows3(&mut h.d, ld, k, k..n, v2, v3, t1, t2, t3);
                    let top = (k + 3).min(i);
                    apply_cols3(&mut h.d, ld, k, 0..top + 1, v2, v3, t1, t2, t3);
                    apply_cols3(&mut z.d, ld, k, 0..n, v2, v3, t1, t2, t3);
                } else {
                    for j in k..n {
                        let sum = h.d[k + j * ld] + v2 * h.d[(k + 1) + j * ld];
                        h.d[k + j * ld] -= sum * t1;
                        h.d[(k + 1) + j * ld] -= sum * t2;
                    }
                    apply_cols2(&mut h.d, ld, k, 0..i + 1, v2, t1, t2);
                    apply_cols2(&mut z.d, ld, k, 0..n, v2, t1, t2);
                }
            }
        }
        if !converged {
            return Err((i, itmax));
        }
        if l + 1 == i {
            // A 2×2 block: standardise it and apply the rotation to the rest of H and to Z.
            let s = lanv2(
                h.d[(i - 1) + (i - 1) * ld],
                h.d[(i - 1) + i * ld],
                h.d[i + (i - 1) * ld],
                h.d[i + i * ld],
            );
            h.d[(i - 1) + (i - 1) * ld] = s.a;
            h.d[(i - 1) + i * ld] = s.b;
            h.d[i + (i - 1) * ld] = s.c;
            h.d[i + i * ld] = s.d;
            if i + 1 < n {
                h.rot_rows(i - 1, i, i + 1..n, s.cs, s.sn);
            }
            h.rot_cols(i - 1, i, 0..i - 1, s.cs, s.sn);
            z.rot_cols(i - 1, i, 0..n, s.cs, s.sn);
        }
        kdefl = 0;
        if l == 0 {
            break;
        }
        i = l - 1;
        if i == 0 {
            break;
        }
    }
    Ok(())
}

/// Rows k, k+1, k+2 over columns `cols`: apply I − τ v vᵀ from the left (v = [1, v2, v3]).
#[inline]
#[allow(clippy::too_many_arguments)]
fn apply_rows3(
    d: &mut [f64],
    ld: usize,
    k: usize,
    cols: core::ops::Range<usize>,
    v2: f64,
    v3: f64,
    t1: f64,
    t2: f64,
    t3: f64,
) {
    for j in cols {
        let col = &mut d[j * ld + k..j * ld + k + 3];
        let sum = col[0] + v2 * col[1] + v3 * col[2];
        col[0] -= sum * t1;
        col[1] -= sum * t2;
        col[2] -= sum * t3;
    }
}

/// Columns k, k+1, k+2 over rows `rows`: apply I − τ v vᵀ from the right.
#[inline]
#[allow(clippy::too_many_arguments)]
fn apply_cols3(
    d: &mut [f64],
    ld: usize,
    k: usize,
    rows: core::ops::Range<usize>,
    v2: f64,
    v3: f64,
    t1: f64,
    t2: f64,
    t3: f64,
) {
    let (_, rest) = d.split_at_mut(k * ld);
    let (c0, rest) = rest.split_at_mut(ld);
    let (c1, rest) = rest.split_at_mut(ld);
    let c2 = &mut rest[..ld];
    let (c0, c1, c2) = (&mut c0[rows.clone()], &mut c1[rows.clone()], &mut c2[rows]);
    for ((x, y), w) in c0.iter_mut().zip(c1.iter_mut()).zip(c2.iter_mut()) {
        let sum = *x + v2 * *y + v3 * *w;
        *x -= sum * t1;
        *y -= sum * t2;
        *w -= sum * t3;
    }
}

/// Columns k, k+1 over rows `rows`: apply I − τ v vᵀ from the right (v = [1, v2]).
#[inline]
fn apply_cols2(
    d: &mut [f64],
    ld: usize,
    k: usize,
    rows: core::ops::Range<usize>,
    v2: f64,
    t1: f64,
    t2: f64,
) {
    let (_, rest) = d.split_at_mut(k * ld);
    let (c0, rest) = rest.split_at_mut(ld);
    let c1 = &mut rest[..ld];
    let (c0, c1) = (&mut c0[rows.clone()], &mut c1[rows]);
    for (x, y) in c0.iter_mut().zip(c1.iter_mut()) {
        let sum = *x + v2 * *y;
        *x -= sum * t1;
        *y -= sum * t2;
    }
}
