//! Integration tests of the three constraints and the tyre stiffness/grip functions, against
//! closed forms, hand computations and physical invariants.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use proptest::prelude::*;

use tyreopt::Error;
use tyreopt::constraints::ride::{
    HalfTruckParams, LinearModel, QuarterTruckParams, RideGrid, RideModel, RideSettings,
    RoadRoughness, frame_share_mass_kg, half_truck_body, ride_comfort,
};
use tyreopt::constraints::{
    HandlingBand, HandlingParams, StartLimit, StartabilityParams, handling, startability,
};
use tyreopt::mission::road::RoadClass;
use tyreopt::tyre::stiffness::{
    CorneringParams, FrictionParams, Surface, VerticalStiffnessParams,
    axle_cornering_stiffness_n_per_rad, cornering_stiffness_n_per_rad, peak_friction,
    vertical_stiffness_n_per_m,
};
use tyreopt::units::G;

// --- fixtures: a 4x2 rigid truck, empty ≈ 5.5/3.0 t and full ≈ 7/11 t on front/rear ----------

const WHEELBASE_M: f64 = 4.2;
const EMPTY_T: (f64, f64) = (5.5, 3.0);
const FULL_T: (f64, f64) = (7.0, 11.0);
const V_MPS: f64 = 80.0 / 3.6;

fn tyre_k(pressure_kpa: f64) -> f64 {
    // 315/70R22.5: W 315 mm, D = 22.5·25.4 + 2·0.7·315 = 1012.5 mm.
    vertical_stiffness_n_per_m(
        pressure_kpa,
        315.0,
        1012.5,
        &VerticalStiffnessParams::default(),
    )
    .unwrap()
}

fn quarter_params(front_t: f64, pressure_kpa: f64) -> QuarterTruckParams {
    let cs = tyreopt::model::ride_params::cab_seat(&Default::default());
    let front =
        tyreopt::model::ride_params::front_axle(&Default::default(), tyre_k(pressure_kpa), 2);
    let fs = frame_share_mass_kg(
        front_t * 1000.0 * G,
        front.axle_mass_kg,
        cs.cab_mass_kg,
        cs.seat_mass_kg,
    )
    .unwrap();
    QuarterTruckParams {
        cab_seat: cs,
        frame_share_mass_kg: fs,
        front,
    }
}

fn quarter(front_t: f64, pressure_kpa: f64) -> RideModel {
    RideModel::Quarter(quarter_params(front_t, pressure_kpa))
}

fn half(loads_t: (f64, f64), pressure_kpa: f64, gyration_factor: f64) -> RideModel {
    let cs = tyreopt::model::ride_params::cab_seat(&Default::default());
    let front =
        tyreopt::model::ride_params::front_axle(&Default::default(), tyre_k(pressure_kpa), 2);
    let rear = tyreopt::model::ride_params::rear_axle(&Default::default(), tyre_k(pressure_kpa), 4);
    let (body, xg) = half_truck_body(
        loads_t.0 * 1000.0 * G,
        loads_t.1 * 1000.0 * G,
        WHEELBASE_M,
        front.axle_mass_kg,
        rear.axle_mass_kg,
        &cs,
        0.0,
    )
    .unwrap();
    RideModel::Half(HalfTruckParams {
        cab_seat: cs,
        body_mass_kg: body,
        body_cog_x_from_front_m: xg,
        body_pitch_inertia_kg_m2: body * (gyration_factor * WHEELBASE_M).powi(2),
        cab_x_from_front_m: 0.0,
        wheelbase_m: WHEELBASE_M,
        front,
        rear,
    })
}

fn aw(model: &RideModel, road: &RoadRoughness, v: f64, s: &RideSettings) -> f64 {
    let g = s.grid().unwrap();
    ride_comfort(model, road, v, &g, s).unwrap().aw_rms_m_s2
}

// --- ride -------------------------------------------------------------------------------------

/// docs/PHYSICS-NOTES.md §8: σ²(z̈_s) = (π Φ0 v / 2)·[k_t c / m_s² + (m_s + m_u) k_s² / (c m_s²)] for the
/// 2-DOF quarter car on a w = 2 road (unweighted, all frequencies).
#[test]
fn two_dof_reduction_matches_quarter_car_closed_form() {
    let grid = RideGrid::new(1e-3, 1e4, 4000).unwrap();
    let road = RoadRoughness {
        phi0_m3: 5e-6,
        waviness: 2.0,
    };
    for (ms, mu, ks, c, kt, v) in [
        (3_000.0, 700.0, 4e5, 2.5e4, 2.8e6, 22.0),
        (400.0, 45.0, 2.2e4, 1.5e3, 2.0e5, 15.0),
        (8_000.0, 1_100.0, 1.0e6, 6.0e4, 4.0e6, 25.0),
    ] {
        let mut m = LinearModel::new(&[ms, mu], &["ms", "mu"]).unwrap();
        m.connect(0, 1, ks, c, "ks", "c").unwrap();
        m.road_input(1, kt, 0.0, 0.0, "kt", "ct").unwrap();
        m.set_output(0).unwrap();
        m.checked_modes().unwrap();
        let num = m.mean_square(&grid, &road, v, false).unwrap();
        let exact = PI * road.phi0_m3 * v / 2.0
            * (kt * c / (ms * ms) + (ms + mu) * ks * ks / (c * ms * ms));
        assert_relative_eq!(num, exact, max_relative = 1e-3);
    }
}

/// Thesis Table 2 is a √Φ0 scaling check (0.289 → 2.8838 for Φ0 1e-6 → 100e-6, ≈ ×10): with a
/// linear model the ratio must be exactly √(Φ0 ratio).
#[test]
fn aw_scales_exactly_with_sqrt_phi0() {
    let s = RideSettings::default();
    for model in [quarter(FULL_T.0, 850.0), half(FULL_T, 850.0, 0.35)] {
        let good = aw(
            &model,
            &RoadRoughness::from_phi0(RoadClass::Good.phi0_m3()),
            V_MPS,
            &s,
        );
        for (class, ratio) in [
            (RoadClass::Normal, 5.0f64),
            (RoadClass::Bad, 10.0),
            (RoadClass::VeryBad, 100.0),
        ] {
            let a = aw(
                &model,
                &RoadRoughness::from_phi0(class.phi0_m3()),
                V_MPS,
                &s,
            );
            assert_relative_eq!(a / good, ratio.sqrt(), max_relative = 1e-12);
        }
    }
}

/// docs/PHYSICS-NOTES.md §2.3: on a fixed time-frequency band a_w ∝ v^((w−1)/2) for a model without
/// delays: doubling v gives √2 for w = 2 and 2 for w = 3.
#[test]
fn aw_speed_power_law_for_quarter_model() {
    let s = RideSettings::default();
    let model = quarter(EMPTY_T.0, 850.0);
    for (w, want) in [(2.0, 2f64.sqrt()), (3.0, 2.0)] {
        let road = RoadRoughness {
            phi0_m3: 5e-6,
            waviness: w,
        };
        // Direct integration at both speeds (not the histogram shortcut).
        let lin = model.linear_model().unwrap();
        let g = s.grid().unwrap();
        let r = (lin.mean_square(&g, &road, 30.0, true).unwrap()
            / lin.mean_square(&g, &road, 15.0, true).unwrap())
        .sqrt();
        assert_relative_eq!(r, want, max_relative = 1e-10);
        let r2 = aw(&model, &road, 30.0, &s) / aw(&model, &road, 15.0, &s);
        assert_relative_eq!(r2, want, max_relative = 1e-10);
    }
}

/// The default grid is converged to 0.1 % against a 20 000-step grid (quarter and half model,
/// empty and full).
#[test]
fn default_grid_is_converged() {
    let road = RoadRoughness::from_phi0(RoadClass::Normal.phi0_m3());
    let coarse = RideSettings::default();
    let fine = RideSettings {
        intervals: 20_000,
        ..coarse
    };
    for model in [
        quarter(EMPTY_T.0, 850.0),
        quarter(FULL_T.0, 850.0),
        half(EMPTY_T, 850.0, 0.35),
        half(FULL_T, 850.0, 0.35),
    ] {
        let a = aw(&model, &road, V_MPS, &coarse);
        let b = aw(&model, &road, V_MPS, &fine);
        assert_relative_eq!(a, b, max_relative = 1e-3);
    }
}

/// Thesis Table 2 / docs/MODEL.md §9: ride r.m.s. is lower fully loaded than empty (bigger frame share
/// → lower body frequency and better isolation).
#[test]
fn ride_is_lower_fully_loaded_than_empty() {
    let s = RideSettings::default();
    let road = RoadRoughness::from_phi0(RoadClass::Good.phi0_m3());
    let (qe, qf) = (
        aw(&quarter(EMPTY_T.0, 850.0), &road, V_MPS, &s),
        aw(&quarter(FULL_T.0, 850.0), &road, V_MPS, &s),
    );
    assert!(qf < qe, "quarter full {qf} vs empty {qe}");
    let (he, hf) = (
        aw(&half(EMPTY_T, 850.0, 0.35), &road, V_MPS, &s),
        aw(&half(FULL_T, 850.0, 0.35), &road, V_MPS, &s),
    );
    assert!(hf < he, "half full {hf} vs empty {he}");
}

/// A half truck whose body has dynamic index I/(m·a·b) = 1 is two decoupled point masses
/// m·b/L over the front and m·a/L over the rear; with the cab over the front axle the seat then
/// sees only the front chain: the half model must reproduce the quarter model with frame share
/// m·b/L, whatever the rear tyres.
#[test]
fn half_truck_with_unit_dynamic_index_equals_quarter_chain() {
    let cs = tyreopt::model::ride_params::cab_seat(&Default::default());
    let front = tyreopt::model::ride_params::front_axle(&Default::default(), tyre_k(850.0), 2);
    let (m, l, xg) = (9_000.0, WHEELBASE_M, 2.4);
    let (a, b) = (xg, l - xg);
    let road = RoadRoughness::from_phi0(RoadClass::Bad.phi0_m3());
    let s = RideSettings::default();
    let q = RideModel::Quarter(QuarterTruckParams {
        cab_seat: cs,
        frame_share_mass_kg: m * b / l,
        front,
    });
    let h = |rear_k: f64, inertia: f64| {
        RideModel::Half(HalfTruckParams {
            cab_seat: cs,
            body_mass_kg: m,
            body_cog_x_from_front_m: xg,
            body_pitch_inertia_kg_m2: inertia,
            cab_x_from_front_m: 0.0,
            wheelbase_m: l,
            front,
            rear: tyreopt::model::ride_params::rear_axle(&Default::default(), rear_k, 4),
        })
    };
    for rear_k in [0.6e6, 1.4e6] {
        assert_relative_eq!(
            aw(&h(rear_k, m * a * b), &road, V_MPS, &s),
            aw(&q, &road, V_MPS, &s),
            max_relative = 1e-9
        );
    }
    // With a smaller pitch inertia the chains couple and the rear tyres matter.
    let d = aw(&h(0.6e6, 0.5 * m * a * b), &road, V_MPS, &s)
        / aw(&h(1.4e6, 0.5 * m * a * b), &road, V_MPS, &s)
        - 1.0;
    assert!(d.abs() > 1e-3, "rear tyre effect {d}");
}

/// Softer (lower-pressure) tyres: lower vertical stiffness, lower Wk-weighted acceleration of the
/// frame share (the closed form of docs/PHYSICS-NOTES.md §8 falls with k_t), higher cornering stiffness
/// (a_p < 0, docs/PHYSICS-NOTES.md §6.1). At the *seat* the 4-DOF chain with the default cab/seat
/// responds slightly the other way (the body mode moves down towards the cab/seat modes), so only
/// the frame direction is asserted.
#[test]
fn softer_tyres_lower_frame_vibration_and_raise_cornering_stiffness() {
    assert!(tyre_k(600.0) < tyre_k(900.0));
    let road = RoadRoughness::from_phi0(RoadClass::Normal.phi0_m3());
    let grid = RideSettings::default().grid().unwrap();
    let frame_aw = |p| {
        let mut lin = quarter(EMPTY_T.0, p).linear_model().unwrap();
        lin.set_output(2).unwrap();
        lin.mean_square(&grid, &road, V_MPS, true).unwrap().sqrt()
    };
    assert!(frame_aw(600.0) < frame_aw(900.0));
    let c = CorneringParams::default();
    let soft = cornering_stiffness_n_per_rad(27_000.0, 600.0, 315.0, &c).unwrap();
    let hard = cornering_stiffness_n_per_rad(27_000.0, 900.0, 315.0, &c).unwrap();
    assert!(soft > hard);
}

#[test]
fn ride_rejects_bad_parameters_and_reports_undamped_models() {
    let road = RoadRoughness::from_phi0(RoadClass::Good.phi0_m3());
    let s = RideSettings::default();
    let g = s.grid().unwrap();
    let base = quarter_params(EMPTY_T.0, 850.0);
    let run = |m: QuarterTruckParams| ride_comfort(&RideModel::Quarter(m), &road, 20.0, &g, &s);
    let field_of = |m: QuarterTruckParams| match run(m) {
        Err(Error::Invalid { field, .. }) => field,
        other => panic!("expected Invalid, got {other:?}"),
    };
    let mut m = base;
    m.cab_seat.cab_mass_kg = 0.0;
    assert_eq!(field_of(m), "ride.cab_seat.cab_mass_kg");
    let mut m = base;
    m.front.tyre_k_n_per_m = -1.0;
    assert_eq!(field_of(m), "ride.front.tyre_k_n_per_m");
    let mut m = base;
    m.front.suspension_k_n_per_m = 0.0;
    assert_eq!(field_of(m), "ride.front.suspension_k_n_per_m");
    let mut m = base;
    m.cab_seat.seat_c_ns_per_m = -5.0;
    assert_eq!(field_of(m), "ride.cab_seat.seat_c_ns_per_m");
    let mut m = base;
    m.front.tyre_count = 0;
    assert_eq!(field_of(m), "ride.front.tyre_count");
    // No damping anywhere: every mode undamped → Numerical, not an integral over a resonance.
    let mut m = base;
    m.cab_seat.seat_c_ns_per_m = 0.0;
    m.cab_seat.cab_mount_c_ns_per_m = 0.0;
    m.front.suspension_c_ns_per_m = 0.0;
    m.front.tyre_c_ns_per_m = 0.0;
    assert!(matches!(run(m), Err(Error::Numerical(_))));
    // A grid too coarse for a lightly damped mode is refined, not silently integrated coarsely.
    let mut m = base;
    m.cab_seat.seat_c_ns_per_m = 150.0;
    let coarse = RideGrid::new(0.5, 80.0, 20).unwrap();
    let fine = RideGrid::new(0.5, 80.0, 20_000).unwrap();
    let a = ride_comfort(&RideModel::Quarter(m), &road, 20.0, &coarse, &s).unwrap();
    let b = ride_comfort(&RideModel::Quarter(m), &road, 20.0, &fine, &s).unwrap();
    let modes = RideModel::Quarter(m)
        .linear_model()
        .unwrap()
        .checked_modes()
        .unwrap();
    assert!(!coarse.resolves(&modes) && fine.resolves(&modes));
    assert_relative_eq!(a.aw_rms_m_s2, b.aw_rms_m_s2, max_relative = 2e-3);
    assert!(run(base).is_ok());
    assert!(ride_comfort(&RideModel::Quarter(base), &road, 0.0, &g, &s).is_err());
}

// --- startability -----------------------------------------------------------------------------

fn start_params(loads_t: (f64, f64), torque_nm: f64) -> StartabilityParams {
    let m = (loads_t.0 + loads_t.1) * 1000.0;
    StartabilityParams {
        mass_kg: m,
        cog_x_from_front_m: WHEELBASE_M * loads_t.1 * 1000.0 / m,
        cog_height_m: 1.4,
        wheelbase_m: WHEELBASE_M,
        engine_launch_torque_nm: torque_nm,
        first_gear_ratio: 14.94,
        final_drive_ratio: 3.08,
        driveline_efficiency: 0.95,
        wheel_radius_m: 0.49,
        rrc_front: 0.006,
        rrc_rear: 0.007,
        rear_tyre_count: 4,
        rear_groove_mm: 14.0,
        surface: Surface::Dry,
        friction: FrictionParams::default(),
        load_transfer: true,
        required_grade_pct: 18.0,
        semitrailer: None,
        driven_share: 1.0,
    }
}

/// Thesis §4.1 / docs/MODEL.md §9: startability rises with (liquid) load — more load on the driven
/// axle — while friction-limited; with load-sensitive μ, load transfer, dry and wet.
#[test]
fn startability_rises_with_load_when_friction_limited() {
    for surface in [Surface::Dry, Surface::Wet] {
        let mut prev = -1.0;
        for k in 0..=10 {
            let x = k as f64 / 10.0;
            let loads = (
                EMPTY_T.0 + x * (FULL_T.0 - EMPTY_T.0),
                EMPTY_T.1 + x * (FULL_T.1 - EMPTY_T.1),
            );
            let p = StartabilityParams {
                surface,
                ..start_params(loads, 2_600.0)
            };
            let r = startability(&p).unwrap();
            assert_eq!(r.limited_by, StartLimit::Friction);
            assert!(
                r.max_grade_pct > prev,
                "{surface:?} x {x}: {}",
                r.max_grade_pct
            );
            prev = r.max_grade_pct;
        }
    }
}

/// Either side of the engine/friction switch, the bound matches the hand-computed closed form
/// (μ constant, thesis form without load transfer): friction tan α = (μa − rrc_f b − rrc_r a)/L;
/// engine α = asin(F_e/(m g √(1+r²))) − atan r with r = (rrc_f b + rrc_r a)/L.
#[test]
fn startability_switches_from_friction_to_engine_at_the_hand_computed_torque() {
    let mut p = start_params(FULL_T, 1.0);
    p.load_transfer = false;
    p.friction.load_sensitivity = 0.0;
    let (m, l, a) = (p.mass_kg, p.wheelbase_m, p.cog_x_from_front_m);
    let b = l - a;
    let mu = p.friction.mu0_dry;
    let r: f64 = (p.rrc_front * b + p.rrc_rear * a) / l;
    let t_f: f64 = (mu * a - p.rrc_front * b - p.rrc_rear * a) / l;
    let alpha_f = t_f.atan();
    // Engine force that exactly holds the friction-limited grade, and the torque giving it.
    let f_star = m * G * (alpha_f.sin() + r * alpha_f.cos());
    let t_star = f_star * p.wheel_radius_m
        / (p.first_gear_ratio * p.final_drive_ratio * p.driveline_efficiency);

    p.engine_launch_torque_nm = 1.05 * t_star;
    let above = startability(&p).unwrap();
    assert_eq!(above.limited_by, StartLimit::Friction);
    assert_relative_eq!(above.max_grade_pct, 100.0 * t_f, max_relative = 1e-9);

    p.engine_launch_torque_nm = 0.95 * t_star;
    let below = startability(&p).unwrap();
    assert_eq!(below.limited_by, StartLimit::Engine);
    let alpha_e = (0.95 * f_star / (m * G * (1.0 + r * r).sqrt())).asin() - r.atan();
    assert_relative_eq!(
        below.max_grade_deg,
        alpha_e.to_degrees(),
        max_relative = 1e-9
    );
    assert!(below.max_grade_pct < above.max_grade_pct);
}

/// With a modest engine the bound switches once, from friction (light rear axle) to engine
/// (heavy truck), as load grows; the grade rises while friction-limited and falls once
/// engine-limited.
#[test]
fn startability_switches_once_from_friction_to_engine_with_load() {
    let mut results = Vec::new();
    for k in 0..=20 {
        let x = k as f64 / 20.0;
        let loads = (
            EMPTY_T.0 + x * (FULL_T.0 - EMPTY_T.0),
            EMPTY_T.1 + x * (FULL_T.1 - EMPTY_T.1),
        );
        results.push(startability(&start_params(loads, 900.0)).unwrap());
    }
    assert_eq!(results[0].limited_by, StartLimit::Friction);
    assert_eq!(results[20].limited_by, StartLimit::Engine);
    let switch = results
        .iter()
        .position(|r| r.limited_by == StartLimit::Engine)
        .unwrap();
    assert!(
        results[switch..]
            .iter()
            .all(|r| r.limited_by == StartLimit::Engine)
    );
    for w in results[..switch].windows(2) {
        assert!(w[1].max_grade_pct > w[0].max_grade_pct);
    }
    for w in results[switch..].windows(2) {
        assert!(w[1].max_grade_pct < w[0].max_grade_pct);
    }
    let last = &results[20];
    assert_eq!(last.ok, last.max_grade_pct >= 18.0);
}

// --- handling ---------------------------------------------------------------------------------

fn handling_at(loads_t: (f64, f64), pressure_kpa: f64) -> (f64, f64) {
    let c = CorneringParams::default();
    let (wf, wr) = (loads_t.0 * 1000.0 * G, loads_t.1 * 1000.0 * G);
    let cf = axle_cornering_stiffness_n_per_rad(wf, 2, pressure_kpa, 315.0, &c).unwrap();
    let cr = axle_cornering_stiffness_n_per_rad(wr, 4, pressure_kpa, 315.0, &c).unwrap();
    let m = (loads_t.0 + loads_t.1) * 1000.0;
    let r = handling(&HandlingParams {
        mass_kg: m,
        cog_x_from_front_m: WHEELBASE_M * loads_t.1 * 1000.0 / m,
        wheelbase_m: WHEELBASE_M,
        front_axle_cornering_stiffness_n_per_rad: cf,
        rear_axle_cornering_stiffness_n_per_rad: cr,
        compliance: Default::default(),
        band: HandlingBand::default(),
    })
    .unwrap();
    // Independent recomputation: K_us·g = W_f/C_f − W_r/C_r [rad/g] (axle weights W).
    let kus_rad_per_g = wf / cf - wr / cr;
    assert_relative_eq!(
        r.k_us_deg_per_g,
        kus_rad_per_g.to_degrees(),
        max_relative = 1e-10
    );
    (r.k_us_deg_per_g, r.k_us_rad_per_n)
}

/// Thesis §4.1: the understeer gradient falls with load (degressive cornering stiffness: the
/// lightly loaded rear twins are relatively stiff when empty), in deg/g and in the thesis's rad/N.
#[test]
fn understeer_falls_with_load() {
    let (e_deg, e_n) = handling_at(EMPTY_T, 850.0);
    let (f_deg, f_n) = handling_at(FULL_T, 850.0);
    assert!(e_deg > 0.0 && f_deg > 0.0, "{e_deg} {f_deg}");
    assert!(f_deg < e_deg && f_n < e_n);
}

// --- tyre functions: physical invariants ------------------------------------------------------

proptest! {
    #[test]
    fn vertical_stiffness_grows_with_pressure_width_diameter(
        p in 300.0f64..1200.0, w in 220.0f64..460.0, d in 900.0f64..1150.0, dp in 1.0f64..100.0
    ) {
        let c = VerticalStiffnessParams::default();
        let k = vertical_stiffness_n_per_m(p, w, d, &c).unwrap();
        prop_assert!(vertical_stiffness_n_per_m(p + dp, w, d, &c).unwrap() > k);
        prop_assert!(vertical_stiffness_n_per_m(p, w + dp, d, &c).unwrap() > k);
        prop_assert!(vertical_stiffness_n_per_m(p, w, d + dp, &c).unwrap() > k);
    }

    #[test]
    fn friction_falls_with_load_and_wet_grip_rises_with_tread(
        fz in 1_000.0f64..80_000.0, dfz in 100.0f64..20_000.0, d in 0.0f64..7.0, dd in 0.1f64..10.0
    ) {
        let f = FrictionParams::default();
        let mu = peak_friction(fz, d, Surface::Dry, &f).unwrap();
        prop_assert!(peak_friction(fz + dfz, d, Surface::Dry, &f).unwrap() < mu);
        prop_assert!(peak_friction(fz, d + dd, Surface::Wet, &f).unwrap()
            > peak_friction(fz, d, Surface::Wet, &f).unwrap());
        prop_assert!(peak_friction(fz, d, Surface::Wet, &f).unwrap() < mu);
    }

    #[test]
    fn cornering_stiffness_is_degressive(fz in 1_000.0f64..70_000.0, dfz in 100.0f64..10_000.0) {
        // Below the MF peak (Fz < p2·Fz0 = 73.8 kN) the stiffness rises and Cα/Fz falls.
        let c = CorneringParams::default();
        let fb = (fz + dfz).min(73_800.0);
        let a = cornering_stiffness_n_per_rad(fz, 850.0, 315.0, &c).unwrap();
        let b = cornering_stiffness_n_per_rad(fb, 850.0, 315.0, &c).unwrap();
        prop_assert!(b > a);
        prop_assert!(b / fb < a / fz);
    }

    #[test]
    fn friction_limited_grade_rises_with_mu(mu0 in 0.3f64..1.0, dmu in 0.01f64..0.3) {
        let mut p = start_params(FULL_T, 5_000.0);
        p.friction.mu0_dry = mu0;
        let a = startability(&p).unwrap();
        p.friction.mu0_dry = mu0 + dmu;
        let b = startability(&p).unwrap();
        prop_assert!(b.max_grade_pct > a.max_grade_pct);
    }
}
