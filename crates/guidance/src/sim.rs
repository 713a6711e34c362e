//! Closed-loop simulation: heave model + controller states integrated by fixed-step RK4,
//! the guidance law sampled every guidance period, x = x₀ + u·t. A sampled controller
//! (see [`crate::sampled`]) runs at its sample instants instead, outside the RK4 state.

use crate::fields::Mode;
use crate::law::{Guards, Law};
use crate::sampled::{self, Discrete, Sampling};
use crate::sensors::{self, Altimeters, Noise, Rng};
use crate::{Error, HeaveModel, Result, Seabed};
use lti::StateSpace;

/// Disturbances: a force at the plant input and a signal added to the measured depth, each
/// a sinusoid `a·sin(ω t)` and/or seeded Gaussian noise held for `hold` seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct Disturbance {
    /// Input force sinusoid (amplitude N, ω rad/s); the paper's Figure 7 uses (2, 1).
    pub input_sine: Option<(f64, f64)>,
    /// Standard deviation of the random input force (N).
    pub input_random_std: f64,
    /// Sensor sinusoid (amplitude m, ω rad/s).
    pub sensor_sine: Option<(f64, f64)>,
    /// Standard deviation of the random sensor signal (m).
    pub sensor_random_std: f64,
    /// Hold time of the random samples (s).
    pub hold: f64,
    /// Seed.
    pub seed: u64,
}

impl Default for Disturbance {
    fn default() -> Self {
        Self {
            input_sine: None,
            input_random_std: 0.0,
            sensor_sine: None,
            sensor_random_std: 0.0,
            hold: 0.1,
            seed: 1,
        }
    }
}

/// A simulation scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Depth or altitude mode with its parameters.
    pub mode: Mode,
    /// Horizontal speed u (m/s).
    pub speed: f64,
    /// Duration (s).
    pub duration: f64,
    /// Integration step (s).
    pub dt: f64,
    /// Guidance period (s): sensors and force sampled, rate held in between.
    pub guidance_period: f64,
    /// The seabed.
    pub seabed: Seabed,
    /// Start (x, z).
    pub start: (f64, f64),
    /// The controller, from e = z_ref − z_measured to F_z (1 input, 1 output).
    pub controller: StateSpace,
    /// Disturbances.
    pub disturbance: Disturbance,
    /// Sensor noise.
    pub noise: Noise,
    /// Thrust limit |F_z| ≤ F_max (N).
    pub thrust_limit: Option<f64>,
    /// Use LS and LF to climb before obstacles reach the point below the vehicle (true), or
    /// fly the paper's method literally with LH alone (false).
    pub lookahead: bool,
    /// The vehicle.
    pub model: HeaveModel,
    /// Altimeter ranges.
    pub altimeters: Altimeters,
    /// Guards and look-ahead settings.
    pub guards: Guards,
    /// Sampled control. `None` with a continuous controller: the controller's states are
    /// integrated with the vehicle's (continuous control). `Some` with a continuous
    /// controller: it is discretised by `c2d(controller, period, method)` and run at
    /// `t_k = k·period`, sampling the depth sensor and holding the thrust in between. A
    /// discrete controller always runs at its own `dt`; `sampling`, if given, must then
    /// have that period (its method is not used). Independent of `guidance_period`.
    pub sampling: Option<Sampling>,
}

/// One recorded sample (every guidance period).
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Horizontal position (m).
    pub x: f64,
    /// Depth (m, z up).
    pub z: f64,
    /// Reference depth (m).
    pub z_ref: f64,
    /// True altitude z − z_b(x) (m).
    pub h: f64,
    /// Seabed height z_b(x) (m).
    pub seabed: f64,
    /// Thrust F_z (N), after the limit.
    pub thrust: f64,
}

/// What a run achieved.
#[derive(Clone, Debug, PartialEq)]
pub struct Metrics {
    /// Smallest true altitude over the run (m).
    pub min_altitude: f64,
    /// Where it occurred (x, m).
    pub min_altitude_x: f64,
    /// Deepest depth (most negative z).
    pub deepest_z: f64,
    /// Shallowest depth (largest z).
    pub shallowest_z: f64,
    /// Whether the vehicle touched or passed the seabed (h ≤ 0 anywhere).
    pub collided: bool,
    /// Whether it broke the surface (z > 0 anywhere).
    pub surfaced: bool,
    /// Altitude mode: whether it went below z_max. Depth mode: false.
    pub z_max_violated: bool,
    /// Final error: z − z_d (depth mode) or h − h_d (altitude mode), at the end.
    pub final_error: f64,
    /// RMS of the tracking error z_ref − z (m).
    pub rms_error: f64,
    /// RMS of the target error z − z_d or h − h_d (m) over the run.
    pub rms_target_error: f64,
    /// Largest |F_z| (N).
    pub peak_thrust: f64,
    /// RMS of F_z (N): the actuator activity.
    pub rms_thrust: f64,
}

/// The result of a run.
#[derive(Clone, Debug)]
pub struct SimResult {
    /// Samples at every guidance period.
    pub samples: Vec<Sample>,
    /// Metrics over every integration step.
    pub metrics: Metrics,
}

pub(crate) fn check(s: &Scenario) -> Result<()> {
    let bad = |field: &'static str, reason: String| Err(Error::Scenario { field, reason });
    let pos = |v: f64| v.is_finite() && v > 0.0;
    if !(s.speed.is_finite() && s.speed.abs() <= 10.0) {
        return bad(
            "speed",
            format!("must be finite and at most 10 m/s, got {}", s.speed),
        );
    }
    if !pos(s.duration) || s.duration > 1e5 {
        return bad(
            "duration",
            format!("must be positive and at most 1e5 s, got {}", s.duration),
        );
    }
    if !pos(s.dt) || s.dt > 0.1 {
        return bad(
            "dt",
            format!("must be positive and at most 0.1 s, got {}", s.dt),
        );
    }
    if s.duration / s.dt > 2e7 {
        return bad(
            "dt",
            format!(
                "duration/dt = {:.3e} steps is more than 2e7",
                s.duration / s.dt
            ),
        );
    }
    if !pos(s.guidance_period) || s.guidance_period < s.dt {
        return bad(
            "guidance_period",
            format!("must be at least dt = {}, got {}", s.dt, s.guidance_period),
        );
    }
    if !(s.start.0.is_finite() && s.start.1.is_finite()) {
        return bad("start", "must be finite".into());
    }
    let zb = s.seabed.height(s.start.0);
    if s.start.1 <= zb {
        return bad(
            "start",
            format!(
                "the vehicle would start at or below the seabed (z = {} ≤ z_b = {zb})",
                s.start.1
            ),
        );
    }
    let a = &s.altimeters;
    for (name, r) in [
        ("range_down", a.range_down),
        ("range_slant", a.range_slant),
        ("range_forward", a.range_forward),
    ] {
        if !(r.is_finite() && r > 0.0) {
            return bad(
                "altimeters",
                format!("{name} must be positive and finite, got {r}"),
            );
        }
    }
    if s.controller.ninputs() != 1 || s.controller.noutputs() != 1 {
        return bad(
            "controller",
            format!(
                "must map the depth error to the thrust (1×1), is {}×{}",
                s.controller.noutputs(),
                s.controller.ninputs()
            ),
        );
    }
    if let Some(f) = s.thrust_limit {
        if !pos(f) {
            return bad("thrust_limit", format!("must be positive, got {f}"));
        }
    }
    let d = &s.disturbance;
    for (field, v) in [
        ("disturbance", d.input_random_std),
        ("disturbance", d.sensor_random_std),
        ("noise", s.noise.depth_std),
        ("noise", s.noise.altimeter_std),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return bad(
                field,
                format!("standard deviations must be finite and non-negative, got {v}"),
            );
        }
    }
    if !pos(d.hold) {
        return bad(
            "disturbance",
            format!("hold must be positive, got {}", d.hold),
        );
    }
    if !(0.0..=1.0).contains(&s.noise.outlier_rate) {
        return bad(
            "noise",
            format!(
                "outlier_rate must lie in [0, 1], got {}",
                s.noise.outlier_rate
            ),
        );
    }
    for (a, w) in [d.input_sine, d.sensor_sine].into_iter().flatten() {
        if !(a.is_finite() && w.is_finite()) {
            return bad(
                "disturbance",
                "sinusoid amplitude and frequency must be finite".into(),
            );
        }
    }
    sampled::check(s)
}

/// RK4 substeps per `dt` that keep the explicit integration stable for the loop's fastest
/// mode: a verified H∞ controller near the optimum can have poles of 1e3 rad/s and more
/// (the paper's problem without a back-off: −709 rad/s), far beyond what RK4 at dt = 0.01 s
/// integrates (|λ|·h ≤ 2.78 on the negative real axis). The loop linearised about w = 0
/// gives the spectral radius ρ; `ceil(ρ·dt/2)` substeps keep |λ|·h ≤ 2 with room for the
/// quadratic damping. A loop that would need more than [`MAX_SUBSTEP_WORK`] steps in all is
/// refused with the numbers, never run for hours.
///
/// With a sampled controller (`continuous = false`) only the vehicle is in the RK4 state:
/// within an integration step the thrust is a held constant, so the integrator's stability
/// depends on the vehicle's own modes (the linearised plant, ρ = 0.96 rad/s, one substep).
/// The controller's modes, however fast, are stepped exactly by its difference equation,
/// and whether the sampled loop is stable is a property of the loop, not of the integrator
/// (an unstable one diverges and is reported as such).
fn substeps(s: &Scenario, continuous: bool, steps: usize) -> Result<usize> {
    let k = &s.controller;
    let nk = if continuous { k.nstates() } else { 0 };
    let (a, b) = s.model.linearised();
    let dk = if continuous { k.d()[(0, 0)] } else { 0.0 };
    // States [w, z, x_K]; e = z_ref − z, F = dk·e + C_K·x_K.
    let acl = faer::Mat::from_fn(2 + nk, 2 + nk, |i, j| match (i, j) {
        (0, 0) => a,
        (0, 1) => -b * dk,
        (0, j) if j >= 2 => b * k.c()[(0, j - 2)],
        (1, 0) => 1.0,
        (i, 1) if i >= 2 => -k.b()[(i - 2, 0)],
        (i, j) if i >= 2 && j >= 2 => k.a()[(i - 2, j - 2)],
        _ => 0.0,
    });
    let zero = |r: usize, c: usize| faer::Mat::<f64>::zeros(r, c);
    let lin = StateSpace::new(acl, zero(2 + nk, 0), zero(0, 2 + nk), zero(0, 0))?;
    let rho = lti::poles(&lin)?
        .iter()
        .fold(0.0f64, |m, l| m.max(l.norm()));
    let sub = ((rho * s.dt / RK4_REACH).ceil() as usize).max(1);
    if (sub as f64) * (steps as f64) > MAX_SUBSTEP_WORK {
        return Err(Error::Scenario {
            field: "controller",
            reason: format!(
                "the closed loop's fastest mode ({rho:.3e} rad/s) needs {sub} RK4 substeps per \
                 dt = {} s, {:.2e} steps in all (more than {MAX_SUBSTEP_WORK:.0e}); design the \
                 controller with a back-off (e.g. --backoff 1.01) or shorten the run",
                s.dt,
                sub as f64 * steps as f64
            ),
        });
    }
    Ok(sub)
}

/// |λ|·h kept at or below this by [`substeps`] (RK4 is stable to 2.78 on the real axis and
/// 2.83 on the imaginary one).
const RK4_REACH: f64 = 2.0;

/// The most RK4 steps one simulation may take (a few seconds of work).
const MAX_SUBSTEP_WORK: f64 = 2e8;

/// Runs a scenario.
///
/// The state `[w, z, x_K]` (heave rate, depth, controller states) is integrated by RK4 with
/// step `dt` (split into equal substeps where the loop's fastest mode needs them); the
/// sensors and the guidance law are sampled every `guidance_period`, and a [`Sample`] is
/// recorded there and at the end. The [`Metrics`] cover every integration step.
///
/// With a sampled controller (a discrete one, or a continuous one with
/// [`Scenario::sampling`]) only `[w, z]` is integrated: at each sample instant
/// `t_k = k·T` the measured depth gives `e_k = z_ref(t_k) − z_measured(t_k)`, the thrust
/// `u_k = C·x_k + D·e_k` (clamped to the limit) is held until `t_{k+1}`, and
/// `x_{k+1} = A·x_k + B·e_k` (see [`sampled_controller`](crate::sampled_controller)).
/// The depth measured at `t_k` is the signal a continuous controller sees at that
/// instant: the gauge's noise drawn at the last guidance sample plus the sensor
/// disturbance.
///
/// Bottom following at 2 m over a slope with the PID baseline, altimeter noise with
/// outliers and a thrust limit, flown with look-ahead:
///
/// ```
/// use guidance::sensors::{Altimeters, Noise};
/// use guidance::{simulate, AltitudeMode, Disturbance, Guards, HeaveModel, Mode, Pid};
/// use guidance::{Scenario, Seabed};
/// let mut s = Scenario {
///     mode: Mode::Altitude(AltitudeMode::default()), // h_d = 2 m, z_max = −15 m
///     speed: 0.5,
///     duration: 80.0,
///     dt: 0.01,
///     guidance_period: 0.1,
///     seabed: Seabed::new(&[(0.0, -6.0), (10.0, -6.0), (35.0, -11.0), (45.0, -11.0)])?,
///     start: (0.0, -0.5),
///     controller: Pid::default().to_ss()?,
///     disturbance: Disturbance::default(),
///     noise: Noise { depth_std: 0.01, altimeter_std: 0.02, outlier_rate: 0.05, seed: 7 },
///     thrust_limit: Some(400.0),
///     lookahead: true,
///     model: HeaveModel::default(),
///     altimeters: Altimeters::default(),
///     guards: Guards::default(),
///     sampling: None, // continuous control
/// };
/// let r = simulate(&s)?;
/// let m = &r.metrics;
/// assert!(!m.collided && !m.surfaced && !m.z_max_violated);
/// assert!(m.peak_thrust <= 400.0);
/// assert_eq!(r.samples.len(), 801); // every 0.1 s from 0 to 80 s
/// // The same seed gives the same run.
/// assert_eq!(simulate(&s)?.metrics, r.metrics);
///
/// // The same PID run digitally at 20 Hz (Tustin) is as safe.
/// s.sampling = Some(guidance::Sampling::tustin(0.05));
/// let m = simulate(&s)?.metrics;
/// assert!(!m.collided && !m.surfaced && !m.z_max_violated);
///
/// // A field out of its domain is named.
/// s.dt = 0.5;
/// assert!(matches!(simulate(&s), Err(guidance::Error::Scenario { field: "dt", .. })));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`Error::Scenario`] naming a field out of its domain (`sampling` for a period that is
/// not a positive whole multiple of `dt`, or that disagrees with a discrete controller's
/// `dt`); [`Error::Diverged`] if the state stops being finite (an unstable controller or
/// sampled loop).
pub fn simulate(s: &Scenario) -> Result<SimResult> {
    check(s)?;
    // A sampled controller keeps its own state; the RK4 state is then [w, z] alone.
    let mut sampled = Discrete::new(s)?;
    let k = &s.controller;
    let nk = if sampled.is_some() { 0 } else { k.nstates() };
    let (ak, bk, ck, dk) = (k.a(), k.b(), k.c(), k.d()[(0, 0)]);
    let steps = (s.duration / s.dt).round() as usize;
    let sub = substeps(s, sampled.is_none(), steps)?;
    let per = ((s.guidance_period / s.dt).round() as usize).max(1);
    let hold = ((s.disturbance.hold / s.dt).round() as usize).max(1);
    let mut rng_sensors = Rng::new(s.noise.seed);
    let mut rng_dist = Rng::new(s.disturbance.seed);
    let (x0, z0) = s.start;
    let mut law = Law::new(s.mode.clone(), s.guards.clone(), s.lookahead, z0)
        .with_vehicle(&s.model, s.thrust_limit)
        .with_loop(sampled.as_ref().map_or(k, |d| &d.controller));
    // State: [w, z, x_K].
    let mut st = vec![0.0; 2 + nk];
    st[1] = z0;
    let limit = s.thrust_limit.unwrap_or(f64::INFINITY);
    let thrust_of = |st: &[f64], e: f64| -> f64 {
        let mut f = dk * e;
        for j in 0..nk {
            f += ck[(0, j)] * st[2 + j];
        }
        f.clamp(-limit, limit)
    };
    // Inside a step the reference moves linearly (the held rate) and the sinusoids are
    // evaluated at the stage times, so RK4 keeps its fourth order between guidance samples.
    let d = &s.disturbance;
    // `held`: the thrust of a sampled controller, constant over the step.
    let deriv =
        |st: &[f64], t: f64, z_ref: f64, n_z: f64, d_f: f64, held: Option<f64>, out: &mut [f64]| {
            let n_z = n_z + d.sensor_sine.map_or(0.0, |(a, w)| a * (w * t).sin());
            let d_f = d_f + d.input_sine.map_or(0.0, |(a, w)| a * (w * t).sin());
            let e = z_ref - (st[1] + n_z);
            let f = held.unwrap_or_else(|| thrust_of(st, e));
            out[0] = s.model.acceleration(st[0], f + d_f);
            out[1] = st[0];
            for i in 0..nk {
                let mut v = bk[(i, 0)] * e;
                for j in 0..nk {
                    v += ak[(i, j)] * st[2 + j];
                }
                out[2 + i] = v;
            }
        };
    let (mut rand_f, mut rand_n) = (0.0, 0.0);
    let mut meas_noise = 0.0;
    let mut samples = Vec::with_capacity(steps / per + 2);
    let mut m = Metrics {
        min_altitude: f64::INFINITY,
        min_altitude_x: x0,
        deepest_z: z0,
        shallowest_z: z0,
        collided: false,
        surfaced: false,
        z_max_violated: false,
        final_error: 0.0,
        rms_error: 0.0,
        rms_target_error: 0.0,
        peak_thrust: 0.0,
        rms_thrust: 0.0,
    };
    let (mut sum_e2, mut sum_t2, mut sum_f2) = (0.0, 0.0, 0.0);
    let target_error = |z: f64, h: f64| match &s.mode {
        Mode::Depth(p) => z - p.z_d,
        Mode::Altitude(p) => h - p.h_d,
    };
    let n = st.len();
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
    );
    for step in 0..=steps {
        let t = step as f64 * s.dt;
        let x = x0 + s.speed * t;
        if step % hold == 0 {
            rand_f = d.input_random_std * rng_dist.normal();
            rand_n = d.sensor_random_std * rng_dist.normal();
        }
        let sensor_sine = d.sensor_sine.map_or(0.0, |(a, w)| a * (w * t).sin());
        let n_sensor = rand_n + sensor_sine;
        if step % per == 0 {
            let r = sensors::read(
                &s.seabed,
                x,
                st[1],
                &s.altimeters,
                &s.noise,
                &mut rng_sensors,
            );
            meas_noise = r.depth - st[1];
            let r = sensors::Readings {
                depth: r.depth + n_sensor,
                ..r
            };
            law.update(x, s.speed, &r);
        }
        // Held parts of the disturbances over the step (the sinusoids are added per stage).
        let n_held = meas_noise + rand_n;
        let n_z = n_held + sensor_sine;
        // Record and measure at this instant.
        let zb = s.seabed.height(x);
        let (z, h) = (st[1], st[1] - zb);
        if !(z.is_finite() && st.iter().all(|v| v.is_finite())) {
            return Err(Error::Diverged { t });
        }
        let e = law.z_ref - (z + n_z);
        // A sampled controller reads the measured depth (with its noise) at t_k = k·T only.
        if let Some(c) = sampled.as_mut().filter(|c| step % c.per == 0) {
            c.sample(e, limit, t)?;
        }
        let held = sampled.as_ref().map(|c| c.u);
        let f = held.unwrap_or_else(|| thrust_of(&st, e));
        if h < m.min_altitude {
            m.min_altitude = h;
            m.min_altitude_x = x;
        }
        m.deepest_z = m.deepest_z.min(z);
        m.shallowest_z = m.shallowest_z.max(z);
        m.peak_thrust = m.peak_thrust.max(f.abs());
        sum_f2 += f * f;
        sum_e2 += (law.z_ref - z).powi(2);
        sum_t2 += target_error(z, h).powi(2);
        if step % per == 0 || step == steps {
            samples.push(Sample {
                t,
                x,
                z,
                z_ref: law.z_ref,
                h,
                seabed: zb,
                thrust: f,
            });
        }
        if step == steps {
            m.final_error = target_error(z, h);
            break;
        }
        // RK4 in `sub` equal substeps; the reference moves with its held rate inside the step.
        let (rate, h) = (law.rate(), s.dt / sub as f64);
        for j in 0..sub {
            let (t0, zr) = (t + j as f64 * h, law.z_ref + rate * j as f64 * h);
            let h2 = 0.5 * h;
            deriv(&st, t0, zr, n_held, rand_f, held, &mut k1);
            for i in 0..n {
                tmp[i] = st[i] + h2 * k1[i];
            }
            deriv(&tmp, t0 + h2, zr + rate * h2, n_held, rand_f, held, &mut k2);
            for i in 0..n {
                tmp[i] = st[i] + h2 * k2[i];
            }
            deriv(&tmp, t0 + h2, zr + rate * h2, n_held, rand_f, held, &mut k3);
            for i in 0..n {
                tmp[i] = st[i] + h * k3[i];
            }
            deriv(&tmp, t0 + h, zr + rate * h, n_held, rand_f, held, &mut k4);
            for i in 0..n {
                st[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        if !st.iter().all(|v| v.is_finite()) {
            return Err(Error::Diverged { t: t + s.dt });
        }
        law.advance(s.dt, st[1] + n_held);
    }
    let count = (steps + 1) as f64;
    m.rms_error = (sum_e2 / count).sqrt();
    m.rms_target_error = (sum_t2 / count).sqrt();
    m.rms_thrust = (sum_f2 / count).sqrt();
    m.collided = m.min_altitude <= 0.0;
    m.surfaced = m.shallowest_z > 0.0;
    if let Mode::Altitude(p) = &s.mode {
        m.z_max_violated = m.deepest_z < p.z_max;
    }
    Ok(SimResult {
        samples,
        metrics: m,
    })
}
