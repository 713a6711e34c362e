//! The Francis implicit double-shift QR iteration on an upper Hessenberg matrix, with the
//! Schur vectors accumulated (T and Z always wanted).
//!
//! - [`lahqr`]: LAPACK dlahqr on rows/columns `ilo..=ihi` — deflation by the Ahues–Tisseur
//!   small-subdiagonal test, Wilkinson double shifts, exceptional shifts after 10 and 20
//!   iterations without deflation, 2×2 blocks standardised by dlanv2.
//! - [`hqr`]: for n ≥ [`NMIN`], aggressive early deflation (Braman, Byers & Mathias, "The
//!   multishift QR algorithm. Part II: Aggressive early deflation", SIMAX 23, 2002; LAPACK
//!   dlaqr0/dlaqr2): the trailing window is reduced to Schur form, converged eigenvalues are
//!   detected from the spike long before the subdiagonal becomes small, and the window's
//!   other eigenvalues serve as shifts for a series of double-shift sweeps.
//!
//! Every loop is bounded; failure returns `(row, iterations)` of the block that did not
//! converge.

use crate::kernels::{lanv2, larfg, Sq};
use crate::reorder::move_up;

/// Below this order AED does not pay (LAPACK's NMIN = 75).
pub(crate) const NMIN: usize = 75;
/// AED deflating more than this percentage of the window skips the sweep (LAPACK NIBBLE).
const NIBBLE: usize = 14;
const KEXSH: usize = 10;
const DAT1: f64 = 0.75;
const DAT2: f64 = -0.4375;

type QrResult = core::result::Result<(), (usize, usize)>;

/// Schur form of the Hessenberg `h`, accumulating into `z`.
pub(crate) fn hqr(h: &mut Sq, z: &mut Sq) -> QrResult {
    let n = h.n;
    if n < NMIN {
        return if n == 0 {
            Ok(())
        } else {
            lahqr(h, z, 0, n - 1)
        };
    }
    aed_qr(h, z)
}

/// Number of shifts and AED window for an active block of order `nh` (LAPACK iparmq).
fn shifts_and_window(nh: usize) -> (usize, usize) {
    let ns = if nh < 30 {
        2
    } else if nh < 60 {
        4
    } else if nh < 150 {
        10
    } else if nh < 590 {
        (nh / (nh as f64).log2().round() as usize).max(10)
    } else if nh < 3000 {
        64
    } else {
        128
    };
    let ns = (ns - ns % 2).max(2);
    let nw = if nh <= 500 { ns } else { 3 * ns / 2 };
    (ns, nw.max(2))
}

/// dlaqr0-style driver: AED on the trailing window, then double-shift sweeps with the
/// window's undeflated eigenvalues as shifts, until the active block is small enough for
/// [`lahqr`].
fn aed_qr(h: &mut Sq, z: &mut Sq) -> QrResult {
    let n = h.n;
    let ulp = f64::EPSILON;
    let smlnum = f64::MIN_POSITIVE * (n as f64 / ulp);
    let itmax = 30 * n.max(10);
    let mut kbot = n; // active block is ktop..kbot (exclusive)
    let mut ndfl = 1usize; // iterations since the last deflation
    let (nsr, nwr) = shifts_and_window(n);
    let nsr = nsr.min((n - 3) / 6).max(2);
    let (nsr, nwr) = (nsr - nsr % 2, nwr.min((n - 1) / 3).max(2));
    for _ in 0..itmax {
        if kbot == 0 {
            return Ok(());
        }
        // Split off the active block at the lowest negligible subdiagonal.
        let mut ktop = kbot - 1;
        while ktop > 0 {
            let sub = h.get(ktop, ktop - 1).abs();
            if sub == 0.0 {
                break;
            }
            let tst = h.get(ktop - 1, ktop - 1).abs() + h.get(ktop, ktop).abs();
            if sub <= smlnum
                || (tst > 0.0 && sub <= ulp * tst && small_subdiagonal(h, ktop, smlnum, ulp))
            {
                h.set(ktop, ktop - 1, 0.0);
                break;
            }
            ktop -= 1;
        }
        let nh = kbot - ktop;
        if nh < NMIN {
            small_block(h, z, ktop, kbot)?;
            kbot = ktop;
            ndfl = 1;
            continue;
        }
        // As dlaqr0: shift count and window from the order of the whole matrix, capped by
        // the active block (recomputing them from the shrinking block starves AED).
        let (nsmax, nw) = (nsr.min(nh - 1), nwr.min(nh - 1));
        let (ld, mut shifts) = aed(h, z, ktop, kbot, nw, smlnum, ulp);
        kbot -= ld;
        if ld > 0 {
            ndfl = 1;
        } else {
            ndfl += 1;
        }
        // Skip the sweep when AED alone made enough progress.
        if ld > 0 && 100 * ld > NIBBLE * nw {
            continue;
        }
        if kbot - ktop < 2 {
            continue;
        }
        if ndfl % 6 == 0 || shifts.is_empty() {
            // Exceptional shifts (dlaqr0's): built from the bottom subdiagonals.
            let i = kbot - 1;
            let s = h.get(i, i - 1).abs() + h.get(i - 1, i - 2).abs();
            let h11 = DAT1 * s + h.get(i, i);
            let im = (-DAT2).sqrt() * s;
            shifts = vec![(h11, im), (h11, -im)];
        }
        // Use at most nsmax shifts, the ones from the bottom of the window, paired.
        let take = shifts.len().min(nsmax);
        let shifts = pair_shifts(&shifts[shifts.len() - take..]);
        for (s1, s2) in shifts {
            if kbot - ktop < 3 {
                break;
            }
            sweep(h, z, ktop, ktop, kbot - 1, s1, s2);
        }
    }
    Err((kbot.saturating_sub(1), itmax))
}

/// Finishes a small isolated active block `ktop..kbot` (H(ktop, ktop−1) = 0): its Schur
/// form is computed on a copy, where the QR sweeps touch only the block (cache-resident),
/// and the accumulated orthogonal V is applied to the rest of H and to Z by one matrix
/// multiply (as dlaqr0 does by letting AED take the whole block), instead of dragging every
/// sweep across full rows of H and all of Z.
fn small_block(h: &mut Sq, z: &mut Sq, ktop: usize, kbot: usize) -> QrResult {
    let n = h.n;
    let jw = kbot - ktop;
    if jw < 2 {
        return Ok(());
    }
    let mut t = Sq::zeros(jw);
    for j in 0..jw {
        for i in 0..(j + 2).min(jw) {
            t.set(i, j, h.get(ktop + i, ktop + j));
        }
    }
    let mut v = Sq::identity(jw);
    lahqr(&mut t, &mut v, 0, jw - 1).map_err(|(row, its)| (row + ktop, its))?;
    for j in 0..jw {
        for i in 0..jw {
            h.set(
                ktop + i,
                ktop + j,
                if i > j + 1 { 0.0 } else { t.get(i, j) },
            );
        }
    }
    apply_window(h, z, &v, ktop, kbot, n);
    Ok(())
}

/// The Ahues–Tisseur refinement of the small-subdiagonal test at row k (dlahqr).
fn small_subdiagonal(h: &Sq, k: usize, smlnum: f64, ulp: f64) -> bool {
    let hkk1 = h.get(k, k - 1).abs();
    let hk1k = h.get(k - 1, k).abs();
    let ab = hkk1.max(hk1k);
    let ba = hkk1.min(hk1k);
    let hkk = h.get(k, k);
    let dd = (h.get(k - 1, k - 1) - hkk).abs();
    let aa = hkk.abs().max(dd);
    let bb = hkk.abs().min(dd);
    let s = aa + ab;
    ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s)))
}

/// Orders shifts into double-shift pairs: conjugate pairs stay together, real shifts are
/// paired with each other; a lone real shift is used twice.
fn pair_shifts(shifts: &[(f64, f64)]) -> Vec<((f64, f64), (f64, f64))> {
    let mut complex = Vec::new();
    let mut real = Vec::new();
    let mut k = 0;
    while k < shifts.len() {
        let (re, im) = shifts[k];
        if im != 0.0 && k + 1 < shifts.len() && shifts[k + 1].1 == -im {
            complex.push(((re, im), (re, -im)));
            k += 2;
        } else if im != 0.0 {
            // An unpaired complex shift (window cut a pair): use its real part.
            real.push(re);
            k += 1;
        } else {
            real.push(re);
            k += 1;
        }
    }
    let mut pairs = complex;
    for c in real.chunks(2) {
        let b = if c.len() == 2 { c[1] } else { c[0] };
        pairs.push(((c[0], 0.0), (b, 0.0)));
    }
    pairs
}

/// Aggressive early deflation on the window `kbot−nw..kbot` of the active block
/// `ktop..kbot` (dlaqr2). Returns the number of eigenvalues deflated and the window's
/// undeflated eigenvalues (as (re, im)) for use as shifts.
fn aed(
    h: &mut Sq,
    z: &mut Sq,
    ktop: usize,
    kbot: usize,
    nw: usize,
    smlnum: f64,
    ulp: f64,
) -> (usize, Vec<(f64, f64)>) {
    let n = h.n;
    let jw = nw.min(kbot - ktop);
    let kwtop = kbot - jw;
    let s = if kwtop == ktop {
        0.0
    } else {
        h.get(kwtop, kwtop - 1)
    };
    if jw == 1 {
        let t = h.get(kwtop, kwtop);
        if s.abs() <= smlnum.max(ulp * t.abs()) {
            if kwtop > ktop {
                h.set(kwtop, kwtop - 1, 0.0);
            }
            return (1, Vec::new());
        }
        return (0, vec![(t, 0.0)]);
    }
    // Schur form of the window: T = Vᵀ·H_w·V.
    let mut t = Sq::zeros(jw);
    for j in 0..jw {
        for i in 0..(j + 2).min(jw) {
            t.set(i, j, h.get(kwtop + i, kwtop + j));
        }
    }
    let mut v = Sq::identity(jw);
    if lahqr(&mut t, &mut v, 0, jw - 1).is_err() {
        return (0, bottom_shifts(h, kbot));
    }
    // Deflation tests from the bottom: undeflatable blocks move to the top (ilst).
    let mut ns = jw;
    let mut ilst = 0usize;
    while ilst < ns {
        let pair = ns >= 2 && t.get(ns - 1, ns - 2) != 0.0;
        if !pair {
            let mut size = t.get(ns - 1, ns - 1).abs();
            if size == 0.0 {
                size = s.abs();
            }
            if (s * v.get(0, ns - 1)).abs() <= smlnum.max(ulp * size) {
                ns -= 1;
            } else {
                if ns - 1 > ilst && move_up(&mut t, &mut v, ns - 1, ilst).is_err() {
                    return (0, bottom_shifts(h, kbot));
                }
                ilst += 1;
            }
        } else {
            let mut size = t.get(ns - 1, ns - 1).abs()
                + t.get(ns - 1, ns - 2).abs().sqrt() * t.get(ns - 2, ns - 1).abs().sqrt();
            if size == 0.0 {
                size = s.abs();
            }
            let spike = (s * v.get(0, ns - 1))
                .abs()
                .max((s * v.get(0, ns - 2)).abs());
            if spike <= smlnum.max(ulp * size) {
                ns -= 2;
            } else {
                if ns - 2 > ilst && move_up(&mut t, &mut v, ns - 2, ilst).is_err() {
                    return (0, bottom_shifts(h, kbot));
                }
                ilst += 2;
            }
        }
    }
    // Shifts: the undeflated eigenvalues of the window.
    let mut shifts = Vec::with_capacity(ns);
    let mut k = 0;
    while k < ns {
        if k + 1 < ns && t.get(k + 1, k) != 0.0 {
            let re = t.get(k, k);
            let im = t.get(k, k + 1).abs().sqrt() * t.get(k + 1, k).abs().sqrt();
            shifts.push((re, im));
            shifts.push((re, -im));
            k += 2;
        } else {
            shifts.push((t.get(k, k), 0.0));
            k += 1;
        }
    }
    // Restore Hessenberg form: reflect the spike s·V(0, 0..ns) onto e1, then reduce
    // T[0..ns, 0..ns] to Hessenberg form, applying everything to T and V.
    let mut spike_top = 0.0;
    if s != 0.0 && ns > 0 {
        let mut work: Vec<f64> = (0..ns).map(|i| s * v.get(0, i)).collect();
        if ns > 1 {
            let (beta, tau) = {
                let (head, tail) = work.split_at_mut(1);
                larfg(head[0], tail)
            };
            work[0] = 1.0;
            // Zero the part of T below the subdiagonal that the reflector would otherwise mix in.
            for j in 0..ns {
                for i in j + 2..ns {
                    // quasi-triangular: already zero
                    debug_assert!(t.get(i, j) == 0.0);
                }
            }
            reflect_left(&mut t, &work, tau, 0, 0..jw);
            reflect_right(&mut t, &work, tau, 0, 0..ns);
            reflect_right(&mut v, &work, tau, 0, 0..jw);
            hessenberg_small(&mut t, &mut v, ns, jw);
            spike_top = beta;
        } else {
            spike_top = work[0];
        }
    }
    // Copy the window back into H and apply V to the rest of H and to Z.
    if kwtop > 0 {
        h.set(kwtop, kwtop - 1, spike_top);
        for i in kwtop + 1..kbot {
            h.set(i, kwtop - 1, 0.0);
        }
    }
    for j in 0..jw {
        for i in 0..jw {
            h.set(
                kwtop + i,
                kwtop + j,
                if i > j + 1 { 0.0 } else { t.get(i, j) },
            );
        }
    }
    apply_window(h, z, &v, kwtop, kbot, n);
    (jw - ns, shifts)
}

/// The standard Wilkinson double shift of the trailing 2×2 block, as a fallback.
fn bottom_shifts(h: &Sq, kbot: usize) -> Vec<(f64, f64)> {
    let i = kbot - 1;
    let l = lanv2(
        h.get(i - 1, i - 1),
        h.get(i - 1, i),
        h.get(i, i - 1),
        h.get(i, i),
    );
    if l.c == 0.0 {
        vec![(l.a, 0.0), (l.d, 0.0)]
    } else {
        let im = l.b.abs().sqrt() * l.c.abs().sqrt();
        vec![(l.a, im), (l.a, -im)]
    }
}

/// `H[..kwtop, w] ← H[..kwtop, w]·V`, `H[w, kbot..] ← Vᵀ·H[w, kbot..]`, `Z[:, w] ← Z[:, w]·V`
/// for the window w = kwtop..kbot (matrix multiplies through faer).
fn apply_window(h: &mut Sq, z: &mut Sq, v: &Sq, kwtop: usize, kbot: usize, n: usize) {
    use faer::linalg::matmul::matmul;
    use faer::reborrow::ReborrowMut;
    use faer::{Accum, Par};
    let jw = kbot - kwtop;
    let vm = v.as_ref();
    {
        let hm = h.as_ref();
        let above = hm.submatrix(0, kwtop, kwtop, jw).to_owned();
        let right = hm.submatrix(kwtop, kbot, jw, n - kbot).to_owned();
        let mut hmut = h.as_mut();
        if kwtop > 0 {
            matmul(
                hmut.rb_mut().submatrix_mut(0, kwtop, kwtop, jw),
                Accum::Replace,
                above.as_ref(),
                vm,
                1.0,
                Par::Seq,
            );
        }
        if kbot < n {
            matmul(
                hmut.rb_mut().submatrix_mut(kwtop, kbot, jw, n - kbot),
                Accum::Replace,
                vm.transpose(),
                right.as_ref(),
                1.0,
                Par::Seq,
            );
        }
    }
    let zcols = z.as_ref().submatrix(0, kwtop, n, jw).to_owned();
    let mut zm = z.as_mut();
    matmul(
        zm.rb_mut().submatrix_mut(0, kwtop, n, jw),
        Accum::Replace,
        zcols.as_ref(),
        vm,
        1.0,
        Par::Seq,
    );
}

/// Rows `r0..r0+len(u)` over `cols`: `M ← (I − τ·u·uᵀ)·M`.
fn reflect_left(m: &mut Sq, u: &[f64], tau: f64, r0: usize, cols: core::ops::Range<usize>) {
    if tau == 0.0 {
        return;
    }
    for j in cols {
        let s: f64 = u
            .iter()
            .enumerate()
            .map(|(k, uk)| uk * m.get(r0 + k, j))
            .sum();
        for (k, uk) in u.iter().enumerate() {
            let val = m.get(r0 + k, j) - tau * s * uk;
            m.set(r0 + k, j, val);
        }
    }
}

/// Columns `c0..c0+len(u)` over `rows`: `M ← M·(I − τ·u·uᵀ)`.
fn reflect_right(m: &mut Sq, u: &[f64], tau: f64, c0: usize, rows: core::ops::Range<usize>) {
    if tau == 0.0 {
        return;
    }
    let ld = m.ld;
    for i in rows {
        let s: f64 = u
            .iter()
            .enumerate()
            .map(|(k, uk)| uk * m.d[i + (c0 + k) * ld])
            .sum();
        for (k, uk) in u.iter().enumerate() {
            m.d[i + (c0 + k) * ld] -= tau * s * uk;
        }
    }
}

/// Householder reduction of the leading `ns×ns` block of the `jw×jw` window T to
/// Hessenberg form, applied to T's columns up to `jw` and accumulated into V.
fn hessenberg_small(t: &mut Sq, v: &mut Sq, ns: usize, jw: usize) {
    if ns < 3 {
        return;
    }
    for c in 0..ns - 2 {
        let len = ns - c - 1;
        let mut u: Vec<f64> = (0..len).map(|k| t.get(c + 1 + k, c)).collect();
        let (beta, tau) = {
            let (head, tail) = u.split_at_mut(1);
            larfg(head[0], tail)
        };
        u[0] = 1.0;
        reflect_left(t, &u, tau, c + 1, c + 1..jw);
        t.set(c + 1, c, beta);
        for k in c + 2..ns {
            t.set(k, c, 0.0);
        }
        reflect_right(t, &u, tau, c + 1, 0..ns);
        reflect_right(v, &u, tau, c + 1, 0..jw);
    }
}

/// Francis double-shift QR (LAPACK dlahqr, WANTT = WANTZ = true) on rows and columns
/// `ilo..=ihi` of the Hessenberg `h`, with the transformations applied to all of `h` and `z`.
pub(crate) fn lahqr(h: &mut Sq, z: &mut Sq, ilo: usize, ihi: usize) -> QrResult {
    if ihi <= ilo {
        return Ok(());
    }
    let ld = h.ld;
    let n = h.n;
    let ulp = f64::EPSILON;
    let safmin = f64::MIN_POSITIVE;
    let nh = ihi - ilo + 1;
    let smlnum = safmin * (nh as f64 / ulp);
    let itmax = 30 * nh.max(10);
    let mut kdefl = 0usize;
    let mut i = ihi;
    loop {
        // Active block is rows/cols l..=i; find l by deflation.
        let mut l = ilo;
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
                    if k >= ilo + 2 {
                        tst += h.d[(k - 1) + (k - 2) * ld].abs();
                    }
                    if k < ihi {
                        tst += h.d[(k + 1) + k * ld].abs();
                    }
                }
                // Ahues & Tisseur (LAWN 122, 1997) conservative small-subdiagonal test.
                if hkk1 <= ulp * tst && small_subdiagonal(h, k, smlnum, ulp) {
                    break;
                }
                k -= 1;
            }
            l = k;
            if l > ilo {
                h.d[l + (l - 1) * ld] = 0.0;
            }
            if l + 1 >= i {
                converged = true;
                break;
            }
            kdefl += 1;

            // Shifts.
            let (h11, h12, h21, h22);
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
            let (s1, s2) = wilkinson_shifts(h11, h12, h21, h22);

            // Look for two consecutive small subdiagonal elements.
            let mut m = i - 2;
            loop {
                if m == l {
                    break;
                }
                let v = first_column(h, m, s1, s2);
                let h00 = h.d[m + (m - 1) * ld].abs() * (v[1].abs() + v[2].abs());
                let h01 = v[0].abs()
                    * (h.d[(m - 1) + (m - 1) * ld].abs()
                        + h.d[m + m * ld].abs()
                        + h.d[(m + 1) + (m + 1) * ld].abs());
                if h00 <= ulp * h01 {
                    break;
                }
                m -= 1;
            }
            sweep(h, z, l, m, i, s1, s2);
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
            z.rot_cols(i - 1, i, 0..z.n, s.cs, s.sn);
        }
        kdefl = 0;
        if l <= ilo + 1 {
            // l == ilo: done; l == ilo + 1: the remaining block ilo..=ilo is 1×1.
            break;
        }
        i = l - 1;
    }
    Ok(())
}

/// The double shift (σ1, σ2) from the 2×2 block [h11 h12; h21 h22] as dlahqr computes it:
/// the complex pair, or for real eigenvalues the one closer to h22 used twice.
fn wilkinson_shifts(h11: f64, h12: f64, h21: f64, h22: f64) -> ((f64, f64), (f64, f64)) {
    let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
    if s == 0.0 {
        return ((0.0, 0.0), (0.0, 0.0));
    }
    let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
    let tr = (h11 + h22) / 2.0;
    let det = (h11 - tr) * (h22 - tr) - h12 * h21;
    let rtdisc = det.abs().sqrt();
    if det >= 0.0 {
        ((tr * s, rtdisc * s), (tr * s, -rtdisc * s))
    } else {
        let a = tr + rtdisc;
        let b = tr - rtdisc;
        let r = if (a - h22).abs() <= (b - h22).abs() {
            a * s
        } else {
            b * s
        };
        ((r, 0.0), (r, 0.0))
    }
}

/// First column of (H − σ1)(H − σ2) at row m, scaled (dlaqr1 / dlahqr).
#[inline]
fn first_column(h: &Sq, m: usize, s1: (f64, f64), s2: (f64, f64)) -> [f64; 3] {
    let ld = h.ld;
    let (rt1r, rt1i) = s1;
    let (rt2r, rt2i) = s2;
    let hmm = h.d[m + m * ld];
    let h21s0 = h.d[(m + 1) + m * ld];
    let s = (hmm - rt2r).abs() + rt2i.abs() + h21s0.abs();
    if s == 0.0 {
        return [0.0; 3];
    }
    let h21s = h21s0 / s;
    let mut v = [
        h21s * h.d[m + (m + 1) * ld] + (hmm - rt1r) * ((hmm - rt2r) / s) - rt1i * (rt2i / s),
        h21s * (hmm + h.d[(m + 1) + (m + 1) * ld] - rt1r - rt2r),
        h21s * h.d[(m + 2) + (m + 1) * ld],
    ];
    let s = v[0].abs() + v[1].abs() + v[2].abs();
    if s > 0.0 {
        v[0] /= s;
        v[1] /= s;
        v[2] /= s;
    }
    v
}

/// One implicit double-shift sweep on the active block `l..=i`, introducing the bulge at
/// row `m ≥ l` and chasing it to the bottom; updates all of `h` (rows to the right, columns
/// above) and `z`.
///
/// The sweep is 60 % of a Schur decomposition, mostly column updates that vectorise; it is
/// compiled twice, for baseline x86-64 and with AVX2, and the AVX2 copy is chosen at run
/// time when the processor has it. No fused multiply-adds are formed (Rust never contracts
/// `a*b + c`), so both copies round identically and results do not depend on the machine.
fn sweep(h: &mut Sq, z: &mut Sq, l: usize, m: usize, i: usize, s1: (f64, f64), s2: (f64, f64)) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor supports AVX2 (checked just above).
            unsafe { sweep_avx2(h, z, l, m, i, s1, s2) };
            return;
        }
    }
    sweep_impl::<false>(h, z, l, m, i, s1, s2);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn sweep_avx2(
    h: &mut Sq,
    z: &mut Sq,
    l: usize,
    m: usize,
    i: usize,
    s1: (f64, f64),
    s2: (f64, f64),
) {
    sweep_impl::<true>(h, z, l, m, i, s1, s2);
}

/// `AVX`: use the AVX2 column kernels; only instantiated as `true` inside [`sweep_avx2`].
#[inline(always)]
fn sweep_impl<const AVX: bool>(
    h: &mut Sq,
    z: &mut Sq,
    l: usize,
    m: usize,
    i: usize,
    s1: (f64, f64),
    s2: (f64, f64),
) {
    let (n, ld) = (h.n, h.ld);
    let (nz, zld) = (z.n, z.ld);
    let mut v = first_column(h, m, s1, s2);
    for k in m..i {
        let nr = 3.min(i - k + 1);
        if k > m {
            for (r, vr) in v.iter_mut().enumerate().take(nr) {
                *vr = h.d[(k + r) + (k - 1) * ld];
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
            // Instead of H(k,k-1) = −H(k,k-1), which fails when v2, v3 underflow (dlahqr).
            h.d[k + (k - 1) * ld] *= 1.0 - t1;
        }
        let v2 = v[1];
        let t2 = t1 * v2;
        if nr == 3 {
            let v3 = v[2];
            let t3 = t1 * v3;
            apply_rows3(&mut h.d, ld, k, k..n, v2, v3, t1, t2, t3);
            let top = (k + 3).min(i);
            apply_cols3::<AVX>(&mut h.d, ld, k, 0..top + 1, v2, v3, t1, t2, t3);
            apply_cols3::<AVX>(&mut z.d, zld, k, 0..nz, v2, v3, t1, t2, t3);
        } else {
            for j in k..n {
                let sum = h.d[k + j * ld] + v2 * h.d[(k + 1) + j * ld];
                h.d[k + j * ld] -= sum * t1;
                h.d[(k + 1) + j * ld] -= sum * t2;
            }
            apply_cols2::<AVX>(&mut h.d, ld, k, 0..i + 1, v2, t1, t2);
            apply_cols2::<AVX>(&mut z.d, zld, k, 0..nz, v2, t1, t2);
        }
    }
}

/// Rows k, k+1, k+2 over columns `cols`: apply I − τ v vᵀ from the left (v = [1, v2, v3]).
#[inline(always)]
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
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn apply_cols3<const AVX: bool>(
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
    #[cfg(target_arch = "x86_64")]
    if AVX {
        // SAFETY: AVX is only true inside `sweep_avx2`, entered after detecting AVX2.
        unsafe { avx2::cols3(c0, c1, c2, v2, v3, t1, t2, t3) };
        return;
    }
    for ((x, y), w) in c0.iter_mut().zip(c1.iter_mut()).zip(c2.iter_mut()) {
        let sum = *x + v2 * *y + v3 * *w;
        *x -= sum * t1;
        *y -= sum * t2;
        *w -= sum * t3;
    }
}

/// Columns k, k+1 over rows `rows`: apply I − τ v vᵀ from the right (v = [1, v2]).
#[inline(always)]
fn apply_cols2<const AVX: bool>(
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
    #[cfg(target_arch = "x86_64")]
    if AVX {
        // SAFETY: as in `apply_cols3`.
        unsafe { avx2::cols2(c0, c1, v2, t1, t2) };
        return;
    }
    for (x, y) in c0.iter_mut().zip(c1.iter_mut()) {
        let sum = *x + v2 * *y;
        *x -= sum * t1;
        *y -= sum * t2;
    }
}

/// AVX2 versions of the column kernels, four rows per instruction. They perform exactly
/// the scalar operations in the same order (multiply and add separately, no FMA), so the
/// results are bitwise those of the scalar code.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::*;

    /// `sum = x + v2·y + v3·w; x −= sum·t1; y −= sum·t2; w −= sum·t3` elementwise.
    #[target_feature(enable = "avx2")]
    #[allow(clippy::too_many_arguments)]
    pub(super) unsafe fn cols3(
        x: &mut [f64],
        y: &mut [f64],
        w: &mut [f64],
        v2: f64,
        v3: f64,
        t1: f64,
        t2: f64,
        t3: f64,
    ) {
        let n = x.len().min(y.len()).min(w.len());
        let (vv2, vv3) = (_mm256_set1_pd(v2), _mm256_set1_pd(v3));
        let (vt1, vt2, vt3) = (_mm256_set1_pd(t1), _mm256_set1_pd(t2), _mm256_set1_pd(t3));
        let (px, py, pw) = (x.as_mut_ptr(), y.as_mut_ptr(), w.as_mut_ptr());
        let mut i = 0;
        while i + 4 <= n {
            // SAFETY: i + 4 ≤ n ≤ each slice's length.
            unsafe {
                let a = _mm256_loadu_pd(px.add(i));
                let b = _mm256_loadu_pd(py.add(i));
                let c = _mm256_loadu_pd(pw.add(i));
                let sum = _mm256_add_pd(
                    _mm256_add_pd(a, _mm256_mul_pd(vv2, b)),
                    _mm256_mul_pd(vv3, c),
                );
                _mm256_storeu_pd(px.add(i), _mm256_sub_pd(a, _mm256_mul_pd(sum, vt1)));
                _mm256_storeu_pd(py.add(i), _mm256_sub_pd(b, _mm256_mul_pd(sum, vt2)));
                _mm256_storeu_pd(pw.add(i), _mm256_sub_pd(c, _mm256_mul_pd(sum, vt3)));
            }
            i += 4;
        }
        for j in i..n {
            let sum = x[j] + v2 * y[j] + v3 * w[j];
            x[j] -= sum * t1;
            y[j] -= sum * t2;
            w[j] -= sum * t3;
        }
    }

    /// `sum = x + v2·y; x −= sum·t1; y −= sum·t2` elementwise.
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn cols2(x: &mut [f64], y: &mut [f64], v2: f64, t1: f64, t2: f64) {
        let n = x.len().min(y.len());
        let vv2 = _mm256_set1_pd(v2);
        let (vt1, vt2) = (_mm256_set1_pd(t1), _mm256_set1_pd(t2));
        let (px, py) = (x.as_mut_ptr(), y.as_mut_ptr());
        let mut i = 0;
        while i + 4 <= n {
            // SAFETY: i + 4 ≤ n ≤ each slice's length.
            unsafe {
                let a = _mm256_loadu_pd(px.add(i));
                let b = _mm256_loadu_pd(py.add(i));
                let sum = _mm256_add_pd(a, _mm256_mul_pd(vv2, b));
                _mm256_storeu_pd(px.add(i), _mm256_sub_pd(a, _mm256_mul_pd(sum, vt1)));
                _mm256_storeu_pd(py.add(i), _mm256_sub_pd(b, _mm256_mul_pd(sum, vt2)));
            }
            i += 4;
        }
        for j in i..n {
            let sum = x[j] + v2 * y[j];
            x[j] -= sum * t1;
            y[j] -= sum * t2;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hessenberg_test_matrix(n: usize, seed: u64) -> Sq {
        let mut state = seed;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
        };
        let mut h = Sq::zeros(n);
        for j in 0..n {
            for i in 0..(j + 2).min(n) {
                h.set(i, j, next());
            }
        }
        h
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn avx2_sweep_is_bitwise_the_scalar_sweep() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        for n in [5usize, 17, 64] {
            let h0 = hessenberg_test_matrix(n, n as u64);
            let (mut h1, mut z1) = (h0.clone(), Sq::identity(n));
            let (mut h2, mut z2) = (h0.clone(), Sq::identity(n));
            let shifts = ((0.3, 0.2), (0.3, -0.2));
            sweep_impl::<false>(&mut h1, &mut z1, 0, 0, n - 1, shifts.0, shifts.1);
            // SAFETY: AVX2 detected above.
            unsafe { sweep_avx2(&mut h2, &mut z2, 0, 0, n - 1, shifts.0, shifts.1) };
            assert_eq!(h1.d, h2.d);
            assert_eq!(z1.d, z2.d);
        }
    }

    #[test]
    fn aed_path_matches_definition() {
        // Large enough for AED (n ≥ NMIN); reconstruct H = Z·T·Zᵀ.
        let n = 150;
        let h0 = hessenberg_test_matrix(n, 7);
        let (mut t, mut z) = (h0.clone(), Sq::identity(n));
        hqr(&mut t, &mut z).unwrap();
        let (hm, tm, zm) = (h0.to_mat(), t.to_mat(), z.to_mat());
        let back = &zm * &tm * zm.transpose();
        let err = (&hm - &back).norm_l2() / hm.norm_l2();
        assert!(err < 1e-13, "{err:e}");
        for j in 0..n {
            for i in j + 2..n {
                assert_eq!(t.get(i, j), 0.0);
            }
        }
    }
}
