//! hinf-toolkit: pure-Rust robust control.
//!
//! This root crate re-exports the member crates so one dependency brings the whole toolkit:
//! [`riccati`] (real Schur form, Riccati, Lyapunov and Sylvester equations), [`lti`] (models,
//! interconnection, frequency response, margins, norms), [`weights`] (makeweight, augw) and
//! [`hinf`] (γ-iterating H∞ synthesis) and [`guidance`] (the paper's potential-field
//! guidance on the nonlinear heave model).

pub use guidance;
pub use hinf;
pub use lti;
pub use riccati;
pub use weights;
