//! The guidance law: altitude estimate (the paper's LH only, or with look-ahead), the
//! potential-field force, and the reference it moves.
//!
//! The paper's eqs. (11) and (17), `z_com = k·F`, are read as a rate: the reference moves
//! along the force, `dz_ref/dt = k·F`, with F sampled every guidance period (an absolute
//! `z_com = k·F` would park the vehicle where F = 0 only if k·F happened to be a depth).
//! Guards a user expects of the literal method: the repulsion is finite as ρ → 0, the
//! command rate is bounded, the reference stays within `lead` of the vehicle, below the
//! surface, and (with look-ahead) above the seabed seen ahead.
//!
//! With look-ahead every forward (LF) echo is read for what it physically says: the seabed
//! at x + d reaches at least the vehicle's depth z. Where d is short of the range at which
//! the seabed seen so far (the line through the LH and LS points) would reach z — by the
//! factor `echo_fraction` — the echo is an obstacle, in both modes and whatever the slope
//! seen so far (a wall rising from a flat bed is one; the echo of an ordinary slope lies
//! where the slope says and is not), or where the slope seen is itself steeper than the
//! vehicle can follow at its speed (`gradient·u > climb_fraction·w_c`). The forward echoes
//! also trace the obstacle's face as the vehicle climbs: each 0.5 m of climb, the hit point
//! x + d either stays (a wall) or recedes (a slope of gradient g); a face the vehicle can
//! follow, `g·u ≤ climb_fraction·w_c`, is left to the field like any slope (a jump of the
//! hit point, onto another obstacle or an outlier, starts a new face); one it cannot follow
//! stays an obstacle even where the seabed seen would predict the echo. An obstacle's top
//! is unknown and may reach the surface margin, `need = −surface_margin − z` above the
//! vehicle; with the vehicle's steady climb rate w_c (from the thrust limit and the heave
//! damping, [`Law::with_vehicle`]) and the time to go `t = d/u − lag` (lag: heave time
//! constant + `min_time_constant`), the law starts climbing when `t ≤
//! need/(climb_fraction·w_c)`, at the rate `need/t` (at most w_c; at w_c the reference
//! leads by all of `lead_climb` at once) that gets over the tallest such obstacle in time,
//! and stops when the echo clears the top; the seabed seen (the LF points counted
//! `wall_allowance` higher) then keeps the reference `seabed_margin` above the crest.
//! Starting only when the climb requires it leaves the bottom following over slopes to the
//! field. An LS echo on a rise steeper than the vehicle can follow, while LF sees nothing,
//! is a rise whose top is unknown but below the vehicle: the reference does not descend
//! below the vehicle's depth over it — raised by the vehicle's descent rate times the
//! climb lag, the depth it would otherwise go on down by — until LS sees its top (a fin or
//! a trench's far wall met while descending is otherwise seen too late, the LS ray
//! climbing its face only as fast as the vehicle closes in). The vehicle follows its
//! reference with a lag (`climb_lag`): the seabed seen within the distance it covers
//! meanwhile, and an obstacle's guessed top, count at full height; only beyond it does the
//! look-ahead's ramp (`climb_rate`) lower them. Where the seabed seen leaves less water than both margins,
//! the reference is the middle of the gap between the surface and the seabed (once that is
//! above the top guard); where a wall guess reaches the surface the reference stays
//! `seabed_margin` above the seabed known to be there (the LF echoes at their depth). Where
//! a guard holds the reference, a hold bias ([`Guards::hold_time`]) brings the vehicle
//! itself there, and the offset of the controller's slow modes is cancelled in the
//! reference ([`Law::with_loop`]). A descent slows as it nears `seabed_margin` above the
//! seabed seen: the reference leads it down by at most half the height left (a step just
//! below the forward ray is seen by LS only about one altitude ahead, and the vehicle
//! must stop in that distance). In depth mode every
//! forward echo also asks for the climb of a wall of unknown top (see
//! [`Guards::wall_allowance`]): the seabed at the vehicle's depth is an obstacle to depth
//! keeping. Without look-ahead (`lookahead: false`) none of this runs: LH alone, the
//! paper's method.

use crate::fields::Mode;
use crate::sensors::Readings;
use crate::slow_modes::SlowModes;
use crate::HeaveModel;
use lti::StateSpace;

/// Guards and look-ahead settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Guards {
    /// Repulsion is held at its value at this distance (m) below it.
    pub rho_min: f64,
    /// Bound on |dz_ref/dt| (m/s).
    pub rate_limit: f64,
    /// Bound on z − z_ref (m): how far the reference may lead the vehicle downwards
    /// (with look-ahead, less near the seabed seen: see the module doc).
    pub lead: f64,
    /// Bound on z_ref − z (m) upwards: climbing away from the seabed may lead further.
    pub lead_up: f64,
    /// Bound on z_ref − z (m) upwards during an obstacle climb (look-ahead; default 4 m): the
    /// controller's thrust grows with the lead, and the climb the law plans with is that of
    /// the thrust limit, not of `lead_up` (the paper's K gives ≈ 190 N for 2.5 m).
    pub lead_climb: f64,
    /// The reference stays at least this far below the surface (m).
    pub surface_margin: f64,
    /// Range of a repulsive field of the surface (m), gain `surface_gain`: near the surface
    /// the vehicle is pushed down as it is pushed up near the seabed.
    pub surface_range: f64,
    /// Gain of the surface's repulsive field.
    pub surface_gain: f64,
    /// With look-ahead, the reference stays at least this far above the seabed seen (m).
    pub seabed_margin: f64,
    /// Look-ahead horizon (s of travel): seabed seen within `speed·horizon` ahead counts.
    pub lookahead_time: f64,
    /// Climb rate (m/s) the look-ahead plans with: a seabed point at distance d ahead
    /// counts as `d/speed·climb_rate` lower, so walls become ramps the vehicle can climb.
    pub climb_rate: f64,
    /// A forward (LF) echo at distance d means the seabed at x + d reaches at least the
    /// vehicle's depth, its top unknown: it counts as this much higher (m), so the vehicle
    /// climbs a wall until the echo stops, and crosses its crest with this clearance. In
    /// depth mode the echo also asks for a climb rate of `(wall_allowance + seabed_margin)·u/d`
    /// (at least `wall_climb_rate`), which adds up (logarithmically in d) to the height of
    /// tall walls seen from afar.
    pub wall_allowance: f64,
    /// A forward (LF) echo is an obstacle where its range is shorter than this fraction of
    /// the range at which the seabed seen below and ahead (LH and LS, extrapolated as a
    /// straight line) would reach the vehicle's depth (default 0.8: the rest absorbs the
    /// altimeters' noise and the curvature of ordinary slopes, where the echo is where the
    /// slope says; at 0.7 a pinnacle behind a trench's far wall passed for the slope the
    /// line across the wall predicted, and the vehicle descended into the trench).
    pub echo_fraction: f64,
    /// Fraction of the vehicle's climb capability the obstacle climb is planned with
    /// (default 0.6): the climb starts when, at this fraction, it would only just be in
    /// time, and the remaining capability absorbs what the plan did not foresee.
    pub climb_fraction: f64,
    /// The least climb rate (m/s) while a forward echo is seen in depth mode (default 0.7):
    /// its top is unknown, and climbing early is what gets over tall ones.
    pub wall_climb_rate: f64,
    /// The shortest time constant (s) of the reference's approach to an equilibrium of the
    /// field: where the field is steeper, the command gain is reduced.
    pub min_time_constant: f64,
    /// With look-ahead, where a guard holds the reference (the surface margin, the seabed
    /// margin, a narrow gap's middle), or the vehicle itself is beyond one (below the
    /// seabed margin or above the surface margin while its reference is free), the vehicle
    /// is brought there: the command is the reference plus a bias that integrates the
    /// vehicle's distance from it, predicted
    /// 0.5 s ahead from its heave rate, `db/dt = (guard − z − 0.5·ż)/hold_time` (default
    /// 2 s), while that distance is within `lead`; |b| ≤ `lead`/4; it decays with the same
    /// time constant once no guard holds. It takes out the loop's short lag at a guard;
    /// the slow offset of a controller's lag dipole (the paper's K: a pole at −0.0099 and
    /// a zero at −0.0015 rad/s, 0.3–1 m for minutes after a long climb) is cancelled
    /// separately (see [`Law::with_loop`]).
    pub hold_time: f64,
}

impl Default for Guards {
    fn default() -> Self {
        Self {
            rho_min: 0.2,
            rate_limit: 1.5,
            lead: 1.0,
            lead_up: 2.5,
            lead_climb: 4.0,
            surface_margin: 0.3,
            surface_range: 1.5,
            surface_gain: 0.5,
            seabed_margin: 0.5,
            lookahead_time: 20.0,
            climb_rate: 0.3,
            wall_allowance: 2.0,
            min_time_constant: 2.0,
            echo_fraction: 0.8,
            climb_fraction: 0.6,
            wall_climb_rate: 0.7,
            hold_time: 2.0,
        }
    }
}

/// The hold bias's bound, as a fraction of `lead`: with the controller's slow modes
/// compensated (see [`Law::with_loop`]) what is left is the loop's short lag; a larger
/// bound lifted the vehicle into the surface over narrow passages.
const HOLD_BIAS_CAP: f64 = 0.25;
/// How far ahead (s) the hold bias predicts the vehicle's distance from a guard.
const HOLD_LEAD: f64 = 0.5;
/// The fraction of its height above the margin depth (floor + seabed_margin) a descent's
/// reference may lead the vehicle by (see [`Law::descent_lead`]). With 1 the reference
/// jumps to the margin depth; seed 11 of the campaign showed a descent at 0.4–0.5 m/s
/// toward a stair that LS saw only 1.3 m ahead grazing its corner.
const DESCENT_APPROACH: f64 = 0.5;
/// The least downward lead (m), so that a vehicle at its margin depth still follows a
/// seabed that falls away.
const DESCENT_LEAD_MIN: f64 = 0.025;
/// Time constant (s) of the filter on the measured depth's rate.
const HEAVE_RATE_FILTER: f64 = 0.5;

/// The climb (m) over which the gradient of a face echoed ahead is measured.
const FACE_RISE: f64 = 0.5;
/// The least recession (m) of the forward hit point over [`FACE_RISE`] that measures a
/// face's gradient: less is the altimeters' noise (up to 0.1 m each echo) on a wall, and
/// the face counts as one (faces steeper than 2:1, 63°, are walls).
const FACE_RUN: f64 = 0.25;

/// Which altimeter saw a seabed point.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Echo {
    /// LH or LS: the seabed below or 45° ahead.
    Below,
    /// LS, on a rise steeper than the vehicle can follow (see [`Law::is_steep`]) while LF
    /// saw nothing: the rise's top is unknown but below the vehicle's depth then. The field
    /// is the highest its top is guessed at (`seabed_margin` below that depth, so that the
    /// reference does not descend onto it).
    Rise(f64),
    /// LF, where the seabed seen predicts it.
    Forward,
    /// LF, an obstacle (see [`Law::is_obstacle`]).
    Obstacle,
}

/// Median of the last three samples of one sensor (rejects isolated outliers).
#[derive(Clone, Debug, Default)]
struct Median3 {
    buf: Vec<Option<f64>>,
}

impl Median3 {
    fn push(&mut self, v: Option<f64>) -> Option<f64> {
        self.buf.push(v);
        if self.buf.len() > 3 {
            self.buf.remove(0);
        }
        let mut vals: Vec<f64> = self.buf.iter().flatten().copied().collect();
        // A dropout counts as "far": sort None last by treating it as +∞.
        let missing = self.buf.len() - vals.len();
        vals.extend(std::iter::repeat_n(f64::INFINITY, missing));
        vals.sort_by(f64::total_cmp);
        let m = vals[vals.len() / 2];
        m.is_finite().then_some(m)
    }
}

/// The guidance state.
#[derive(Clone, Debug)]
pub struct Law {
    mode: Mode,
    guards: Guards,
    lookahead: bool,
    /// The depth reference z_ref (the command: the guidance's goal plus the hold bias).
    pub z_ref: f64,
    /// The depth the guidance moves and guards (z_ref without the hold bias).
    goal: f64,
    /// The hold bias (see [`Guards::hold_time`]).
    bias: f64,
    rate: f64,
    /// Seabed points seen ahead: (x, z, which echo).
    seabed_seen: Vec<(f64, f64, Echo)>,
    lh: Median3,
    ls: Median3,
    lf: Median3,
    last_h: Option<f64>,
    floor: f64,
    floor_echo: f64,
    /// The seabed known ahead: LH, LS and the LF echoes at their own depth.
    floor_known: f64,
    lf_range: Option<f64>,
    ls_range: Option<f64>,
    lh_range: Option<f64>,
    /// The forward hit point (x + LF, z) the face gradient is measured from.
    face_anchor: Option<(f64, f64)>,
    /// The gradient of the face the forward echoes trace as the vehicle climbs, once
    /// measured over a climb of [`FACE_RISE`] (+∞ for a wall; `None` before).
    face_gradient: Option<f64>,
    /// The x of the last forward hit point.
    face_last: Option<f64>,
    /// The steady climb rate (m/s) the vehicle can reach (see [`Law::with_vehicle`]).
    climb_capability: f64,
    /// The time (s) from a climb command to the vehicle climbing at its rate.
    climb_lag: f64,
    /// Whether the last update asked for an obstacle climb.
    obstacle_climbing: bool,
    /// The controller's slow modes (see [`Law::with_loop`]).
    slow: Option<SlowModes>,
    /// The last measured depth given to [`Law::advance`].
    z_prev: Option<f64>,
    /// The heave rate ż estimated from the measured depth (low-passed over
    /// [`HEAVE_RATE_FILTER`]).
    heave_rate: f64,
}

impl Law {
    /// A law starting with the reference at the vehicle's depth.
    pub fn new(mode: Mode, guards: Guards, lookahead: bool, z0: f64) -> Self {
        Self {
            mode,
            guards,
            lookahead,
            z_ref: z0,
            goal: z0,
            bias: 0.0,
            rate: 0.0,
            seabed_seen: Vec::new(),
            lh: Median3::default(),
            ls: Median3::default(),
            lf: Median3::default(),
            last_h: None,
            floor: f64::NEG_INFINITY,
            floor_echo: f64::NEG_INFINITY,
            floor_known: f64::NEG_INFINITY,
            lf_range: None,
            ls_range: None,
            lh_range: None,
            face_anchor: None,
            face_gradient: None,
            face_last: None,
            climb_capability: f64::INFINITY,
            climb_lag: 0.0,
            obstacle_climbing: false,
            slow: None,
            z_prev: None,
            heave_rate: 0.0,
        }
        .with_vehicle(&HeaveModel::default(), None)
    }

    /// The law told the vehicle's climb capability: the heave model and the thrust limit
    /// |F_z| ≤ F_max. The steady climb rate is the w > 0 at which the thrust balances the
    /// damping and the net weight, `|Z_w|·w + |Z_w|w||·w² = F_max − (W − B)` (the paper's
    /// eq. 41 with ẇ = 0), bounded by the reference's `rate_limit`; the lag from command to
    /// climb is the heave time constant `(m − Z_ẇ)/|Z_w|` plus `min_time_constant`.
    /// [`Law::new`] assumes the paper's vehicle without a thrust limit.
    ///
    /// ```
    /// use guidance::{AltitudeMode, Guards, HeaveModel, Law, Mode};
    /// let law = Law::new(Mode::Altitude(AltitudeMode::default()), Guards::default(), true, -5.0)
    ///     .with_vehicle(&HeaveModel::default(), Some(400.0));
    /// // 400 N against 100.8·w + 154.3·w²: 1.32 m/s.
    /// assert!((law.climb_capability() - 1.316).abs() < 1e-3);
    /// // (60 + 44.63)/100.8 + 2 s.
    /// assert!((law.climb_lag() - 3.038).abs() < 1e-3);
    /// ```
    pub fn with_vehicle(mut self, model: &HeaveModel, thrust_limit: Option<f64>) -> Self {
        let (l, q) = (model.linear_damping.abs(), model.quadratic_damping.abs());
        let net = thrust_limit.unwrap_or(f64::INFINITY) - (model.weight - model.buoyancy);
        let terminal = if net.is_nan() || net <= 0.0 {
            0.0
        } else if !net.is_finite() {
            f64::INFINITY
        } else if q > 0.0 {
            (-l + (l * l + 4.0 * q * net).sqrt()) / (2.0 * q)
        } else if l > 0.0 {
            net / l
        } else {
            f64::INFINITY
        };
        self.climb_capability = terminal.min(self.guards.rate_limit);
        let tau = if l > 0.0 {
            (model.mass - model.added_mass) / l
        } else {
            0.0
        };
        self.climb_lag = if tau.is_finite() { tau } else { 0.0 } + self.guards.min_time_constant;
        self
    }

    /// The law told the controller that flies its reference (from e = z_ref − z to the
    /// thrust): with look-ahead, the reference then carries the offset that cancels the
    /// thrust of the controller's slow modes, real stable poles slower than
    /// `1/(10·climb_lag)` (see the module `slow_modes`). The paper's K has one at
    /// −0.0099 rad/s: after a long climb it holds the vehicle 0.3–1 m below its reference
    /// for minutes; with the offset the loop tracks as without that mode. A controller
    /// without slow modes (a PID) is flown as given. Call after [`Law::with_vehicle`].
    ///
    /// ```
    /// use guidance::{DepthMode, Guards, Law, Mode};
    /// let k = lti::tf(&[1078.17, 3911.77, 2765.90, 4.03088],
    ///                 &[1.0, 7.72212, 24.5783, 30.7526, 0.305075])?.to_ss()?;
    /// let law = Law::new(Mode::Depth(DepthMode::default()), Guards::default(), true, -5.0)
    ///     .with_loop(&k);
    /// assert!(law.compensates_slow_modes());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_loop(mut self, controller: &StateSpace) -> Self {
        let corner = if self.climb_lag > 0.0 {
            0.1 / self.climb_lag
        } else {
            0.0
        };
        self.slow = SlowModes::of(controller, corner);
        self
    }

    /// Whether the reference carries the offset of the controller's slow modes.
    pub fn compensates_slow_modes(&self) -> bool {
        self.lookahead && self.slow.is_some()
    }

    /// The steady climb rate (m/s) the law plans obstacle climbs with (before
    /// `climb_fraction`).
    pub fn climb_capability(&self) -> f64 {
        self.climb_capability
    }

    /// The lag (s) from a climb command to the vehicle climbing at its rate: the heave time
    /// constant `(m − Z_ẇ)/|Z_w|` plus `min_time_constant` (3.04 s for the paper's vehicle).
    /// An obstacle first echoed at range d needs `need ≤ w_c·(d/u − lag)` to be climbed in
    /// time, `need` the climb to its top plus `seabed_margin`.
    pub fn climb_lag(&self) -> f64 {
        self.climb_lag
    }

    /// One guidance update at horizontal position x and speed u: new force and rate (with
    /// look-ahead, the obstacle rule of the module documentation).
    ///
    /// On station 1 m above a flat bed at 0.8 m/s, a forward echo 8 m ahead (a wall; the
    /// flat bed seen would never reach the vehicle's depth) asks for a climb, at once:
    ///
    /// ```
    /// use guidance::sensors::Readings;
    /// use guidance::{AltitudeMode, Guards, Law, Mode};
    /// let mode = Mode::Altitude(AltitudeMode { h_d: 1.0, ..AltitudeMode::default() });
    /// let mut law = Law::new(mode, Guards::default(), true, -11.0);
    /// let flat = Readings { depth: -11.0, lh: Some(1.0), ls: Some(2f64.sqrt()), lf: None };
    /// law.update(0.0, 0.8, &flat);
    /// assert!(law.rate().abs() < 0.01); // on station (z_max repels a little), nothing ahead
    /// let wall = Readings { lf: Some(8.0), ..flat };
    /// for _ in 0..3 {
    ///     law.update(0.0, 0.8, &wall); // three samples: the median filter passes the echo
    /// }
    /// assert!(law.rate() > 1.0);
    /// ```
    pub fn update(&mut self, x: f64, speed: f64, r: &Readings) {
        let z = r.depth;
        let h = if self.lookahead {
            let s = std::f64::consts::FRAC_1_SQRT_2;
            let lh = self.lh.push(r.lh);
            let ls = self.ls.push(r.ls);
            let lf = self.lf.push(r.lf);
            self.lf_range = lf;
            self.ls_range = ls;
            self.lh_range = lh;
            self.track_face(x, z, lf, speed.abs() * self.climb_lag);
            if let Some(d) = lh {
                self.seabed_seen.push((x, z - d, Echo::Below));
            }
            if let Some(d) = ls {
                // A rise steeper than the vehicle can follow, seen by LS below the forward
                // ray: its top is unknown, up to the vehicle's depth (LF saw nothing there);
                // descending onto it, the vehicle would meet it before LS saw its top. A
                // descending vehicle goes on down for about the loop's lag after its
                // reference stops: the reference is held that much higher, so that the
                // vehicle stops where it is.
                let kind = if lf.is_none() && self.is_steep(speed) {
                    let overshoot = (-self.heave_rate).max(0.0) * self.climb_lag;
                    Echo::Rise(z - self.guards.seabed_margin + overshoot)
                } else {
                    Echo::Below
                };
                self.seabed_seen.push((x + s * d, z - s * d, kind));
            }
            if let Some(d) = lf {
                // In depth mode any seabed at the vehicle's depth is an obstacle.
                let depth_mode = matches!(self.mode, Mode::Depth(_));
                let kind = if depth_mode || self.is_obstacle(d, speed) {
                    Echo::Obstacle
                } else {
                    Echo::Forward
                };
                self.seabed_seen.push((x + d, z, kind));
            }
            let horizon = speed.abs() * self.guards.lookahead_time;
            self.seabed_seen.retain(|p| p.0 >= x - 1.0);
            let grad = if speed.abs() > 1e-9 {
                self.guards.climb_rate / speed.abs()
            } else {
                0.0
            };
            let here = lh.map(|d| z - d).unwrap_or(f64::NEG_INFINITY);
            // The vehicle follows its reference with the climb lag: seabed seen within the
            // distance it covers meanwhile counts at its full height, and so does the
            // guessed top of an obstacle (`allowance` above its echo); that of a forward
            // echo where the seabed seen predicts it only as a ramp from the vehicle.
            let near = speed.abs() * self.climb_lag;
            let ramp = |p: &(f64, f64, Echo), lift: f64, from: f64| {
                p.1 + lift - grad * (p.0 - x - from).max(0.0)
            };
            let floor = |allowance: Option<f64>| {
                self.seabed_seen
                    .iter()
                    .filter(|p| {
                        p.0 <= x + horizon
                            && (allowance.is_some() || matches!(p.2, Echo::Below | Echo::Rise(_)))
                    })
                    .map(|p| {
                        let a = allowance.unwrap_or(0.0);
                        match p.2 {
                            Echo::Below => ramp(p, 0.0, near),
                            Echo::Rise(top) => ramp(p, a.min(top - p.1).max(0.0), near),
                            Echo::Obstacle => ramp(p, a, near),
                            Echo::Forward => ramp(p, 0.0, near).max(ramp(p, a, 0.0)),
                        }
                    })
                    .fold(here, f64::max)
            };
            let zb = floor(Some(self.guards.wall_allowance));
            self.floor_echo = floor(None);
            self.floor_known = floor(Some(0.0));
            self.floor = zb;
            if zb.is_finite() {
                z - zb
            } else {
                f64::INFINITY
            }
        } else {
            // The paper's method: the LH altimeter alone; without an echo, the last value.
            match r.lh {
                Some(d) => {
                    self.last_h = Some(d);
                    d
                }
                None => self.last_h.unwrap_or(f64::INFINITY),
            }
        };
        let g = &self.guards;
        // In altitude mode without any altitude, attraction has nothing to act on.
        let no_altitude = !h.is_finite();
        let h_for_force = if no_altitude { 1e6 } else { h };
        let total = |z: f64, h: f64| -> f64 {
            let f = match &self.mode {
                Mode::Altitude(_) if no_altitude => 0.0,
                m => m.force(z, h, g.rho_min),
            };
            f - crate::fields::repulsive(-z, g.surface_gain, g.surface_range, g.rho_min)
        };
        let f = total(z, h_for_force);
        // dz_ref/dt = k·F makes a first-order loop around an equilibrium with time constant
        // 1/(k·|dF/dz|). Near an obstacle the repulsion is steep (∝ 1/ρ³) and that loop
        // would outrun the vehicle's (≈ 1.5 s): the gain is reduced so that the time
        // constant is never below `min_time_constant`.
        let dz = 0.01;
        let slope =
            (total(z + dz, h_for_force + dz) - total(z - dz, h_for_force - dz)) / (2.0 * dz);
        let k = self.mode.command_gain();
        let k_eff = k / (k.abs() * slope.abs() * g.min_time_constant).max(1.0);
        let mut rate = k_eff * f;
        self.obstacle_climbing = false;
        if self.lookahead {
            if let Some(d) = self.lf_range {
                // In depth mode any seabed at the vehicle's depth ahead is an obstacle to
                // depth keeping; the echo also asks for the climb of a wall of unknown top.
                if matches!(self.mode, Mode::Depth(_)) {
                    let wall = (g.wall_allowance + g.seabed_margin) * speed.abs() / d.max(0.5);
                    rate = rate.max(wall.max(g.wall_climb_rate));
                }
                let climb = self.obstacle_climb(z, d, speed);
                if climb > 0.0 && self.is_obstacle(d, speed) {
                    rate = rate.max(climb);
                    self.obstacle_climbing = true;
                }
            }
        }
        self.rate = rate.clamp(-g.rate_limit, g.rate_limit);
    }

    /// The range at which the seabed seen so far would cross the vehicle's depth ahead: the
    /// straight line through the LH point (x, z − LH) and the LS point
    /// (x + LS/√2, z − LS/√2), if it rises; +∞ if it does not or one echo is missing.
    fn expected_forward_range(&self) -> f64 {
        match (self.lh_range, self.seen_gradient()) {
            (Some(h), g) if g > 0.0 => h / g,
            _ => f64::INFINITY,
        }
    }

    /// Follows the face the forward echoes trace: each time the vehicle has climbed
    /// [`FACE_RISE`] above the anchor, the gradient from the anchor's hit point to the new
    /// one (+∞ if the hit point did not recede: a wall). The face is lost with the echo,
    /// and starts anew (gradient +∞) where the hit point jumps further than the vehicle
    /// covers in its climb lag (`near`): the echo has passed over one obstacle's top onto
    /// another's face (a fin's echo giving way to a shoal's 22 m further read as a 2 % face
    /// and stopped the climb), or it is an outlier the median filter passed (an anchor on
    /// one read a 76° flank as a 0.34 gradient).
    fn track_face(&mut self, x: f64, z: f64, lf: Option<f64>, near: f64) {
        let Some(d) = lf else {
            self.face_anchor = None;
            self.face_last = None;
            self.face_gradient = None;
            return;
        };
        let hit = (x + d, z);
        let jumped = self
            .face_last
            .is_some_and(|h| (hit.0 - h).abs() > near.max(FACE_RUN));
        self.face_last = Some(hit.0);
        match self.face_anchor {
            Some(_) if jumped => {
                self.face_anchor = Some(hit);
                self.face_gradient = None;
            }
            Some(a) if z - a.1 < FACE_RISE => {}
            Some(a) => {
                let run = hit.0 - a.0;
                self.face_gradient = Some(if run > FACE_RUN {
                    (z - a.1) / run
                } else {
                    f64::INFINITY
                });
                self.face_anchor = Some(hit);
            }
            None => self.face_anchor = Some(hit),
        }
    }

    /// A forward echo at range d is an obstacle where it is short of where the seabed seen
    /// so far, continuing as seen, would be (by `echo_fraction` of the LH–LS line's
    /// range), whatever its slope — unless the echoes, as the vehicle climbed, traced a
    /// face the vehicle can follow at speed u: gradient·u ≤ `climb_fraction`·capability.
    /// A face the echoes traced that the vehicle cannot follow is an obstacle even where
    /// the seabed seen predicts the echo: an LH–LS line across a trench's far wall is a
    /// slope that continues to a pinnacle behind it, and the climb it started stopped.
    fn is_obstacle(&self, d: f64, speed: f64) -> bool {
        let g = &self.guards;
        let followable =
            |gradient: f64| gradient * speed.abs() <= g.climb_fraction * self.climb_capability;
        let short = d < g.echo_fraction * self.expected_forward_range();
        let unfollowable = !followable(self.face_gradient.unwrap_or(f64::INFINITY));
        self.is_steep(speed) || ((short || self.face_gradient.is_some()) && unfollowable)
    }

    /// Whether the seabed seen below and ahead (the LH–LS line) rises steeper than the
    /// vehicle can follow at speed u: gradient·u > `climb_fraction`·capability.
    fn is_steep(&self, speed: f64) -> bool {
        self.seen_gradient() * speed.abs() > self.guards.climb_fraction * self.climb_capability
    }

    /// The gradient of the seabed seen below and ahead: the line through the LH and LS
    /// points (0 if one echo is missing).
    fn seen_gradient(&self) -> f64 {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        match (self.lh_range, self.ls_range) {
            (Some(h), Some(l)) if l > 0.0 => (h - s * l) / (s * l),
            _ => 0.0,
        }
    }

    /// The climb rate an obstacle echoed at range d asks for. Its top is unknown: it may
    /// reach the surface margin, `need = −surface_margin − z` above the vehicle. Time to go
    /// `t = d/u − climb_lag`; no climb while `t > need/(climb_fraction·capability)` (a climb
    /// started later at that rate is still in time), else `need/t`, at most the capability.
    /// The climb stops when the echo clears the obstacle's top.
    fn obstacle_climb(&self, z: f64, d: f64, speed: f64) -> f64 {
        let g = &self.guards;
        let need = -g.surface_margin - z;
        let cap = self.climb_capability;
        if !(need > 0.0 && speed.abs() > 1e-9 && cap > 0.0) {
            return 0.0;
        }
        let t_go = d / speed.abs() - self.climb_lag;
        if t_go > need / (g.climb_fraction * cap) {
            return 0.0;
        }
        if t_go > 0.0 {
            (need / t_go).min(cap)
        } else {
            cap
        }
    }

    /// How far below the vehicle the reference may lead: `lead`, but with the look-ahead
    /// on at most [`DESCENT_APPROACH`]·(z − floor − seabed_margin), and never less than
    /// [`DESCENT_LEAD_MIN`]. A descent thus slows as it nears the margin depth over the
    /// seabed seen, as an approach with the loop's lag as time constant: a face higher than
    /// the margin just below LF's horizontal ray is seen by LS only about one altitude
    /// ahead, and the vehicle must be able to stop its descent and climb in that distance.
    fn descent_lead(&self, z: f64) -> f64 {
        let g = &self.guards;
        if !(self.lookahead && self.floor.is_finite()) {
            return g.lead;
        }
        let approach = DESCENT_APPROACH * (z - self.floor - g.seabed_margin);
        g.lead.min(approach.max(DESCENT_LEAD_MIN))
    }

    /// The held reference rate dz_ref/dt (m/s).
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// Advances the reference by dt with the held rate and applies the guards; `z` is the
    /// measured depth.
    pub fn advance(&mut self, dt: f64, z: f64) {
        if !(z.is_finite() && dt.is_finite()) {
            return;
        }
        let g = &self.guards;
        let mut r = self.goal + self.rate * dt;
        let up = if self.obstacle_climbing {
            g.lead_up.max(g.lead_climb)
        } else {
            g.lead_up
        };
        if self.obstacle_climbing && self.rate >= self.climb_capability {
            // A climb that needs all the vehicle can give: the reference leads by all the
            // lead allowed at once, not by what its rate has built up (a 33 m climb at
            // 1.18 m/s otherwise ran at 300 of the 336 N the plan counted on).
            r = r.max(z + up);
        }
        r = r.clamp(z - self.descent_lead(z), z + up);
        // During an obstacle climb the reference may rise to half the surface margin: the
        // vehicle ends a climb still below its reference (the loop's lag), and a climb
        // planned to stop at the margin arrives short of crests just below it.
        let top = if self.obstacle_climbing {
            -0.5 * g.surface_margin
        } else {
            -g.surface_margin
        };
        if !self.lookahead {
            self.goal = r.min(top);
            self.z_ref = self.goal;
            return;
        }
        let hard = self.floor_echo + g.seabed_margin;
        let soft = self.floor + g.seabed_margin;
        let held = if hard > top {
            // A shoal closer to the surface than both margins: the middle of the gap
            // between the surface and the seabed seen, once it is above the top guard
            // (before LS has seen the crest, the seabed seen is a point on its face, and
            // the middle below it took the vehicle down onto the crest).
            r = (0.5 * self.floor_echo.min(0.0)).max(top);
            true
        } else {
            // A wall guess (LF) that reaches the surface yields to it: the reference stays
            // at least `seabed_margin` above the seabed known to be there (LF echoes at
            // their depth) and the middle between the surface margin and the seabed seen.
            let known = (self.floor_known + g.seabed_margin).min(top);
            let bottom = if soft > top {
                known.max(0.5 * (top + hard))
            } else {
                soft
            };
            let c = r.clamp(bottom, top);
            // A guard holds where it clamps the reference, and where the vehicle itself is
            // beyond it (after a long climb the loop's slow offset lets it sag below a free
            // reference too).
            let beyond = z < bottom || z > top;
            (std::mem::replace(&mut r, c) != c) || beyond
        };
        self.goal = r;
        if let Some(zp) = self.z_prev {
            let k = (dt / HEAVE_RATE_FILTER).min(1.0);
            self.heave_rate += k * ((z - zp) / dt - self.heave_rate);
        }
        self.z_prev = Some(z);
        // The distance predicted HOLD_LEAD ahead: a vehicle still closing on the guard
        // is a transient, not an offset.
        self.bias = self.hold_bias(held, r - z - HOLD_LEAD * self.heave_rate, dt);
        // The controller's slow modes integrate the error it saw over the step.
        let slow = match self.slow.as_mut() {
            Some(m) => {
                m.step(self.z_ref - z, dt);
                m.offset()
            }
            None => 0.0,
        };
        self.z_ref = r + self.bias + slow;
    }

    /// The hold bias after dt (see [`Guards::hold_time`]): while a guard holds the goal and
    /// the vehicle's predicted distance `error` from it is within `lead` (`lead_climb`
    /// during an obstacle climb),
    /// `db/dt = error/hold_time`, |b| ≤ `lead`/4 (a climb still further away is a
    /// transient, not an offset); held once the vehicle is further away; decaying with
    /// `hold_time` once no guard holds.
    fn hold_bias(&self, held: bool, error: f64, dt: f64) -> f64 {
        let g = &self.guards;
        let k = (dt / g.hold_time).min(1.0);
        let cap = HOLD_BIAS_CAP * g.lead;
        // During an obstacle climb the vehicle may be as far behind as the climb's lead.
        let reach = if self.obstacle_climbing {
            g.lead_climb.max(g.lead)
        } else {
            g.lead
        };
        if !held {
            self.bias * (1.0 - k)
        } else if error.abs() < reach {
            (self.bias + k * error).clamp(-cap, cap)
        } else {
            self.bias
        }
    }
}
