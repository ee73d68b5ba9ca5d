//! Run a prepared fitment: the drive loop, the constraints, the cost, and the [`Report`] built
//! from their result types.

use super::axle_pass::{AxleRun, PassAxle};
use super::prepare::PreparedFitment;
use crate::drive::{DriveResult, EngineMode, Recorder, simulate};
use crate::error::Result;
use crate::report::*;
use crate::tyre::{Fitment, Tyre};
use crate::units::{G, j_to_kwh};

impl PreparedFitment<'_> {
    /// Evaluate: drive the compiled trace, check the constraints, cost it.
    pub fn evaluate(&self) -> Result<Report> {
        self.evaluate_with(&mut ())
    }

    /// Evaluate and record the per-step trace.
    pub fn evaluate_with<R: Recorder>(&self, rec: &mut R) -> Result<Report> {
        let c = self.compiled;
        let table = match c.engine_mode {
            EngineMode::Tabulated => c.tables.optimal.as_ref(),
            EngineMode::Direct => None,
        };
        let d = simulate(
            &c.cycle,
            &self.vehicle,
            &c.tables.driveline,
            table,
            c.tables.amt.as_ref(),
            &self.drive,
            rec,
        );
        let (d, extra) = self.split_rear_group(d);
        self.report(&d, &extra)
            .and_then(super::feasibility::finite_report)
    }

    /// With a rear group of several axles: the per-axle pass ([`super::axle_pass`]) over the
    /// rear group (and the semitrailer when a tag axle shares its slot). Returns the loop's
    /// result with `rear` the drive axle's (its rolling work the whole rear group's, as
    /// `energy_kwh.roll_drive` reports it) and `trailer` the semitrailer's own, and the further
    /// rear axles' runs. A 4x2 returns the loop's result unchanged.
    fn split_rear_group(&self, d: DriveResult) -> (DriveResult, Vec<AxleRun>) {
        if self.rear_group.is_empty() {
            return (d, Vec::new());
        }
        let c = self.compiled;
        let mut axles: Vec<PassAxle<'_>> = self
            .rear_group
            .iter()
            .map(|g| PassAxle {
                tyres: &g.tyres,
                load_n: g.load_n,
                driven: g.axle.driven,
            })
            .collect();
        if let Some(st) = &self.semitrailer_tyres {
            axles.push(PassAxle {
                tyres: st,
                load_n: self.loads.trailer_n,
                driven: false,
            });
        }
        let mut runs = super::axle_pass::run(&c.cycle, &self.vehicle, &self.drive, &axles);
        let st_run = match self.semitrailer_tyres {
            Some(_) => runs.pop(),
            None => None,
        };
        let mut out = d.clone();
        let roll_trailer = match (st_run, &self.trailer) {
            (Some(r), _) => r.roll_j,
            (None, Some(_)) => d.roll_trailer_j,
            (None, None) => 0.0,
        };
        if let Some(r) = st_run {
            out.rrc_trailer_x_m = r.rrc_x_m;
            out.wear_trailer_mm = r.wear_mm;
            out.temp_trailer_x_m = r.temp_x_m;
        } else if self.trailer.is_none() {
            out.rrc_trailer_x_m = 0.0;
            out.wear_trailer_mm = 0.0;
            out.temp_trailer_x_m = 0.0;
            out.wear_trailer_sources = Default::default();
        }
        out.roll_trailer_j = roll_trailer;
        out.roll_rear_j = d.roll_rear_j + d.roll_trailer_j - roll_trailer;
        let main = runs.remove(0);
        out.rrc_rear_x_m = main.rrc_x_m;
        out.wear_rear_mm = main.wear_mm;
        out.temp_rear_x_m = main.temp_x_m;
        (out, runs)
    }

    fn report(&self, d: &DriveResult, extra: &[AxleRun]) -> Result<Report> {
        let c = self.compiled;
        let fit = self.fitment;
        let m = &c.mission;
        let e = &m.economics;
        let km = d.distance_m / 1000.0;
        let litres = d.fuel_g / 1000.0 / e.fuel_density_kg_per_l;
        let l100 = litres / km * 100.0;
        let mut warnings = Vec::new();
        if d.full_load_exceeded_steps > 0 && m.constant_speed_kmh.is_some() {
            warnings.push(format!(
                "constant speed: the demand exceeds the engine's full load on {} steps (up to {:.1} % of full load; climbs the truck could not take at this speed); fuel there is read at the map's edge",
                d.full_load_exceeded_steps,
                d.max_torque_fraction * 100.0
            ));
        } else if d.full_load_exceeded_steps > 0 {
            warnings.push(format!(
                "engine torque above full load on {} steps (up to {:.1} % of full load): raise mission.driver.traction_margin_pct",
                d.full_load_exceeded_steps,
                d.max_torque_fraction * 100.0
            ));
        }
        let outside = 0.5 * (self.front.outside_fraction + self.rear.outside_fraction);
        if outside > 0.0 {
            warnings.push(format!(
                "rrc surrogate clamped outside its validity region on {:.1} % of the table points",
                outside * 100.0
            ));
        }
        let constraints = super::assemble::constraints(self)?;
        let wear_f = d.wear_front_mm / d.distance_m * 1e5;
        let wear_r = d.wear_rear_mm / d.distance_m * 1e5;
        let mut cb = crate::cost::breakdown(
            e,
            l100,
            &axle_cost(
                &fit.front,
                self.front.net_tyre_price,
                wear_f,
                c.truck.tyres_front,
            ),
            &axle_cost(
                &fit.rear,
                self.rear.net_tyre_price,
                wear_r,
                c.truck.tyres_rear,
            ),
            m.payload_kg / 1000.0,
        );
        let front_cost = axle_cost(
            &fit.front,
            self.front.net_tyre_price,
            wear_f,
            c.truck.tyres_front,
        );
        let extra_cost: Vec<f64> = self
            .rear_group
            .iter()
            .skip(1)
            .zip(extra)
            .map(|(g, r)| {
                crate::cost::add_rear_axle(
                    &mut cb,
                    e,
                    &front_cost,
                    &axle_cost(
                        &fit.rear,
                        g.prepared.net_tyre_price,
                        r.wear_mm / d.distance_m * 1e5,
                        g.axle.tyres,
                    ),
                    m.payload_kg / 1000.0,
                )
            })
            .collect();
        let wear_t = d.wear_trailer_mm / d.distance_m * 1e5;
        if let Some(a) = &self.trailer {
            crate::cost::add_trailer(
                &mut cb,
                e,
                &axle_cost(
                    &fit.front,
                    self.front.net_tyre_price,
                    wear_f,
                    c.truck.tyres_front,
                ),
                &axle_cost(fit.trailer(), a.net_tyre_price, wear_t, a.n_tyres),
                m.payload_kg / 1000.0,
            );
        }
        let axles = self.axle_reports(d, &cb, extra, &extra_cost);
        let feasible = constraints.limits.ok
            && constraints.startability.ok
            && constraints.handling.ok
            && constraints.ride.ok;
        let violations = if feasible {
            Vec::new()
        } else {
            violations(&constraints)
        };
        for (i, _) in c
            .truck
            .rear_axles
            .iter()
            .enumerate()
            .filter(|(_, a)| a.lifted)
        {
            warnings.push(format!(
                "truck.rear_axles[{i}] runs lifted: it carries no load, and its tyres neither roll nor wear (not in axles[])"
            ));
        }
        for (axle, a) in [("front", &self.front), ("rear", &self.rear)]
            .into_iter()
            .chain(self.trailer.as_ref().map(|a| ("trailer", a)))
        {
            if a.anchored_fallback {
                warnings.push(format!(
                    "{axle} tyre: the RRC surrogate cannot evaluate it, so its label RRC is carried to the load by VECTO's load law (declared model)"
                ));
            }
        }
        Ok(Report {
            subject: subject(self, fit),
            distance_km: km,
            duration_s: d.drive_time_s + d.standstill_s,
            mean_speed_kmh: km / ((d.drive_time_s + d.standstill_s) / 3600.0),
            fuel: Fuel {
                l_per_100km: l100,
                litres,
                kg: d.fuel_g / 1000.0,
                bsfc_g_per_kwh: d.fuel_g / j_to_kwh(d.engine_positive_j).max(1e-12),
            },
            energy_kwh: EnergyKwh {
                roll_steer: j_to_kwh(d.roll_front_j),
                roll_drive: j_to_kwh(d.roll_rear_j),
                roll_trailer: j_to_kwh(d.roll_trailer_j),
                air: j_to_kwh(d.air_j),
                grade: j_to_kwh(d.grade_j),
                inertia: j_to_kwh(d.inertia_j),
                brake: j_to_kwh(d.brake_j),
                engine_drag: j_to_kwh(d.engine_drag_j),
                driveline_loss: j_to_kwh(d.driveline_loss_j),
                retarder: j_to_kwh(d.retarder_j),
                tyre_slip: j_to_kwh(d.tyre_slip_j),
                aux: j_to_kwh(d.aux_j),
                aux_motored: j_to_kwh(d.aux_motored_j),
                engine_positive: j_to_kwh(d.engine_positive_j),
            },
            rrc: RrcSummary {
                model: RrcModels {
                    front: self.front.model,
                    rear: self.rear.model,
                },
                front_mean: d.rrc_front_x_m / d.distance_m,
                rear_mean: d.rrc_rear_x_m / d.distance_m,
                front_mean_new: d.rrc_front_x_m / d.distance_m * self.front.new_over_life,
                rear_mean_new: d.rrc_rear_x_m / d.distance_m * self.rear.new_over_life,
                outside_validity_fraction: outside,
            },
            wear: Wear {
                front_mm_per_100km: wear_f,
                rear_mm_per_100km: wear_r,
                front_life_km: life_km(&fit.front, wear_f),
                rear_life_km: life_km(&fit.rear, wear_r),
                front_surface_temp_c: d.temp_front_x_m / d.distance_m,
                rear_surface_temp_c: d.temp_rear_x_m / d.distance_m,
                front_sources: WearShares::of(&d.wear_front_sources),
                rear_sources: WearShares::of(&d.wear_rear_sources),
                lateral_source: c.lateral_source.clone(),
                by_position: crate::report::PositionWear::worst_of(&axles),
            },
            cost: Cost {
                currency: e.currency.clone(),
                mode: e.mode,
                fuel_price_per_l: e.fuel_price_per_l,
                annual_km: e.annual_km,
                per_year: e.annual_km.map(|km| PerYear {
                    fuel: cb.fuel_per_100km * km / 100.0,
                    tyre: cb.tyre_per_100km * km / 100.0,
                    total: cb.total_per_100km * km / 100.0,
                    fuel_l: l100 * km / 100.0,
                }),
                breakdown: cb,
            },
            co2: Co2 {
                kg_per_100km: crate::cost::co2_kg_per_100km(e, l100),
            },
            feasible,
            violations,
            constraints,
            gear_shifts: d.gear_shifts,
            traction_interruption: d.interrupts_traction.then_some(
                crate::report::TractionInterruption {
                    shifts: d.clutch_openings,
                    clutch_open_s: d.clutch_open_s,
                    delay_s: d.interruption_delay_s,
                },
            ),
            axles,
            warnings,
        })
    }
}

impl PreparedFitment<'_> {
    /// The report's `axles[]`: steer, drive and (with a semitrailer) trailer groups.
    fn axle_reports(
        &self,
        d: &DriveResult,
        cb: &crate::cost::CostBreakdown,
        extra: &[AxleRun],
        extra_cost: &[f64],
    ) -> Vec<AxleReport> {
        let c = self.compiled;
        let fit = self.fitment;
        let tractor = if c.truck.is_tractor() {
            "tractor"
        } else {
            "rigid"
        };
        let x = d.distance_m;
        let group = |position: &str,
                     unit: &str,
                     axles: u32,
                     a: &super::prepare::PreparedAxle,
                     t: &Tyre,
                     rrc_x: f64,
                     wear_mm: f64,
                     temp_x: f64,
                     cost: f64| {
            let wear = wear_mm / x * 1e5;
            AxleReport {
                position: position.into(),
                unit: unit.into(),
                axles,
                tyres: a.n_tyres,
                load_kg: a.load_per_tyre_n * f64::from(a.n_tyres) / G,
                load_per_tyre_kg: a.load_per_tyre_n / G,
                tyre: t.name.clone(),
                rrc_model: a.model,
                rrc_mean: rrc_x / x,
                wear_mm_per_100km: wear,
                life_km: life_km(t, wear),
                surface_temp_c: temp_x / x,
                tyre_cost_per_100km: cost,
            }
        };
        let mut v = vec![
            group(
                "steer",
                tractor,
                1,
                &self.front,
                &fit.front,
                d.rrc_front_x_m,
                d.wear_front_mm,
                d.temp_front_x_m,
                cb.tyre_front_per_100km,
            ),
            group(
                "drive",
                tractor,
                1,
                &self.rear,
                &fit.rear,
                d.rrc_rear_x_m,
                d.wear_rear_mm,
                d.temp_rear_x_m,
                cb.tyre_rear_per_100km - extra_cost.iter().sum::<f64>(),
            ),
        ];
        // further rear axles: a tag axle (`tag`) or a second drive axle (`drive`)
        for ((g, r), cost) in self.rear_group.iter().skip(1).zip(extra).zip(extra_cost) {
            v.push(group(
                g.axle.position(),
                tractor,
                1,
                &g.prepared,
                &fit.rear,
                r.rrc_x_m,
                r.wear_mm,
                r.temp_x_m,
                *cost,
            ));
        }
        if let (Some(a), Some(st)) = (&self.trailer, &c.truck.semitrailer) {
            v.push(group(
                "trailer",
                st.unit(),
                st.axles,
                a,
                fit.trailer(),
                d.rrc_trailer_x_m,
                d.wear_trailer_mm,
                d.temp_trailer_x_m,
                cb.tyre_trailer_per_100km,
            ));
        }
        v
    }
}

fn subject(p: &PreparedFitment<'_>, fit: &Fitment) -> Subject {
    let c = p.compiled;
    let m = &c.mission;
    Subject {
        tyre: fit.name(),
        tyre_front: fit.front.name.clone(),
        tyre_rear: fit.rear.name.clone(),
        truck: c.truck.name.clone(),
        mission: m.name.clone(),
        road: c.cycle.name.clone(),
        payload_kg: m.payload_kg,
        load_type: m.load_type,
        mass_kg: p.loads.mass_kg,
        front_axle_kg: p.loads.front_n / G,
        rear_axle_kg: p.loads.rear_n / G,
        tread_depth_mm: fit.front.tread_depth_mm,
        tyre_data: TyrePair {
            front: tyre_data(&fit.front, p.front.model),
            rear: tyre_data(&fit.rear, p.rear.model),
        },
        tyre_price: fit.front.price,
    }
}

/// Life to the minimum depth [km] at a wear rate [mm/100 km]; infinite without wear.
fn life_km(t: &Tyre, wear_mm_per_100km: f64) -> f64 {
    crate::tyre::wear::tyre_life_km(t.tread_depth_mm, t.min_tread_depth_mm, wear_mm_per_100km)
        .ok()
        .flatten()
        .unwrap_or(f64::INFINITY)
}

fn axle_cost(
    t: &Tyre,
    net_price: f64,
    wear_mm_per_100km: f64,
    n: u32,
) -> crate::cost::AxleTyreCost {
    crate::cost::AxleTyreCost {
        wear_mm_per_100km,
        tyre_price: net_price,
        tyre_count: n,
        new_tread_depth_mm: t.tread_depth_mm,
        min_tread_depth_mm: t.min_tread_depth_mm,
    }
}

impl crate::model::Compiled {
    /// Prepare and evaluate a fitment (the convenience of [`Compiled::prepare`] +
    /// [`PreparedFitment::evaluate`]).
    ///
    /// [`Compiled::prepare`]: crate::model::Compiled::prepare
    pub fn evaluate(&self, fit: &Fitment) -> Result<Report> {
        self.prepare(fit)?.evaluate()
    }

    /// Prepare, evaluate and record the per-step trace.
    pub fn evaluate_with<R: Recorder>(&self, fit: &Fitment, rec: &mut R) -> Result<Report> {
        self.prepare(fit)?.evaluate_with(rec)
    }
}

/// The violated limits and constraints as short phrases (error path: only when infeasible).
fn violations(c: &Constraints) -> Vec<String> {
    let mut v = c.limits.violations();
    if !c.startability.ok {
        v.push(format!(
            "startability {:.1} % < required {:.1} %",
            c.startability.max_grade_pct, c.startability.required_grade_pct
        ));
    }
    if !c.handling.ok {
        v.push(format!(
            "understeer {:.2} deg/g outside {}–{} deg/g",
            c.handling.k_us_deg_per_g, c.handling.min_deg_per_g, c.handling.max_deg_per_g
        ));
    }
    if !c.ride.ok {
        v.push(format!(
            "ride a_w {:.3} m/s² > limit {:.3} m/s²",
            c.ride.aw_rms_m_s2, c.ride.limit_m_s2
        ));
    }
    v
}

fn tyre_data(t: &Tyre, model: crate::tyre::RrcChoice) -> TyreData {
    let r = t.rating();
    TyreData {
        size: t.size.clone(),
        load_index: r.load_index.map(|l| l.to_string()),
        rating_source: Some(r.source),
        speed_symbol: r.speed.as_ref().map(|s| s.0.clone()),
        max_pressure_kpa: r.rated_pressure_kpa,
        declared_rrc_kg_per_t: r.label_rrc_kg_per_t,
        rrc_class: r.rrc_class.map(|c| c.to_string()),
        rrc_band_kg_per_t: r.rrc_band_kg_per_t,
        wet_grip_class: r.wet_grip_class.to_string(),
        rrc_model: model,
        mass_kg: t.geometry().mass_kg,
    }
}

/// What the lateral wear share stands for on this mission.
pub(super) fn lateral_source(m: &crate::mission::Mission) -> String {
    let curved = m.road_is_curved();
    let a = m.lateral_accel_rms_m_s2;
    match (curved, a > 0.0) {
        (true, true) => format!(
            "road curvature (and the lateral allowance {a} m/s² r.m.s. on its straight parts)"
        ),
        (true, false) => "road curvature".into(),
        (false, true) => format!(
            "the mission's lateral-acceleration allowance {a} m/s² r.m.s. (an assumption: the road has no curvature)"
        ),
        (false, false) => "none (straight road, no allowance)".into(),
    }
}
