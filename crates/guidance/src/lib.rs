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
//! - [`Pid`]: the PID baseline of the paper's Figure 7 comparison.
//!
//! The controller is any [`lti::StateSpace`] from e = z_ref − z to F_z, e.g. the H∞
//! controller synthesised by the `hinf` crate (this crate does not depend on it).

#![warn(missing_docs)]

mod controller;
mod error;
pub mod fields;
mod heave;
mod law;
mod seabed;
pub mod sensors;
mod sim;

pub use controller::Pid;
pub use error::{Error, Result};
pub use fields::{AltitudeMode, DepthMode, Mode};
pub use heave::HeaveModel;
pub use law::{Guards, Law};
pub use seabed::Seabed;
pub use sim::{simulate, Disturbance, Metrics, Sample, Scenario, SimResult};
