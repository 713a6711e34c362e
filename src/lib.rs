//! hinf-toolkit: pure-Rust robust control.
//!
//! This root crate re-exports the member crates so one dependency brings the whole toolkit:
//! [`riccati`] (real Schur form, Riccati, Lyapunov and Sylvester equations). The LTI models,
//! weights, H∞ synthesis and guidance crates join as they land.

pub use riccati;
