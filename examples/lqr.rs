//! LQR depth controller for the AUV heave model of the paper (eq. 42), solved with the
//! toolkit's CARE and checked against the defining equation — the README's "run" command
//! until the design CLI lands.
//!
//! Plant: ẋ = A·x + B·u with x = [w, z] (heave velocity, depth), u = F_z (N):
//! A = [[−0.96, 0], [1, 0]], B = [0.0095, 0]ᵀ. Weights: Q = diag(0, 1) on depth, R = 1e-4.
//!
//! Run: `cargo run --release --example lqr`

use faer::mat;
use hinf_toolkit::riccati::{are_residual, care, lyap, schur, AreOptions};

fn main() -> Result<(), hinf_toolkit::riccati::Error> {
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
