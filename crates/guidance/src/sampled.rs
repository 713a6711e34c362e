//! Sampled control inside the continuous simulation: the controller runs as a difference
//! equation at sample instants `t_k = k·T`, the depth sensor is sampled there and the
//! thrust held (zero-order hold) until `t_{k+1}`, while RK4 integrates the vehicle.
//!
//! A continuous controller is discretised by [`lti::c2d`] with the scenario's
//! [`Sampling`] (MATLAB `c2d(K, T, method)`); a controller that is already discrete runs
//! at its own sample time. The sampled loop is the usual picture of digital control:
//! sampler, difference equation, zero-order hold (Franklin, Powell & Workman, *Digital
//! Control of Dynamic Systems*, 3rd ed., §4.3 and §6.1; Åström & Wittenmark,
//! *Computer-Controlled Systems*, 3rd ed., §2.3 and §8.2).

use crate::{Error, Result, Scenario};
use faer::Mat;
use lti::{Method, StateSpace};

/// How a continuous controller is run as a sampled one: every `period` seconds, after its
/// discretisation by `method` (`c2d(K, period, method)`).
///
/// The period must be a whole multiple of the scenario's integration step `dt` (within
/// 1e-9 relative) and at least `dt`; it is independent of the guidance period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampling {
    /// The sample period T (s).
    pub period: f64,
    /// The discretisation method ([`Method::TUSTIN`] is the usual choice for a controller).
    pub method: Method,
}

impl Sampling {
    /// Tustin (bilinear) discretisation at period `period`, without pre-warping.
    pub fn tustin(period: f64) -> Self {
        Self {
            period,
            method: Method::TUSTIN,
        }
    }
}

/// Two periods agree, or a period is a whole multiple of a step, within this relative
/// tolerance: the periods come from decimal inputs (0.1 = 10·0.01 only to rounding), and
/// 1e-9 is far above that rounding and far below any period a user means.
const PERIOD_TOL: f64 = 1e-9;

/// The sample period of the controller's loop: the discrete controller's own `dt`, or the
/// scenario's `sampling.period`, or `None` for a continuous controller run continuously.
pub(crate) fn period(s: &Scenario) -> Option<f64> {
    s.controller.dt().or(s.sampling.map(|p| p.period))
}

/// Validates the sampling of a scenario whose `dt` is already valid.
///
/// A discrete controller with `sampling` given needs `sampling.period` equal to its `dt`
/// (the method then has nothing to discretise and is not used); a period that is not a
/// positive finite whole multiple of `dt` is refused, naming `sampling` or, for the
/// discrete controller's own `dt`, `controller`.
pub(crate) fn check(s: &Scenario) -> Result<()> {
    let bad = |field: &'static str, reason: String| Err(Error::Scenario { field, reason });
    if let Some(p) = s.sampling {
        if !(p.period.is_finite() && p.period > 0.0) {
            return bad(
                "sampling",
                format!("the period must be positive and finite, got {}", p.period),
            );
        }
    }
    let (field, t) = match (s.controller.dt(), s.sampling) {
        (None, None) => return Ok(()),
        (None, Some(p)) => ("sampling", p.period),
        (Some(dt), None) => ("controller", dt),
        (Some(dt), Some(p)) => {
            if (p.period - dt).abs() > PERIOD_TOL * dt {
                return bad(
                    "sampling",
                    format!(
                        "the controller is discrete with sample time {dt} s, so a sampling \
                         period must equal it (or be left out), got {}",
                        p.period
                    ),
                );
            }
            ("sampling", p.period)
        }
    };
    let n = (t / s.dt).round();
    if t < s.dt * (1.0 - PERIOD_TOL) || (t - n * s.dt).abs() > PERIOD_TOL * t {
        let what = if field == "controller" {
            "the controller's sample time"
        } else {
            "the sampling period"
        };
        return bad(
            field,
            format!(
                "{what} {t} s must be a whole multiple of the integration step dt = {} s \
                 (and at least dt); {t}/{} = {}",
                s.dt,
                s.dt,
                t / s.dt
            ),
        );
    }
    Ok(())
}

/// The controller the sampled loop runs: `c2d(controller, sampling.period,
/// sampling.method)` for a continuous controller with [`Sampling`], the controller itself
/// when it is already discrete, `None` for a continuous controller without sampling (it is
/// integrated with the vehicle).
///
/// ```
/// use guidance::Sampling;
/// // The paper's K(s) at 10 Hz by Tustin: its poles map to z = (1 + sT/2)/(1 − sT/2).
/// let k = lti::tf(
///     &[1078.17, 3911.77, 2765.90, 4.03088],
///     &[1.0, 7.72212, 24.5783, 30.7526, 0.305075],
/// )?
/// .to_ss()?;
/// let kd = guidance::sampled_controller(&k, Some(Sampling::tustin(0.1)))?.unwrap();
/// assert_eq!(kd.dt(), Some(0.1));
/// assert!(lti::is_stable(&kd)?);
/// // Without sampling a continuous controller stays continuous.
/// assert!(guidance::sampled_controller(&k, None)?.is_none());
/// # Ok::<(), guidance::Error>(())
/// ```
///
/// # Errors
/// [`Error::Scenario`] naming `sampling` when the discretisation fails (e.g. a pre-warping
/// frequency at or above the Nyquist frequency π/T, or `matched` on a controller it cannot
/// map), with lti's reason.
pub fn sampled_controller(
    controller: &StateSpace,
    sampling: Option<Sampling>,
) -> Result<Option<StateSpace>> {
    match (controller.is_discrete(), sampling) {
        (true, _) => Ok(Some(controller.clone())),
        (false, None) => Ok(None),
        (false, Some(p)) => lti::c2d(controller, p.period, p.method)
            .map(Some)
            .map_err(|e| Error::Scenario {
                field: "sampling",
                reason: format!(
                    "discretising the controller by {} at T = {} s: {e}",
                    p.method.name(),
                    p.period
                ),
            }),
    }
}

/// A discrete controller in the loop: its state, its period in integration steps and the
/// thrust it holds.
pub(crate) struct Discrete {
    a: Mat<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: f64,
    x: Vec<f64>,
    next: Vec<f64>,
    /// Integration steps per sample period.
    pub per: usize,
    /// The thrust held since the last sample (N).
    pub u: f64,
    /// The discrete controller flown.
    pub controller: StateSpace,
}

impl Discrete {
    /// The sampled controller of a checked scenario, `None` for a continuous loop.
    pub(crate) fn new(s: &Scenario) -> Result<Option<Self>> {
        let (Some(k), Some(t)) = (sampled_controller(&s.controller, s.sampling)?, period(s)) else {
            return Ok(None);
        };
        let n = k.nstates();
        Ok(Some(Self {
            a: k.a().clone(),
            b: (0..n).map(|i| k.b()[(i, 0)]).collect(),
            c: (0..n).map(|j| k.c()[(0, j)]).collect(),
            d: k.d()[(0, 0)],
            x: vec![0.0; n],
            next: vec![0.0; n],
            per: ((t / s.dt).round() as usize).max(1),
            u: 0.0,
            controller: k,
        }))
    }

    /// One sample at time `t` with error `e`: `u_k = C·x_k + D·e_k` clamped to `limit`,
    /// `x_{k+1} = A·x_k + B·e_k`; the thrust is held in `self.u`.
    ///
    /// # Errors
    /// [`Error::Diverged`] when the controller's state or thrust stops being finite (an
    /// unstable controller or loop).
    pub(crate) fn sample(&mut self, e: f64, limit: f64, t: f64) -> Result<()> {
        let n = self.x.len();
        let mut u = self.d * e;
        for j in 0..n {
            u += self.c[j] * self.x[j];
        }
        for i in 0..n {
            let mut v = self.b[i] * e;
            for j in 0..n {
                v += self.a[(i, j)] * self.x[j];
            }
            self.next[i] = v;
        }
        std::mem::swap(&mut self.x, &mut self.next);
        if !(u.is_finite() && self.x.iter().all(|v| v.is_finite())) {
            return Err(Error::Diverged { t });
        }
        self.u = u.clamp(-limit, limit);
        Ok(())
    }
}

/// The sampled loop of a scenario, linearised: what sampling costs in stability margin.
///
/// The vehicle is taken as its linearisation (eq. 42, [`crate::HeaveModel::linear_model`])
/// and discretised exactly for a held input, `G_d = c2d(G, T, zoh)` (the thrust *is* held
/// between samples, so this is the plant the digital controller sees at the samples); the
/// loop is `L(z) = G_d(z)·K_d(z)` with the discrete controller of
/// [`sampled_controller`], closed by `e = z_ref − z`.
#[derive(Clone, Debug, PartialEq)]
pub struct SampledLoop {
    /// The sample period T (s).
    pub period: f64,
    /// How a continuous controller was discretised; `None` for a controller given in
    /// discrete time.
    pub method: Option<Method>,
    /// Gain and phase margins of `L(z) = G_d(z)·K_d(z)` (frequencies in rad/s, up to the
    /// Nyquist frequency π/T).
    pub margins: lti::Margins,
    /// Whether the linearised sampled closed loop is stable (every pole inside |z| < 1).
    pub stable: bool,
    /// For a continuous controller: the margins of the continuous loop `G(s)·K(s)` that the
    /// sampled one replaces.
    pub continuous_margins: Option<lti::Margins>,
}

/// The linearised sampled loop of a scenario (see [`SampledLoop`]); `None` for a
/// continuous controller without sampling.
///
/// The paper's K(s) at 2 Hz (Tustin) keeps a stable loop but gives up margin:
///
/// ```
/// use guidance::{sampled_loop, Sampling};
/// # let k = lti::tf(
/// #     &[1078.17, 3911.77, 2765.90, 4.03088],
/// #     &[1.0, 7.72212, 24.5783, 30.7526, 0.305075],
/// # )?
/// # .to_ss()?;
/// # let mut s = guidance::Scenario {
/// #     mode: guidance::Mode::Depth(guidance::DepthMode::default()),
/// #     speed: 0.5, duration: 10.0, dt: 0.01, guidance_period: 0.1,
/// #     seabed: guidance::Seabed::new(&[(0.0, -11.0), (100.0, -11.0)])?,
/// #     start: (0.0, -0.5), controller: k, disturbance: Default::default(),
/// #     noise: Default::default(), thrust_limit: None, lookahead: false,
/// #     model: Default::default(), altimeters: Default::default(),
/// #     guards: Default::default(), sampling: None,
/// # };
/// // `s`: the paper's depth case with K(s) (hidden above).
/// assert!(sampled_loop(&s)?.is_none()); // continuous control
/// s.sampling = Some(Sampling::tustin(0.5));
/// let l = sampled_loop(&s)?.unwrap();
/// let (pm, pm_c) = (l.margins.phase_margin_deg.unwrap(), l.continuous_margins.unwrap().phase_margin_deg.unwrap());
/// assert!(l.stable && pm < pm_c - 10.0); // 55° instead of 68°
/// # Ok::<(), guidance::Error>(())
/// ```
///
/// # Errors
/// As [`crate::simulate`] for the scenario's fields; [`Error::Lti`] if the margins cannot
/// be computed (e.g. a loop pole on the unit circle at a grid frequency).
pub fn sampled_loop(s: &Scenario) -> Result<Option<SampledLoop>> {
    crate::sim::check(s)?;
    let (Some(kd), Some(period)) = (sampled_controller(&s.controller, s.sampling)?, period(s))
    else {
        return Ok(None);
    };
    let g = s.model.linear_model()?;
    let gd = lti::c2d(&g, period, Method::Zoh)?;
    let l = lti::series(&kd, &gd)?;
    let closed = lti::feedback_gain(&l, 1.0, -1.0)?;
    let continuous_margins = if s.controller.is_discrete() {
        None
    } else {
        Some(lti::margin(&lti::series(&s.controller, &g)?)?)
    };
    Ok(Some(SampledLoop {
        period,
        method: if s.controller.is_discrete() {
            None
        } else {
            s.sampling.map(|p| p.method)
        },
        margins: lti::margin(&l)?,
        stable: lti::is_stable(&closed)?,
        continuous_margins,
    }))
}
