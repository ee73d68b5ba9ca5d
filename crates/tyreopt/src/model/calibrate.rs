//! Calibrate the wear constant so a tyre reaches a known life on a compiled mission.

use super::compile::Compiled;
use crate::error::Result;
use crate::tyre::{Fitment, Tyre};

/// Which axle a calibration refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axle {
    /// Steer axle.
    Front,
    /// Drive axle.
    Rear,
}

/// Result of [`Compiled::calibrate_wear`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WearCalibration {
    /// Axle whose life was the target.
    pub axle: Axle,
    /// Wear constant before [nm/J].
    pub k_before_nm_per_j: f64,
    /// Life before \[km\].
    pub life_before_km: f64,
    /// Calibrated wear constant [nm/J].
    pub k_nm_per_j: f64,
    /// Life with the calibrated constant, re-evaluated \[km\].
    pub life_km: f64,
    /// Target life \[km\].
    pub target_life_km: f64,
}

impl Compiled {
    /// Set the wear constant K of `axle`'s tyre so that it reaches `target_life_km` on this
    /// mission. Wear is linear in K (nothing feeds back into slip or temperature), so one
    /// evaluation and a ratio are exact; the result is re-evaluated to confirm it. The same K is
    /// applied to both axles' tyres when they are the same model.
    pub fn calibrate_wear(
        &self,
        fit: &Fitment,
        axle: Axle,
        target_life_km: f64,
    ) -> Result<(Fitment, WearCalibration)> {
        crate::error::check_positive("target_life_km", target_life_km)?;
        let r0 = self.evaluate(fit)?;
        let (tyre, life0) = match axle {
            Axle::Front => (&fit.front, r0.wear.front_life_km),
            Axle::Rear => (&fit.rear, r0.wear.rear_life_km),
        };
        if !life0.is_finite() {
            return Err(crate::Error::invalid(
                "wear",
                "the tyre does not wear on this mission (zero slip); nothing to calibrate",
            ));
        }
        let k0 = tyre.wear.wear_constant_k_nm_per_j;
        let k = crate::tyre::wear::calibrate_wear_constant(k0, life0, target_life_km)?;
        let mut out = fit.clone();
        let same = fit.front.name == fit.rear.name;
        let with_k = |t: &Tyre| -> Result<Tyre> {
            let mut spec = t.spec().clone();
            spec.wear.wear_constant_k_nm_per_j = k;
            t.with_spec(spec)
        };
        if axle == Axle::Front || same {
            out.front = with_k(&fit.front)?;
        }
        if axle == Axle::Rear || same {
            out.rear = with_k(&fit.rear)?;
        }
        let r1 = self.evaluate(&out)?;
        let life = match axle {
            Axle::Front => r1.wear.front_life_km,
            Axle::Rear => r1.wear.rear_life_km,
        };
        Ok((
            out,
            WearCalibration {
                axle,
                k_before_nm_per_j: k0,
                life_before_km: life0,
                k_nm_per_j: k,
                life_km: life,
                target_life_km,
            },
        ))
    }
}
