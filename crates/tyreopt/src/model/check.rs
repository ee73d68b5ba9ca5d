//! Where a tyre's RRC queries fall on a compiled mission (thesis Table 1 regions), per axle.

use super::compile::Compiled;
use crate::error::Result;
use crate::tyre::TyreSpec;
use crate::tyre::rrc_surrogate::{Region, RrcInputs, RrcSurrogate};
use serde::Serialize;

/// One axle's RRC-region check (see [`Compiled::rrc_check`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxleRrcCheck {
    /// `front` or `rear`.
    pub axle: &'static str,
    /// The surrogate query at standstill (speed 0 km/h; load per tyre, pressure, geometry).
    pub query: RrcInputs,
    /// The worst region over the speeds the drive visits.
    pub worst: Region,
    /// Share of the drive's cells whose query lies outside the extended region [-].
    pub outside_fraction: f64,
    /// Highest cell speed of the drive [km/h].
    pub v_max_kmh: f64,
}

impl Compiled {
    /// Where `tyre`'s RRC queries fall on this mission, per axle (the same tyre on both axles,
    /// at each axle's static load per tyre, at every cell speed of the drive).
    pub fn rrc_check(&self, tyre: &TyreSpec) -> Result<[AxleRrcCheck; 2]> {
        let g = tyre.geometry().map_err(|e| e.prefixed("tyre"))?;
        let v: Vec<f64> = self.cycle.v_mean_mps.iter().map(|v| v * 3.6).collect();
        let v_max_kmh = v.iter().cloned().fold(0.0, f64::max);
        let t = &self.truck;
        let axle = |name: &'static str, load_n: f64, n: u32| {
            let q = |speed_kmh: f64| RrcInputs {
                load_per_tyre_n: load_n / f64::from(n),
                speed_kmh,
                pressure_kpa: tyre.pressure_kpa,
                diameter_mm: g.diameter_mm,
                width_mm: g.width_mm,
                groove_mm: g.groove_mm,
            };
            let regions: Vec<Region> = v.iter().map(|s| RrcSurrogate::region(&q(*s))).collect();
            let worst = if regions.contains(&Region::Outside) {
                Region::Outside
            } else if regions.contains(&Region::Extended) {
                Region::Extended
            } else {
                Region::Inside
            };
            let outside = regions.iter().filter(|r| **r == Region::Outside).count() as f64
                / regions.len().max(1) as f64;
            AxleRrcCheck {
                axle: name,
                query: q(0.0),
                worst,
                outside_fraction: outside,
                v_max_kmh,
            }
        };
        Ok([
            axle("front", self.loads.front_n, t.tyres_front),
            // with a rear group: the drive axle's share of it
            axle(
                "rear",
                self.loads.rear_n * t.rear_group()[0].share,
                t.tyres_rear,
            ),
        ])
    }
}
