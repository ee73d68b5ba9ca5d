//! Prepare a fitment once: per axle the RRC table over speed, the stiffnesses and the wear model.

use super::compile::Compiled;
use super::rrc_memo::RrcKey;
use crate::drive::{AxleSpeedTable, AxleTyres, Prepared};
use crate::error::{Error, Result};
use crate::tyre::rating::ISO28580_C3_SPEED_KMH;
use crate::tyre::rrc::declared_rrc;
use crate::tyre::rrc_surrogate::{OutsidePolicy, Region, RrcInputs, RrcSurrogate};
use crate::tyre::stiffness::{
    cornering_stiffness_unchecked, longitudinal_slip_stiffness_unchecked,
    vertical_stiffness_unchecked,
};
use crate::tyre::temperature::TyreThermalGeometry;
use crate::tyre::wear::{WearModel, WearOperatingPoint};
use crate::tyre::{Fitment, RrcChoice, SpeedTable, Tyre, TyreRrc};

/// Mass of each tyre a truck's curb mass includes when it names none \[kg\]: a 315/70 R22.5
/// (the size table's 62 kg).
pub const DEFAULT_CURB_TYRE_MASS_KG: f64 = 62.0;

/// One axle of a prepared fitment: what the constraints and the report read (the RRC table and
/// the wear model are in the drive loop's [`AxleTyres`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedAxle {
    /// Per-tyre static load \[N\].
    pub load_per_tyre_n: f64,
    /// Number of tyres on the axle.
    pub n_tyres: u32,
    /// RRC model used (`declared` where the anchored model fell back to VECTO's load law).
    pub model: RrcChoice,
    /// New-tyre RRC over life-average RRC at the mean moving speed [-] (1 for `declared`).
    pub new_over_life: f64,
    /// The anchored model fell back to VECTO's load law (the surrogate could not evaluate).
    pub anchored_fallback: bool,
    /// Net cost of one tyre in the mission's currency: (price + fitting − casing value) ·
    /// exchange rate \[currency\].
    pub net_tyre_price: f64,
    /// Share of the RRC table's speed points outside the surrogate's region [-].
    pub outside_fraction: f64,
    /// Longitudinal slip stiffness of one tyre [N per unit slip].
    pub slip_stiffness_n: f64,
    /// Cornering stiffness of the axle (all its tyres) [N/rad].
    pub cornering_stiffness_n_per_rad: f64,
    /// Vertical stiffness of one tyre [N/m].
    pub vertical_stiffness_n_per_m: f64,
}

/// One axle of a truck's rear group with several axles (docs/MULTI-AXLE.md §9): its place and
/// share, its tyres as the constraints read them and as the per-axle pass drives them.
#[derive(Debug, Clone)]
pub struct RearGroupAxle {
    /// Position, tyres, driven, share.
    pub axle: crate::truck::RearAxle,
    /// Its static load \[N\].
    pub load_n: f64,
    /// Its tyres (the fitment's drive tyre) at that load.
    pub prepared: PreparedAxle,
    /// The same as the drive loop's per-axle inputs (for [`super::axle_pass`]).
    pub tyres: AxleTyres,
}

/// A fitment prepared on a compiled (truck, mission): built once by [`Compiled::prepare`], then
/// [`PreparedFitment::evaluate`] runs the drive loop and the constraints on it.
#[derive(Debug, Clone)]
pub struct PreparedFitment<'a> {
    pub(super) compiled: &'a Compiled,
    pub(super) fitment: &'a Fitment,
    /// The vehicle with this fitment's tyre masses (the compiled vehicle ± the difference to
    /// the tyres the curb mass includes).
    pub(super) vehicle: crate::drive::Vehicle,
    /// Static loads with this fitment's tyre masses.
    pub(super) loads: crate::truck::AxleLoads,
    pub(super) front: PreparedAxle,
    pub(super) rear: PreparedAxle,
    pub(super) trailer: Option<PreparedAxle>,
    pub(super) drive: Prepared,
    /// The rear group's axles when it has more than the drive axle (empty for a 4x2). The drive
    /// loop then sees position groups: its rear slot the driven axles, its trailer slot the
    /// non-driven rear axles with the semitrailer's group ([`super::axle_pass`] splits them).
    pub(super) rear_group: Vec<RearGroupAxle>,
    /// The semitrailer's own tyres when the loop's trailer slot also holds a tag axle.
    pub(super) semitrailer_tyres: Option<AxleTyres>,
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

    /// Static loads with this fitment's tyre masses.
    pub fn loads(&self) -> &crate::truck::AxleLoads {
        &self.loads
    }

    /// The steer axle.
    pub fn front(&self) -> &PreparedAxle {
        &self.front
    }

    /// The drive axle.
    pub fn rear(&self) -> &PreparedAxle {
        &self.rear
    }

    /// The semitrailer's axle group (all its tyres), if the truck has one.
    pub fn trailer(&self) -> Option<&PreparedAxle> {
        self.trailer.as_ref()
    }

    /// What the drive loop reads.
    pub fn drive(&self) -> &Prepared {
        &self.drive
    }

    /// The vehicle the drive loop runs (this fitment's masses; with a rear group its rear and
    /// trailer loads are the loop's position groups).
    pub fn vehicle(&self) -> &crate::drive::Vehicle {
        &self.vehicle
    }

    /// The rear group's axles, drive axle first, when there are several (empty for a 4x2).
    pub fn rear_group(&self) -> &[RearGroupAxle] {
        &self.rear_group
    }
}

impl Compiled {
    /// Prepare `fitment` on this compiled (truck, mission): per axle the RRC table over the
    /// speeds the drive visits, slip, cornering and vertical stiffness at the axle's load, and the
    /// wear model with its speed tables. The surrogate RRC tables are remembered per (surrogate,
    /// tyre RRC inputs, load), so preparing a tyre again at the same load skips the surrogate
    /// (bit for bit the same tables).
    pub fn prepare<'a>(&'a self, fitment: &'a Fitment) -> Result<PreparedFitment<'a>> {
        let t = &self.truck;
        let loads = self.loads_with(fitment);
        let mut vehicle = self.vehicle.clone();
        vehicle.mass_kg = loads.mass_kg;
        vehicle.front_load_n = loads.front_n;
        vehicle.rear_load_n = loads.rear_n;
        vehicle.trailer_load_n = loads.trailer_n;
        let (front, af) = self
            .prepare_axle(
                &fitment.front,
                loads.front_n,
                t.tyres_front,
                t.toe_front_deg,
                0.0,
            )
            .map_err(|e| name_axle(e, "tyre.front", &fitment.front))?;
        let (rear, ar) = self
            .prepare_axle(&fitment.rear, loads.rear_n, t.tyres_rear, t.toe_rear(), 0.0)
            .map_err(|e| name_axle(e, "tyre.rear", &fitment.rear))?;
        let (trailer, at) = match &t.semitrailer {
            Some(st) => {
                let tt = fitment.trailer();
                let (p, a) = self
                    .prepare_axle(
                        tt,
                        loads.trailer_n,
                        st.tyres(),
                        st.toe_deg,
                        crate::tyre::wear::group_scrub_m2(
                            st.axles,
                            st.axle_spacing_m,
                            st.axle_group_x_m,
                        ),
                    )
                    .map_err(|e| name_axle(e, "tyre.trailer", tt))?;
                (Some(p), Some(a))
            }
            None => (None, None),
        };
        if t.rear_axles.is_empty() {
            return Ok(PreparedFitment {
                compiled: self,
                fitment,
                drive: Prepared::new(&vehicle, af, ar, at),
                vehicle,
                loads,
                front,
                rear,
                trailer,
                rear_group: Vec::new(),
                semitrailer_tyres: None,
            });
        }
        // A rear group: each axle with the drive tyre at its share of the group's load, and
        // the group's scrub in curves on its own axles and on the steer axle that holds it
        // (docs/MULTI-AXLE.md §9.6): the stiffnesses first, then the axles with their scrub.
        // A lifted axle carries nothing and is left out.
        let axles: Vec<crate::truck::RearAxle> =
            t.rear_group().into_iter().filter(|a| !a.lifted).collect();
        let rear_at = |i: usize, load_n: f64, tyres: u32, scrub_m2: f64| {
            self.prepare_axle(&fitment.rear, load_n, tyres, t.toe_rear(), scrub_m2)
                .map_err(|e| name_axle(e, &format!("tyre.rear (rear axle {i})"), &fitment.rear))
        };
        let mut stiff = Vec::with_capacity(axles.len());
        for (i, a) in axles.iter().enumerate() {
            let (p, _) = rear_at(i, a.share * loads.rear_n, a.tyres, 0.0)?;
            stiff.push((a.x_m, p.cornering_stiffness_n_per_rad));
        }
        let (scrub_f, scrub_r) =
            crate::truck::rear_group::group_scrub_m2(front.cornering_stiffness_n_per_rad, &stiff);
        let (front, af) = self
            .prepare_axle(
                &fitment.front,
                loads.front_n,
                t.tyres_front,
                t.toe_front_deg,
                scrub_f,
            )
            .map_err(|e| name_axle(e, "tyre.front", &fitment.front))?;
        let mut group = Vec::new();
        for (i, (a, scrub)) in axles.into_iter().zip(scrub_r).enumerate() {
            let load_n = a.share * loads.rear_n;
            let (p, d) = rear_at(i, load_n, a.tyres, scrub)?;
            group.push(RearGroupAxle {
                axle: a,
                load_n,
                prepared: p,
                tyres: d,
            });
        }
        let v_max = self.v_table_max_mps;
        let driven: Vec<(&AxleTyres, f64)> = group
            .iter()
            .filter(|g| g.axle.driven)
            .map(|g| (&g.tyres, g.load_n))
            .collect();
        let mut free: Vec<(&AxleTyres, f64)> = group
            .iter()
            .filter(|g| !g.axle.driven)
            .map(|g| (&g.tyres, g.load_n))
            .collect();
        if let Some(st) = &at {
            free.insert(0, (st, loads.trailer_n));
        }
        vehicle.rear_load_n = driven.iter().map(|(_, f)| f).sum();
        vehicle.trailer_load_n = free.iter().map(|(_, f)| f).sum();
        let rear_slot = position_group(&driven, v_max)?;
        let trailer_slot = if free.is_empty() {
            None
        } else {
            Some(position_group(&free, v_max)?)
        };
        let shared = free.len() > 1;
        let semitrailer_tyres = at.filter(|_| shared);
        let rear = group[0].prepared;
        Ok(PreparedFitment {
            compiled: self,
            fitment,
            drive: Prepared::new(&vehicle, af, rear_slot, trailer_slot),
            vehicle,
            loads,
            front,
            rear,
            trailer,
            rear_group: group,
            semitrailer_tyres,
        })
    }

    /// Forget the RRC tables this compiled mission remembers from earlier preparations (see
    /// [`Compiled::prepare`]); the next preparation evaluates the surrogate again. Results do
    /// not change either way: this is for timing the uncached preparation.
    pub fn forget_rrc_tables(&self) {
        self.rrc_memo.clear();
    }

    /// The static loads with `fitment`'s tyres: each tyre's mass difference to the truck's
    /// `curb_tyre_mass_kg` sits at its axle (at the wheel centre's height, its rolling radius).
    pub fn loads_with(&self, fitment: &Fitment) -> crate::truck::AxleLoads {
        let t = &self.truck;
        let m0 = t.curb_tyre_mass_kg.unwrap_or(DEFAULT_CURB_TYRE_MASS_KG);
        let (gf, gr) = (fitment.front.geometry(), fitment.rear.geometry());
        let dm_f = f64::from(t.tyres_front) * (gf.mass_kg - m0);
        let dm_r = f64::from(t.tyres_rear_group()) * (gr.mass_kg - m0);
        let l = self.loads;
        let g = crate::units::G;
        if let Some(tl) = l.trailer {
            // a tractor: its CoG is its own; the semitrailer's tyres sit on its axle group
            let gt = fitment.trailer().geometry();
            let m0_t = t
                .semitrailer
                .as_ref()
                .and_then(|s| s.curb_tyre_mass_kg)
                .unwrap_or(m0);
            let dm_t = f64::from(t.tyres_trailer()) * (gt.mass_kg - m0_t);
            let m1 = l.tractor_mass_kg();
            let m1n = m1 + dm_f + dm_r;
            let mut tl = tl;
            tl.mass_kg += dm_t;
            return crate::truck::AxleLoads {
                mass_kg: l.mass_kg + dm_f + dm_r + dm_t,
                cog_x_m: (m1 * l.cog_x_m + dm_r * t.wheelbase_m) / m1n,
                cog_height_m: (m1 * l.cog_height_m
                    + dm_f * gf.rolling_radius_m
                    + dm_r * gr.rolling_radius_m)
                    / m1n,
                front_n: l.front_n + dm_f * g,
                rear_n: l.rear_n + dm_r * g,
                trailer_n: l.trailer_n + dm_t * g,
                trailer: Some(tl),
            };
        }
        let m = l.mass_kg + dm_f + dm_r;
        crate::truck::AxleLoads {
            mass_kg: m,
            cog_x_m: (l.mass_kg * l.cog_x_m + dm_r * t.wheelbase_m) / m,
            cog_height_m: (l.mass_kg * l.cog_height_m
                + dm_f * gf.rolling_radius_m
                + dm_r * gr.rolling_radius_m)
                / m,
            front_n: l.front_n + dm_f * g,
            rear_n: l.rear_n + dm_r * g,
            trailer_n: 0.0,
            trailer: None,
        }
    }

    /// One axle's tyres at a static axle load [N].
    fn prepare_axle(
        &self,
        tyre: &Tyre,
        axle_load_n: f64,
        n_tyres: u32,
        toe_deg: f64,
        group_scrub_m2: f64,
    ) -> Result<(PreparedAxle, AxleTyres)> {
        let g = tyre.geometry();
        let load = axle_load_n / f64::from(n_tyres);
        let rate = self.mission.economics.rate_from(tyre.currency.as_deref())?;
        let net_tyre_price = (tyre.price + tyre.fitting_cost - tyre.casing_value) * rate;
        let v_max = self.v_table_max_mps;
        let (rrc, model, new_over_life, fallback) = self.rrc_table(tyre, load)?;
        // The tyre's constants were checked when it was loaded (`Tyre::new`) and the axle
        // loads when the mission was compiled; only the per-tyre load is checked here.
        if !(load.is_finite() && load > 0.0) {
            return Err(Error::invalid(
                "load_n",
                format!("the per-tyre load must be > 0 N, got {load}"),
            ));
        }
        if !(0.0..=25.0).contains(&group_scrub_m2) {
            return Err(Error::invalid(
                "group_scrub_m2",
                format!("must be between 0 and 25 m², got {group_scrub_m2}"),
            ));
        }
        let cx =
            longitudinal_slip_stiffness_unchecked(load, tyre.pressure_kpa, &tyre.slip_stiffness);
        let ca =
            cornering_stiffness_unchecked(load, tyre.pressure_kpa, g.width_mm, &tyre.cornering);
        let kz = vertical_stiffness_unchecked(
            tyre.pressure_kpa,
            g.width_mm,
            g.diameter_mm,
            &tyre.vertical_stiffness,
        );
        let geom = TyreThermalGeometry::from_tyre_dimensions_unchecked(
            g.diameter_mm,
            g.width_mm,
            g.rim_diameter_in,
        );
        // The groove term uses the mean depth over the tyre's life, (new + minimum)/2, since
        // wear is reported as a life-average rate.
        let wear = WearModel::new_unchecked(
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
                group_scrub_m2,
            },
        );
        let speed_terms = AxleSpeedTable::new(&rrc, &wear, v_max);
        let n = f64::from(n_tyres);
        let axle = PreparedAxle {
            load_per_tyre_n: load,
            n_tyres,
            model,
            new_over_life,
            anchored_fallback: fallback,
            net_tyre_price,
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

impl Compiled {
    /// The RRC table over speed of `tyre` at per-tyre load `load` \[N\], the model actually used,
    /// the new-over-life-average RRC ratio, and whether the anchored model fell back.
    fn rrc_table(&self, tyre: &Tyre, load: f64) -> Result<(SpeedTable, RrcChoice, f64, bool)> {
        let g = tyre.geometry();
        let common = [
            load,
            tyre.pressure_kpa,
            g.diameter_mm,
            g.width_mm,
            g.groove_mm,
            g.new_groove_mm,
        ];
        let key = |surrogate: &std::sync::Arc<RrcSurrogate>, kind, policy, extra: [f64; 3]| {
            let mut bits = [0u64; 9];
            for (b, x) in bits.iter_mut().zip(common.iter().chain(extra.iter())) {
                *b = x.to_bits();
            }
            RrcKey {
                surrogate: surrogate.clone(),
                kind,
                policy,
                bits,
            }
        };
        match tyre.rrc() {
            TyreRrc::Declared { .. } => self.rrc_table_computed(tyre, load),
            TyreRrc::Surrogate { surrogate, policy } => self
                .rrc_memo
                .get_or_compute(key(surrogate, 0, *policy, [0.0; 3]), || {
                    self.rrc_table_computed(tyre, load)
                }),
            TyreRrc::Anchored {
                surrogate,
                rrc_iso,
                fz_iso_n,
                test_pressure_kpa,
            } => self.rrc_memo.get_or_compute(
                key(
                    surrogate,
                    1,
                    OutsidePolicy::Error,
                    [*rrc_iso, *fz_iso_n, *test_pressure_kpa],
                ),
                || self.rrc_table_computed(tyre, load),
            ),
        }
    }

    /// [`Compiled::rrc_table`] without the memo.
    fn rrc_table_computed(
        &self,
        tyre: &Tyre,
        load: f64,
    ) -> Result<(SpeedTable, RrcChoice, f64, bool)> {
        let g = tyre.geometry();
        let v_max = self.v_table_max_mps;
        let at = |groove_mm: f64| RrcInputs {
            load_per_tyre_n: load,
            speed_kmh: 0.0,
            pressure_kpa: tyre.pressure_kpa,
            diameter_mm: g.diameter_mm,
            width_mm: g.width_mm,
            groove_mm,
        };
        let v_ref_kmh = [self.mean_moving_speed_mps * 3.6];
        // New over life-average groove, at the mean moving speed (1 when the surrogate cannot
        // evaluate there).
        let ratio = |s: &RrcSurrogate, policy| -> f64 {
            let new = s.eval_speeds(&at(g.new_groove_mm), &v_ref_kmh, policy);
            let life = s.eval_speeds(&at(g.groove_mm), &v_ref_kmh, policy);
            match (new, life) {
                (Ok(n), Ok(l)) if l[0].rrc > 0.0 => n[0].rrc / l[0].rrc,
                _ => 1.0,
            }
        };
        let table = |s: &RrcSurrogate, policy, scale: f64| {
            SpeedTable::from_batch(v_max, |speeds| {
                let kmh: Vec<f64> = speeds.iter().map(|v| v * 3.6).collect();
                Ok(s.eval_speeds(&at(g.groove_mm), &kmh, policy)?
                    .into_iter()
                    .map(|e| (scale * e.rrc, e.region == Region::Outside))
                    .collect())
            })
        };
        Ok(match tyre.rrc() {
            TyreRrc::Declared { rrc_iso, fz_iso_n } => (
                SpeedTable::constant(declared_rrc(*rrc_iso, *fz_iso_n, load)),
                RrcChoice::Declared,
                1.0,
                false,
            ),
            TyreRrc::Surrogate { surrogate, policy } => (
                table(surrogate, *policy, 1.0)?,
                RrcChoice::Surrogate,
                ratio(surrogate, *policy),
                false,
            ),
            TyreRrc::Anchored {
                surrogate,
                rrc_iso,
                fz_iso_n,
                test_pressure_kpa,
            } => {
                let test = RrcInputs {
                    load_per_tyre_n: *fz_iso_n,
                    speed_kmh: ISO28580_C3_SPEED_KMH,
                    pressure_kpa: *test_pressure_kpa,
                    diameter_mm: g.diameter_mm,
                    width_mm: g.width_mm,
                    groove_mm: g.new_groove_mm,
                };
                let s_test = surrogate
                    .eval(&test, OutsidePolicy::Error)
                    .ok()
                    .filter(|e| e.region != Region::Outside && e.rrc > 0.0);
                let anchored = s_test.and_then(|t| {
                    table(surrogate, OutsidePolicy::Error, rrc_iso / t.rrc)
                        .ok()
                        .filter(|tab| tab.outside_fraction_points == 0.0)
                });
                match anchored {
                    Some(tab) => (
                        tab,
                        RrcChoice::Anchored,
                        ratio(surrogate, OutsidePolicy::Error),
                        false,
                    ),
                    None => (
                        SpeedTable::constant(declared_rrc(*rrc_iso, *fz_iso_n, load)),
                        RrcChoice::Declared,
                        1.0,
                        true,
                    ),
                }
            }
        })
    }
}

/// Several axles as one position group of the drive loop: the group's RRC over speed is the
/// load-weighted mean, Σ RRC_i·F_i / Σ F_i (so the loop's rolling resistance RRC·ΣF is the sum
/// of the axles' exactly), its tyres and slip stiffness add up, its rotating inertia is the
/// axles' (I/r² summed), and its wear model is the first axle's (the per-axle wear comes from
/// [`super::axle_pass`]). One axle is returned as it is.
fn position_group(axles: &[(&AxleTyres, f64)], v_max_mps: f64) -> Result<AxleTyres> {
    let (first, _) = axles[0];
    if axles.len() == 1 {
        return Ok(first.clone());
    }
    let total: f64 = axles.iter().map(|(_, f)| f).sum();
    let rrc = SpeedTable::from_batch(v_max_mps, |speeds| {
        Ok(speeds
            .iter()
            .map(|v| {
                let r = axles.iter().map(|(a, f)| a.rrc.at(*v) * f).sum::<f64>() / total;
                (r, false)
            })
            .collect())
    })?;
    let n_tyres: u32 = axles.iter().map(|(a, _)| a.n_tyres).sum();
    let rot: f64 = axles
        .iter()
        .map(|(a, _)| f64::from(a.n_tyres) * a.inertia_kg_m2 / (a.radius_m * a.radius_m))
        .sum();
    let r = first.radius_m;
    let speed_terms = AxleSpeedTable::new(&rrc, &first.wear, v_max_mps);
    Ok(AxleTyres {
        rrc,
        n_tyres,
        radius_m: r,
        slip_stiffness_n: axles.iter().map(|(a, _)| a.slip_stiffness_n).sum(),
        inertia_kg_m2: rot * r * r / f64::from(n_tyres),
        wear: first.wear,
        speed_terms,
    })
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
