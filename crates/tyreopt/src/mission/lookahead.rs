//! VECTO's driver on the distance grid: look-ahead coasting (LAC) with its deceleration
//! decision factor, and overspeed on descents (docs/MODEL.md §4, `model = "vecto"`).
//!
//! What VECTO 3.x does (its `DefaultDriverStrategy`, declaration parameters of its
//! `DeclarationData.Driver`), and what this module does on the grid:
//! - **Look-ahead.** Within a preview window of max(2·ds, 10·v\[km/h\] m, 1.2 × the stopping
//!   distance at the `.vacc` deceleration) every drop of the target speed below the current
//!   speed is a candidate. For each the driver computes the decision factor
//!   DF = 2.5 − 1.5·f_vel(v_target)·f_vdrop(v − v_target) ([`decision_factor`]) and the
//!   coasting distance d = ΔE / (DF·F_coast) ([`coasting_distance_m`]) with
//!   ΔE = m·g·(h_now − h_target) + ½·m_eff·(v² − v_target²) and
//!   F_coast = F_air(mean of v² and v_target²) + F_roll(mean slope) + the coasting drag at the
//!   current speed. It starts coasting at the grid node nearest to s_target − d (only above
//!   50 km/h; below, it brakes only). While coasting the speed follows the coasting dynamics
//!   ([`coast_v1_sq`]), never below the `.vacc` deceleration and never above the target
//!   (or overspeed) cap; when the braking curve (the `.vacc` deceleration back from the target)
//!   is reached it brakes along it. Coasting ends at the target point, or earlier when the
//!   speed has fallen to the new target (the driver then holds it up to the target point).
//! - **Overspeed.** Where the target is above 50 km/h, a descent whose coasting dynamics
//!   accelerate the truck lets the speed rise up to target + `overspeed_kmh` with the engine at
//!   drag; only above that the trace brakes (holds the cap). Back on a level road the truck
//!   coasts down to the target. Before a drop the truck must be at the (lower) target at the
//!   target point, as with LAC: unlike VECTO, which raises the look-ahead targets by the
//!   overspeed too, the trace never enters a lower-speed zone above its target.
//! - **Feasibility.** Every cell's acceleration stays within what the simple driver's forward
//!   pass allows (the `.vacc` limit and the traction margin), so the drive loop can drive it.
//!
//! The coasting drag [`super::driver::VehicleForDriver::coast_drag_n`] is an approximation of
//! what the drive loop computes when it finds the engine motored: engine drag torque plus the
//! auxiliaries' torque, through a constant driveline efficiency, in the highest gear whose
//! engine speed is at least 1.1 × idle ([`coast_drag_curve`]). F_roll uses the reference RRC.
//!
//! Differences to VECTO kept on purpose: the kinetic energy of ΔE uses the effective mass
//! (VECTO: vehicle + reduced wheel mass for both terms) and the potential energy the vehicle
//! mass; VECTO decides every 0.5 s time step, this grid decides per node (10 m).

use super::driver::{AccelLimits, VehicleForDriver};
use crate::error::Result;
use crate::truck::{Curve, Engine};
use crate::units::{G, kmh_to_mps, radps_to_rpm, rpm_to_radps};

/// VECTO's decision-factor offset [-] (`DecisionFactorCoastingOffset`).
pub const DF_OFFSET: f64 = 2.5;
/// VECTO's decision-factor scaling [-] (`DecisionFactorCoastingScaling`).
pub const DF_SCALING: f64 = 1.5;
/// Look-ahead distance factor \[m per km/h\]: the preview window is 10 m per km/h of speed.
pub const PREVIEW_M_PER_KMH: f64 = 10.0;
/// Lowest speed at which look-ahead coasting starts, and lowest target speed at which
/// overspeed is allowed \[km/h\] (VECTO `LookAhead.MinimumSpeed`, `OverSpeedEcoRoll.MinSpeed`).
pub const MIN_SPEED_KMH: f64 = 50.0;
/// Lowest engine speed of the coasting gear, as a multiple of idle [-].
pub const COAST_MIN_IDLE_FACTOR: f64 = 1.1;

/// f_vel of the decision factor: VECTO's `LAC-DF-Vtarget` table (v_target \[km/h\] → [-]):
/// (0, 0), (48, 0), (52, 1), (100, 1), linear in between and flat beyond.
pub fn df_velocity_factor(v_target_kmh: f64) -> f64 {
    ((v_target_kmh - 48.0) / 4.0).clamp(0.0, 1.0)
}

/// f_vdrop of the decision factor: VECTO's `LAC-DF-Vdrop` table (v_drop \[km/h\] → [-]):
/// (−100, 1), (9, 1), (11, 0), (100, 0), linear in between and flat beyond.
pub fn df_drop_factor(v_drop_kmh: f64) -> f64 {
    ((11.0 - v_drop_kmh) / 2.0).clamp(0.0, 1.0)
}

/// VECTO's deceleration decision factor DF = 2.5 − 1.5·f_vel(v_target)·f_vdrop(v_drop) [-]
/// (1 = coast as early as the energy allows, 2.5 = late), speeds in \[m/s\].
pub fn decision_factor(v_target_mps: f64, v_drop_mps: f64) -> f64 {
    DF_OFFSET
        - DF_SCALING * df_velocity_factor(v_target_mps * 3.6) * df_drop_factor(v_drop_mps * 3.6)
}

/// Coasting-start distance before the target point \[m\]: ΔE \[J\] / (DF [-] · F_coast \[N\]).
/// Negative when the energy rises toward the target (then the driver does not coast);
/// `None` when F_coast is not a resisting force.
pub fn coasting_distance_m(delta_e_j: f64, df: f64, f_coast_n: f64) -> Option<f64> {
    (f_coast_n > 0.0 && df > 0.0).then(|| delta_e_j / (df * f_coast_n))
}

/// Speed squared at the end of a coasting cell [m²/s²] (may be negative: the truck would stop
/// inside the cell): from `v0` \[m/s\] over `ds` \[m\] with the speed-independent resisting force
/// `f_n` \[N\] (rolling + grade + coasting drag) and air drag `k_air`·v² \[N\] (`k_air` in
/// [kg/m]) taken, as the drive loop does, at the cell's mean v² = (v0² + v1²)/2, with effective
/// mass `m_eff_kg` \[kg\]. Exact: ½·m_eff·(v0² − v1²) = (f + k_air·(v0² + v1²)/2)·ds.
pub fn coast_v1_sq(v0: f64, ds: f64, f_n: f64, k_air: f64, m_eff_kg: f64) -> f64 {
    (m_eff_kg * v0 * v0 - 2.0 * ds * f_n - ds * k_air * v0 * v0) / (m_eff_kg + ds * k_air)
}

/// Braking distance \[m\] from `v_from` to `v_to` \[m/s\] (v_from ≥ v_to ≥ 0) along the `.vacc`
/// deceleration curve (VECTO `ComputeDecelerationDistance`): Σ Δ(v²) / (2·|a|) over 200 speed
/// steps, a at each step's mean speed.
pub fn braking_distance_m(dec: &Curve, v_from: f64, v_to: f64) -> f64 {
    if v_from <= v_to {
        return 0.0;
    }
    let steps = 200;
    let dv = (v_from - v_to) / steps as f64;
    (0..steps)
        .map(|k| {
            let a = v_to + k as f64 * dv;
            let b = a + dv;
            let dec = -dec.at(0.5 * (a + b)).min(-1e-3);
            (b * b - a * a) / (2.0 * dec)
        })
        .sum()
}

/// The coasting drag at the wheels \[N\] (≥ 0, a resisting force) vs speed [m/s] (0–40 m/s
/// every 0.2 m/s): in the highest gear whose engine speed is at least 1.1 × idle (and at most
/// the engine's highest speed), −(T_drag(n) − P_aux/ω)·i/(η·r) with T_drag the engine's drag
/// torque \[N·m\] (≤ 0), P_aux the auxiliaries' power \[W\] the motored engine still drives, i
/// the total ratio, η that gear's driveline efficiency and r the planning wheel radius \[m\]
/// (the drive loop's negative-torque law, `t_engine = t_wheel·η/i + P_aux/ω`, at the drag
/// curve). Below the first gear's 1.1 × idle the clutch is open: 0 N.
pub fn coast_drag_curve(
    engine: &Engine,
    total_ratio: &[f64],
    efficiency: &[f64],
    aux_w: f64,
    radius_m: f64,
) -> Result<Curve> {
    let n_min = COAST_MIN_IDLE_FACTOR * engine.idle_speed_rpm;
    let mut v = Vec::with_capacity(201);
    let mut f = Vec::with_capacity(201);
    for k in 0..=200 {
        let vk = k as f64 * 0.2;
        let w_wheel = vk / radius_m;
        let gear = (0..total_ratio.len()).rev().find(|&g| {
            let n = radps_to_rpm(w_wheel * total_ratio[g]);
            n >= n_min && n <= engine.max_speed_rpm
        });
        let force = match gear {
            Some(g) => {
                let n = radps_to_rpm(w_wheel * total_ratio[g]);
                let t = engine.drag_nm(n) - aux_w / rpm_to_radps(n);
                (-t * total_ratio[g] / (efficiency[g] * radius_m)).max(0.0)
            }
            None => 0.0,
        };
        v.push(vk);
        f.push(force);
    }
    Curve::new("coast drag", v, f)
}

/// The road and targets on the fine grid, as the driver passes see them.
pub(super) struct Grid<'a> {
    /// Cell length \[m\].
    pub ds: f64,
    /// Per cell: sin of the road angle [-].
    pub sin_a: &'a [f64],
    /// Per cell: cos of the road angle [-].
    pub cos_a: &'a [f64],
    /// Per node: altitude \[m\].
    pub h: &'a [f64],
    /// Per cell: target speed [m/s].
    pub vt: &'a [f64],
    /// Per node: the target limit [m/s] (lower of the neighbouring cells' targets; 0 at stops).
    pub vlim: &'a [f64],
}

/// The VECTO driver's trace on the fine grid: node speeds [m/s] and per cell whether the speed
/// follows the coasting dynamics exactly. `accel_v1(i, v0)` is the forward pass's highest
/// speed at node i+1 from `v0` at node i (the `.vacc` limit and the traction).
pub(super) fn vecto_trace(
    g: &Grid<'_>,
    limits: &AccelLimits,
    veh: &VehicleForDriver,
    rrc: f64,
    overspeed_kmh: f64,
    mut accel_v1: impl FnMut(usize, f64) -> Result<f64>,
) -> Result<(Vec<f64>, Vec<bool>)> {
    let n = g.vt.len();
    let ds = g.ds;
    let v_min = kmh_to_mps(MIN_SPEED_KMH);
    let os = kmh_to_mps(overspeed_kmh);
    let k_air = 0.5 * veh.air_density_kg_m3 * veh.cd_a_m2;
    let (m, m_eff) = (veh.mass_kg, veh.effective_mass_kg);
    // Overspeed caps: per cell target + overspeed where the target is above 50 km/h.
    let cap_cell: Vec<f64> =
        g.vt.iter()
            .map(|&v| if os > 0.0 && v > v_min { v + os } else { v })
            .collect();
    let stop = |j: usize| g.vlim[j] == 0.0;
    let cap_node: Vec<f64> = (0..=n)
        .map(|j| {
            if stop(j) {
                return 0.0;
            }
            let l = if j > 0 {
                cap_cell[j - 1]
            } else {
                f64::INFINITY
            };
            let r = if j < n { cap_cell[j] } else { f64::INFINITY };
            l.min(r)
        })
        .collect();
    // Node limits of the braking curve: the cap inside a target zone, the (lower) target
    // itself where the target drops.
    let lim: Vec<f64> = (0..=n)
        .map(|j| {
            if j > 0 && j < n && g.vt[j] < g.vt[j - 1] {
                g.vlim[j]
            } else {
                cap_node[j].min(if stop(j) { 0.0 } else { f64::INFINITY })
            }
        })
        .collect();
    // Backward pass: the braking curve at the `.vacc` deceleration.
    let mut vb = lim.clone();
    for i in (0..n).rev() {
        let vn = vb[i + 1];
        let dec = -limits.dec.at(vn).min(-1e-3);
        let reach = (vn * vn + 2.0 * dec * ds).sqrt();
        if vb[i] > reach {
            vb[i] = reach;
        }
    }
    // Target drops (look-ahead candidates): nodes whose limit is below the previous node's.
    let drops: Vec<usize> = (1..=n).filter(|&j| lim[j] < lim[j - 1]).collect();
    let s = |j: usize| j as f64 * ds;
    let coast_force = |i: usize, v0: f64| -> f64 {
        m * G * (rrc * g.cos_a[i] + g.sin_a[i]) + veh.coast_drag_n.at(v0)
    };

    #[derive(Clone, Copy)]
    enum Mode {
        Drive,
        /// Coasting toward the drop at this node.
        Coast(usize),
        /// Holding this speed [m/s] up to this node.
        Hold(f64, usize),
    }
    let mut mode = Mode::Drive;
    let mut v = vec![0.0; n + 1];
    let mut coast = vec![false; n];
    v[0] = vb[0];
    let mut next_drop = 0usize; // index into `drops` of the first drop after the current node
    let crawl = 1.0;
    for i in 0..n {
        let v0 = v[i];
        while next_drop < drops.len() && drops[next_drop] <= i {
            next_drop += 1;
        }
        let acc_v1 = accel_v1(i, v0)?;
        // Look-ahead: start coasting when a drop's coasting-start point is reached.
        if matches!(mode, Mode::Drive) && v0 > v_min {
            let stop_d = braking_distance_m(&limits.dec, v0, 0.0);
            let window = (2.0 * ds)
                .max(PREVIEW_M_PER_KMH * v0 * 3.6)
                .max(1.2 * stop_d);
            for &j in &drops[next_drop..] {
                let dist = s(j) - s(i);
                if dist > window {
                    break;
                }
                let vj = lim[j];
                if vj >= v0 {
                    continue;
                }
                let de = m * G * (g.h[i] - g.h[j]) + 0.5 * m_eff * (v0 * v0 - vj * vj);
                let slope = (g.h[j] - g.h[i]) / dist;
                let cos_mean = 1.0 / (1.0 + slope * slope).sqrt();
                let f_coast = k_air * 0.5 * (v0 * v0 + vj * vj)
                    + m * G * rrc * cos_mean
                    + veh.coast_drag_n.at(v0);
                let df = decision_factor(vj, v0 - vj);
                if let Some(d) = coasting_distance_m(de, df, f_coast)
                    && d >= 0.0
                    && dist <= d + 0.5 * ds
                {
                    mode = Mode::Coast(j);
                    break;
                }
            }
        }
        let x = coast_v1_sq(v0, ds, coast_force(i, v0), k_air, m_eff);
        let v_coast = x.max(0.0).sqrt();
        let (v1, coasting) = match mode {
            Mode::Coast(j) => {
                // never below the `.vacc` deceleration (unless the traction cannot hold it)
                let dec = limits.dec.at(v0).min(-1e-3);
                let v_dec = (v0 * v0 + 2.0 * dec * ds).max(0.0).sqrt();
                let lower = v_dec.min(acc_v1);
                let upper = vb[i + 1].min(acc_v1).min(cap_node[i + 1]);
                let mut v1 = v_coast.max(lower).min(upper);
                let mut exact = v1 == v_coast;
                // fallen to the new target before its point: hold it (not below 5 km/h)
                let hold = lim[j].max(kmh_to_mps(5.0));
                if i + 1 >= j {
                    mode = Mode::Drive;
                } else if v1 <= hold {
                    v1 = v1.max(hold.min(upper));
                    exact = v1 == v_coast;
                    mode = Mode::Hold(hold, j);
                }
                (v1, exact)
            }
            Mode::Hold(vh, j) => {
                if i + 1 >= j {
                    mode = Mode::Drive;
                }
                (vh.min(vb[i + 1]).min(acc_v1).min(cap_node[i + 1]), false)
            }
            Mode::Drive => {
                let over = os > 0.0 && g.vt[i] > v_min && (x > v0 * v0 || v0 > g.vt[i] + 1e-9);
                if over {
                    // engine at drag: speed up on the descent to the cap, coast down after it
                    let upper = vb[i + 1].min(acc_v1).min(cap_node[i + 1]);
                    let floor = g.vlim[i + 1].min(upper);
                    let v1 = v_coast.min(upper).max(floor);
                    (v1, v1 == v_coast)
                } else {
                    let mut v1 = g.vlim[i + 1].min(vb[i + 1]).min(acc_v1);
                    if v0 == 0.0 && v1 == 0.0 {
                        // two consecutive stop nodes: creep through the cell
                        v1 = (2.0 * limits.acc.at(0.0) * ds)
                            .sqrt()
                            .min(g.vlim[i + 1].max(crawl));
                    }
                    (v1, false)
                }
            }
        };
        v[i + 1] = v1;
        coast[i] = coasting;
    }
    Ok((v, coast))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decision_factor_at_the_table_points_and_between() {
        let k = |x: f64| x / 3.6;
        // v_target ≥ 52 km/h and v_drop ≤ 9 km/h: earliest coasting
        assert_eq!(decision_factor(k(80.0), k(5.0)), 1.0);
        assert_eq!(decision_factor(k(52.0), k(9.0)), 1.0);
        // v_target ≤ 48 km/h or v_drop ≥ 11 km/h: late
        assert_eq!(decision_factor(k(48.0), k(5.0)), 2.5);
        assert_eq!(decision_factor(k(80.0), k(11.0)), 2.5);
        assert_eq!(decision_factor(0.0, k(30.0)), 2.5);
        // between: f_vel(50) = 0.5, f_vdrop(10) = 0.5 → 2.5 − 1.5·0.25 = 2.125
        assert!((decision_factor(k(50.0), k(10.0)) - 2.125).abs() < 1e-12);
        // f_vel(49) = 0.25, f_vdrop(0) = 1 → 2.5 − 0.375
        assert!((decision_factor(k(49.0), 0.0) - 2.125).abs() < 1e-12);
        // f_vel(100) = 1, f_vdrop(9.5) = 0.75 → 2.5 − 1.125 = 1.375
        assert!((decision_factor(k(100.0), k(9.5)) - 1.375).abs() < 1e-12);
        // flat beyond the tables
        assert_eq!(df_velocity_factor(130.0), 1.0);
        assert_eq!(df_drop_factor(-120.0), 1.0);
    }

    #[test]
    fn coasting_step_balances_energy_exactly() {
        let (v0, ds, f, k, m) = (22.0, 10.0, 3000.0, 3.9, 36_000.0);
        let x = coast_v1_sq(v0, ds, f, k, m);
        let lhs = 0.5 * m * (v0 * v0 - x);
        let rhs = (f + k * 0.5 * (v0 * v0 + x)) * ds;
        assert!((lhs - rhs).abs() < 1e-9 * rhs);
    }

    #[test]
    fn braking_distance_on_a_constant_deceleration() {
        let dec = Curve::new("dec", vec![0.0], vec![-0.5]).unwrap();
        let d = braking_distance_m(&dec, 20.0, 10.0);
        assert!((d - (400.0 - 100.0) / 1.0).abs() < 1e-9);
        assert_eq!(braking_distance_m(&dec, 10.0, 12.0), 0.0);
        assert_eq!(coasting_distance_m(1.0, 1.0, 0.0), None);
    }
}
