//! Continuous-time algebraic Riccati equations by the Hamiltonian/Schur method.
//!
//! `AᵀX + XA − XGX + Q = 0` with symmetric Q and symmetric, possibly indefinite G (the H∞
//! case G = B₂B₂ᵀ − γ⁻²B₁B₁ᵀ), solved as in Laub (IEEE TAC 24, 1979) and SLICOT SB02MD:
//!
//! 1. optional symplectic balancing of the Hamiltonian (Benner 2001) and scaling of its
//!    off-diagonal blocks, G ← σG, Q ← Q/σ with σ = sqrt(‖Q‖_F/‖G‖_F) (SB02MD's SCAL = 'G');
//! 2. real Schur form of `H = [A, −G; −Q, −Aᵀ]`, reordered so the n stable eigenvalues lead;
//! 3. `X = U₂₁·U₁₁⁻¹` from the leading Schur vectors `[U₁₁; U₂₁]`, symmetrised, unscaled.
//!
//! The stabilising solution exists iff H has no eigenvalue on the imaginary axis and the
//! stable invariant subspace is complementary to `[0; I]` (U₁₁ invertible).

use crate::balance::balance_hamiltonian;
use crate::kernels::Sq;
use crate::reorder::{reorder_sq, select_by};
use crate::schur::{eigenvalues_of, schur_sq};
use crate::{check, Error, Result};
use faer::linalg::solvers::Solve;
use faer::{c64, Mat, MatRef, Side};

/// Options of [`are`] and [`care`]. Every tolerance is relative and documented.
#[derive(Clone, Debug)]
pub struct AreOptions {
    /// Symplectic balancing of the Hamiltonian before the Schur decomposition (default true):
    /// exact (powers of two) and cheap, it protects badly scaled problems.
    pub balance: bool,
    /// Scale G and Q to equal norms (default true, SB02MD's SCAL = 'G').
    pub scale: bool,
    /// An eigenvalue λ of the (balanced, scaled) Hamiltonian H counts as lying on the
    /// imaginary axis when `|Re λ| ≤ imag_axis_tol·‖H‖_F` (default 1e-10). Closer than this,
    /// the closed loop is not reliably stable and X loses at least ten digits.
    pub imag_axis_tol: f64,
    /// U₁₁ counts as singular when its reciprocal 1-norm condition estimate is below this
    /// (default `n·ε`): X would carry no correct digits.
    pub rcond_tol: Option<f64>,
}

impl Default for AreOptions {
    fn default() -> Self {
        Self {
            balance: true,
            scale: true,
            imag_axis_tol: 1e-10,
            rcond_tol: None,
        }
    }
}

/// The stabilising solution of `AᵀX + XA − XGX + Q = 0`.
#[derive(Clone, Debug)]
pub struct AreSolution {
    /// The symmetric stabilising solution X.
    pub x: Mat<f64>,
    /// Relative residual `‖AᵀX + XA − XGX + Q‖_F / (2‖AᵀX‖_F + ‖XGX‖_F + ‖Q‖_F)`.
    pub residual: f64,
    /// Reciprocal 1-norm condition estimate of U₁₁ (small: X is ill-determined).
    pub rcond: f64,
    /// The closed-loop eigenvalues `λ(A − G·X)`: the stable eigenvalues of the Hamiltonian.
    pub poles: Vec<c64>,
}

/// Solves the algebraic Riccati equation `AᵀX + XA − XGX + Q = 0` for its stabilising
/// solution (all eigenvalues of A − GX in the open left half plane), with Q and G
/// symmetric and G possibly indefinite. Laub's Schur method; see the module docs.
///
/// # Errors
/// [`Error::NotSquare`], [`Error::DimensionMismatch`], [`Error::NonFinite`],
/// [`Error::NotSymmetric`] naming the argument; [`Error::ImaginaryAxisEigenvalue`] with the
/// offending eigenvalue; [`Error::SingularU11`]; [`Error::SchurNoConvergence`];
/// [`Error::SwapRejected`].
///
/// # Example
/// The double integrator with unit weights, whose solution is known in closed form:
/// ```
/// use faer::mat;
/// let a = mat![[0.0, 1.0], [0.0, 0.0]];
/// let g = mat![[0.0, 0.0], [0.0, 1.0]]; // B·R⁻¹·Bᵀ with B = [0; 1], R = 1
/// let q = mat![[1.0, 0.0], [0.0, 1.0]];
/// let sol = riccati::are(a.as_ref(), g.as_ref(), q.as_ref(), &Default::default()).unwrap();
/// let s3 = 3f64.sqrt();
/// assert!((sol.x[(0, 0)] - s3).abs() < 1e-13 && (sol.x[(0, 1)] - 1.0).abs() < 1e-13);
/// assert!((sol.x[(1, 1)] - s3).abs() < 1e-13 && sol.residual < 1e-14);
/// ```
pub fn are(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    opts: &AreOptions,
) -> Result<AreSolution> {
    let n = check::square("A", a)?;
    check::dims("G", g, n, n)?;
    check::dims("Q", q, n, n)?;
    check::finite("A", a)?;
    check::finite("G", g)?;
    check::finite("Q", q)?;
    check::symmetric("G", g)?;
    check::symmetric("Q", q)?;
    if let Some(t) = opts.rcond_tol {
        if !(t.is_finite() && t >= 0.0) {
            return Err(Error::InvalidArgument {
                name: "rcond_tol",
                reason: format!("must be finite and ≥ 0, got {t}"),
            });
        }
    }
    if !(opts.imag_axis_tol.is_finite() && opts.imag_axis_tol >= 0.0) {
        return Err(Error::InvalidArgument {
            name: "imag_axis_tol",
            reason: format!("must be finite and ≥ 0, got {}", opts.imag_axis_tol),
        });
    }
    if n == 0 {
        return Ok(AreSolution {
            x: Mat::zeros(0, 0),
            residual: 0.0,
            rcond: 1.0,
            poles: Vec::new(),
        });
    }
    let (mut ab, mut gb, mut qb) = (
        check::symmetrise(&a.to_owned()),
        check::symmetrise(&g.to_owned()),
        check::symmetrise(&q.to_owned()),
    );
    ab.as_mut().copy_from(a);
    let d = if opts.balance {
        balance_hamiltonian(&mut ab, &mut gb, &mut qb)
    } else {
        vec![1.0; n]
    };
    let (gn, qn) = (check::fro(gb.as_ref()), check::fro(qb.as_ref()));
    let sigma = if opts.scale && gn > 0.0 && qn > 0.0 {
        (qn / gn).sqrt()
    } else {
        1.0
    };

    // H = [A, −σG; −Q/σ, −Aᵀ].
    let mut h = Sq::zeros(2 * n);
    for j in 0..n {
        for i in 0..n {
            h.set(i, j, ab[(i, j)]);
            h.set(i, j + n, -sigma * gb[(i, j)]);
            h.set(i + n, j, -qb[(i, j)] / sigma);
            h.set(i + n, j + n, -ab[(j, i)]);
        }
    }
    let hnorm = check::fro(h.as_ref());
    let (mut t, mut u) = schur_sq(h, "H")?;

    // No eigenvalue on (or numerically on) the imaginary axis, and exactly n stable ones.
    let ev = eigenvalues_of(&t);
    let threshold = opts.imag_axis_tol * hnorm;
    let nearest = ev
        .iter()
        .copied()
        .min_by(|x, y| x.re.abs().total_cmp(&y.re.abs()))
        .expect("n ≥ 1");
    let nstable = ev.iter().filter(|l| l.re < 0.0).count();
    if nearest.re.abs() <= threshold || nstable != n {
        return Err(Error::ImaginaryAxisEigenvalue {
            eigenvalue: nearest,
            distance: nearest.re.abs(),
            threshold,
        });
    }
    let select = select_by(&t, |l| l.re < 0.0);
    let m = reorder_sq(&mut t, &mut u, &select)?;
    debug_assert_eq!(m, n);
    let poles: Vec<c64> = eigenvalues_of(&t).into_iter().take(n).collect();

    let (xt, rcond) = graph_solution(&u, n, opts.rcond_tol)?;
    // Undo scaling and balancing: X = σ·D⁻¹·X_bal·D⁻¹, symmetrised.
    let x = Mat::from_fn(n, n, |i, j| {
        sigma * 0.5 * (xt[(i, j)] + xt[(j, i)]) / (d[i] * d[j])
    });
    if !x.norm_max().is_finite() {
        return Err(Error::SolutionOverflow { name: "X" });
    }
    let residual = are_residual(a, g, q, x.as_ref());
    Ok(AreSolution {
        x,
        residual,
        rcond,
        poles,
    })
}

/// `Xᵀ` with `X = U₂₁·U₁₁⁻¹` from the leading n Schur vectors `[U₁₁; U₂₁]` of a 2n×2n
/// matrix (the graph of X spans them), and the reciprocal condition estimate of U₁₁.
/// Fails with [`Error::SingularU11`] below `rcond_tol` (default n·ε).
pub(crate) fn graph_solution(u: &Sq, n: usize, rcond_tol: Option<f64>) -> Result<(Mat<f64>, f64)> {
    // X = U21·U11⁻¹ ⇔ U11ᵀ·Xᵀ = U21ᵀ.
    let u11 = Mat::from_fn(n, n, |i, j| u.get(i, j));
    let u21t = Mat::from_fn(n, n, |i, j| u.get(n + j, i));
    let lu = u11.partial_piv_lu();
    let rcond = check::rcond_estimate(&lu, u11.as_ref());
    let rtol = rcond_tol.unwrap_or(n as f64 * f64::EPSILON);
    // rcond is NaN-free by construction (0 for a non-finite estimate).
    if rcond <= rtol {
        return Err(Error::SingularU11 { rcond });
    }
    Ok((lu.solve_transpose(&u21t), rcond))
}

/// Relative residual `‖AᵀX + XA − XGX + Q‖_F / (2‖AᵀX‖_F + ‖XGX‖_F + ‖Q‖_F)` of a
/// candidate solution X (0 for an exact one).
pub fn are_residual(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
) -> f64 {
    let atx = a.transpose() * x;
    let xgx = x * g * x;
    let r = &atx + atx.transpose() - &xgx + q;
    let denom = 2.0 * check::fro(atx.as_ref()) + check::fro(xgx.as_ref()) + check::fro(q);
    if denom > 0.0 {
        check::fro(r.as_ref()) / denom
    } else {
        check::fro(r.as_ref())
    }
}

/// The LQR solution of [`care`].
#[derive(Clone, Debug)]
pub struct CareSolution {
    /// The stabilising solution X of `AᵀX + XA − (XB + S)R⁻¹(BᵀX + Sᵀ) + Q = 0`.
    pub x: Mat<f64>,
    /// The optimal state-feedback gain `K = R⁻¹(BᵀX + Sᵀ)` (u = −K·x).
    pub k: Mat<f64>,
    /// Relative residual of the equation (see [`AreSolution::residual`]).
    pub residual: f64,
    /// Reciprocal condition estimate of U₁₁.
    pub rcond: f64,
    /// Closed-loop eigenvalues `λ(A − B·K)`.
    pub poles: Vec<c64>,
}

/// The LQR Riccati equation of MATLAB/python-control `care(A, B, Q, R, S)`:
/// `AᵀX + XA − (XB + S)·R⁻¹·(BᵀX + Sᵀ) + Q = 0`, R symmetric positive definite, S the
/// optional cross weight (n×m). Reduced to [`are`] with `Ã = A − BR⁻¹Sᵀ`,
/// `G = BR⁻¹Bᵀ`, `Q̃ = Q − SR⁻¹Sᵀ` (R⁻¹ applied through its Cholesky factor).
///
/// # Errors
/// As [`are`], plus [`Error::NotPositiveDefinite`] for R and dimension errors naming B, R, S.
pub fn care(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
    opts: &AreOptions,
) -> Result<CareSolution> {
    let n = check::square("A", a)?;
    let m = b.ncols();
    check::dims("B", b, n, m)?;
    check::dims("Q", q, n, n)?;
    check::dims("R", r, m, m)?;
    check::finite("A", a)?;
    check::finite("B", b)?;
    check::finite("Q", q)?;
    check::finite("R", r)?;
    check::symmetric("Q", q)?;
    check::symmetric("R", r)?;
    if let Some(s) = s {
        check::dims("S", s, n, m)?;
        check::finite("S", s)?;
    }
    let llt = r
        .llt(Side::Lower)
        .map_err(|_| Error::NotPositiveDefinite { name: "R" })?;
    // R⁻¹Bᵀ and R⁻¹Sᵀ through the Cholesky factor.
    let rinv_bt = llt.solve(b.transpose());
    let g = check::symmetrise(&(b * &rinv_bt));
    let (at, qt) = match s {
        Some(s) => {
            let rinv_st = llt.solve(s.transpose());
            (a - b * &rinv_st, check::symmetrise(&(q - s * &rinv_st)))
        }
        None => (a.to_owned(), check::symmetrise(&q.to_owned())),
    };
    let sol = are(at.as_ref(), g.as_ref(), qt.as_ref(), opts)?;
    let mut btx_st = b.transpose() * &sol.x;
    if let Some(s) = s {
        btx_st += s.transpose();
    }
    let k = llt.solve(&btx_st);
    Ok(CareSolution {
        x: sol.x,
        k,
        residual: sol.residual,
        rcond: sol.rcond,
        poles: sol.poles,
    })
}
