//! Controllers in the loop: any state-space model from the error e = z_ref − z to the
//! thrust F_z, and the PID baseline as one.

use lti::StateSpace;

/// A PID controller with a first-order derivative filter,
/// `F = Kp·e + Ki·∫e + Kd·s/(Tf·s + 1)·e`.
#[derive(Clone, Debug, PartialEq)]
pub struct Pid {
    /// Proportional gain (N/m).
    pub kp: f64,
    /// Integral gain (N/(m·s)).
    pub ki: f64,
    /// Derivative gain (N·s/m).
    pub kd: f64,
    /// Derivative filter time constant (s).
    pub tf: f64,
}

impl Default for Pid {
    /// Tuned on the linear plant 0.0095/(s(s + 0.96)) for about the H∞ loop's bandwidth:
    /// Kp = 105 and Kd = 67 place the PD loop at ω_n = 1 rad/s, ζ = 0.8; Ki = 10 removes
    /// steady offsets; Tf = 0.05 s.
    fn default() -> Self {
        Self {
            kp: 105.0,
            ki: 10.0,
            kd: 67.0,
            tf: 0.05,
        }
    }
}

impl Pid {
    /// The PID as a state-space model: states (∫e, the derivative filter's state),
    /// `A = [0 0; 0 −1/Tf]`, `B = [1; 1/Tf]`, `C = [Ki, −Kd/Tf]`, `D = Kp + Kd/Tf`.
    ///
    /// # Errors
    /// [`lti::Error`] for non-finite gains or Tf ≤ 0 (then 1/Tf is not finite).
    pub fn to_ss(&self) -> lti::Result<StateSpace> {
        if self.tf.is_nan() || self.tf <= 0.0 {
            return Err(lti::Error::InvalidArgument {
                name: "Pid::tf",
                reason: format!(
                    "the derivative filter time constant must be positive, got {}",
                    self.tf
                ),
            });
        }
        let t = self.tf;
        StateSpace::new(
            faer::mat![[0.0, 0.0], [0.0, -1.0 / t]],
            faer::mat![[1.0], [1.0 / t]],
            faer::mat![[self.ki, -self.kd / t]],
            faer::mat![[self.kp + self.kd / t]],
        )
    }
}
