//! Vertical-plane guidance of an AUV by artificial potential fields, with any linear
//! controller in the loop (the paper's §2–3.5 and §4).
//!
//! - [`HeaveModel`]: the nonlinear heave dynamics of eq. (41) with Tables 1–2, and its
//!   linearisation (eq. 42);
//! - [`fields`]: the attractive and repulsive forces of the depth mode (eqs. 6–10) and the
//!   altitude mode (eqs. 12–16), z up, forces along +z;
//! - [`Seabed`]: piecewise-linear profiles with vertical steps, and ray casting;
//! - [`sensors`]: the LH, LS, LF altimeters and the depth gauge, with seeded noise and
//!   outliers;
//! - [`Law`]: the guidance law (command as a rate, guards, optional look-ahead);
//! - [`simulate`]: fixed-step RK4 of vehicle + controller, with disturbances and a thrust
//!   limit, and the [`Metrics`] a user checks (collision, surfacing, z_max, errors, thrust);
//! - [`Pid`]: the PID baseline of the paper's Figure 7 comparison;
//! - [`Sampling`], [`sampled_controller`]: a digital controller in the loop, sampling the
//!   depth sensor and holding the thrust between samples (module [`sampled`]);
//! - [`monte_carlo()`]: a scenario flown many times in parallel, the heave coefficients
//!   drawn from [`HeaveRanges`]; the outcome distribution, and [`replay`] of one run;
//! - [`campaign()`]: seeded random seabeds and missions flown in parallel, each judged
//!   against [`feasibility`] (was a collision avoidable at all?).
//!
//! The controller is any [`lti::StateSpace`] from e = z_ref − z to F_z, e.g. the H∞
//! controller synthesised by the `hinf` crate (this crate does not depend on it).
//!
//! # A tour
//!
//! Coordinates and units: x (m) along the track, z (m) up with z = 0 at the surface (so
//! depths are negative), the seabed z_b(x), the altitude h = z − z_b(x); the vehicle moves
//! at a constant horizontal speed u (m/s), x = x₀ + u·t; the heave thrust F_z is in N and
//! time in s.
//!
//! A [`Scenario`] gathers everything one run needs: the guidance [`Mode`] with its field
//! parameters ([`DepthMode`]: attraction to a depth z_d, repulsion from the seabed;
//! [`AltitudeMode`]: attraction to an altitude h_d, repulsion from a maximum depth
//! z_max), the [`Seabed`], the start point, the controller, the vehicle ([`HeaveModel`]),
//! the altimeters, noise, disturbances, an optional thrust limit and the [`Guards`].
//! Every guidance period (0.1 s in the paper's cases) [`simulate`] reads the sensors
//! ([`sensors::read`]: depth gauge and the LH/LS/LF altimeters, ray-cast against the
//! seabed), lets the [`Law`] turn the potential-field force into a rate of the depth
//! reference z_ref, and holds that rate until the next sample. Between samples fixed-step
//! RK4 integrates the heave rate w, the depth z and the controller's states together: the
//! controller sees `e = z_ref − z_measured` and commands F_z, which drives the nonlinear
//! heave dynamics. The result is a [`SimResult`]: a [`Sample`] per guidance period and the
//! [`Metrics`] over every step (collision, surfacing, z_max, errors, thrust).
//!
//! The paper's depth case 1 (§3.5.1, Figure 8): cruise at −5 m over a hill that rises to
//! −5.5 m, with its H∞ controller K(s) in the loop:
//!
//! ```
//! use guidance::{simulate, DepthMode, Disturbance, Guards, HeaveModel, Mode, Scenario, Seabed};
//! let k = lti::tf(
//!     &[1078.17, 3911.77, 2765.90, 4.03088],
//!     &[1.0, 7.72212, 24.5783, 30.7526, 0.305075],
//! )?
//! .to_ss()?;
//! let seabed = Seabed::new(&[
//!     (0.0, -11.0), (20.0, -11.0), (30.0, -5.5), (35.0, -5.5), (45.0, -11.0), (100.0, -11.0),
//! ])?;
//! let s = Scenario {
//!     mode: Mode::Depth(DepthMode::default()), // z_d = −5 m, k_az 0.5, l_z 2, k_rh 0.8, h0 5
//!     speed: 0.5,
//!     duration: 200.0,
//!     dt: 0.01,
//!     guidance_period: 0.1,
//!     seabed,
//!     start: (0.0, -0.5),
//!     controller: k,
//!     disturbance: Disturbance::default(),
//!     noise: guidance::sensors::Noise::default(),
//!     thrust_limit: None,
//!     lookahead: false, // the paper's method: the LH altimeter alone
//!     model: HeaveModel::default(),
//!     altimeters: guidance::sensors::Altimeters::default(),
//!     guards: Guards::default(),
//!     sampling: None, // continuous control; Some(Sampling::tustin(0.1)) runs it at 10 Hz
//! };
//! let r = simulate(&s)?;
//! let m = &r.metrics;
//! assert!(!m.collided && !m.surfaced);
//! assert!(m.final_error.abs() < 0.05); // back at z_d = −5 m after the hill
//! // Over the top of the hill (x = 30…35 m, seabed at −5.5 m) the vehicle is above it.
//! assert!(r.samples.iter().filter(|p| (30.0..=35.0).contains(&p.x)).all(|p| p.h > 0.3));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod campaign;
mod controller;
mod error;
pub mod fields;
mod heave;
mod law;
pub mod monte_carlo;
pub mod sampled;
mod seabed;
pub mod sensors;
mod sim;
mod slow_modes;

pub use campaign::{campaign, feasibility, Campaign, Case, Feasibility, Feature};
pub use controller::Pid;
pub use error::{Error, Result};
pub use fields::{AltitudeMode, DepthMode, Mode};
pub use heave::HeaveModel;
pub use law::{Guards, Law};
pub use monte_carlo::{
    flight, monte_carlo, replay, run_seed, Flight, HeaveRanges, MonteCarlo, Outcome, Quantiles,
    Range,
};
pub use sampled::{sampled_controller, sampled_loop, SampledLoop, Sampling};
pub use seabed::Seabed;
pub use sim::{simulate, Disturbance, Metrics, Sample, Scenario, SimResult};
