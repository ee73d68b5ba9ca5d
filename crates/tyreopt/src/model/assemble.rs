//! Fill the constraints' parameter structs from a prepared fitment and turn their results into
//! the report's `constraints` section. Computed once per fitment, not per step; the
//! stiffnesses come from the [`PreparedFitment`], never recomputed.

use super::prepare::{PreparedAxle, PreparedFitment};
use super::ride_params::{cab_seat as cab_seat_params, front_axle, rear_axle};
use crate::constraints::handling::handling_unchecked;
use crate::constraints::limits::{AxleLimitParams, limits};
use crate::constraints::ride::ride_comfort_histogram_unchecked;
use crate::constraints::ride::{frame_share_mass_kg, half_truck_body};
use crate::constraints::startability::startability_unchecked;
use crate::constraints::*;
use crate::error::Result;
use crate::mission::RideSpeed;
use crate::report::{Constraints, HandlingReport, RideReport};
use crate::truck::RideModelKind;
use crate::truck::chassis::{DUAL_SPACING_PER_WIDTH, Envelope};
use crate::tyre::Tyre;

/// The three constraints for one prepared fitment.
pub(super) fn constraints(p: &PreparedFitment<'_>) -> Result<Constraints> {
    let c = p.compiled;
    let fit = p.fitment;
    let t = &c.truck;
    let m = &c.mission;
    let req = &m.requirements;
    let loads = &p.loads;
    let pt = &t.powertrain;
    let rear_geom = fit.rear.geometry();

    // Startability (eqs 29–30) with load transfer, tyre friction and low-speed RRC.
    // A tractor starts with its own mass and CoG, the semitrailer on the kingpin.
    let semitrailer = match (&t.semitrailer, &loads.trailer, &p.drive.trailer) {
        (Some(st), Some(tl), Some(tt)) => Some(SemitrailerStart {
            mass_kg: tl.mass_kg,
            cog_x_m: tl.cog_x_m,
            cog_height_m: tl.cog_height_m,
            axle_group_x_m: st.axle_group_x_m,
            kingpin_x_m: st.fifth_wheel_x_m,
            kingpin_height_m: st.fifth_wheel_height_m,
            // the semitrailer's own tyres (the loop's slot also holds a tag axle's)
            rrc: p.semitrailer_tyres.as_ref().unwrap_or(tt).rrc.at(0.0),
            drawbar: st.coupling == crate::truck::Coupling::Drawbar,
        }),
        _ => None,
    };
    // A rear group acts at its load centre; only its driven axles' share gives traction.
    let group = t.rear_group();
    let driven_tyres: u32 = group.iter().filter(|a| a.driven).map(|a| a.tyres).sum();
    let sp = StartabilityParams {
        mass_kg: loads.tractor_mass_kg(),
        cog_x_from_front_m: loads.cog_x_m,
        cog_height_m: loads.cog_height_m,
        wheelbase_m: t.rear_load_x_m(),
        engine_launch_torque_nm: c.launch_torque_nm,
        first_gear_ratio: pt.gear_ratios[0],
        final_drive_ratio: pt.final_drive_ratio,
        driveline_efficiency: pt.efficiency(0),
        wheel_radius_m: rear_geom.rolling_radius_m,
        rrc_front: p.drive.front.rrc.at(0.0),
        rrc_rear: p.drive.rear.rrc.at(0.0),
        rear_tyre_count: driven_tyres,
        rear_groove_mm: rear_geom.groove_mm,
        surface: m.surface,
        friction: wet_grip_scaled(&fit.rear),
        load_transfer: true,
        required_grade_pct: req.startability_grade_pct,
        semitrailer,
        driven_share: crate::truck::rear_group::driven_share(&group),
    };
    let st = startability_unchecked(&sp)?;
    let st_lifted = if t.has_liftable_axle() {
        let lifted = t.rear_group_lifted(true);
        let x: Vec<f64> = lifted.iter().map(|a| a.x_m).collect();
        let s: Vec<f64> = lifted.iter().map(|a| a.share).collect();
        Some(startability_unchecked(&StartabilityParams {
            wheelbase_m: crate::truck::rear_group::load_centre_m(&x, &s),
            driven_share: crate::truck::rear_group::driven_share(&lifted),
            ..sp.clone()
        })?)
    } else {
        None
    };
    let st_wet = if m.surface == crate::tyre::stiffness::Surface::Wet {
        st.clone()
    } else {
        startability_unchecked(&StartabilityParams {
            surface: crate::tyre::stiffness::Surface::Wet,
            ..sp
        })?
    };

    // Handling (eq 31) from the axles' cornering stiffness at their loads; a rear group enters
    // through its stiffness-weighted centre L_c and total stiffness (docs/MULTI-AXLE.md §9).
    let cf = p.front.cornering_stiffness_n_per_rad;
    let group_c: Vec<(f64, f64)> = p
        .rear_group
        .iter()
        .map(|g| (g.axle.x_m, g.prepared.cornering_stiffness_n_per_rad))
        .collect();
    let leq =
        (!group_c.is_empty()).then(|| crate::truck::rear_group::equivalent_wheelbase(cf, &group_c));
    let (cr, wheelbase_h) = match leq {
        Some((lc, _, _)) => (group_c.iter().map(|(_, c)| c).sum(), lc),
        None => (p.rear.cornering_stiffness_n_per_rad, t.wheelbase_m),
    };
    // A tractor's understeer takes its axle loads with the kingpin's share (docs/MULTI-AXLE.md
    // §2.3: W_F/C_f − W_R/C_r): the mass on its axles and its centre.
    let (h_mass, h_cog) = if t.semitrailer.is_some() {
        let w = loads.front_n + loads.rear_n;
        (w / crate::units::G, loads.rear_n / w * t.rear_load_x_m())
    } else {
        (loads.mass_kg, loads.cog_x_m)
    };
    let h = handling_unchecked(&HandlingParams {
        mass_kg: h_mass,
        cog_x_from_front_m: h_cog,
        wheelbase_m: wheelbase_h,
        front_axle_cornering_stiffness_n_per_rad: cf,
        rear_axle_cornering_stiffness_n_per_rad: cr,
        compliance: Compliance {
            front_axle_mass_kg: loads.front_n / crate::units::G,
            steer_trail_m: t.compliance.steer_trail_m,
            steering_stiffness_nm_per_rad: t.compliance.steering_stiffness_nm_per_rad,
            pneumatic_trail_m: t.compliance.pneumatic_trail_m,
            roll_steer_deg_per_g: t.compliance.roll_steer_deg_per_g,
        },
        band: HandlingBand {
            min_deg_per_g: req.handling_min_deg_per_g,
            max_deg_per_g: req.handling_max_deg_per_g,
        },
    });

    // Ride comfort: the tyres' vertical stiffness under the axle(s).
    let r = &t.ride;
    let cab_seat = cab_seat_params(&r.cab_seat);
    let front = front_axle(r, p.front.vertical_stiffness_n_per_m, t.tyres_front);
    // a rear group rides as one axle with all its tyres at its load centre
    let rear = rear_axle(r, p.rear.vertical_stiffness_n_per_m, t.tyres_rear_group());
    let ride_wheelbase_m = t.rear_load_x_m();
    let model = match r.model {
        RideModelKind::Quarter => RideModel::Quarter(QuarterTruckParams {
            cab_seat,
            frame_share_mass_kg: frame_share_mass_kg(
                loads.front_n,
                r.front_axle_mass_kg,
                cab_seat.cab_mass_kg,
                cab_seat.seat_mass_kg,
            )?,
            front,
        }),
        RideModelKind::Half => {
            let (body, x) = half_truck_body(
                loads.front_n,
                loads.rear_n,
                ride_wheelbase_m,
                r.front_axle_mass_kg,
                r.rear_axle_mass_kg,
                &cab_seat,
                r.cab_x_from_front_m,
            )?;
            let rg = r.body_pitch_radius_fraction * ride_wheelbase_m;
            RideModel::Half(HalfTruckParams {
                cab_seat,
                body_mass_kg: body,
                body_cog_x_from_front_m: x,
                body_pitch_inertia_kg_m2: body * rg * rg,
                cab_x_from_front_m: r.cab_x_from_front_m,
                wheelbase_m: ride_wheelbase_m,
                front,
                rear,
            })
        }
    };
    let road = RoadRoughness {
        phi0_m3: m.phi0_m3(),
        waviness: m.waviness,
    };
    let settings = RideSettings {
        limit_m_s2: req.comfort_limit_m_s2,
        ..RideSettings::default()
    };
    let mean_v = c.mean_moving_speed_mps;
    let rd = match m.ride_speed {
        RideSpeed::Mean => ride_comfort_histogram_unchecked(
            &model,
            &road,
            &[SpeedBin {
                speed_mps: mean_v,
                weight: 1.0,
            }],
            &c.ride_grid,
            &settings,
        ),
        RideSpeed::Histogram => {
            ride_comfort_histogram_unchecked(&model, &road, &c.speed_bins, &c.ride_grid, &settings)
        }
    }
    .map_err(super::feasibility::ride_input_error)?;

    let top_speed_kmh = c.v_table_max_mps * 3.6;
    let front_lim = axle_limit_params(
        &fit.front,
        &p.front,
        loads.front_n / crate::units::G,
        t.limits.front_axle_kg,
        &t.packaging.front,
        p.front.n_tyres >= 4,
    );
    // With a rear group the drive axle carries its share; the further axles are checked too.
    let drive_n = p.rear_group.first().map_or(loads.rear_n, |g| g.load_n);
    let rear_lim = axle_limit_params(
        &fit.rear,
        &p.rear,
        drive_n / crate::units::G,
        t.limits.rear_axle_kg,
        &t.packaging.rear,
        p.rear.n_tyres >= 4,
    );
    let extra_lim: Vec<AxleLimitParams<'_>> = p
        .rear_group
        .iter()
        .skip(1)
        .map(|g| {
            axle_limit_params(
                &fit.rear,
                &g.prepared,
                g.load_n / crate::units::G,
                g.axle.permitted_kg,
                &t.packaging.rear,
                g.axle.tyres >= 4,
            )
        })
        .collect();
    let trailer_env = Envelope::default();
    let lim = match (&t.semitrailer, &p.trailer) {
        (Some(st), Some(a)) => crate::constraints::limits::limits_with_trailer(
            &front_lim,
            &rear_lim,
            &axle_limit_params(
                fit.trailer(),
                a,
                loads.trailer_n / crate::units::G,
                st.permitted_group_kg,
                &trailer_env,
                st.tyres_per_axle >= 4,
            ),
            loads.mass_kg,
            t.limits.gross_kg,
            top_speed_kmh,
        ),
        _ => limits(
            &front_lim,
            &rear_lim,
            loads.mass_kg,
            t.limits.gross_kg,
            top_speed_kmh,
        ),
    }
    .with_rear_axles(&extra_lim, top_speed_kmh);

    let margin_h = (h.k_us_deg_per_g - req.handling_min_deg_per_g)
        .min(req.handling_max_deg_per_g - h.k_us_deg_per_g);
    Ok(Constraints {
        limits: lim,
        startability: st,
        startability_wet: st_wet,
        startability_tag_lifted: st_lifted,
        handling: HandlingReport {
            result: h,
            margin_deg_per_g: margin_h,
            c_front_n_per_rad: cf,
            c_rear_n_per_rad: cr,
            rear_centroid_m: leq.map(|l| l.0),
            equivalent_wheelbase_m: leq.map(|l| l.2),
        },
        ride: RideReport {
            margin_m_s2: rd.limit_m_s2 - rd.aw_rms_m_s2,
            result: rd,
            phi0_m3: road.phi0_m3,
            speed_kmh: mean_v * 3.6,
        },
    })
}

/// A tyre's friction law with its wet peak scaled by the label's wet-grip index relative to a
/// class-C tyre (G = 1.02, taken as the default law's tyre).
fn wet_grip_scaled(t: &Tyre) -> crate::tyre::stiffness::FrictionParams {
    use crate::tyre::rating::{LabelClass, wet_grip_index};
    let mut f = t.friction;
    f.mu0_wet *= wet_grip_index(t.rating().wet_grip_class) / wet_grip_index(LabelClass::C);
    f
}

/// One axle position's limit inputs: the tyre's capacity at its set pressure (single or twin),
/// the permitted axle load and the position's envelope (twin spacing narrows the width).
fn axle_limit_params<'a>(
    t: &Tyre,
    a: &PreparedAxle,
    axle_load_kg: f64,
    permitted_axle_kg: f64,
    env: &'a Envelope,
    twin: bool,
) -> AxleLimitParams<'a> {
    let g = t.geometry();
    let r = t.rating();
    let max_width_mm = match (twin, env.dual_spacing_mm) {
        (true, Some(s)) => env.max_width_mm.min(s / DUAL_SPACING_PER_WIDTH),
        _ => env.max_width_mm,
    };
    AxleLimitParams {
        axle_load_kg,
        n_tyres: a.n_tyres,
        twin,
        tyre_capacity_kg: r.capacity_kg(t.pressure_kpa, twin),
        permitted_axle_kg,
        pressure_kpa: t.pressure_kpa,
        max_pressure_kpa: r.rated_pressure_kpa,
        diameter_mm: g.diameter_mm,
        width_mm: g.width_mm,
        rim_in: g.rim_diameter_in,
        max_diameter_mm: env.max_diameter_mm,
        max_width_mm,
        rims_in: &env.rims_in,
        speed_rating_kmh: r.speed.as_ref().map(|s| s.1),
    }
}
