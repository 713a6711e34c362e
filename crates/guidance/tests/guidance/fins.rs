//! Issue 15: fins and walls rising sheer from a flat seabed, flown with look-ahead. A
//! forward echo short of where the seabed seen so far would be is an obstacle in both
//! modes; the two fins the issue reports (altitude mode at 1 m) are passed, and a seeded
//! sweep of fins and walls seen early enough is passed too.

use guidance::*;

use crate::common::lookahead_scenario;

/// A flat seabed at `floor` with a sheer fin `height` m high and `width` m wide at x = `at`
/// (a wall, if `width` is infinite: the seabed stays up).
fn fin(floor: f64, at: f64, height: f64, width: f64) -> Vec<(f64, f64)> {
    let top = floor + height;
    if width.is_finite() {
        vec![
            (0.0, floor),
            (at, floor),
            (at, top),
            (at + width, top),
            (at + width, floor),
            (at + width + 50.0, floor),
        ]
    } else {
        vec![(0.0, floor), (at, floor), (at, top), (at + 50.0, top)]
    }
}

fn scenario(mode: Mode, seabed: &[(f64, f64)], speed: f64) -> Scenario {
    let length = seabed.last().unwrap().0;
    lookahead_scenario(
        mode,
        Seabed::new(seabed).unwrap(),
        -0.5,
        speed,
        length / speed,
    )
}

fn altitude(h_d: f64) -> Mode {
    Mode::Altitude(AltitudeMode {
        h_d,
        ..AltitudeMode::default()
    })
}

/// The first fin: altitude 1 m at 0.8 m/s over a flat seabed at −12 m, a fin 7 m
/// high and 2 m wide at x = 40 (the 30 m forward altimeter sees its face from x = 10).
/// The vehicle starts on station, 1 m above the bed. Before the change it hit the fin face
/// at x = 40 with a minimum altitude of −1.18 m (measured; the issue reports −1.1 m).
#[test]
fn seven_metre_fin_at_one_metre_altitude() {
    let mut s = scenario(altitude(1.0), &fin(-12.0, 40.0, 7.0, 2.0), 0.8);
    s.start = (0.0, -11.0);
    let m = simulate(&s).unwrap().metrics;
    println!(
        "7 m fin: min h {:.3} at {:.1}",
        m.min_altitude, m.min_altitude_x
    );
    assert!(!m.collided && !m.surfaced && !m.z_max_violated, "{m:?}");
    assert!(m.min_altitude > 0.3, "{m:?}");
}

/// The second fin: the same at 0.6 m/s over an 8 m fin 1 m wide. Before the change:
/// minimum altitude −1.79 m at the fin face (measured).
#[test]
fn eight_metre_fin_at_one_metre_altitude() {
    let mut s = scenario(altitude(1.0), &fin(-12.0, 40.0, 8.0, 1.0), 0.6);
    s.start = (0.0, -11.0);
    let m = simulate(&s).unwrap().metrics;
    println!(
        "8 m fin: min h {:.3} at {:.1}",
        m.min_altitude, m.min_altitude_x
    );
    assert!(!m.collided && !m.surfaced && !m.z_max_violated, "{m:?}");
    assert!(m.min_altitude > 0.3, "{m:?}");
}

/// A seeded sweep of sheer fins and walls rising from a flat bed: heights 1–10 m, widths
/// 0.5–5 m (a quarter of them walls that stay up), speeds 0.2–1.2 m/s, desired altitudes
/// (or depths as far above the bed) 0.5–3 m, both modes, a third with noisy altimeters.
/// Each obstacle stands 45 m ahead of a vehicle on station, so the 30 m forward altimeter
/// sees its face at least 30/u s before it arrives: with the paper's vehicle (climb
/// capability `rate_limit`, 1.5 m/s, no thrust limit) every one is avoidable, with time to
/// spare (the tallest needs 10 m of climb in 25 s at 1.2 m/s). Measured: before the change
/// (the `steep_gradient` rule) 8 of these 120 collided, all in altitude mode at h_d < 1.7 m
/// over fins of 7–10 m (minimum altitudes −0.6 to −4.1 m); now none. The smallest altitude
/// left, 0.03 m, is a depth-mode run whose field equilibrium sits at a 1.8 m fin's top: a
/// forward ray grazing the top sees nothing, and LS sees the top only when over it.
#[test]
fn a_sweep_of_fins_and_walls_seen_early_is_passed() {
    let mut rng = sensors::Rng::new(15);
    let total = 120;
    let mut fails = Vec::new();
    let mut worst = f64::INFINITY;
    for case in 0..total {
        let floor = -16.0 + 6.0 * rng.uniform();
        let height = (1.0 + 9.0 * rng.uniform()).min(-1.5 - floor);
        let width = if rng.uniform() < 0.25 {
            f64::INFINITY
        } else {
            0.5 + 4.5 * rng.uniform()
        };
        let speed = 0.2 + 1.0 * rng.uniform();
        let h = 0.5 + 2.5 * rng.uniform();
        let depth = rng.uniform() < 0.5;
        let mode = if depth {
            Mode::Depth(DepthMode {
                z_d: floor + h,
                ..DepthMode::default()
            })
        } else {
            Mode::Altitude(AltitudeMode {
                h_d: h,
                z_max: floor - 1.0,
                ..AltitudeMode::default()
            })
        };
        let bed = fin(floor, 45.0, height, width);
        let mut s = scenario(mode, &bed, speed);
        s.duration = 120.0 / speed;
        s.start = (0.0, floor + h);
        if rng.uniform() < 1.0 / 3.0 {
            s.noise = sensors::Noise {
                depth_std: 0.02,
                altimeter_std: 0.05,
                outlier_rate: 0.05,
                seed: case,
            };
        }
        let m = simulate(&s).unwrap().metrics;
        worst = worst.min(m.min_altitude);
        let failed = m.collided || m.surfaced || m.z_max_violated;
        if failed || m.min_altitude < 0.3 {
            println!(
                "case {case}: {} h {h:.2} u {speed:.2} bed {floor:.1} fin {height:.1} × {width:.1}: \
                 min h {:.2} at {:.1}, z [{:.2}, {:.2}]",
                if depth { "depth" } else { "altitude" },
                m.min_altitude,
                m.min_altitude_x,
                m.deepest_z,
                m.shallowest_z
            );
        }
        if failed {
            fails.push(case);
        }
    }
    println!(
        "{} of {total} failed; smallest altitude {worst:.3} m",
        fails.len()
    );
    assert!(fails.is_empty(), "{fails:?}");
    assert!(worst > 0.0);
}

/// With a thrust limit the climb capability is smaller (150 N: 0.71 m/s steady, from
/// 100.8·w + 154.3·w² = 150), and the climb starts earlier. The two fins and a
/// 10 m fin at 1.2 m/s, at 150, 250 and 400 N. Before the change every one of these nine
/// collided (measured: minimum altitudes −1.2 to −4.7 m); now the smallest is 0.66 m.
#[test]
fn fins_are_passed_with_a_thrust_limit() {
    for limit in [150.0, 250.0, 400.0] {
        for (height, width, speed) in [(7.0, 2.0, 0.8), (8.0, 1.0, 0.6), (10.0, 2.0, 1.2)] {
            let mut s = scenario(altitude(1.0), &fin(-12.0, 40.0, height, width), speed);
            s.start = (0.0, -11.0);
            s.thrust_limit = Some(limit);
            let m = simulate(&s).unwrap().metrics;
            println!(
                "{limit} N, fin {height} m at {speed} m/s: min h {:.3} at {:.1}",
                m.min_altitude, m.min_altitude_x
            );
            assert!(!m.collided && !m.surfaced && !m.z_max_violated, "{m:?}");
            assert!(m.min_altitude > 0.3, "{m:?}");
            assert!(m.peak_thrust <= limit);
        }
    }
}

/// Slopes of 20–80° rising 8 m from a flat bed, altitude mode at 0.5–2 m and 0.5–1 m/s.
/// A slope the vehicle can follow is not an obstacle: once the forward echoes, as the
/// vehicle climbs, trace a face of gradient g with g·u within `climb_fraction` of the
/// climb capability, the field follows it, without leaping. Measured RMS altitude errors
/// on the 20° and 30° slopes: 0.77–1.19 m (0.77–1.22 m before the controller's slow mode
/// was cancelled in the reference; before the face tracking: 0.81–1.70 m, and it
/// hit the 80° slope at 1 m/s, h_d = 1 m, and at 0.8 m/s, h_d = 0.5 m; 0.77–1.18 m before
/// the hold bias also acted where the vehicle sags below the seabed margin, which costs
/// the 30° slope at 1 m/s 0.04 m of RMS and removed 6 of 8 collisions in 50 000 campaign
/// runs).
#[test]
fn slopes_are_followed_and_steep_ones_climbed_safely() {
    for deg in [20.0f64, 30.0, 45.0, 60.0, 80.0] {
        for (h_d, speed) in [(1.0, 0.5), (1.0, 1.0), (2.0, 0.5), (0.5, 0.8)] {
            let g = deg.to_radians().tan();
            let bed = [
                (0.0, -14.0),
                (30.0, -14.0),
                (30.0 + 8.0 / g, -6.0),
                (90.0, -6.0),
            ];
            let mut s = scenario(altitude(h_d), &bed, speed);
            s.start = (0.0, -14.0 + h_d);
            let m = simulate(&s).unwrap().metrics;
            println!(
                "{deg}° h_d {h_d} u {speed}: min h {:.3}, RMS altitude error {:.3}",
                m.min_altitude, m.rms_target_error
            );
            assert!(!m.collided && !m.surfaced && !m.z_max_violated, "{m:?}");
            if deg <= 30.0 {
                assert!(m.rms_target_error < 1.25, "{deg}°: {m:?}");
            }
        }
    }
}
