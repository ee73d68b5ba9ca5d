//! Prepare a fitment once: per axle the RRC table over speed, the stiffnesses and the wear model.

use super::compile::Compiled;
use crate::drive::{AxleSpeedTable, AxleTyres, Prepared};
use crate::error::{Error, Result};
use crate::tyre::rrc::declared_rrc;
use crate::tyre::rrc_surrogate::{Region, RrcInputs};
use crate::tyre::stiffness::{
    cornering_stiffness_n_per_rad, longitudinal_slip_stiffness_n, vertical_stiffness_n_per_m,
};
use crate::tyre::temperature::TyreThermalGeometry;
use crate::tyre::wear::{WearModel, WearOperatingPoint};
use crate::tyre::{Fitment, RrcChoice, SpeedTable, Tyre, TyreRrc};

/// One axle of a prepared fitment: what the constraints and the report read (the RRC table and
/// the wear model are in the drive loop's [`AxleTyres`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedAxle {
    /// Per-tyre static load \[N\].
    pub load_per_tyre_n: f64,
    /// Number of tyres on the axle.
    pub n_tyres: u32,
    /// RRC model used.
    pub model: RrcChoice,
    /// Share of the RRC table's speed points outside the surrogate's region [-].
    pub outside_fraction: f64,
    /// Longitudinal slip stiffness of one tyre [N per unit slip].
    pub slip_stiffness_n: f64,
    /// Cornering stiffness of the axle (all its tyres) [N/rad].
    pub cornering_stiffness_n_per_rad: f64,
    /// Vertical stiffness of one tyre [N/m].
    pub vertical_stiffness_n_per_m: f64,
}

/// A fitment prepared on a compiled (truck, mission): built once by [`Compiled::prepare`], then
/// [`PreparedFitment::evaluate`] runs the drive loop and the constraints on it.
#[derive(Debug, Clone)]
pub struct PreparedFitment<'a> {
    pub(super) compiled: &'a Compiled,
    pub(super) fitment: &'a Fitment,
    pub(super) front: PreparedAxle,
    pub(super) rear: PreparedAxle,
    pub(super) drive: Prepared,
}

impl<'a> PreparedFitment<'a> {
    /// The compiled (truck, mission).
    pub fn compiled(&self) -> &'a Compiled {
        self.compiled
    }

    /// The fitment.
    pub fn fitment(&self) -> &'a Fitment {
        self.fitment
    }

    /// The steer axle.
    pub fn front(&self) -> &PreparedAxle {
        &self.front
    }

    /// The drive axle.
    pub fn rear(&self) -> &PreparedAxle {
        &self.rear
    }

    /// What the drive loop reads.
    pub fn drive(&self) -> &Prepared {
        &self.drive
    }
}

impl Compiled {
    /// Prepare `fitment` on this compiled (truck, mission): per axle the RRC table over the
    /// speeds the drive visits, slip, cornering and vertical stiffness at the axle's load, and the
    /// wear model with its speed tables.
    pub fn prepare<'a>(&'a self, fitment: &'a Fitment) -> Result<PreparedFitment<'a>> {
        let t = &self.truck;
        let (front, af) = self
            .prepare_axle(
                &fitment.front,
                self.loads.front_n,
                t.tyres_front,
                t.toe_front_deg,
            )
            .map_err(|e| name_axle(e, "tyre.front", &fitment.front))?;
        let (rear, ar) = self
            .prepare_axle(&fitment.rear, self.loads.rear_n, t.tyres_rear, t.toe_rear())
            .map_err(|e| name_axle(e, "tyre.rear", &fitment.rear))?;
        Ok(PreparedFitment {
            compiled: self,
            fitment,
            front,
            rear,
            drive: Prepared::new(&self.vehicle, af, ar),
        })
    }

    /// One axle's tyres at a static axle load [N].
    fn prepare_axle(
        &self,
        tyre: &Tyre,
        axle_load_n: f64,
        n_tyres: u32,
        toe_deg: f64,
    ) -> Result<(PreparedAxle, AxleTyres)> {
        let g = tyre.geometry();
        let load = axle_load_n / f64::from(n_tyres);
        let v_max = self.v_table_max_mps;
        let rrc = match tyre.rrc() {
            TyreRrc::Declared { rrc_iso, fz_iso_n } => {
                SpeedTable::constant(declared_rrc(*rrc_iso, *fz_iso_n, load))
            }
            TyreRrc::Surrogate { surrogate, policy } => SpeedTable::from_batch(v_max, |speeds| {
                let kmh: Vec<f64> = speeds.iter().map(|v| v * 3.6).collect();
                let q = RrcInputs {
                    load_per_tyre_n: load,
                    speed_kmh: 0.0,
                    pressure_kpa: tyre.pressure_kpa,
                    diameter_mm: g.diameter_mm,
                    width_mm: g.width_mm,
                    groove_mm: g.groove_mm,
                };
                Ok(surrogate
                    .eval_speeds(&q, &kmh, *policy)?
                    .into_iter()
                    .map(|e| (e.rrc, e.region == Region::Outside))
                    .collect())
            })?,
        };
        let cx = longitudinal_slip_stiffness_n(load, tyre.pressure_kpa, &tyre.slip_stiffness)?;
        let ca =
            cornering_stiffness_n_per_rad(load, tyre.pressure_kpa, g.width_mm, &tyre.cornering)?;
        let kz = vertical_stiffness_n_per_m(
            tyre.pressure_kpa,
            g.width_mm,
            g.diameter_mm,
            &tyre.vertical_stiffness,
        )?;
        let geom = TyreThermalGeometry::from_tyre_dimensions(
            g.diameter_mm,
            g.width_mm,
            g.rim_diameter_in,
        )?;
        // The groove term uses the mean depth over the tyre's life, (new + minimum)/2, since
        // wear is reported as a life-average rate.
        let wear = WearModel::new(
            &tyre.wear,
            &tyre.temperature,
            &geom,
            &WearOperatingPoint {
                load_n: load,
                pressure_kpa: tyre.pressure_kpa,
                groove_depth_mm: 0.5 * (tyre.tread_depth_mm + tyre.min_tread_depth_mm),
                c_x_n_per_slip: cx,
                c_alpha_n_per_rad: ca,
                toe_deg,
                ambient_c: self.mission.ambient_temp_c,
            },
        )?;
        let speed_terms = AxleSpeedTable::new(&rrc, &wear, v_max);
        let n = f64::from(n_tyres);
        let axle = PreparedAxle {
            load_per_tyre_n: load,
            n_tyres,
            model: tyre.rrc().model(),
            outside_fraction: rrc.outside_fraction_points,
            slip_stiffness_n: cx,
            cornering_stiffness_n_per_rad: n * ca,
            vertical_stiffness_n_per_m: kz,
        };
        let drive = AxleTyres {
            rrc,
            n_tyres,
            radius_m: g.rolling_radius_m,
            slip_stiffness_n: cx * n,
            inertia_kg_m2: g.inertia_kg_m2,
            wear,
            speed_terms,
        };
        Ok((axle, drive))
    }
}

/// Name the axle and tyre in an error from preparing it (error path only).
fn name_axle(e: Error, field: &str, tyre: &Tyre) -> Error {
    match e {
        Error::OutOfRange { what, message } => Error::OutOfRange {
            what: format!("{what} for {field} {:?}", tyre.name),
            message,
        },
        e => e.prefixed(field),
    }
}
