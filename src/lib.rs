//! hinf-toolkit: pure-Rust robust control.
//!
//! This root crate re-exports the member crates so one dependency brings the whole toolkit:
//! [`riccati`] (real Schur form, Riccati, Lyapunov and Sylvester equations) and [`lti`] (models,
//! interconnection, frequency response, margins, norms). The weights, H∞ synthesis and guidance
//! crates join as they land.

pub use lti;
pub use riccati;
