//! Shared by the guidance tests.

/// The paper's K(s) (the coefficients SLICOT SB10FD gives at γ = 0.9757811, recorded by
/// tests/reference/hinf_sb10.py).
pub fn paper_k() -> lti::StateSpace {
    lti::tf(
        &[1078.17, 3911.77, 2765.90, 4.03088],
        &[1.0, 7.72212, 24.5783, 30.7526, 0.305075],
    )
    .unwrap()
    .to_ss()
    .unwrap()
}

/// A look-ahead scenario flown with the paper's K: the default model, sensors, noise and
/// guards, no thrust limit, dt = 0.01 s, a guidance period of 0.1 s, starting at x = 0.
pub fn lookahead_scenario(
    mode: guidance::Mode,
    seabed: guidance::Seabed,
    start_z: f64,
    speed: f64,
    duration: f64,
) -> guidance::Scenario {
    guidance::Scenario {
        mode,
        speed,
        duration,
        dt: 0.01,
        guidance_period: 0.1,
        seabed,
        start: (0.0, start_z),
        controller: paper_k(),
        disturbance: guidance::Disturbance::default(),
        noise: guidance::sensors::Noise::default(),
        thrust_limit: None,
        lookahead: true,
        model: guidance::HeaveModel::default(),
        altimeters: guidance::sensors::Altimeters::default(),
        guards: guidance::Guards::default(),
        sampling: None,
    }
}
