//! The error type of the crate.

/// Why a scenario could not be flown.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The seabed profile is invalid.
    #[error("seabed: {0}")]
    Seabed(String),
    /// A scenario field is out of its domain.
    #[error("scenario field {field}: {reason}")]
    Scenario {
        /// The field.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The simulation state stopped being finite (an unstable loop).
    #[error("the simulation diverged at t = {t} s (is the controller stabilising?)")]
    Diverged {
        /// Time (s).
        t: f64,
    },
    /// An LTI operation failed.
    #[error(transparent)]
    Lti(#[from] lti::Error),
}

/// Shorthand for results of this crate.
pub type Result<T> = core::result::Result<T, Error>;
