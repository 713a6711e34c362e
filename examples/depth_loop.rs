//! The AUV depth loop of the paper, as far as the toolkit reaches today — the README's
//! "run" command until the `hinf-design` CLI lands:
//!
//! 1. analysis of the paper's H∞ loop: G = 0.0095/(s(s + 0.96)) (eq. 42) with the printed
//!    K(s), its stability, margins, ‖[W1·S; W2·K·S; W3·T]‖∞ with the weights of eq. (43),
//!    and its step response;
//! 2. an LQR depth controller for the same plant (CARE), checked against its closed form;
//! 3. a 128-state CARE, Lyapunov equation and Schur decomposition with their residuals.
//!
//! Run: `cargo run --release --example depth_loop`

use faer::mat;
use hinf_toolkit::lti::{
    self, feedback, hinf_norm, is_stable, margin, series, tf, vstack, StateSpace,
};
use hinf_toolkit::riccati::{are_residual, care, lyap, schur, AreOptions};

fn paper_loop() -> Result<(), lti::Error> {
    let g = tf(&[0.0095], &[1.0, 0.96, 0.0])?.to_ss()?;
    let k = tf(
        &[1078.0, 3912.0, 2766.0, 4.031],
        &[1.0, 7.722, 24.58, 30.75, 0.3051],
    )?
    .to_ss()?;
    let one = StateSpace::gain(mat![[1.0]])?;
    let l = series(&k, &g)?;
    let t = feedback(&l, &one, -1.0)?;
    let s = feedback(&one, &l, -1.0)?;
    let ks = feedback(&k, &g, -1.0)?;
    println!("The paper's H∞ depth loop: G = 0.0095/(s(s+0.96)), K(s) as printed in the paper");
    println!("  closed loop stable: {}", is_stable(&t)?);
    let m = margin(&l)?;
    if let (Some(gm), Some(wpc), Some(pm), Some(wgc)) = (
        m.gain_margin,
        m.phase_crossover,
        m.phase_margin_deg,
        m.gain_crossover,
    ) {
        println!(
            "  gain margin {gm:.4} ({:.2} dB) at {wpc:.4} rad/s",
            20.0 * gm.log10()
        );
        println!("  phase margin {pm:.2}° at {wgc:.4} rad/s");
    }
    let w1 = tf(&[10.0], &[100.0, 1.0])?.to_ss()?;
    let w2 = StateSpace::gain(mat![[1.0 / 1000.0]])?;
    let w3 = tf(&[1.0, 550.0], &[300.0, 800.0])?.to_ss()?;
    let n = vstack(
        &vstack(&series(&s, &w1)?, &series(&ks, &w2)?)?,
        &series(&t, &w3)?,
    )?;
    let h = hinf_norm(&n)?;
    println!(
        "  ‖[W1·S; W2·K·S; W3·T]‖∞ = {:.5} at {:.4} rad/s (weights of eq. 43)",
        h.norm, h.peak_frequency
    );
    let tgrid: Vec<f64> = (0..=200).map(|i| i as f64 * 0.05).collect();
    let step = lti::step(&t, &tgrid)?.remove(0);
    let (peak, at) = (0..tgrid.len())
        .map(|i| (step.y[(0, i)], tgrid[i]))
        .fold((f64::MIN, 0.0), |a, b| if b.0 > a.0 { b } else { a });
    println!(
        "  unit depth step: peak {peak:.3} at t = {at:.2} s, y(10 s) = {:.4}\n",
        step.y[(0, tgrid.len() - 1)]
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    paper_loop()?;
    let a = mat![[-0.96, 0.0], [1.0, 0.0]];
    let b = mat![[0.0095], [0.0]];
    let q = mat![[0.0, 0.0], [0.0, 1.0]];
    let r = mat![[1e-4]];

    let sol = care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        None,
        &AreOptions::default(),
    )?;
    println!("LQR depth controller for the AUV heave model (paper eq. 42)");
    println!(
        "  X = [[{:.6}, {:.6}], [{:.6}, {:.6}]]",
        sol.x[(0, 0)],
        sol.x[(0, 1)],
        sol.x[(1, 0)],
        sol.x[(1, 1)]
    );
    println!(
        "  K = [{:.6}, {:.6}]   (u = −K·x)",
        sol.k[(0, 0)],
        sol.k[(0, 1)]
    );
    for p in &sol.poles {
        println!("  closed-loop pole {:+.6} {:+.6}j", p.re, p.im);
    }
    println!(
        "  relative residual ‖AᵀX + XA − XBR⁻¹BᵀX + Q‖ / (…) = {:.2e}",
        sol.residual
    );
    println!("  rcond(U11) = {:.2e}", sol.rcond);

    // Independent check of the depth gain: for this plant the LQR gain on z is sqrt(q_z / r)
    // (the integrator channel), i.e. 100 here.
    let kz_exact = (q[(1, 1)] / r[(0, 0)]).sqrt();
    println!(
        "  depth gain K_z = {:.12} (closed form sqrt(q_z/r) = {kz_exact})",
        sol.k[(0, 1)]
    );

    // A larger problem: 128 states, 32 inputs, seeded; residual and timing.
    let n = 128;
    let mut seed = 0x2545_F491_4F6C_DD1D_u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    let scale = 2.0 / (n as f64).sqrt();
    let a = faer::Mat::<f64>::from_fn(n, n, |_, _| scale * next());
    let b = faer::Mat::<f64>::from_fn(n, 32, |_, _| next());
    let c = faer::Mat::<f64>::from_fn(n, n, |_, _| next());
    let q = c.transpose() * &c;
    let r = faer::Mat::<f64>::identity(32, 32);
    let t = std::time::Instant::now();
    let big = care(
        a.as_ref(),
        b.as_ref(),
        q.as_ref(),
        r.as_ref(),
        None,
        &AreOptions::default(),
    )?;
    let elapsed = t.elapsed();
    let g = &b * b.transpose();
    println!(
        "\nRandom LQR, n = {n}, m = 32: solved in {:.1} ms",
        elapsed.as_secs_f64() * 1e3
    );
    println!(
        "  relative residual {:.2e} (recomputed: {:.2e})",
        big.residual,
        are_residual(a.as_ref(), g.as_ref(), q.as_ref(), big.x.as_ref())
    );
    println!(
        "  slowest closed-loop pole: Re = {:.4}",
        big.poles
            .iter()
            .map(|p| p.re)
            .fold(f64::NEG_INFINITY, f64::max)
    );

    // Lyapunov: the closed loop's controllability Gramian, and its Schur form.
    let acl = &a - &b * &big.k;
    let gram = lyap(acl.as_ref(), g.as_ref())?;
    let res = &acl * &gram + &gram * acl.transpose() + &g;
    println!(
        "  Lyapunov residual ‖A_cl·P + P·A_clᵀ + BBᵀ‖ = {:.2e}",
        res.norm_l2()
    );
    let s = schur(acl.as_ref())?;
    let back = &s.q * &s.t * s.q.transpose();
    println!(
        "  Schur reconstruction ‖A_cl − QTQᵀ‖/‖A_cl‖ = {:.2e}",
        (&acl - &back).norm_l2() / acl.norm_l2()
    );
    Ok(())
}
