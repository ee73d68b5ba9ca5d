//! Per-axle results for axles the drive loop runs as one position group (docs/MULTI-AXLE.md
//! §9): a rear group's axles and, beside a tag axle, the semitrailer's group.
//!
//! The drive loop knows three position groups (steer, drive, free-rolling). A 6x4's two drive
//! axles share its drive slot, a tag axle shares the free-rolling slot with the semitrailer;
//! [`crate::model::Compiled::prepare`] builds each slot so that its rolling resistance is exactly the sum of its
//! axles'. The loop's speed trace, and so each cell's wheel force, does not depend on how the
//! axles are grouped (a backward simulation), so this pass walks the cycle once more and puts
//! each axle's own shear through its own tyres:
//!
//! ```text
//! F_wheel = ΣF_roll + m_eff·a + F_air + F_grade             (as in the loop)
//! traction (F_wheel ≥ 0):  driven axle  G_i = F_wheel·F_i/F_driven − F_roll,i
//!                          free axle    G_i = −F_roll,i
//! braking:                 every axle   G_i = F_wheel·F_i/F_total − F_roll,i
//! ```
//!
//! — traction shared by static load over the driven axles (a 6x4's inter-axle differential
//! splits torque equally, which with equal loads is the same), braking by static load over all
//! axles as the loop does.

use crate::drive::{AxleTyres, Prepared, Vehicle};
use crate::mission::Cycle;
use crate::units::G;

/// One axle driven through the pass.
#[derive(Debug, Clone, Copy)]
pub struct PassAxle<'a> {
    /// Its tyres (RRC table, wear model, speed terms).
    pub tyres: &'a AxleTyres,
    /// Its static load \[N\].
    pub load_n: f64,
    /// Whether it takes traction.
    pub driven: bool,
}

/// One axle's sums over the run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AxleRun {
    /// Work against its rolling resistance \[J\].
    pub roll_j: f64,
    /// Distance-weighted sum of its RRC \[m\].
    pub rrc_x_m: f64,
    /// Wear of one of its tyres \[mm\].
    pub wear_mm: f64,
    /// Distance-weighted sum of its surface temperature [°C·m].
    pub temp_x_m: f64,
}

/// Walk `cyc` with the loop's position groups `fit` on vehicle `veh` and return, for each of
/// `axles`, its rolling work, RRC, wear and temperature sums (formulas in the module docs).
pub fn run(cyc: &Cycle, veh: &Vehicle, fit: &Prepared, axles: &[PassAxle<'_>]) -> Vec<AxleRun> {
    let (fzf, fzr, fzt) = (veh.front_load_n, veh.rear_load_n, veh.trailer_load_n);
    let total = fzf + fzr + fzt;
    let driven: f64 = axles.iter().filter(|a| a.driven).map(|a| a.load_n).sum();
    let mg = veh.mass_kg * G;
    let mut out = vec![AxleRun::default(); axles.len()];
    for i in 0..cyc.len() {
        let v = cyc.v_mean_mps[i];
        let ds = cyc.ds_m[i];
        let ca = cyc.cos_a[i];
        let kappa = cyc.curvature_per_m[i];
        let roll = |a: &AxleTyres, fz: f64| a.speed_terms.at(v)[0] * fz * ca;
        let mut f_wheel = roll(&fit.front, fzf) + roll(&fit.rear, fzr);
        if let Some(t) = &fit.trailer {
            f_wheel += roll(t, fzt);
        }
        f_wheel += fit.effective_mass_kg * cyc.accel_mps2[i]
            + veh.k_air * cyc.v2_mean[i]
            + mg * cyc.sin_a[i];
        let traction = f_wheel >= 0.0;
        for (a, o) in axles.iter().zip(out.iter_mut()) {
            let [rrc, kf, rise] = a.tyres.speed_terms.at(v);
            let f_roll = rrc * a.load_n * ca;
            let share = match (traction, a.driven) {
                (true, true) => a.load_n / driven,
                (true, false) => 0.0,
                (false, _) => a.load_n / total,
            };
            let g = f_wheel * share - f_roll;
            let (w, temp) = a.tyres.wear.wear_and_temperature(
                v,
                g / f64::from(a.tyres.n_tyres),
                kappa,
                kf,
                rise,
            );
            o.roll_j += f_roll * ds;
            o.rrc_x_m += rrc * ds;
            o.wear_mm += w * ds;
            o.temp_x_m += temp * ds;
        }
    }
    out
}
