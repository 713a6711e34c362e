//! System norms: H∞ (Bruinsma–Steinbuch) and H2 (controllability Gramian).

use crate::freq::{sigma_max, singular_values, FreqEvaluator};
use crate::{analysis, Error, Result, StateSpace};
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};

/// Options of [`hinf_norm_with`].
#[derive(Clone, Debug)]
pub struct HinfOptions {
    /// Relative accuracy: the returned norm γ satisfies γ ≤ ‖G‖∞ ≤ (1 + 2·tol)·γ
    /// (default 1e-10).
    pub tol: f64,
    /// An eigenvalue λ of the Hamiltonian is taken as a candidate crossing frequency Im λ
    /// when `|Re λ| ≤ imag_tol·max(1, |λ|)` (default 1e-6). Generous on purpose: a spurious
    /// candidate costs one frequency evaluation and can only raise the lower bound to a true
    /// value of σ_max, while a missed one stops the iteration early. Eigenvalues on the axis
    /// near a coalescing pair are computed with errors far above ε (1e-8 missed the peak of
    /// the paper's mixed-sensitivity loop, whose realisation repeats poles).
    pub imag_tol: f64,
    /// Iteration bound (default 50; the iteration converges quadratically, in under ten
    /// steps in practice).
    pub max_iter: usize,
}

impl Default for HinfOptions {
    fn default() -> Self {
        Self {
            tol: 1e-10,
            imag_tol: 1e-6,
            max_iter: 50,
        }
    }
}

/// The H∞ norm and where it is attained.
#[derive(Clone, Debug, PartialEq)]
pub struct HinfNorm {
    /// ‖G‖∞ = sup_ω σ_max(G(jω)), to the relative tolerance.
    pub norm: f64,
    /// A frequency (rad/s) where σ_max(G(jω)) equals `norm`; `f64::INFINITY` when the
    /// supremum is attained only as ω → ∞ (then `norm` = σ_max(D)).
    pub peak_frequency: f64,
    /// Iterations of the level-set method.
    pub iterations: usize,
}

/// ‖G‖∞ of a stable model with default options; see [`hinf_norm_with`].
///
/// # Errors
/// As [`hinf_norm_with`].
pub fn hinf_norm(sys: &StateSpace) -> Result<HinfNorm> {
    hinf_norm_with(sys, &HinfOptions::default())
}

/// The H∞ norm of a stable model by the level-set method of Bruinsma & Steinbuch (Systems &
/// Control Letters 14, 1990) and Boyd & Balakrishnan (1990): γ is a singular value of
/// G(jω) iff jω is an eigenvalue of
///
/// `H(γ) = [A − B R⁻¹ Dᵀ C, −γ B R⁻¹ Bᵀ; γ Cᵀ S⁻¹ C, −(A − B R⁻¹ Dᵀ C)ᵀ]`, `R = DᵀD − γ²I`,
/// `S = DDᵀ − γ²I`.
///
/// Starting from the largest σ_max at ω = 0, at the poles' natural frequencies and at
/// infinity, each step takes γ = (1 + 2·tol)·γ_lb, finds the imaginary eigenvalues ωᵢ of
/// H(γ) and moves γ_lb to the largest σ_max at the midpoints of consecutive ωᵢ, refined by a
/// golden-section search inside the best intervals; with no imaginary eigenvalue, γ_lb is
/// within the tolerance. Quadratically convergent, usually two eigenvalue problems.
///
/// Convention: the H∞ norm is defined here for stable systems only; an unstable model (any
/// pole with Re ≥ 0) is [`Error::Unstable`], not an infinite value.
///
/// # Errors
/// [`Error::Unstable`] naming the pole; [`Error::InvalidArgument`] for bad options;
/// [`Error::NoConvergence`] if `max_iter` is exhausted (not seen in practice).
pub fn hinf_norm_with(sys: &StateSpace, opts: &HinfOptions) -> Result<HinfNorm> {
    if !(opts.tol > 0.0 && opts.tol < 1.0 && opts.imag_tol > 0.0 && opts.imag_tol.is_finite()) {
        return Err(Error::InvalidArgument {
            name: "HinfOptions",
            reason: format!(
                "tol must be in (0, 1) and imag_tol positive, got {} and {}",
                opts.tol, opts.imag_tol
            ),
        });
    }
    let poles = analysis::poles(sys)?;
    if let Some(p) = poles
        .iter()
        .copied()
        .filter(|p| p.re >= 0.0)
        .max_by(|a, b| a.re.total_cmp(&b.re))
    {
        return Err(Error::Unstable {
            what: "hinf_norm",
            pole: p,
        });
    }
    let (n, m, p) = (sys.nstates(), sys.ninputs(), sys.noutputs());
    let d = sys.d();
    let sigma_d = singular_values(&Mat::from_fn(p, m, |i, j| c64::new(d[(i, j)], 0.0)))?
        .first()
        .copied()
        .unwrap_or(0.0);
    if n == 0 || m == 0 || p == 0 {
        return Ok(HinfNorm {
            norm: sigma_d,
            peak_frequency: f64::INFINITY,
            iterations: 0,
        });
    }
    let ev = FreqEvaluator::new(sys)?;
    let smax = |w: f64| -> Result<f64> { sigma_max(&ev.eval(w)?) };

    // Initial lower bound: ω = 0, ∞, and the natural frequencies of the (at most 8) most
    // lightly damped poles — the likely peaks (Bruinsma & Steinbuch use the single most
    // resonant one). The level-set iteration finds the global peak from any start; a good
    // start saves iterations.
    // Each candidate carries the half-width of the bracket its peak is searched in (±25 %;
    // a bracket of a few |Re λ| around a resonance was tried and missed peaks shaped by
    // neighbouring modes, costing an extra eigenvalue problem at n = 32 and 64).
    let (mut gamma_lb, mut peak, mut halfwidth) = (sigma_d, f64::INFINITY, 0.0);
    let mut candidates = vec![(0.0, 0.0)];
    let mut resonant: Vec<c64> = poles.iter().copied().filter(|pl| pl.im > 0.0).collect();
    resonant.sort_by(|x, y| (y.im / -y.re).total_cmp(&(x.im / -x.re)));
    for pl in resonant.iter().take(8) {
        candidates.push((pl.norm(), 0.25 * pl.norm()));
        candidates.push((pl.im, 0.25 * pl.im));
    }
    if let Some(slow) = poles.iter().map(|p| p.norm()).min_by(f64::total_cmp) {
        candidates.push((slow, 0.25 * slow));
    }
    for (w, hw) in candidates {
        let s = smax(w)?;
        if s > gamma_lb {
            gamma_lb = s;
            peak = w;
            halfwidth = hw;
        }
    }
    if gamma_lb == 0.0 {
        return Ok(HinfNorm {
            norm: 0.0,
            peak_frequency: 0.0,
            iterations: 0,
        });
    }
    // Climb the best candidate's peak before the first eigenvalue problem: when it is the
    // global one, that problem already finds the level set empty and the iteration ends
    // after one O(n³) step instead of two (60 steps shrink the bracket by 0.618⁶⁰ ≈ 3e-13).
    if peak.is_finite() && peak > 0.0 && halfwidth > 0.0 {
        let (w, s) = golden_max(
            &smax,
            peak - halfwidth,
            peak + halfwidth,
            (peak, gamma_lb),
            60,
        )?;
        if s > gamma_lb {
            gamma_lb = s;
            peak = w;
        }
    }
    let (a, b, c) = (sys.a(), sys.b(), sys.c());
    for iter in 1..=opts.max_iter {
        let gamma = (1.0 + 2.0 * opts.tol) * gamma_lb;
        let h = hamiltonian(a, b, c, d, gamma);
        let mut omegas: Vec<f64> = riccati::eigenvalues(h.as_ref())?
            .into_iter()
            .filter(|l| l.re.abs() <= opts.imag_tol * l.norm().max(1.0) && l.im >= 0.0)
            .map(|l| l.im)
            .collect();
        if omegas.is_empty() {
            return Ok(HinfNorm {
                norm: gamma_lb,
                peak_frequency: peak,
                iterations: iter,
            });
        }
        omegas.sort_by(f64::total_cmp);
        omegas.dedup();
        let mut improved = false;
        // A single crossing frequency: it is itself a candidate.
        let intervals: Vec<(f64, f64)> = if omegas.len() == 1 {
            vec![(omegas[0], omegas[0])]
        } else {
            omegas.windows(2).map(|w| (w[0], w[1])).collect()
        };
        // σ_max at each midpoint (Bruinsma–Steinbuch), then a golden-section search inside
        // the best intervals: frequency evaluations cost O(n²) against the O(n³) of a
        // Hamiltonian eigenvalue problem, and landing on the local peak usually leaves the
        // next level set empty, so the iteration ends one eigenvalue problem sooner.
        let mut scored = Vec::with_capacity(intervals.len());
        for (lo, hi) in intervals {
            let w = 0.5 * (lo + hi);
            scored.push((smax(w)?, w, lo, hi));
        }
        scored.sort_by(|x, y| y.0.total_cmp(&x.0));
        for &(s_mid, w_mid, lo, hi) in scored.iter().take(REFINED_INTERVALS) {
            if s_mid <= gamma_lb {
                break;
            }
            let (w, s) = golden_max(&smax, lo, hi, (w_mid, s_mid), 32)?;
            if s > gamma_lb {
                gamma_lb = s;
                peak = w;
                improved = true;
            }
        }
        if !improved {
            // The imaginary eigenvalues are rounding artefacts of a level within the
            // tolerance of the peak: γ_lb is converged.
            return Ok(HinfNorm {
                norm: gamma_lb,
                peak_frequency: peak,
                iterations: iter,
            });
        }
    }
    Err(Error::NoConvergence {
        what: "hinf_norm level-set iteration",
        iterations: opts.max_iter,
    })
}

/// Intervals refined by golden-section search per level-set iteration.
const REFINED_INTERVALS: usize = 1;

/// Golden-section search for a maximum of σ_max on [lo, hi] in at most `steps` steps,
/// keeping `start` if nothing beats it. Inside a level-set interval 32 steps shrink it by
/// 0.618³² ≈ 2e-7, and σ_max is quadratic at its peak, so the value is then within ~1e-13
/// relative of the local maximum (the frequency only to ~1e-7). Returns the best (ω, σ_max).
fn golden_max(
    smax: &impl Fn(f64) -> Result<f64>,
    mut lo: f64,
    mut hi: f64,
    start: (f64, f64),
    steps: usize,
) -> Result<(f64, f64)> {
    let mut best = start;
    if hi <= lo {
        return Ok(best);
    }
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
    let (mut f1, mut f2) = (smax(x1)?, smax(x2)?);
    for _ in 0..steps {
        if hi - lo <= 1e-12 * hi {
            break;
        }
        if f1 >= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - r * (hi - lo);
            f1 = smax(x1)?;
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + r * (hi - lo);
            f2 = smax(x2)?;
        }
    }
    for (x, f) in [(x1, f1), (x2, f2)] {
        if f > best.1 {
            best = (x, f);
        }
    }
    Ok(best)
}

/// The Hamiltonian H(γ) of [`hinf_norm_with`].
fn hamiltonian(a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>, d: &Mat<f64>, gamma: f64) -> Mat<f64> {
    let (n, m, p) = (a.nrows(), b.ncols(), c.nrows());
    let g2 = gamma * gamma;
    let r = d.transpose() * d - Mat::<f64>::identity(m, m) * faer::Scale(g2);
    let s = d * d.transpose() - Mat::<f64>::identity(p, p) * faer::Scale(g2);
    let rlu = r.partial_piv_lu();
    let slu = s.partial_piv_lu();
    let rinv_dtc = rlu.solve(d.transpose() * c);
    let rinv_bt = rlu.solve(b.transpose());
    let sinv_c = slu.solve(c);
    let a11 = a - b * &rinv_dtc;
    let h12 = (b * &rinv_bt) * faer::Scale(-gamma);
    let h21 = (c.transpose() * &sinv_c) * faer::Scale(gamma);
    Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => a11[(i, j)],
        (true, false) => h12[(i, j - n)],
        (false, true) => h21[(i - n, j)],
        (false, false) => -a11[(j - n, i - n)],
    })
}

/// The H2 norm `sqrt(trace(C·P·Cᵀ))` of a stable, strictly proper model, with P the
/// controllability Gramian (`A·P + P·Aᵀ + B·Bᵀ = 0`, Bartels–Stewart).
///
/// # Errors
/// [`Error::Unstable`]; [`Error::Infinite`] when D ≠ 0.
pub fn h2_norm(sys: &StateSpace) -> Result<f64> {
    if let Some(p) = analysis::unstable_pole(sys)? {
        return Err(Error::Unstable {
            what: "h2_norm",
            pole: p,
        });
    }
    if sys.d().norm_max() != 0.0 {
        return Err(Error::Infinite {
            what: "the H2 norm",
            reason: "the feedthrough D is nonzero".into(),
        });
    }
    if sys.nstates() == 0 {
        return Ok(0.0);
    }
    let bbt = sys.b() * sys.b().transpose();
    let gram = riccati::lyap(sys.a().as_ref(), bbt.as_ref())?;
    let cpc = sys.c() * &gram * sys.c().transpose();
    let trace: f64 = (0..cpc.nrows()).map(|i| cpc[(i, i)]).sum();
    Ok(trace.max(0.0).sqrt())
}
