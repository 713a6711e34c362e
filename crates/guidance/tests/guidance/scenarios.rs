//! The paper's simulation cases (§3.5) as assertions on the metrics. The scenarios and the
//! checks are shared with `sampled.rs`, which flies the same cases with a digital controller.

use approx::abs_diff_eq;
use guidance::*;

use crate::common::paper_k;

fn scenario(mode: Mode, seabed: &[(f64, f64)], duration: f64, lookahead: bool) -> Scenario {
    Scenario {
        mode,
        speed: 0.5,
        duration,
        dt: 0.01,
        guidance_period: 0.1,
        seabed: Seabed::new(seabed).unwrap(),
        start: (0.0, -0.5),
        controller: paper_k(),
        disturbance: Disturbance::default(),
        noise: sensors::Noise::default(),
        thrust_limit: None,
        lookahead,
        model: HeaveModel::default(),
        altimeters: sensors::Altimeters::default(),
        guards: Guards::default(),
        sampling: None,
    }
}

const DEPTH1: [(f64, f64); 6] = [
    (0.0, -11.0),
    (20.0, -11.0),
    (30.0, -5.5),
    (35.0, -5.5),
    (45.0, -11.0),
    (100.0, -11.0),
];
const DEPTH2: [(f64, f64); 6] = [
    (0.0, -8.0),
    (30.0, -8.0),
    (40.0, -13.0),
    (62.0, -13.0),
    (62.0, -7.5),
    (100.0, -7.5),
];
const ALT: [(f64, f64); 8] = [
    (0.0, -6.0),
    (10.0, -6.0),
    (35.0, -11.0),
    (45.0, -11.0),
    (65.0, -7.0),
    (75.0, -7.0),
    (100.0, -13.0),
    (120.0, -13.0),
];

fn show(name: &str, r: &SimResult) {
    let m = &r.metrics;
    println!("{name}: min h {:.3} at x {:.1}, z in [{:.2}, {:.2}], final err {:.3}, rms {:.3}, peak F {:.0}", m.min_altitude, m.min_altitude_x, m.deepest_z, m.shallowest_z, m.final_error, m.rms_error, m.peak_thrust);
}

/// The paper's four cases of §3.5 (Figures 8–11).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Case {
    /// §3.5.1.1: depth −5 m over a hill.
    Depth1,
    /// §3.5.1.2: depth −7 m over a shelf, a deep section and a cliff.
    Depth2,
    /// §3.5.2.1: altitude 2 m, z_max = −15 m.
    Altitude1,
    /// §3.5.2.2: altitude 2 m, z_max = −10 m.
    Altitude2,
}

/// The four cases.
pub(crate) const CASES: [Case; 4] = [Case::Depth1, Case::Depth2, Case::Altitude1, Case::Altitude2];

/// A paper case flown with the paper's K(s), continuously.
pub(crate) fn paper_case(case: Case, lookahead: bool) -> Scenario {
    let altitude = |z_max: f64| {
        Mode::Altitude(AltitudeMode {
            z_max,
            ..AltitudeMode::default()
        })
    };
    match case {
        Case::Depth1 => scenario(Mode::Depth(DepthMode::default()), &DEPTH1, 200.0, lookahead),
        Case::Depth2 => scenario(
            Mode::Depth(DepthMode {
                z_d: -7.0,
                ..DepthMode::default()
            }),
            &DEPTH2,
            200.0,
            lookahead,
        ),
        Case::Altitude1 => scenario(altitude(-15.0), &ALT, 240.0, lookahead),
        Case::Altitude2 => scenario(altitude(-10.0), &ALT, 240.0, lookahead),
    }
}

/// The paper's claims about a case (see docs/ARCHITECTURE.md, "The scenarios"), asserted.
pub(crate) fn assert_claims(case: Case, r: &SimResult) {
    let m = &r.metrics;
    assert!(
        !m.collided && !m.surfaced && !m.z_max_violated,
        "{case:?}: {m:?}"
    );
    let within = |a: f64, b: f64| r.samples.iter().filter(move |s| (a..=b).contains(&s.x));
    match case {
        Case::Depth1 => {
            assert!(
                abs_diff_eq!(m.final_error, 0.0, epsilon = 0.05),
                "{case:?} returns to z_d: {}",
                m.final_error
            );
            // Over the hill (x 30–35, seabed −5.5) it climbs above −5.5.
            assert!(
                within(30.0, 35.0).all(|s| s.z > -5.5 + 0.3),
                "{case:?}: hill"
            );
        }
        Case::Depth2 => {
            // Over the first shelf (seabed −8, z_d −7) it stays above the desired depth.
            assert!(
                within(15.0, 30.0).all(|s| s.z > -7.0 && s.h > 0.8),
                "{case:?}: shelf"
            );
            // In the deep section it reaches z_d (with look-ahead it starts rising from
            // x ≈ 60.4 for the cliff at 62: seabed seen within the distance it covers in its
            // climb lag, 0.5 m/s × 3.04 s, counts at full height).
            assert!(
                within(52.0, 60.0).all(|s| abs_diff_eq!(s.z, -7.0, epsilon = 0.1)),
                "{case:?}: deep"
            );
        }
        Case::Altitude1 => {
            // Bottom following within 0.1 m on the flats, once past their first 8 m (the
            // first flat, x < 10, is the initial dive).
            for (a, b) in [(43.0, 45.0), (73.0, 75.0), (110.0, 120.0)] {
                for s in within(a, b) {
                    assert!(
                        abs_diff_eq!(s.h, 2.0, epsilon = 0.1),
                        "{case:?}: x = {}: h = {}",
                        s.x,
                        s.h
                    );
                }
            }
        }
        // With z_max = −10 m the vehicle cannot follow the deeper flats: the claim is z_max.
        Case::Altitude2 => {}
    }
}

#[test]
fn depth_case_1_climbs_over_the_hill_and_returns() {
    for look in [false, true] {
        let r = simulate(&paper_case(Case::Depth1, look)).unwrap();
        show(&format!("depth 1 look {look}"), &r);
        assert_claims(Case::Depth1, &r);
    }
}

#[test]
fn depth_case_2_cruises_above_the_bottom_dives_to_z_d_and_climbs_the_cliff() {
    for look in [false, true] {
        let r = simulate(&paper_case(Case::Depth2, look)).unwrap();
        show(&format!("depth 2 look {look}"), &r);
        assert_claims(Case::Depth2, &r);
        for s in r.samples.iter().filter(|s| (60.0..=66.0).contains(&s.x)) {
            println!(
                "  x {:.1} z {:.3} h {:.3} zref {:.3}",
                s.x, s.z, s.h, s.z_ref
            );
        }
    }
}

#[test]
fn altitude_cases_follow_the_bottom_and_respect_z_max() {
    for case in [Case::Altitude1, Case::Altitude2] {
        for look in [false, true] {
            let r = simulate(&paper_case(case, look)).unwrap();
            show(&format!("{case:?} look {look}"), &r);
            assert_claims(case, &r);
        }
    }
}
