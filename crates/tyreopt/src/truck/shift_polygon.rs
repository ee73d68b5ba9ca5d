//! VECTO's AMT gear-shift logic (declaration mode, VECTO 3.x): shift polygons and the classic
//! `AMTShiftStrategy`, as pure functions and a small state machine that a drive loop asks once
//! per time step.
//!
//! # Shift polygons (VECTO 3.x `DeclarationData.Gearbox.ComputeManualTransmissionShiftPolygon`;
//! AMT uses the same polygons as MT)
//!
//! All polygons live on the gearbox input side (engine speed n \[rpm\], input torque T [N·m]).
//! With n_idle the idle speed, n_rated the speed of maximum full-load power ([`rated_speed`]),
//! n95h the highest speed where full-load power is 95 % of its maximum ([`n95h_speed_rpm`]),
//! T_max the maximum full-load torque, T_drag,max the most negative drag torque, i_N the top gear's
//! ratio, i_axle the axle ratio and r_dyn the dynamic tyre radius:
//!
//! - n_85 = 85 km/h / r_dyn · i_axle · i_N (engine speed at 85 km/h in the top gear);
//!   n_vhigh = min(n_85, n_rated); diffRatio = i_{N−1}/i_N − 1;
//! - P1 = (n_idle/2, 0), P2 = (1.1·n_idle, 0), P3 = (0.9·n_vhigh, T_FL(0.9·n_vhigh)),
//!   P4 = (n_vhigh·(1 + diffRatio/3), 0), P5 = (n95h, T_max),
//!   P6 = (P2.n, line P1→P3 at P2.n), P7 = (P4.n, line P2→P5 at P4.n) — see [`DeclarationPoints`];
//! - **downshift line** (every gear but the first): the segment P6→P3 is moved down parallel
//!   until it lies on or below 0.98·T_FL at every full-load-curve point with n < 0.95·P3.n, and is
//!   extended to 1.1·T_max ([`move_below_full_load`]); the line is
//!   (1.1·n_idle, 1.1·T_drag,max) → P6corr → P3corr;
//! - **upshift line** (every gear but the top): the envelope at higher speed
//!   ([`envelope_higher_speed`]) of P4 → P7 → P5 and of the next gear's (uncorrected) downshift
//!   points mapped into this gear, x' = 1.07 · x · i_g/i_{g+1}, y' = y · i_{g+1}/i_g, for P2, P6
//!   and P3, the last extended to torque 1.1·T_max; its first point's torque becomes
//!   1.1·T_drag,max; a gear with a maximum input speed has its upshift line clipped at that speed
//!   (VECTO ≥ 3.1).
//!
//! A point lies *below* (left of) a downshift line when it is on the low-speed/high-torque side
//! and *above* (right of) an upshift line when it is on the high-speed/low-torque side; the test
//! is VECTO's cross product against the line segment whose speed range holds n ([`ShiftLine`]).
//!
//! # Shift strategy (VECTO 3.x `AMTShiftStrategy`; see [`AmtShifter::next_gear`])
//!
//! Emergency shifts first (gear down while the input speed is below idle, up while it reaches
//! min(n95h, the gear's maximum input speed)), then, once `shift_time_s` has passed since the last
//! shift: a downshift check (not within `downshift_after_upshift_s` of an upshift; gears may be
//! skipped), then, while the driver accelerates or cruises, an upshift check (not within
//! `upshift_after_downshift_s` of a downshift; gears may be skipped; early upshift when the next
//! gear keeps a 20 % power reserve; the new gear must still allow 0.1 m/s²). Every constant of
//! [`AmtSettings`] names its source.
//!
//! What is not modelled here: the engine's dynamic (PT1) full-load curve (the caller reports the
//! full-load power it uses), a gearbox maximum torque per gear (VECTO's `IntersectFullLoadCurves`),
//! and the traction interruption itself (the caller decides what the vehicle does while the clutch
//! is open; the shifter only starts its timers at the engage time).

use std::sync::Arc;

use crate::error::{Error, Result, check_non_negative, check_positive, check_range};
use crate::truck::engine::{Curve, Engine};
use crate::units::{kmh_to_mps, radps_to_rpm, rpm_to_radps};

/// VECTO `DeclarationData.Gearbox.TruckMaxAllowedSpeed`: the speed for n_85 \[km/h\].
pub const TRUCK_MAX_ALLOWED_SPEED_KMH: f64 = 85.0;
/// VECTO `ShiftPolygonRPMMargin`: speed margin of the mapped next-gear downshift line [-] (7 %).
pub const SHIFT_POLYGON_RPM_MARGIN: f64 = 0.07;
/// VECTO `ShiftPolygonEngineFldMargin`: the downshift line stays below this share of full load [-].
pub const SHIFT_POLYGON_FLD_MARGIN: f64 = 0.98;

/// Tolerance for equal speeds \[rpm\] and torques [N·m] in the polygon geometry.
const EPS: f64 = 1e-6;

// =============================================================================================
// Engine characteristic speeds
// =============================================================================================

/// Speed \[rpm\] and power \[W\] of maximum full-load power on a piecewise-linear full-load curve
/// (x = speed \[rpm\], y = torque [N·m]), as VECTO's `EngineFullLoadCurve.ComputeRatedSpeed`:
/// on every segment T = k·n + d the power T·n peaks at n = −d/(2k) when that lies inside the
/// segment, otherwise at the better end point; the best segment wins (the first on ties).
pub fn rated_speed(full_load: &Curve) -> (f64, f64) {
    let p = |n: f64, t: f64| t * rpm_to_radps(n);
    let (mut best_n, mut best_p) = (full_load.x[0], p(full_load.x[0], full_load.y[0]));
    for i in 1..full_load.x.len() {
        let (n1, t1, n2, t2) = (
            full_load.x[i - 1],
            full_load.y[i - 1],
            full_load.x[i],
            full_load.y[i],
        );
        let k = (t2 - t1) / (n2 - n1);
        let d = t2 - k * n2;
        let cand = if k.abs() < 1e-12 {
            (n2, p(n2, t2))
        } else {
            let n = -d / (2.0 * k);
            if n < n1 || n > n2 {
                if p(n2, t2) > p(n1, t1) {
                    (n2, p(n2, t2))
                } else {
                    (n1, p(n1, t1))
                }
            } else {
                (n, p(n, k * n + d))
            }
        };
        if cand.1 > best_p {
            (best_n, best_p) = cand;
        }
    }
    (best_n, best_p)
}

/// Every speed \[rpm\] where the full-load power equals `power_w` \[W\], ascending (VECTO
/// `FindEngineSpeedForPower`: on each segment T = k·n + d, solve (k·n + d)·ω(n) = P).
pub fn speeds_for_power(full_load: &Curve, power_w: f64) -> Vec<f64> {
    // P = T·n·π/30, so in rpm·N·m units the target is P·30/π
    let target = power_w / rpm_to_radps(1.0);
    let mut out = Vec::new();
    for i in 1..full_load.x.len() {
        let (n1, t1, n2, t2) = (
            full_load.x[i - 1],
            full_load.y[i - 1],
            full_load.x[i],
            full_load.y[i],
        );
        let k = (t2 - t1) / (n2 - n1);
        let d = t2 - k * n2;
        let mut roots = Vec::with_capacity(2);
        if k.abs() < 1e-4 {
            if d.abs() > 1e-4 {
                roots.push(target / d);
            }
        } else {
            // k·n² + d·n − target = 0
            let disc = d * d + 4.0 * k * target;
            if disc >= 0.0 {
                let s = disc.sqrt();
                roots.push((-d + s) / (2.0 * k));
                roots.push((-d - s) / (2.0 * k));
            }
        }
        out.extend(roots.into_iter().filter(|&n| n >= n1 && n <= n2));
    }
    out.sort_by(f64::total_cmp);
    out
}

/// n95h \[rpm\]: the highest speed where the full-load power is 95 % of its maximum (VECTO
/// `N95hSpeed`). An error when that speed is not above the rated speed (a curve that does not
/// fall off after its power peak).
pub fn n95h_speed_rpm(full_load: &Curve) -> Result<f64> {
    let (n_rated, p_max) = rated_speed(full_load);
    match speeds_for_power(full_load, 0.95 * p_max).last() {
        Some(&n) if n > n_rated => Ok(n),
        _ => Err(Error::invalid(
            "engine.full_load",
            format!(
                "the full-load power must fall to 95 % of its maximum above the rated speed {n_rated:.0} rpm (n95h)"
            ),
        )),
    }
}

/// The characteristic engine speeds the shift strategy uses \[rpm\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineSpeeds {
    /// Idle speed \[rpm\].
    pub idle_rpm: f64,
    /// Rated speed (maximum full-load power) \[rpm\], [`rated_speed`].
    pub rated_rpm: f64,
    /// n95h \[rpm\], [`n95h_speed_rpm`].
    pub n95h_rpm: f64,
}

impl EngineSpeeds {
    /// The speeds of `engine` as VECTO computes them from its full-load curve.
    pub fn of(engine: &Engine) -> Result<Self> {
        let s = EngineSpeeds {
            idle_rpm: engine.idle_speed_rpm,
            rated_rpm: rated_speed(&engine.full_load).0,
            n95h_rpm: n95h_speed_rpm(&engine.full_load)?,
        };
        s.validate()?;
        Ok(s)
    }

    /// Check 0 < idle < rated < n95h.
    pub fn validate(&self) -> Result<()> {
        check_positive("engine_speeds.idle_rpm", self.idle_rpm)?;
        if !(self.rated_rpm > self.idle_rpm
            && self.n95h_rpm > self.rated_rpm
            && self.n95h_rpm.is_finite())
        {
            return Err(Error::invalid(
                "engine_speeds",
                format!(
                    "need idle < rated < n95h, got {} / {} / {} rpm",
                    self.idle_rpm, self.rated_rpm, self.n95h_rpm
                ),
            ));
        }
        Ok(())
    }

    /// VECTO's clutch-closing speed idle + norm·(rated − idle) \[rpm\] for a norm [-].
    pub fn clutch_closing_rpm(&self, norm: f64) -> f64 {
        self.idle_rpm + norm * (self.rated_rpm - self.idle_rpm)
    }
}

// =============================================================================================
// Shift lines
// =============================================================================================

/// One shift line on the gearbox input side: points (n \[rpm\], T [N·m]) in ascending speed, points
/// of equal speed in ascending torque (a vertical part). At least two points.
#[derive(Debug, Clone, PartialEq)]
pub struct ShiftLine {
    points: Vec<(f64, f64)>,
}

impl ShiftLine {
    /// A line through `points` (n \[rpm\], T [N·m]); `field` names it in errors. Points must be
    /// finite, at least two, in non-decreasing speed and, at equal speed, increasing torque.
    pub fn new(field: &str, points: Vec<(f64, f64)>) -> Result<Self> {
        if points.len() < 2 {
            return Err(Error::invalid(
                field,
                "a shift line needs at least 2 points",
            ));
        }
        for (i, p) in points.iter().enumerate() {
            if !(p.0.is_finite() && p.1.is_finite()) {
                return Err(Error::invalid(
                    field,
                    format!("point {} is not finite", i + 1),
                ));
            }
            if i > 0 {
                let q = points[i - 1];
                if p.0 < q.0 || (p.0 == q.0 && p.1 <= q.1) {
                    return Err(Error::invalid(
                        field,
                        format!(
                            "points must ascend in speed (and in torque at equal speed): point {} ({}, {}) after ({}, {})",
                            i + 1,
                            p.0,
                            p.1,
                            q.0,
                            q.1
                        ),
                    ));
                }
            }
        }
        Ok(ShiftLine { points })
    }

    /// The points (n \[rpm\], T [N·m]), ascending in speed.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// Index i of the segment (points i, i+1) that VECTO tests n \[rpm\] against: the last segment
    /// whose start is below n (the first segment for n at or below the first point).
    fn section(&self, n: f64) -> usize {
        let below = self.points.partition_point(|p| p.0 < n);
        below.saturating_sub(1).min(self.points.len() - 2)
    }

    /// Cross product (b − a) × (c − a) of segment i with the point c = (n, t).
    fn cross(&self, i: usize, n: f64, t: f64) -> f64 {
        let (a, b) = (self.points[i], self.points[i + 1]);
        (b.0 - a.0) * (t - a.1) - (b.1 - a.1) * (n - a.0)
    }

    /// Whether (n \[rpm\], t [N·m]) lies left of the line (lower speed / higher torque), VECTO's
    /// `IsBelowDownshiftCurve` / `IsBelowUpshiftCurve`: false beyond the last point's speed.
    pub fn is_left_of(&self, n: f64, t: f64) -> bool {
        if n > self.points[self.points.len() - 1].0 {
            return false;
        }
        let i = self.section(n);
        if self.points[i].0 < n && self.points[i + 1].0 < n {
            return false;
        }
        self.cross(i, n, t) > EPS
    }

    /// Whether (n \[rpm\], t [N·m]) lies right of the line (higher speed / lower torque), VECTO's
    /// `IsAboveUpshiftCurve` / `IsAboveDownshiftCurve`: true beyond the last point's speed.
    pub fn is_right_of(&self, n: f64, t: f64) -> bool {
        if n > self.points[self.points.len() - 1].0 {
            return true;
        }
        let i = self.section(n);
        if self.points[i].0 > n && self.points[i + 1].0 > n {
            return false;
        }
        self.cross(i, n, t) < -EPS
    }

    /// The line's torque [N·m] at speed n \[rpm\] on the segment VECTO picks (extrapolated beyond
    /// the ends); +∞ on a vertical segment (VECTO `InterpolateDownshift`).
    pub fn torque_at(&self, n: f64) -> f64 {
        let i = self.section(n);
        let (a, b) = (self.points[i], self.points[i + 1]);
        if (b.0 - a.0).abs() < EPS {
            return f64::INFINITY;
        }
        a.1 + (b.1 - a.1) * (n - a.0) / (b.0 - a.0)
    }

    /// The line's speed \[rpm\] at torque t [N·m] (linear between the points that bracket t,
    /// clamped to the end points' speeds): for a line whose torque rises with speed.
    pub fn speed_at(&self, t: f64) -> f64 {
        let p = &self.points;
        if t <= p[0].1 {
            return p[0].0;
        }
        for w in p.windows(2) {
            if t <= w[1].1 {
                if (w[1].1 - w[0].1).abs() < EPS {
                    return w[1].0;
                }
                return w[0].0 + (w[1].0 - w[0].0) * (t - w[0].1) / (w[1].1 - w[0].1);
            }
        }
        p[p.len() - 1].0
    }
}

// =============================================================================================
// Declaration polygons
// =============================================================================================

/// The construction points of VECTO's declaration shift polygon (module docs), each (n \[rpm\],
/// T [N·m]), and the speeds they come from \[rpm\]. The same for every gear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeclarationPoints {
    /// (n_idle/2, 0).
    pub p1: (f64, f64),
    /// (1.1·n_idle, 0).
    pub p2: (f64, f64),
    /// (0.9·n_vhigh, T_FL(0.9·n_vhigh)).
    pub p3: (f64, f64),
    /// (n_vhigh·(1 + diffRatio/3), 0).
    pub p4: (f64, f64),
    /// (n95h, T_max).
    pub p5: (f64, f64),
    /// (P2.n, line P1→P3 at P2.n).
    pub p6: (f64, f64),
    /// (P4.n, line P2→P5 at P4.n).
    pub p7: (f64, f64),
    /// Engine speed at 85 km/h in the top gear \[rpm\].
    pub n_85_top_rpm: f64,
    /// min(n_85_top, n_rated) \[rpm\].
    pub n_vhigh_rpm: f64,
    /// Rated speed \[rpm\].
    pub n_rated_rpm: f64,
    /// n95h \[rpm\].
    pub n95h_rpm: f64,
    /// T_max, the maximum full-load torque [N·m].
    pub t_max_nm: f64,
    /// T_drag,max, the most negative drag torque [N·m] (< 0).
    pub t_drag_max_nm: f64,
}

/// Value at `x` of the straight line through `a` and `b`.
fn line_at(a: (f64, f64), b: (f64, f64), x: f64) -> f64 {
    a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
}

fn check_gearing(gear_ratios: &[f64], axle_ratio: f64, r_dyn_m: f64) -> Result<()> {
    if gear_ratios.len() < 2 {
        return Err(Error::invalid(
            "gear_ratios",
            format!(
                "shift polygons need at least 2 gears, got {}",
                gear_ratios.len()
            ),
        ));
    }
    for (i, r) in gear_ratios.iter().enumerate() {
        check_positive(&format!("gear_ratios[{i}]"), *r)?;
        if i > 0 && *r >= gear_ratios[i - 1] {
            return Err(Error::invalid(
                "gear_ratios",
                "ratios must fall strictly from first to top gear",
            ));
        }
    }
    check_positive("axle_ratio", axle_ratio)?;
    check_range("r_dyn_m", r_dyn_m, 0.1, 1.5)
}

/// The construction points P1…P7 for `engine` and a gearbox (ratios first gear first [-], axle
/// ratio [-], dynamic tyre radius r_dyn \[m\]); see the module docs.
pub fn declaration_points(
    engine: &Engine,
    gear_ratios: &[f64],
    axle_ratio: f64,
    r_dyn_m: f64,
) -> Result<DeclarationPoints> {
    check_gearing(gear_ratios, axle_ratio, r_dyn_m)?;
    let fl = &engine.full_load;
    let (n_rated, _) = rated_speed(fl);
    let n95h = n95h_speed_rpm(fl)?;
    let t_max = fl.y.iter().cloned().fold(f64::MIN, f64::max);
    let t_drag_max = engine.drag.y.iter().cloned().fold(0.0, f64::min);
    let top = gear_ratios.len() - 1;
    let n_85 = radps_to_rpm(
        kmh_to_mps(TRUCK_MAX_ALLOWED_SPEED_KMH) / r_dyn_m * axle_ratio * gear_ratios[top],
    );
    let n_vhigh = n_85.min(n_rated);
    let diff_ratio = gear_ratios[top - 1] / gear_ratios[top] - 1.0;
    let idle = engine.idle_speed_rpm;
    let p1 = (idle / 2.0, 0.0);
    let p2 = (1.1 * idle, 0.0);
    let p3 = (0.9 * n_vhigh, fl.at(0.9 * n_vhigh));
    let p4 = (n_vhigh * (1.0 + diff_ratio / 3.0), 0.0);
    let p5 = (n95h, t_max);
    let p6 = (p2.0, line_at(p1, p3, p2.0));
    let p7 = (p4.0, line_at(p2, p5, p4.0));
    Ok(DeclarationPoints {
        p1,
        p2,
        p3,
        p4,
        p5,
        p6,
        p7,
        n_85_top_rpm: n_85,
        n_vhigh_rpm: n_vhigh,
        n_rated_rpm: n_rated,
        n95h_rpm: n95h,
        t_max_nm: t_max,
        t_drag_max_nm: t_drag_max,
    })
}

/// VECTO `MoveDownshiftBelowFld`: the segment `a`→`b` (n \[rpm\], T [N·m], rising) moved down
/// parallel until no point of `limit` lies below it, then re-cut: the returned start keeps
/// `a`'s speed, the returned end lies at torque `t_top` [N·m]. The offset is the smallest of
/// b.T − k·b.n and every limit point's T − k·n (k the slope), so a segment already below every
/// point only gets extended.
pub fn move_below_full_load(
    a: (f64, f64),
    b: (f64, f64),
    limit: &[(f64, f64)],
    t_top: f64,
) -> Result<((f64, f64), (f64, f64))> {
    let k = (b.1 - a.1) / (b.0 - a.0);
    if !(k.is_finite() && k > 0.0) {
        return Err(Error::Numerical(format!(
            "downshift line from ({}, {}) to ({}, {}) must rise with speed",
            a.0, a.1, b.0, b.1
        )));
    }
    let d = limit
        .iter()
        .map(|p| p.1 - k * p.0)
        .fold(b.1 - k * b.0, f64::min);
    Ok(((a.0, k * a.0 + d), ((t_top - d) / k, t_top)))
}

/// Intersection of the segments p→q and r→s, if they cross (end points included).
fn segment_intersection(
    p: (f64, f64),
    q: (f64, f64),
    r: (f64, f64),
    s: (f64, f64),
) -> Option<(f64, f64)> {
    let (dx1, dy1, dx2, dy2) = (q.0 - p.0, q.1 - p.1, s.0 - r.0, s.1 - r.1);
    let den = dx1 * dy2 - dy1 * dx2;
    if den.abs() < 1e-12 {
        return None;
    }
    let u = ((r.0 - p.0) * dy2 - (r.1 - p.1) * dx2) / den;
    let v = ((r.0 - p.0) * dy1 - (r.1 - p.1) * dx1) / den;
    let ok = |z: f64| (-1e-9..=1.0 + 1e-9).contains(&z);
    (ok(u) && ok(v)).then_some((p.0 + u * dx1, p.1 + u * dy1))
}

/// Whether `m` lies on the segment a→b (within the polygon tolerance).
fn on_segment(a: (f64, f64), b: (f64, f64), m: (f64, f64)) -> bool {
    let cross = (b.0 - a.0) * (m.1 - a.1) - (b.1 - a.1) * (m.0 - a.0);
    let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt().max(1.0);
    cross.abs() / len < 1e-6
        && m.0 >= a.0.min(b.0) - EPS
        && m.0 <= a.0.max(b.0) + EPS
        && m.1 >= a.1.min(b.1) - EPS
        && m.1 <= a.1.max(b.1) + EPS
}

/// Points `pts` projected vertically onto the (infinite) line of every non-vertical segment of
/// `line`.
fn project_onto(line: &[(f64, f64)], pts: &[(f64, f64)], out: &mut Vec<(f64, f64)>) {
    for w in line.windows(2) {
        if (w[1].0 - w[0].0).abs() < EPS {
            continue;
        }
        out.extend(pts.iter().map(|p| (p.0, line_at(w[0], w[1], p.0))));
    }
}

/// VECTO `IntersectTakeHigherShiftLine`: the envelope at higher speed of two polylines that each
/// start at zero torque (points (n \[rpm\], T [N·m])). All vertices, the segments' crossings and
/// the vertices projected onto the other polyline's segment lines are swept from the highest
/// speed down; at each speed the lowest non-zero torque is kept, and the sweep stops at the first
/// speed that holds a zero-torque point (which is kept). Middle points collinear with their
/// neighbours are dropped; the result ascends in speed (then torque).
///
/// As in VECTO, projections onto a segment's extension can add a point above the highest
/// torque of the shorter polyline (beyond T_max, where the engine never operates).
pub fn envelope_higher_speed(a: &[(f64, f64)], b: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = a.iter().chain(b.iter()).cloned().collect();
    for wa in a.windows(2) {
        for wb in b.windows(2) {
            if let Some(p) = segment_intersection(wa[0], wa[1], wb[0], wb[1]) {
                pts.push(p);
            }
        }
    }
    let mut proj = Vec::new();
    project_onto(a, b, &mut proj);
    project_onto(b, a, &mut proj);
    pts.extend(proj);

    let mut xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
    xs.sort_by(|u, v| v.total_cmp(u));
    xs.dedup_by(|u, v| (*u - *v).abs() < EPS);
    let mut sweep: Vec<(f64, f64)> = Vec::new();
    for x in xs {
        let at_x = pts.iter().filter(|p| (p.0 - x).abs() < EPS);
        if let Some(low) = at_x
            .clone()
            .filter(|p| p.1.abs() >= EPS)
            .min_by(|u, v| u.1.total_cmp(&v.1))
        {
            sweep.push(*low);
        }
        if let Some(zero) = at_x.clone().find(|p| p.1.abs() < EPS) {
            sweep.push(*zero);
            break;
        }
    }
    // drop middle points collinear with their neighbours (as VECTO: against the original list)
    let mut keep = vec![true; sweep.len()];
    for i in 0..sweep.len().saturating_sub(2) {
        if on_segment(sweep[i], sweep[i + 2], sweep[i + 1]) {
            keep[i + 1] = false;
        }
    }
    let mut out: Vec<(f64, f64)> = sweep
        .into_iter()
        .zip(keep)
        .filter_map(|(p, k)| k.then_some(p))
        .collect();
    out.sort_by(|u, v| u.0.total_cmp(&v.0).then(u.1.total_cmp(&v.1)));
    out
}

/// The lower-speed envelope of a rising upshift line and the vertical line n = `n_max` \[rpm\]
/// over the line's torque range (VECTO ≥ 3.1 `IntersectTakeLowerShiftLine` for a gear's maximum
/// input speed).
fn clip_at_speed(points: &[(f64, f64)], n_max: f64) -> Vec<(f64, f64)> {
    if points.iter().all(|p| p.0 <= n_max) {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(points.len() + 1);
    for (i, p) in points.iter().enumerate() {
        if p.0 <= n_max {
            out.push(*p);
            continue;
        }
        // first point beyond n_max: cut the segment from the previous point, then go vertical
        match i.checked_sub(1).map(|j| points[j]) {
            Some(q) if q.0 < n_max => out.push((n_max, line_at(q, *p, n_max))),
            Some(_) => {}
            None => out.push((n_max, p.1)),
        }
        let t_top = points[points.len() - 1].1;
        if out.last().is_none_or(|l| t_top > l.1 + EPS) {
            out.push((n_max, t_top));
        }
        break;
    }
    out
}

/// Shift polygons of every gear (0-based, first gear first): a downshift and an upshift line
/// each, on the gearbox input side, and each gear's maximum input speed.
#[derive(Debug, Clone, PartialEq)]
pub struct ShiftPolygons {
    down: Vec<Option<ShiftLine>>,
    up: Vec<Option<ShiftLine>>,
    max_input_speed_rpm: Vec<Option<f64>>,
}

impl ShiftPolygons {
    /// Polygons from given lines (e.g. a `.vgbx`'s shift-polygon files): one entry per gear in
    /// `down`, `up` and `max_input_speed_rpm` (\[rpm\]; empty = no limits). The first gear has no
    /// downshift line and the top gear no upshift line; a missing line never triggers a shift.
    pub fn new(
        down: Vec<Option<ShiftLine>>,
        up: Vec<Option<ShiftLine>>,
        max_input_speed_rpm: Vec<Option<f64>>,
    ) -> Result<Self> {
        let n = down.len();
        if n < 2 || up.len() != n {
            return Err(Error::invalid(
                "shift_polygons",
                format!(
                    "need one downshift and one upshift entry per gear (>= 2 gears), got {} and {}",
                    down.len(),
                    up.len()
                ),
            ));
        }
        let max = if max_input_speed_rpm.is_empty() {
            vec![None; n]
        } else {
            max_input_speed_rpm
        };
        if max.len() != n {
            return Err(Error::invalid(
                "max_input_speed_rpm",
                format!("needs one entry per gear ({n}) or none, got {}", max.len()),
            ));
        }
        for (g, m) in max.iter().enumerate() {
            if let Some(m) = m {
                check_positive(&format!("max_input_speed_rpm[{g}]"), *m)?;
            }
        }
        Ok(ShiftPolygons {
            down,
            up,
            max_input_speed_rpm: max,
        })
    }

    /// VECTO 3.x declaration polygons (AMT = MT) for `engine` and a gearbox: ratios first gear
    /// first [-], axle ratio [-], dynamic tyre radius \[m\], and each gear's maximum input speed
    /// \[rpm\] (`None` = unlimited; an empty slice = none limited). See the module docs.
    pub fn declaration(
        engine: &Engine,
        gear_ratios: &[f64],
        axle_ratio: f64,
        r_dyn_m: f64,
        max_input_speed_rpm: &[Option<f64>],
    ) -> Result<Self> {
        let pp = declaration_points(engine, gear_ratios, axle_ratio, r_dyn_m)?;
        let n_gears = gear_ratios.len();
        let t_top = 1.1 * pp.t_max_nm;
        let t_drag = 1.1 * pp.t_drag_max_nm;
        // the full-load curve with VECTO's 2 % margin, below 0.95·P3.n
        let limit: Vec<(f64, f64)> = engine
            .full_load
            .x
            .iter()
            .zip(&engine.full_load.y)
            .take_while(|(n, _)| **n < 0.95 * pp.p3.0)
            .map(|(n, t)| (*n, SHIFT_POLYGON_FLD_MARGIN * t))
            .collect();
        let (p6c, p3c) = move_below_full_load(pp.p6, pp.p3, &limit, t_top)?;
        let down_line = ShiftLine::new("downshift line", vec![(pp.p2.0, t_drag), p6c, p3c])?;
        let mut down = Vec::with_capacity(n_gears);
        let mut up = Vec::with_capacity(n_gears);
        for g in 0..n_gears {
            down.push((g > 0).then(|| down_line.clone()));
            if g + 1 == n_gears {
                up.push(None);
                continue;
            }
            let r = gear_ratios[g] / gear_ratios[g + 1];
            let map = |p: (f64, f64)| (p.0 * r * (1.0 + SHIFT_POLYGON_RPM_MARGIN), p.1 / r);
            let (p2m, p3m, p6m) = (map(pp.p2), map(pp.p3), map(pp.p6));
            let p3m_ext = (
                p6m.0 + (t_top - p6m.1) * (p3m.0 - p6m.0) / (p3m.1 - p6m.1),
                t_top,
            );
            let mut pts = envelope_higher_speed(&[pp.p4, pp.p7, pp.p5], &[p2m, p6m, p3m_ext]);
            if let Some(Some(n_max)) = max_input_speed_rpm.get(g) {
                check_positive(&format!("max_input_speed_rpm[{g}]"), *n_max)?;
                pts = clip_at_speed(&pts, *n_max);
            }
            if pts.len() < 2 {
                return Err(Error::Numerical(format!(
                    "upshift line of gear {} has fewer than 2 points",
                    g + 1
                )));
            }
            pts[0].1 = t_drag;
            up.push(Some(ShiftLine::new(
                &format!("upshift line of gear {}", g + 1),
                pts,
            )?));
        }
        ShiftPolygons::new(down, up, max_input_speed_rpm.to_vec())
    }

    /// Number of gears.
    pub fn num_gears(&self) -> usize {
        self.down.len()
    }

    /// The downshift line of `gear` (0-based; `None` for the first gear or out of range).
    pub fn down(&self, gear: usize) -> Option<&ShiftLine> {
        self.down.get(gear).and_then(Option::as_ref)
    }

    /// The upshift line of `gear` (0-based; `None` for the top gear or out of range).
    pub fn up(&self, gear: usize) -> Option<&ShiftLine> {
        self.up.get(gear).and_then(Option::as_ref)
    }

    /// Maximum input speed of `gear` \[rpm\] (0-based), if limited.
    pub fn max_input_speed_rpm(&self, gear: usize) -> Option<f64> {
        self.max_input_speed_rpm.get(gear).copied().flatten()
    }

    /// Whether (n \[rpm\], t [N·m]) in `gear` lies below (left of) its downshift line: a
    /// downshift is wanted. False without a downshift line.
    pub fn below_downshift(&self, gear: usize, n_rpm: f64, t_nm: f64) -> bool {
        self.down(gear).is_some_and(|l| l.is_left_of(n_rpm, t_nm))
    }

    /// Whether (n \[rpm\], t [N·m]) in `gear` lies above (right of) its upshift line: an upshift
    /// is wanted. False without an upshift line.
    pub fn above_upshift(&self, gear: usize, n_rpm: f64, t_nm: f64) -> bool {
        self.up(gear).is_some_and(|l| l.is_right_of(n_rpm, t_nm))
    }

    /// Whether (n \[rpm\], t [N·m]) in `gear` lies above (right of) its downshift line; true
    /// without a downshift line (first gear).
    pub fn above_downshift(&self, gear: usize, n_rpm: f64, t_nm: f64) -> bool {
        self.down(gear).is_none_or(|l| l.is_right_of(n_rpm, t_nm))
    }

    /// Whether (n \[rpm\], t [N·m]) in `gear` lies below (left of) its upshift line; true
    /// without an upshift line (top gear).
    pub fn below_upshift(&self, gear: usize, n_rpm: f64, t_nm: f64) -> bool {
        self.up(gear).is_none_or(|l| l.is_left_of(n_rpm, t_nm))
    }
}

// =============================================================================================
// The shift strategy
// =============================================================================================

/// What the caller reports for a candidate gear at the current step (the operating point if the
/// gearbox were in that gear). As in VECTO, the demand is the one the driver can have in that
/// gear: when the wanted acceleration exceeds full load, the torque and power are those of full
/// load (the driver backs off), so `t_in_nm` and `p_eng_w` never exceed the full-load values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearOp {
    /// Gearbox input (engine-side) speed in this gear \[rpm\]: output speed × ratio.
    pub n_rpm: f64,
    /// Gearbox input torque the demand needs in this gear [N·m].
    pub t_in_nm: f64,
    /// Engine power the demand needs in this gear \[W\] (with auxiliaries, as the caller counts).
    pub p_eng_w: f64,
    /// Full-load power of the engine at `n_rpm` \[W\].
    pub p_full_load_w: f64,
    /// Acceleration the vehicle would reach in this gear with the engine at full load
    /// \[m/s²\] (VECTO `EstimateAccelerationForGear`).
    pub accel_possible_mps2: f64,
}

impl GearOp {
    /// Power reserve 1 − P_eng/P_full_load [-] (−1 when there is no full-load power).
    pub fn power_reserve(&self) -> f64 {
        if self.p_full_load_w > 0.0 {
            1.0 - self.p_eng_w / self.p_full_load_w
        } else {
            -1.0
        }
    }
}

/// The AMT shift strategy's constants. `Default` = VECTO early 3.x declaration mode (the
/// generation of the 2017 Class 5 reference run; VECTO `DeclarationData.Gearbox`, the `.vgbx`
/// of `data/vecto/class5-tractor-4x2_vecto3.x/` carries the same values).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AmtSettings {
    /// Minimum time between two normal shifts \[s\], counted from the engage time of the last
    /// shift (`MinTimeBetweenGearshifts`, `ShiftTime`: 2 s in early 3.x, 1.5 s later).
    pub shift_time_s: f64,
    /// No downshift within this time after an upshift \[s\] (`DownshiftAfterUpshiftDelay`, 10 s).
    pub downshift_after_upshift_s: f64,
    /// No upshift within this time after a downshift \[s\] (`UpshiftAfterDownshiftDelay`, 10 s).
    pub upshift_after_downshift_s: f64,
    /// Power reserve an early upshift (and a skipped gear) must keep [-] (`TorqueReserve`, 0.2).
    pub torque_reserve: f64,
    /// Power reserve of the start gear [-] (`TorqueReserveStart`, 0.2).
    pub start_torque_reserve: f64,
    /// Minimum full-load acceleration in the new gear after an upshift \[m/s²\]
    /// (`UpshiftMinAcceleration`, 0.1).
    pub upshift_min_accel_mps2: f64,
    /// Whether shifts may skip gears (AMT: true; `AMTShiftStrategy.SkipGears`).
    pub skip_gears: bool,
    /// Whether to shift up early when the next gear keeps the reserve (AMT: true;
    /// `AMTShiftStrategy.EarlyShiftUp`).
    pub early_upshift: bool,
    /// Clutch-closing speed as a share of rated − idle above idle [-]
    /// (`Constants.SimulationSettings.ClutchClosingSpeedNorm`, 0.065): bounds the start gear and
    /// [`AmtShifter::init_gear`].
    pub clutch_closing_speed_norm: f64,
    /// Traction interruption of a shift \[s\] (AMT 1 s, `GearboxType.TractionInterruption`): the
    /// timers start at the engage time, decision time + this.
    pub traction_interruption_s: f64,
    /// Vehicle speed the start gear is chosen for \[m/s\] (`StartSpeed`, 2 m/s early 3.x): the
    /// caller evaluates [`AmtShifter::start_gear`]'s operating points at this speed.
    pub start_speed_mps: f64,
    /// Acceleration the start gear is chosen for \[m/s²\] (`StartAcceleration`, 0.6 m/s²).
    pub start_acceleration_mps2: f64,
}

impl Default for AmtSettings {
    fn default() -> Self {
        AmtSettings {
            shift_time_s: 2.0,
            downshift_after_upshift_s: 10.0,
            upshift_after_downshift_s: 10.0,
            torque_reserve: 0.2,
            start_torque_reserve: 0.2,
            upshift_min_accel_mps2: 0.1,
            skip_gears: true,
            early_upshift: true,
            clutch_closing_speed_norm: 0.065,
            traction_interruption_s: 1.0,
            start_speed_mps: 2.0,
            start_acceleration_mps2: 0.6,
        }
    }
}

impl AmtSettings {
    /// Check every field (times >= 0, reserves in [0, 1), ...).
    pub fn validate(&self) -> Result<()> {
        check_non_negative("amt.shift_time_s", self.shift_time_s)?;
        check_non_negative(
            "amt.downshift_after_upshift_s",
            self.downshift_after_upshift_s,
        )?;
        check_non_negative(
            "amt.upshift_after_downshift_s",
            self.upshift_after_downshift_s,
        )?;
        check_range("amt.torque_reserve", self.torque_reserve, 0.0, 0.99)?;
        check_range(
            "amt.start_torque_reserve",
            self.start_torque_reserve,
            0.0,
            0.99,
        )?;
        check_range(
            "amt.upshift_min_accel_mps2",
            self.upshift_min_accel_mps2,
            -5.0,
            5.0,
        )?;
        check_range(
            "amt.clutch_closing_speed_norm",
            self.clutch_closing_speed_norm,
            0.0,
            1.0,
        )?;
        check_non_negative("amt.traction_interruption_s", self.traction_interruption_s)?;
        check_positive("amt.start_speed_mps", self.start_speed_mps)?;
        check_non_negative("amt.start_acceleration_mps2", self.start_acceleration_mps2)
    }
}

/// Why the gear changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShiftReason {
    /// The input speed left [idle, min(n95h, max input speed)) (no timers apply).
    Emergency,
    /// A downshift by the downshift line.
    Down,
    /// An upshift by the upshift line or an early upshift.
    Up,
    /// The gear set by [`AmtShifter::start_gear`] or [`AmtShifter::init_gear`].
    Init,
}

/// One gear change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShiftEvent {
    /// Decision time \[s\].
    pub t_s: f64,
    /// Gear before (0-based).
    pub from: usize,
    /// Gear after (0-based).
    pub to: usize,
    /// Why.
    pub reason: ShiftReason,
}

/// VECTO's AMT shift strategy as a state machine: the current gear and the times of the last
/// shifts. Cheap to clone (the polygons are shared); one per run.
#[derive(Debug, Clone)]
pub struct AmtShifter {
    polygons: Arc<ShiftPolygons>,
    settings: AmtSettings,
    speeds: EngineSpeeds,
    gear: usize,
    /// Engage time of the last shift \[s\].
    last_shift_s: f64,
    /// Engage time of the last upshift \[s\].
    last_upshift_s: f64,
    /// Engage time of the last downshift \[s\].
    last_downshift_s: f64,
    last_event: Option<ShiftEvent>,
}

impl AmtShifter {
    /// A shifter in the first gear with no shift in its history. `polygons` may be shared
    /// (`Arc`) between runs.
    pub fn new(
        polygons: impl Into<Arc<ShiftPolygons>>,
        settings: AmtSettings,
        speeds: EngineSpeeds,
    ) -> Result<Self> {
        settings.validate()?;
        speeds.validate()?;
        Ok(AmtShifter {
            polygons: polygons.into(),
            settings,
            speeds,
            gear: 0,
            last_shift_s: f64::NEG_INFINITY,
            last_upshift_s: f64::NEG_INFINITY,
            last_downshift_s: f64::NEG_INFINITY,
            last_event: None,
        })
    }

    /// The current gear (0-based).
    pub fn gear(&self) -> usize {
        self.gear
    }

    /// The polygons.
    pub fn polygons(&self) -> &ShiftPolygons {
        &self.polygons
    }

    /// The settings.
    pub fn settings(&self) -> &AmtSettings {
        &self.settings
    }

    /// The engine speeds.
    pub fn speeds(&self) -> &EngineSpeeds {
        &self.speeds
    }

    /// The last gear change, if any.
    pub fn last_shift(&self) -> Option<ShiftEvent> {
        self.last_event
    }

    /// Put the gearbox in `gear` (0-based) without a shift (timers unchanged): for a run that
    /// starts in a known gear. An error when the gear does not exist.
    pub fn set_gear(&mut self, gear: usize) -> Result<()> {
        if gear >= self.polygons.num_gears() {
            return Err(Error::invalid(
                "gear",
                format!(
                    "must be below the number of gears {}, got {gear}",
                    self.polygons.num_gears()
                ),
            ));
        }
        self.gear = gear;
        Ok(())
    }

    fn top(&self) -> usize {
        self.polygons.num_gears() - 1
    }

    /// Record a change to `to` decided at `t_s` \[s\]; the timers start at the engage time.
    fn shift(&mut self, t_s: f64, to: usize, reason: ShiftReason) -> usize {
        let from = self.gear;
        if to != from {
            let engaged = t_s + self.settings.traction_interruption_s;
            self.last_shift_s = engaged;
            if reason != ShiftReason::Init {
                if to > from {
                    self.last_upshift_s = engaged;
                } else {
                    self.last_downshift_s = engaged;
                }
            }
            self.last_event = Some(ShiftEvent {
                t_s,
                from,
                to,
                reason,
            });
            self.gear = to;
        }
        to
    }

    /// A new start in `gear` at `t_s` \[s\]: timers cleared, an `Init` event recorded.
    fn restart(&mut self, t_s: f64, gear: usize) -> usize {
        self.last_shift_s = f64::NEG_INFINITY;
        self.last_upshift_s = f64::NEG_INFINITY;
        self.last_downshift_s = f64::NEG_INFINITY;
        self.gear = gear;
        self.last_event = Some(ShiftEvent {
            t_s,
            from: gear,
            to: gear,
            reason: ShiftReason::Init,
        });
        gear
    }

    /// Gear for a standing start (VECTO `InitStartGear`). `op(g)` must describe the start: the
    /// vehicle at `start_speed_mps` accelerating at `start_acceleration_mps2`. The highest start
    /// gear is the highest whose input speed exceeds the clutch-closing speed; from there down to
    /// the second gear, the first whose input speed is above idle and not above the rated speed
    /// and whose power reserve is at least `start_torque_reserve` is taken; else the first gear.
    /// Resets the timers (a new start) and sets the gear.
    pub fn start_gear(&mut self, t_s: f64, op: impl Fn(usize) -> GearOp) -> usize {
        let n_cc = self
            .speeds
            .clutch_closing_rpm(self.settings.clutch_closing_speed_norm);
        let max_start = (0..=self.top())
            .rev()
            .find(|&g| op(g).n_rpm > n_cc)
            .unwrap_or(0);
        let mut chosen = 0;
        for g in (1..=max_start).rev() {
            let o = op(g);
            if o.n_rpm > self.speeds.rated_rpm || o.n_rpm <= 0.0 {
                continue;
            }
            if o.n_rpm > self.speeds.idle_rpm
                && o.power_reserve() >= self.settings.start_torque_reserve
            {
                chosen = g;
                break;
            }
        }
        self.restart(t_s, chosen)
    }

    /// Gear for a run that starts while moving (VECTO `InitGear`): from the top gear down to the
    /// second, the first whose point is neither below its downshift nor above its upshift line
    /// and keeps `start_torque_reserve` (one gear lower when its input speed is below the
    /// clutch-closing speed); a gear above its upshift line gives the next higher gear; else the
    /// first gear. Resets the timers and sets the gear.
    pub fn init_gear(&mut self, t_s: f64, op: impl Fn(usize) -> GearOp) -> usize {
        let p = &self.polygons;
        let n_cc = self
            .speeds
            .clutch_closing_rpm(self.settings.clutch_closing_speed_norm);
        let mut chosen = 0;
        for g in (1..=self.top()).rev() {
            let o = op(g);
            let below = p.below_downshift(g, o.n_rpm, o.t_in_nm);
            let above = p.above_upshift(g, o.n_rpm, o.t_in_nm);
            if !below && !above && o.power_reserve() >= self.settings.start_torque_reserve {
                chosen = if o.n_rpm < n_cc { g - 1 } else { g };
                break;
            }
            if above && g < self.top() {
                chosen = g + 1;
                break;
            }
        }
        self.restart(t_s, chosen)
    }

    /// The input speed \[rpm\] at or above which `gear` must shift up: min(n95h, its maximum
    /// input speed).
    fn speed_too_high_rpm(&self, gear: usize) -> f64 {
        self.polygons
            .max_input_speed_rpm(gear)
            .map_or(self.speeds.n95h_rpm, |m| m.min(self.speeds.n95h_rpm))
    }

    /// Emergency correction of `gear` (VECTO `ShiftRequired`'s first block / `Engage`): down while
    /// the input speed is below idle, then up while it reaches the upper limit.
    pub fn emergency_gear(&self, gear: usize, op: &impl Fn(usize) -> GearOp) -> usize {
        let mut g = gear;
        while g > 0 && op(g).n_rpm < self.speeds.idle_rpm {
            g -= 1;
        }
        while g < self.top() && op(g).n_rpm >= self.speed_too_high_rpm(g) {
            g += 1;
        }
        g
    }

    /// Torque reserve [-] of the point `o` in `gear` against the lower of its full-load torque
    /// and its downshift line (VECTO's skip-gear check).
    fn skip_reserve(&self, gear: usize, o: &GearOp) -> f64 {
        let w = rpm_to_radps(o.n_rpm);
        let t_fl = if w > 0.0 { o.p_full_load_w / w } else { 0.0 };
        let t_ds = self
            .polygons
            .down(gear)
            .map_or(f64::INFINITY, |l| l.torque_at(o.n_rpm));
        let t_max = t_fl.min(t_ds);
        if t_max.abs() < EPS {
            -1.0
        } else {
            1.0 - o.t_in_nm / t_max
        }
    }

    /// VECTO `DoCheckDownshift`: one gear down when the point is below the downshift line; with
    /// skip gears, further down while the lower gear keeps `torque_reserve` and stays below its
    /// upshift line.
    fn check_downshift(&self, op: &impl Fn(usize) -> GearOp) -> usize {
        let g = self.gear;
        let o = op(g);
        if g == 0 || !self.polygons.below_downshift(g, o.n_rpm, o.t_in_nm) {
            return g;
        }
        let mut ng = g - 1; // the first gear has no downshift line
        while self.settings.skip_gears && ng > 0 {
            let cand = ng - 1;
            let oc = op(cand);
            if self.skip_reserve(cand, &oc) >= self.settings.torque_reserve
                && self.polygons.below_upshift(cand, oc.n_rpm, oc.t_in_nm)
            {
                ng = cand;
                continue;
            }
            break;
        }
        ng
    }

    /// VECTO `DoCheckUpshift` (+ early upshift): one gear up when the point is above the upshift
    /// line; with skip gears, further up while the higher gear keeps `torque_reserve` and stays
    /// above its downshift line; then one more gear when it is not below its downshift line and
    /// keeps `torque_reserve` of power.
    fn check_upshift_target(&self, op: &impl Fn(usize) -> GearOp) -> usize {
        let g = self.gear;
        let top = self.top();
        let o = op(g);
        let mut ng = g;
        if g < top && self.polygons.above_upshift(g, o.n_rpm, o.t_in_nm) {
            ng = g + 1; // the top gear has no upshift line
            while self.settings.skip_gears && ng < top {
                let cand = ng + 1;
                let oc = op(cand);
                if self.skip_reserve(cand, &oc) >= self.settings.torque_reserve
                    && self.polygons.above_downshift(cand, oc.n_rpm, oc.t_in_nm)
                {
                    ng = cand;
                    continue;
                }
                break;
            }
        }
        if self.settings.early_upshift && ng < top {
            let cand = ng + 1;
            let oc = op(cand);
            if !self.polygons.below_downshift(cand, oc.n_rpm, oc.t_in_nm)
                && oc.power_reserve() >= self.settings.torque_reserve
            {
                ng = cand;
            }
        }
        ng
    }

    /// VECTO `CheckUpshift`'s acceleration test of an upshift from `g` to `ng`: the new gear must
    /// allow `upshift_min_accel_mps2`; a skipping shift that does not falls back to g + 1 if that
    /// does, else no shift.
    fn accel_check(&self, g: usize, ng: usize, op: &impl Fn(usize) -> GearOp) -> usize {
        let min = self.settings.upshift_min_accel_mps2;
        if op(ng).accel_possible_mps2 >= min {
            return ng;
        }
        if ng == g + 1 || op(g + 1).accel_possible_mps2 < min {
            return g;
        }
        g + 1
    }

    /// The gear for the step at time `t_s` \[s\] while the vehicle moves (do not call it at
    /// standstill: VECTO never shifts while the vehicle stands; use [`Self::start_gear`]).
    /// `driving` = the driver accelerates or cruises (upshifts allowed), false while coasting or
    /// braking. `op(g)` is the operating point in gear g (0-based). Updates the gear and the
    /// timers when it shifts.
    ///
    /// Order (VECTO 3.x `AMTShiftStrategy.ShiftRequired`): in the first gear below idle nothing
    /// happens (the clutch slips); emergency shifts ([`Self::emergency_gear`]) regardless of the
    /// timers; nothing more before `shift_time_s` has passed since the last engage; a downshift
    /// check unless within `downshift_after_upshift_s` of the last upshift; if none, and
    /// `driving`, an upshift check unless within `upshift_after_downshift_s` of the last
    /// downshift. VECTO's clutch-closing correction after a normal shift is commented out in
    /// its `ShiftRequired` and is not applied here.
    pub fn next_gear(&mut self, t_s: f64, driving: bool, op: impl Fn(usize) -> GearOp) -> usize {
        let g = self.gear;
        if g == 0 && op(0).n_rpm < self.speeds.idle_rpm {
            return g;
        }
        let eg = self.emergency_gear(g, &op);
        if eg != g {
            return self.shift(t_s, eg, ShiftReason::Emergency);
        }
        if t_s < self.last_shift_s + self.settings.shift_time_s {
            return g;
        }
        if t_s - self.last_upshift_s >= self.settings.downshift_after_upshift_s {
            let ng = self.check_downshift(&op);
            if ng != g {
                return self.shift(t_s, ng, ShiftReason::Down);
            }
        }
        if !driving || t_s - self.last_downshift_s < self.settings.upshift_after_downshift_s {
            return g;
        }
        let ng = self.check_upshift_target(&op);
        if ng == g {
            return g;
        }
        let ng = self.accel_check(g, ng, &op);
        if ng != g {
            return self.shift(t_s, ng, ShiftReason::Up);
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(pts: &[(f64, f64)]) -> ShiftLine {
        ShiftLine::new("t", pts.to_vec()).unwrap()
    }

    #[test]
    fn move_below_matches_vectos_own_unit_test() {
        // VECTO ShiftPolygonTest.CorrectDownShiftByEngineFldTest: segment (10,10)-(22,20),
        // slope 10/12; the tightest limit point is (17, 14.7): d = 14.7 − 17·10/12 = 0.5333;
        // start (10, 10·10/12 + 0.5333) = (10, 8.8667); end at 20: (20 − 0.5333)·1.2 = 23.36.
        let limit = [
            (8.0, 9.8),
            (9.0, 10.78),
            (10.0, 11.27),
            (11.0, 11.76),
            (12.0, 12.25),
            (13.0, 12.74),
            (14.0, 13.23),
            (15.0, 13.72),
            (16.0, 14.21),
            (17.0, 14.7),
            (18.0, 16.17),
            (19.0, 17.64),
            (20.0, 19.11),
            (21.0, 20.58),
            (22.0, 22.05),
        ];
        let (a, b) = move_below_full_load((10.0, 10.0), (22.0, 20.0), &limit, 20.0).unwrap();
        assert!((a.0 - 10.0).abs() < 1e-9);
        assert!((a.1 - 8.86666).abs() < 1e-3, "{a:?}");
        assert!((b.0 - 23.36).abs() < 1e-3, "{b:?}");
        assert!((b.1 - 20.0).abs() < 1e-12);
    }

    #[test]
    fn left_and_right_of_a_line_with_a_vertical_part() {
        let l = line(&[(600.0, -100.0), (600.0, 500.0), (1100.0, 1500.0)]);
        // left of the vertical part at any torque
        assert!(l.is_left_of(550.0, 2000.0) && l.is_left_of(550.0, 0.0));
        // on the sloped part: torque at 850 rpm is 1000 N·m
        assert!(l.is_left_of(850.0, 1010.0));
        assert!(!l.is_left_of(850.0, 990.0));
        assert!(l.is_right_of(850.0, 990.0));
        // beyond the last point: right of, never left of
        assert!(!l.is_left_of(1200.0, 5000.0));
        assert!(l.is_right_of(1200.0, 5000.0));
        assert_eq!(l.torque_at(850.0), 1000.0);
        assert_eq!(l.torque_at(500.0), f64::INFINITY);
        assert_eq!(l.speed_at(1000.0), 850.0);
    }

    #[test]
    fn envelope_takes_the_higher_speed_line() {
        // a: vertical at 1000 rpm up to 500 N·m, then to (1500, 1500); b: vertical at 800 up to
        // 400, then to (1200, 1800). On a's slope T = 500 + 2(n − 1000), on b's T = 400 +
        // 3.5(n − 800): they meet at 1.5n = 900, n = 600 rpm, outside both, and at 1000 rpm b is
        // at 1100 N·m > 500: a lies at higher speed throughout, so the envelope is a (the sweep
        // point (1200, 900), b's end projected onto a, is collinear and dropped).
        let a = [(1000.0, 0.0), (1000.0, 500.0), (1500.0, 1500.0)];
        let b = [(800.0, 0.0), (800.0, 400.0), (1200.0, 1800.0)];
        let e = envelope_higher_speed(&a, &b);
        assert_eq!(e, a.to_vec());
    }

    #[test]
    fn clip_at_speed_goes_vertical() {
        let pts = [(1000.0, -300.0), (1000.0, 500.0), (2000.0, 2500.0)];
        // at 1500 rpm the line has 1500 N·m
        let c = clip_at_speed(&pts, 1500.0);
        assert_eq!(
            c,
            vec![
                (1000.0, -300.0),
                (1000.0, 500.0),
                (1500.0, 1500.0),
                (1500.0, 2500.0)
            ]
        );
        assert_eq!(clip_at_speed(&pts, 2500.0), pts.to_vec());
    }

    #[test]
    fn bad_lines_and_settings_are_errors_naming_the_field() {
        assert!(ShiftLine::new("x", vec![(1.0, 1.0)]).is_err());
        assert!(ShiftLine::new("x", vec![(2.0, 1.0), (1.0, 2.0)]).is_err());
        let s = AmtSettings {
            torque_reserve: 1.5,
            ..AmtSettings::default()
        };
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("amt.torque_reserve"), "{e}");
    }
}
