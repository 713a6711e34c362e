//! Conversions between model types. `tf → ss` by the controller canonical form of each
//! entry (MATLAB's tf2ss for SISO); `zpk → ss` through the transfer function.

use crate::{poly, Error, Result, StateSpace, TransferFunction, Zpk};
use faer::Mat;

/// A SISO realisation (A, B, C, D).
type SisoParts = (Mat<f64>, Mat<f64>, Mat<f64>, f64);

/// Controller canonical realisation of num/den: den made monic, `D = b₀`,
/// `A = [−a₁ … −aₙ; I 0]`, `B = e₁`, `C = [b₁ − b₀a₁, …, bₙ − b₀aₙ]`.
fn siso_realisation(num: &[f64], den: &[f64], what: String) -> Result<SisoParts> {
    let den = poly::trim(den);
    let num = poly::trim(num);
    let n = den.len() - 1;
    if !poly::is_zero(&num) && num.len() - 1 > n {
        return Err(Error::Improper {
            what,
            reason: "improper (numerator degree above denominator degree)",
        });
    }
    let lead = den[0];
    let a_coef: Vec<f64> = den.iter().map(|c| c / lead).collect();
    let mut b_coef = vec![0.0; n + 1];
    for (k, c) in num.iter().rev().enumerate() {
        b_coef[n - k] = c / lead;
    }
    let d = b_coef[0];
    let a = Mat::from_fn(n, n, |i, j| {
        if i == 0 {
            -a_coef[j + 1]
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    let b = Mat::from_fn(n, 1, |i, _| if i == 0 { 1.0 } else { 0.0 });
    let c = Mat::from_fn(1, n, |_, j| b_coef[j + 1] - d * a_coef[j + 1]);
    Ok((a, b, c, d))
}

impl TransferFunction {
    /// A state-space realisation: each entry in controller canonical form, stacked
    /// block-diagonally (minimal for SISO; for MIMO the order is the sum of the entries'
    /// degrees).
    ///
    /// # Errors
    /// [`Error::Improper`] naming the first entry with deg num > deg den.
    pub fn to_ss(&self) -> Result<StateSpace> {
        let (p, m) = (self.noutputs(), self.ninputs());
        let mut blocks = Vec::with_capacity(p * m);
        for i in 0..p {
            for j in 0..m {
                blocks.push((
                    i,
                    j,
                    siso_realisation(self.num(i, j), self.den(i, j), format!("({i}, {j})"))?,
                ));
            }
        }
        let n: usize = blocks.iter().map(|b| b.2 .0.nrows()).sum();
        let (mut a, mut bm, mut c, mut d) = (
            Mat::zeros(n, n),
            Mat::zeros(n, m),
            Mat::zeros(p, n),
            Mat::zeros(p, m),
        );
        let mut off = 0;
        for (i, j, (ab, bb, cb, db)) in blocks {
            let k = ab.nrows();
            a.as_mut().submatrix_mut(off, off, k, k).copy_from(&ab);
            bm.as_mut().submatrix_mut(off, j, k, 1).copy_from(&bb);
            c.as_mut().submatrix_mut(i, off, 1, k).copy_from(&cb);
            d[(i, j)] = db;
            off += k;
        }
        StateSpace::new(a, bm, c, d)
    }
}

impl Zpk {
    /// A state-space realisation (through [`Zpk::to_tf`]).
    ///
    /// # Errors
    /// [`Error::Improper`] if there are more zeros than poles.
    pub fn to_ss(&self) -> Result<StateSpace> {
        self.to_tf()?.to_ss()
    }
}
