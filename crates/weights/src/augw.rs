//! The generalized plant of the mixed-sensitivity problem.

use crate::makeweight::check_weight;
use crate::{Error, Result};
use faer::Mat;
use lti::StateSpace;

/// The exogenous inputs of the augmented plant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Exogenous {
    /// The reference r only (MATLAB and python-control `augw`):
    /// `P = [W1, −W1·G; 0, W2; 0, W3·G; I, −G]`.
    #[default]
    Reference,
    /// The paper's `[r; d; n]` (its eqs. 21–24): d adds to the plant input, n to the
    /// measured output, both with unit weight; z3 weights the noise-free output:
    /// `P = [W1, −W1·G, −W1, −W1·G; 0, 0, 0, W2; 0, W3·G, 0, W3·G; I, −G, −I, −G]`.
    /// The disturbance input reaches every plant mode, which keeps an exact integrator in
    /// G from making the problem singular.
    ReferenceDisturbanceNoise,
}

/// The augmented plant with its partition and channel names.
#[derive(Clone, Debug)]
pub struct Augmented {
    /// P with inputs `[w; u]` and outputs `[z; e]`, states `[x_G; x_W1; x_W2; x_W3]`.
    pub plant: StateSpace,
    /// Number of measurements (the last outputs): the width of e = r − y.
    pub nmeas: usize,
    /// Number of controls (the last inputs): the width of u.
    pub ncon: usize,
    /// Input names, e.g. `["r", "d", "n", "u"]` (indexed `r[1]`, `r[2]` when wider than 1).
    pub inputs: Vec<String>,
    /// Output names, e.g. `["W1·e", "W2·u", "W3·y", "e"]`.
    pub outputs: Vec<String>,
}

/// `augw(G, W1, W2, W3)` in the MATLAB / python-control convention (exogenous r only);
/// see [`augw_with`].
///
/// # Errors
/// As [`augw_with`].
pub fn augw(
    g: &StateSpace,
    w1: Option<&StateSpace>,
    w2: Option<&StateSpace>,
    w3: Option<&StateSpace>,
) -> Result<Augmented> {
    augw_with(g, w1, w2, w3, Exogenous::Reference)
}

/// The generalized plant P for `‖[W1·S; W2·K·S; W3·T]‖∞ < γ` with `u = K·e`, `e = r − y`
/// (S = (I + GK)⁻¹, T = GK(I + GK)⁻¹); with [`Exogenous::ReferenceDisturbanceNoise`] the
/// paper's eq. (24). W1 and W3 act on signals of the plant's output width, W2 on its input
/// width; a SISO weight on a wider signal is repeated on each channel (`W·I`), as in
/// python-control. Any of the weights may be absent, not all. The realisation shares G's
/// states: order n_G + n_W1 + n_W2 + n_W3.
///
/// # Errors
/// [`Error::NoWeights`]; [`Error::UnstableWeight`] and [`Error::Size`] from
/// [`check_weight`]; [`Error::Size`] for a plant without inputs or outputs.
pub fn augw_with(
    g: &StateSpace,
    w1: Option<&StateSpace>,
    w2: Option<&StateSpace>,
    w3: Option<&StateSpace>,
    exogenous: Exogenous,
) -> Result<Augmented> {
    let (ny, nu) = (g.noutputs(), g.ninputs());
    if ny == 0 || nu == 0 {
        return Err(Error::Size {
            name: "G",
            reason: format!("must have inputs and outputs, is {ny}×{nu}"),
        });
    }
    if w1.is_none() && w2.is_none() && w3.is_none() {
        return Err(Error::NoWeights);
    }
    let prepare =
        |name: &'static str, w: Option<&StateSpace>, width: usize| -> Result<Option<StateSpace>> {
            let Some(w) = w else { return Ok(None) };
            let w = if w.ninputs() == 1 && w.noutputs() == 1 && width > 1 {
                let mut acc = w.clone();
                for _ in 1..width {
                    acc = lti::append(&acc, w);
                }
                acc
            } else {
                w.clone()
            };
            check_weight(name, &w, width)?;
            Ok(Some(w))
        };
    let w1 = prepare("W1", w1, ny)?;
    let w2 = prepare("W2", w2, nu)?;
    let w3 = prepare("W3", w3, ny)?;

    let rdn = exogenous == Exogenous::ReferenceDisturbanceNoise;
    let nexo = if rdn { ny + nu + ny } else { ny };
    let ncols = nexo + nu;
    let ng = g.nstates();
    let dims = |w: &Option<StateSpace>| w.as_ref().map_or((0, 0), |w| (w.nstates(), w.noutputs()));
    let ((n1, k1), (n2, k2), (n3, k3)) = (dims(&w1), dims(&w2), dims(&w3));
    let nx = ng + n1 + n2 + n3;

    // Input selectors: columns of r, d, n, u in [w; u].
    let sel = |offset: usize, width: usize| {
        Mat::from_fn(width, ncols, |i, j| f64::from(u8::from(j == offset + i)))
    };
    let r_sel = sel(0, ny);
    let u_sel = sel(nexo, nu);
    // v = u (+ d): the plant input. y = C_G·x_G + D_G·v. e = r − y (− n).
    let mut v_w = u_sel.clone();
    if rdn {
        v_w += sel(ny, nu);
    }
    let mut y_x = Mat::<f64>::zeros(ny, nx);
    y_x.as_mut().submatrix_mut(0, 0, ny, ng).copy_from(g.c());
    let y_w = g.d() * &v_w;
    let e_x = -&y_x;
    let mut e_w = &r_sel - &y_w;
    if rdn {
        e_w -= sel(ny + nu, ny);
    }

    let mut a = Mat::<f64>::zeros(nx, nx);
    let mut b = Mat::<f64>::zeros(nx, ncols);
    let nz = k1 + k2 + k3;
    let mut c = Mat::<f64>::zeros(nz + ny, nx);
    let mut d = Mat::<f64>::zeros(nz + ny, ncols);
    // Plant: ẋ_G = A_G x_G + B_G v.
    a.as_mut().submatrix_mut(0, 0, ng, ng).copy_from(g.a());
    b.as_mut()
        .submatrix_mut(0, 0, ng, ncols)
        .copy_from(g.b() * &v_w);
    // A weight W driven by the signal (s_x·x + s_w·w): states at `row`, outputs at `zrow`.
    let mut place = |w: &StateSpace, s_x: &Mat<f64>, s_w: &Mat<f64>, row: usize, zrow: usize| {
        let (nw, kw) = (w.nstates(), w.noutputs());
        a.as_mut().submatrix_mut(row, row, nw, nw).copy_from(w.a());
        let bx = w.b() * s_x;
        let mut ablk = a.as_mut().submatrix_mut(row, 0, nw, nx);
        ablk += &bx;
        b.as_mut()
            .submatrix_mut(row, 0, nw, ncols)
            .copy_from(w.b() * s_w);
        let mut cblk = c.as_mut().submatrix_mut(zrow, 0, kw, nx);
        cblk.copy_from(w.d() * s_x);
        let mut cw = c.as_mut().submatrix_mut(zrow, row, kw, nw);
        cw += w.c();
        d.as_mut()
            .submatrix_mut(zrow, 0, kw, ncols)
            .copy_from(w.d() * s_w);
    };
    let zero_x = Mat::<f64>::zeros(nu, nx);
    if let Some(w) = &w1 {
        place(w, &e_x, &e_w, ng, 0);
    }
    if let Some(w) = &w2 {
        place(w, &zero_x, &u_sel, ng + n1, k1);
    }
    if let Some(w) = &w3 {
        place(w, &y_x, &y_w, ng + n1 + n2, k1 + k2);
    }
    // The measurement e.
    c.as_mut().submatrix_mut(nz, 0, ny, nx).copy_from(&e_x);
    d.as_mut().submatrix_mut(nz, 0, ny, ncols).copy_from(&e_w);

    let names = |base: &str, width: usize| -> Vec<String> {
        if width == 1 {
            vec![base.to_string()]
        } else {
            (1..=width).map(|i| format!("{base}[{i}]")).collect()
        }
    };
    let mut inputs = names("r", ny);
    if rdn {
        inputs.extend(names("d", nu));
        inputs.extend(names("n", ny));
    }
    inputs.extend(names("u", nu));
    let mut outputs = Vec::new();
    outputs.extend(names("W1·e", k1));
    outputs.extend(names("W2·u", k2));
    outputs.extend(names("W3·y", k3));
    outputs.extend(names("e", ny));
    Ok(Augmented {
        plant: StateSpace::new(a, b, c, d)?,
        nmeas: ny,
        ncon: nu,
        inputs,
        outputs,
    })
}
