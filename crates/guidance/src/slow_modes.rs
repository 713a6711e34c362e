//! The controller's slow modes, run alongside it so that the guidance can take out the
//! tracking offset they leave.
//!
//! A controller K(s) with a stable real pole p much slower than the loop (|p| below
//! `1/(10·lag)`, lag the vehicle's climb lag) splits as `K = K_fast + Σ rᵢ/(s − pᵢ)`, with
//! the residue `rᵢ = lim (s − pᵢ)·K(s)`. Each slow part integrates the tracking error
//! e = z_ref − z with a leak, `ẋᵢ = pᵢ·xᵢ + e`, and adds `rᵢ·xᵢ` to the thrust for 1/|pᵢ|
//! seconds afterwards. The paper's K has one, p = −0.0099 rad/s with r = −0.759 N/(m·s): a
//! 25 s climb 4 m behind the reference leaves ≈ −67 N for minutes, which K_fast
//! (DC gain 89.9 N/m) only balances 0.74 m below the reference. Adding
//! `b = −Σ rᵢ·xᵢ / K_fast(0)` to the reference cancels that thrust at low frequency: the
//! loop tracks as with K_fast alone. With b in e the slow states obey
//! `ẋ = p·x + e₀ − 𝟙·Σ rⱼ·xⱼ/K_fast(0)`: the poles move to the zeros of the low-frequency
//! part of K (one mode: the dipole's zero, −0.0015 rad/s for the paper's K).
//!
//! Controllers without such modes (a PID's integrator is at 0 and is not slow in this
//! sense, its filter pole is fast), complex slow pairs, controllers whose K_fast(0) is
//! not a finite positive gain and controllers whose low-frequency zeros are not all in the
//! left half plane (the compensation would drift) are left alone.

use faer::Mat;
use lti::{c64, FreqEvaluator, StateSpace};

/// The slow modes of a controller and their states.
#[derive(Clone, Debug)]
pub(crate) struct SlowModes {
    /// Slow poles pᵢ < 0 (rad/s).
    poles: Vec<f64>,
    /// Their residues rᵢ (N per m·s).
    residues: Vec<f64>,
    /// K_fast(0) = K(0) + Σ rᵢ/pᵢ (N/m).
    fast_dc: f64,
    /// The states xᵢ.
    x: Vec<f64>,
}

impl SlowModes {
    /// The slow modes of SISO controller `k` (continuous or discrete): real stable poles
    /// slower than `corner` rad/s; `None` if there are none or K_fast(0) is not finite
    /// and positive.
    pub(crate) fn of(k: &StateSpace, corner: f64) -> Option<Self> {
        let poles = lti::poles(k).ok()?;
        let dt = k.dt();
        // Continuous-time equivalents of the poles: s = ln(z)/dt for a discrete K.
        let to_s = |p: c64| -> Option<f64> {
            match dt {
                None => (p.im.abs() <= 1e-9 * p.norm().max(1e-12)).then_some(p.re),
                Some(h) => (p.im.abs() <= 1e-12 && p.re > 0.0).then(|| p.re.ln() / h),
            }
        };
        let slow: Vec<f64> = poles
            .iter()
            .filter_map(|&p| to_s(p))
            .filter(|&p| p < 0.0 && -p < corner)
            .collect();
        if slow.is_empty() {
            return None;
        }
        let eval = FreqEvaluator::new(k).ok()?;
        let at = |s: f64| -> Option<f64> {
            let point = match dt {
                None => c64::new(s, 0.0),
                Some(h) => c64::new((s * h).exp(), 0.0),
            };
            eval.eval_at(point, s).ok().map(|m| m[(0, 0)].re)
        };
        let mut residues = Vec::with_capacity(slow.len());
        for &p in &slow {
            // (s − p)·K(s) on both sides of p: the residue, with K's regular part cancelled.
            let d = 1e-4 * p.abs();
            let r = 0.5 * d * (at(p + d)? - at(p - d)?);
            residues.push(r);
        }
        let fast_dc = at(0.0)? + slow.iter().zip(&residues).map(|(p, r)| r / p).sum::<f64>();
        let valid = fast_dc.is_finite() && fast_dc > 0.0 && residues.iter().all(|r| r.is_finite());
        (valid && compensated_is_stable(&slow, &residues, fast_dc)?).then(|| Self {
            x: vec![0.0; slow.len()],
            poles: slow,
            residues,
            fast_dc,
        })
    }

    /// Advances the states by dt with the tracking error e held (exact for the leak).
    pub(crate) fn step(&mut self, e: f64, dt: f64) {
        for (x, &p) in self.x.iter_mut().zip(&self.poles) {
            let a = (p * dt).exp();
            *x = a * *x + e * (a - 1.0) / p;
        }
    }

    /// The reference offset `−Σ rᵢ·xᵢ / K_fast(0)` (m) that cancels the slow thrust.
    pub(crate) fn offset(&self) -> f64 {
        let u: f64 = self.x.iter().zip(&self.residues).map(|(x, r)| r * x).sum();
        -u / self.fast_dc
    }
}

/// Whether the slow states stay bounded once their offset is in the error they integrate:
/// `ẋ = (diag(p) − 𝟙·rᵀ/K_fast(0))·x + e₀`, whose eigenvalues are the zeros of the
/// low-frequency part `K_fast(0) + Σ rᵢ/(s − pᵢ)` of K. A slow zero in the right half
/// plane would make the compensation drift without bound: such a controller is left alone.
fn compensated_is_stable(poles: &[f64], residues: &[f64], fast_dc: f64) -> Option<bool> {
    let n = poles.len();
    let a = Mat::from_fn(n, n, |i, j| {
        let diag = if i == j { poles[i] } else { 0.0 };
        diag - residues[j] / fast_dc
    });
    let drift = lti::ss(
        a.as_ref(),
        Mat::<f64>::zeros(n, 1).as_ref(),
        Mat::<f64>::zeros(1, n).as_ref(),
        Mat::<f64>::zeros(1, 1).as_ref(),
    )
    .ok()?;
    Some(lti::poles(&drift).ok()?.iter().all(|p| p.re < 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's K(s) = N(s)/D(s).
    const NUM: [f64; 4] = [1078.17, 3911.77, 2765.90, 4.03088];
    const DEN: [f64; 5] = [1.0, 7.72212, 24.5783, 30.7526, 0.305075];

    fn paper_k() -> StateSpace {
        lti::tf(&NUM, &DEN).and_then(|t| t.to_ss()).unwrap()
    }

    #[test]
    fn the_papers_k_has_one_slow_mode_and_its_residue_is_the_partial_fraction() {
        let m = SlowModes::of(&paper_k(), 1.0 / 30.0).unwrap();
        assert_eq!(m.poles.len(), 1);
        let p = m.poles[0];
        // Partial fraction by hand: N(p)/D'(p).
        let n = |s: f64| NUM.iter().fold(0.0, |acc, c| acc * s + c);
        let dd = |s: f64| ((4.0 * s + 3.0 * DEN[1]) * s + 2.0 * DEN[2]) * s + DEN[3];
        assert!((p + 0.009_93).abs() < 1e-4, "{p}");
        assert!((m.residues[0] - n(p) / dd(p)).abs() < 1e-6 * n(p).abs());
        // K(0) = N(0)/D(0); K_fast(0) = K(0) − r/(0 − p).
        let k0 = NUM[3] / DEN[4];
        assert!((m.fast_dc - (k0 + m.residues[0] / p)).abs() < 1e-9 * m.fast_dc);
        assert!((m.fast_dc - 89.9).abs() < 0.5, "{}", m.fast_dc);
    }

    #[test]
    fn a_constant_error_is_cancelled_at_low_frequency() {
        // e held at 1 m: after 1/|p|·5 s the slow thrust is r·(−1/p)·(1 − e^{−5}); the
        // offset makes K_fast(0)·(1 + b) + r·x = K_fast(0).
        let mut m = SlowModes::of(&paper_k(), 1.0 / 30.0).unwrap();
        let p = m.poles[0];
        for _ in 0..((5.0 / -p) / 0.01) as usize {
            m.step(1.0, 0.01);
        }
        let u_slow = m.residues[0] * m.x[0];
        assert!((m.fast_dc * m.offset() + u_slow).abs() < 1e-9);
        assert!(m.offset() > 0.8, "{}", m.offset());
    }

    #[test]
    fn a_slow_zero_in_the_right_half_plane_is_left_alone() {
        // K = 10 − 0.2/(s + 0.01): K_fast(0) = 10, the low-frequency zero at
        // −0.01 + 0.02 > 0; the compensation would drift, so there is none.
        let k = lti::tf(&[10.0, 0.1 - 0.2], &[1.0, 0.01])
            .and_then(|t| t.to_ss())
            .unwrap();
        assert!(SlowModes::of(&k, 1.0 / 30.0).is_none());
        // With the residue halved the zero is at the origin's left: compensated.
        let k = lti::tf(&[10.0, 0.1 - 0.05], &[1.0, 0.01])
            .and_then(|t| t.to_ss())
            .unwrap();
        let m = SlowModes::of(&k, 1.0 / 30.0).unwrap();
        assert!((m.residues[0] + 0.05).abs() < 1e-9 && (m.fast_dc - 10.0).abs() < 1e-9);
    }

    #[test]
    fn a_pid_has_no_slow_mode() {
        // K = 100 + 10/s + 50s/(0.1s + 1): poles 0 and −10.
        let k = lti::tf(&[50.0 + 10.0, 100.0 + 1.0, 10.0], &[0.1, 1.0, 0.0])
            .unwrap()
            .to_ss()
            .unwrap();
        assert!(SlowModes::of(&k, 1.0 / 30.0).is_none());
    }
}
