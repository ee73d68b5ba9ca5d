//! Foundation tests: energy balance against independent identities, trace consistency, the
//! full-load limit, grid convergence and the directions fuel must move in.

use tyreopt::drive::Step;
use tyreopt::tyre::RrcChoice;
use tyreopt::units::G;
use tyreopt::{Compiled, Fitment, Inputs, Report, Scenario, TyreSpec};

fn base() -> Scenario {
    Scenario::default_scenario().unwrap()
}

fn run(s: &Scenario) -> (Compiled, Report, Vec<Step>) {
    let (i, c) = load(s);
    run_c(&i.fitment, c)
}

/// Load and compile a scenario.
fn load(s: &Scenario) -> (Inputs, Compiled) {
    let i = s.load().unwrap();
    let c = i.compile().unwrap();
    (i, c)
}

fn run_c(fit: &Fitment, c: Compiled) -> (Compiled, Report, Vec<Step>) {
    let mut steps = Vec::new();
    let r = c.evaluate_with(fit, &mut steps).unwrap();
    (c, r, steps)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn whole_run_energy_balance_and_independent_identities() {
    for road in ["embedded:longhaul", "embedded:regional", "embedded:urban"] {
        let mut s = base();
        s.mission.road = road.into();
        // the direct gear choice, so per-step bounds see no table interpolation
        let (i, c) = load(&s);
        let c = c.with_engine_mode(tyreopt::drive::EngineMode::Direct);
        let (c, r, steps) = run_c(&i.fitment, c);
        let e = &r.energy_kwh;
        assert!(
            rel(e.engine_positive, e.demand_sum()) < 1e-6,
            "{road}: engine {} vs demands+losses {}",
            e.engine_positive,
            e.demand_sum()
        );
        // Grade work equals m·g·Σ sin α·ds of the resampled road (VECTO's E_grad; with the
        // grade a tangent this is slightly less than m·g·Δh), independent of the loop.
        let cy = c.cycle();
        let rise: f64 = cy.sin_a.iter().zip(&cy.ds_m).map(|(s, d)| s * d).sum();
        let mgh = c.loads().mass_kg * G * rise / 3.6e6;
        assert!(
            (e.grade - mgh).abs() < 1e-6 * e.engine_positive,
            "{road}: grade {} vs mgh {mgh}",
            e.grade
        );
        // Inertia is the change of kinetic energy: the cycles start and end at rest.
        let v0 = c.cycle().v_node_mps[0];
        let v1 = *c.cycle().v_node_mps.last().unwrap();
        let prep = c.prepare(&i.fitment).unwrap();
        let dke = 0.5 * prep.drive().effective_mass_kg * (v1 * v1 - v0 * v0) / 3.6e6;
        assert!(
            (e.inertia - dke).abs() < 1e-6 * e.engine_positive,
            "{road}: inertia {} vs ΔKE {dke}",
            e.inertia
        );
        // Air work recomputed from the cycle: ½ρCdA·Σ mean(v²)·ds.
        let k = 0.5 * s.mission.air_density_kg_m3 * s.truck.cd_a_m2;
        let air: f64 = c
            .cycle()
            .v2_mean
            .iter()
            .zip(&c.cycle().ds_m)
            .map(|(v2, ds)| k * v2 * ds)
            .sum::<f64>()
            / 3.6e6;
        assert!(rel(e.air, air) < 1e-9);
        // Auxiliaries: power × total time.
        assert!(rel(e.aux, s.truck.aux_power_kw * r.duration_s / 3600.0) < 1e-9);
        // Per step: balance, non-negative losses and brake, losses bounded by the efficiencies.
        let eta_min =
            s.truck.powertrain.gearbox_efficiency * s.truck.powertrain.final_drive_efficiency;
        for (i, st) in steps.iter().enumerate() {
            let lhs = st.engine_positive_j;
            // e_eng = wheel + brake + losses + retarder + aux + engine inertia; the negative
            // part of e_eng is the engine's drag
            let rhs = st.energy_uses_j();
            assert!(
                (lhs - rhs).abs() <= 1e-6 * lhs.abs().max(1.0),
                "{road} step {i}: {lhs} vs {rhs}"
            );
            assert!(
                st.driveline_loss_j >= -1e-9,
                "{road} step {i}: negative loss"
            );
            assert!(st.brake_j >= 0.0);
            if st.wheel_work_j > 0.0 && st.speed_kmh > 20.0 {
                // gear + axle losses (1/η − 1) plus at most a few % tyre slip
                let bound = st.wheel_work_j * (1.0 / eta_min - 1.0 + 0.05);
                assert!(
                    st.driveline_loss_j <= bound,
                    "{road} step {i}: loss {} > {bound}",
                    st.driveline_loss_j
                );
            }
        }
        // BSFC of a modern diesel over a cycle: 185–240 g/kWh.
        assert!(
            r.fuel.bsfc_g_per_kwh > 185.0 && r.fuel.bsfc_g_per_kwh < 240.0,
            "{road}: bsfc {}",
            r.fuel.bsfc_g_per_kwh
        );
    }
}

#[test]
fn trace_distance_time_consistency_and_full_load() {
    let (c, r, steps) = run(&base());
    assert_eq!(steps.len(), c.cycle().len());
    let mut t = 0.0;
    let mut d = 0.0;
    for (i, st) in steps.iter().enumerate() {
        let dt = st.time_s - t - c.cycle().stop_s[i];
        assert!(dt > 0.0);
        d += st.speed_kmh / 3.6 * dt;
        t = st.time_s;
        assert!(
            st.engine_torque_nm <= st.full_load_nm * (1.0 + 1e-9),
            "step {i} above full load"
        );
        assert!(
            st.engine_rpm >= 559.0 && st.engine_rpm <= 2100.0 + 1e-6,
            "step {i} rpm {}",
            st.engine_rpm
        );
    }
    assert!(
        rel(d, r.distance_km * 1000.0) < 1e-9,
        "∫v dt = {d} m vs {}",
        r.distance_km * 1000.0
    );
    // the trace clock includes stops, so it ends at the duration less the last node's stop
    let last_stop = *c.cycle().stop_s.last().unwrap();
    assert!(rel(t + last_stop, r.duration_s) < 1e-12);
    assert!(
        (r.distance_km - 100.185).abs() < 0.01,
        "LongHaul is 100.185 km"
    );
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    // VECTO's generic rigid trucks run 20–35 L/100 km.
    assert!(
        r.fuel.l_per_100km > 18.0 && r.fuel.l_per_100km < 35.0,
        "{}",
        r.fuel.l_per_100km
    );
}

#[test]
fn halving_the_step_changes_fuel_by_less_than_half_a_percent() {
    for road in ["embedded:longhaul", "embedded:regional"] {
        let mut s = base();
        s.mission.road = road.into();
        let f10 = run(&s).1.fuel.l_per_100km;
        s.mission.driver.step_m = 5.0;
        let f5 = run(&s).1.fuel.l_per_100km;
        assert!(rel(f10, f5) < 0.005, "{road}: {f10} at 10 m vs {f5} at 5 m");
    }
}

fn fuel(s: &Scenario) -> f64 {
    run(s).1.fuel.l_per_100km
}

#[test]
fn fuel_rises_with_payload_cda_rrc_and_road_height() {
    let b = base();
    let f0 = fuel(&b);
    let mut s = b.clone();
    s.mission.payload_kg = 0.0;
    let empty = fuel(&s);
    assert!(empty < f0, "empty {empty} vs full {f0}");
    let mut s = b.clone();
    s.truck.cd_a_m2 *= 1.2;
    assert!(fuel(&s) > f0);
    let mut s = b.clone();
    s.options.rrc_model = RrcChoice::Declared;
    let d1 = fuel(&s);
    s.fitment = tyreopt::FitmentSpec::same(TyreSpec {
        declared_rrc_kg_per_t: Some(8.0),
        ..s.fitment.front.clone()
    });
    assert!(fuel(&s) > d1);
    let mut last = 0.0;
    for h in [0.25, 1.0, 2.0, 4.0] {
        let mut s = b.clone();
        s.mission.road = "embedded:regional".into();
        s.mission.road_height_scale = h;
        let f = fuel(&s);
        assert!(f > last, "height ×{h}: {f} after {last}");
        last = f;
    }
}

#[test]
fn constant_speed_raises_fuel_with_speed() {
    let mut last = 0.0;
    for v in [40.0, 60.0, 80.0, 100.0] {
        let mut s = base();
        s.mission.constant_speed_kmh = Some(v);
        let f = fuel(&s);
        assert!(f > last, "{v} km/h: {f}");
        last = f;
    }
}

#[test]
fn thesis_shift_schedule_runs_and_respects_full_load() {
    let mut s = base();
    s.truck.powertrain.shift.strategy = tyreopt::truck::ShiftStrategy::Thesis;
    let (_, r, steps) = run(&s);
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    assert!(
        steps
            .iter()
            .all(|st| st.engine_torque_nm <= st.full_load_nm * (1.0 + 1e-9))
    );
    assert!(rel(r.energy_kwh.engine_positive, r.energy_kwh.demand_sum()) < 1e-6);
}

#[test]
fn evaluation_is_deterministic_and_round_trips_through_json() {
    let s = base();
    let a = tyreopt::evaluate(&s).unwrap();
    let text = serde_json::to_string(&s).unwrap();
    let s2: Scenario = serde_json::from_str(&text).unwrap();
    let b = tyreopt::evaluate(&s2).unwrap();
    assert_eq!(a, b);
    // and the report itself round-trips exactly (serde_json's float_roundtrip)
    let back: Report = serde_json::from_str(&serde_json::to_string(&a).unwrap()).unwrap();
    assert_eq!(a, back);
}

#[test]
fn tabulated_engine_matches_direct_choice() {
    // The fuel-optimal choice through the OptimalTable vs the direct per-step choice, also on a
    // steep road (height ×4) where braking exceeds the table's power range.
    for (road, h) in [
        ("embedded:longhaul", 1.0),
        ("embedded:regional", 1.0),
        ("embedded:urban", 1.0),
        ("embedded:regional", 4.0),
    ] {
        let mut s = base();
        s.mission.road = road.into();
        s.mission.road_height_scale = h;
        let (i, c) = load(&s);
        let tab = c.evaluate(&i.fitment).unwrap();
        let c = c.with_engine_mode(tyreopt::drive::EngineMode::Direct);
        let dir = c.evaluate(&i.fitment).unwrap();
        let d = rel(tab.fuel.l_per_100km, dir.fuel.l_per_100km);
        assert!(
            d < 0.003,
            "{road}: tabulated {} vs direct {} L/100km",
            tab.fuel.l_per_100km,
            dir.fuel.l_per_100km
        );
        assert!(
            rel(
                tab.energy_kwh.engine_positive,
                dir.energy_kwh.engine_positive
            ) < 0.003
        );
        assert!(rel(dir.energy_kwh.engine_positive, dir.energy_kwh.demand_sum()) < 1e-6);
    }
}

#[test]
fn rrc_speed_table_error_is_bounded_against_the_surrogate() {
    use tyreopt::tyre::TyreRrc;
    use tyreopt::tyre::rrc_surrogate::{OutsidePolicy, RrcInputs};
    let mut s = base();
    s.options.rrc_model = RrcChoice::Surrogate;
    let (i, c) = load(&s);
    for spec in tyreopt::scenario::default_tyres().unwrap() {
        let tyre = i.tyre(spec).unwrap();
        let sur = match tyre.rrc() {
            TyreRrc::Surrogate { surrogate, .. } => surrogate.clone(),
            _ => panic!("this run uses the surrogate"),
        };
        let g = *tyre.geometry();
        let fit = Fitment::same(tyre.clone());
        let p = c.prepare(&fit).unwrap();
        let a = p.front();
        assert_eq!(a.n_tyres, c.truck().tyres_front);
        assert!(
            rel(
                a.load_per_tyre_n,
                c.loads_with(&fit).front_n / f64::from(a.n_tyres)
            ) < 1e-12
        );
        let table = &p.drive().front.rrc;
        let mut worst = 0.0f64;
        let v_max = c.cycle().v_node_mps.iter().cloned().fold(0.0, f64::max);
        for k in 0..=1000 {
            let v = k as f64 * v_max / 1000.0; // the speeds the drive visits
            let direct = sur
                .eval(
                    &RrcInputs {
                        load_per_tyre_n: a.load_per_tyre_n,
                        speed_kmh: v * 3.6,
                        pressure_kpa: tyre.pressure_kpa,
                        diameter_mm: g.diameter_mm,
                        width_mm: g.width_mm,
                        groove_mm: g.groove_mm,
                    },
                    OutsidePolicy::Error,
                )
                .unwrap()
                .rrc;
            worst = worst.max(rel(table.at(v), direct));
        }
        // documented bound: the 0.5 m/s table adds < 0.1 % to RRC
        assert!(
            worst < 1e-3,
            "{}: worst relative table error {worst}",
            tyre.name
        );
    }
}

#[test]
fn merging_cruise_cells_moves_fuel_and_wear_by_less_than_0_2_percent() {
    for road in ["embedded:longhaul", "embedded:regional"] {
        let mut s = base();
        s.mission.road = road.into();
        let (c, merged, _) = run(&s);
        s.mission.driver.max_merged_step_m = 0.0;
        let (c0, fine, _) = run(&s);
        assert!(
            c.cycle().len() * 2 < c0.cycle().len(),
            "merging should cut the steps"
        );
        assert!((c.cycle().distance_m - c0.cycle().distance_m).abs() < 1e-6);
        assert!((c.cycle().altitude_change_m - c0.cycle().altitude_change_m).abs() < 1e-9);
        assert!(
            rel(merged.fuel.l_per_100km, fine.fuel.l_per_100km) < 0.002,
            "{road}"
        );
        assert!(rel(merged.wear.front_mm_per_100km, fine.wear.front_mm_per_100km) < 0.002);
        assert!(rel(merged.wear.rear_mm_per_100km, fine.wear.rear_mm_per_100km) < 0.002);
        assert!(rel(merged.duration_s, fine.duration_s) < 1e-9);
    }
}

#[test]
fn default_grid_stays_within_0_3_percent_of_a_1_m_grid() {
    // Issue 9's accuracy bound: the default 10 m grid with cruise runs merged up to 500 m
    // (while the grade stays in a ±0.3 % band) against 1 m cells and no merging.
    for road in ["embedded:longhaul", "embedded:regional"] {
        let mut s = base();
        s.mission.road = road.into();
        let (c, coarse, _) = run(&s);
        s.mission.driver.step_m = 1.0;
        s.mission.driver.max_merged_step_m = 0.0;
        let (c1, fine, _) = run(&s);
        assert!(c1.cycle().len() > 40 * c.cycle().len(), "{road}");
        let d = rel(coarse.fuel.l_per_100km, fine.fuel.l_per_100km);
        assert!(
            d < 0.003,
            "{road}: {} vs {} L/100 km on 1 m cells",
            coarse.fuel.l_per_100km,
            fine.fuel.l_per_100km
        );
        assert!(rel(coarse.cost.total_per_100km, fine.cost.total_per_100km) < 0.003);
    }
}

#[test]
fn merging_stops_at_the_grade_band() {
    // With no band (100 %), runs merge up to the length limit regardless of grade, so there
    // are fewer cells; with a zero band only cells of identical sin α merge.
    let mut s = base();
    let (c, _, _) = run(&s);
    s.mission.driver.merge_grade_band_pct = 100.0;
    let (c_wide, _, _) = run(&s);
    s.mission.driver.merge_grade_band_pct = 0.0;
    let (c_zero, _, _) = run(&s);
    assert!(c_wide.cycle().len() < c.cycle().len());
    assert!(c.cycle().len() < c_zero.cycle().len());
    for cyc in [c.cycle(), c_wide.cycle(), c_zero.cycle()] {
        assert!(cyc.ds_m.iter().all(|d| *d <= 500.0 + 1e-6));
    }
}

#[test]
fn default_tyres_differ_in_fuel_through_their_rrc() {
    // Same truck, mission and speed trace: fuel orders like the tyres' mean RRC, and the energy
    // difference is (to first order) the rolling-resistance work difference.
    let s = base();
    let (i, c) = load(&s);
    let mut rs: Vec<Report> = tyreopt::scenario::default_tyres()
        .unwrap()
        .into_iter()
        .map(|t| c.evaluate(&i.same(t).unwrap()).unwrap())
        .collect();
    rs.sort_by(|a, b| a.fuel.l_per_100km.total_cmp(&b.fuel.l_per_100km));
    for w in rs.windows(2) {
        assert!(w[0].fuel.l_per_100km < w[1].fuel.l_per_100km);
        let rrc = |r: &Report| r.rrc.front_mean + r.rrc.rear_mean;
        assert!(
            rrc(&w[0]) < rrc(&w[1]),
            "{} vs {}",
            w[0].subject.tyre,
            w[1].subject.tyre
        );
        let roll = |r: &Report| {
            r.energy_kwh.roll_steer + r.energy_kwh.roll_drive + r.energy_kwh.roll_trailer
        };
        let d_roll = roll(&w[1]) - roll(&w[0]);
        let d_eng = w[1].energy_kwh.engine_positive - w[0].energy_kwh.engine_positive;
        assert!(d_roll > 0.0 && d_eng > 0.0);
        // engine work grows by the rolling work plus its driveline losses (η ≈ 0.95), ± slip
        // and gear-choice effects of the different radii
        assert!(
            (d_eng / d_roll - 1.05).abs() < 0.3,
            "ΔE_eng/ΔE_roll = {}",
            d_eng / d_roll
        );
    }
    assert!(rel(rs[2].fuel.l_per_100km, rs[0].fuel.l_per_100km) > 0.003);
}

#[test]
fn wear_calibration_hits_its_target_within_a_tenth_of_a_percent() {
    use tyreopt::model::Axle;
    let s = base();
    let (i, c) = load(&s);
    for (axle, target) in [(Axle::Front, 150_000.0), (Axle::Rear, 300_000.0)] {
        let (fit, cal) = c.calibrate_wear(&i.fitment, axle, target).unwrap();
        assert!(
            rel(cal.life_km, target) < 1e-3,
            "{axle:?}: {} km",
            cal.life_km
        );
        let r = c.evaluate(&fit).unwrap();
        let life = match axle {
            Axle::Front => r.wear.front_life_km,
            Axle::Rear => r.wear.rear_life_km,
        };
        assert!(rel(life, target) < 1e-3);
        // independent: life = usable depth / wear rate
        let usable = s.fitment.front.tread_depth_mm - s.fitment.front.min_tread_depth_mm;
        let rate = match axle {
            Axle::Front => r.wear.front_mm_per_100km,
            Axle::Rear => r.wear.rear_mm_per_100km,
        };
        assert!(rel(usable / rate * 100.0, life) < 1e-9);
    }
    assert!(c.calibrate_wear(&i.fitment, Axle::Front, -1.0).is_err());
}

#[test]
fn mg_per_stroke_map_gives_the_same_fuel_as_the_g_per_h_map() {
    // Write the default VECTO map (g/h) as a per-cylinder mg/stroke CSV by inverting eq 24
    // (fuel mg/s = cylinders/2 · A · n/60), point the truck at it: same fuel.
    let s = base();
    let bytes = tyreopt::formats::embedded::embedded("vecto-12.7l.vmap").unwrap();
    let map = tyreopt::formats::parse_vmap(bytes, "vmap").unwrap();
    let cyl = s.truck.engine.cylinders as f64;
    let mut csv = String::from("speed_rpm,torque_nm,fuel_mg_per_stroke\n");
    for i in 0..map.speed_rpm.len() {
        let n = map.speed_rpm[i];
        let mg_s = map.fuel_g_per_h[i] / 3.6;
        let a = mg_s / (cyl / 2.0 * n / 60.0);
        csv.push_str(&format!("{},{},{}\n", n, map.torque_nm[i], a));
    }
    let dir = std::env::temp_dir().join(format!("tyreopt-mgstroke-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("map.csv");
    std::fs::write(&path, csv).unwrap();
    let mut t = s.clone();
    t.truck.engine.fuel_map = path.display().to_string();
    let a = tyreopt::evaluate(&s).unwrap();
    let b = tyreopt::evaluate(&t).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        rel(a.fuel.l_per_100km, b.fuel.l_per_100km) < 1e-9,
        "{} vs {}",
        a.fuel.l_per_100km,
        b.fuel.l_per_100km
    );
}

#[test]
fn fast_constant_speed_stays_inside_the_extended_region() {
    // 119 km/h is inside the surrogate's extended region (≤ 120 km/h): the default `error`
    // policy must not trip on table nodes beyond the speeds the drive visits.
    let mut s = base();
    s.mission.constant_speed_kmh = Some(119.0);
    let r = tyreopt::evaluate(&s).unwrap();
    assert_eq!(r.rrc.outside_validity_fraction, 0.0);
    assert!((r.mean_speed_kmh - 119.0).abs() < 1e-6);
}

#[test]
fn acceleration_limits_must_allow_driving_off() {
    let dir = std::env::temp_dir().join(format!("tyreopt-vacc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("zero.vacc");
    std::fs::write(
        &p,
        "v [km/h],acc [m/s2],dec [m/s2]\n0,0,-1\n10,1,-1\n100,0.5,-0.5\n",
    )
    .unwrap();
    let e = tyreopt::formats::load::Loader::new()
        .accel_limits(p.to_str().unwrap())
        .unwrap_err();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(e.is_input_error());
    assert!(e.to_string().contains("zero.vacc"), "{e}");
}

mod random_roads {
    use super::*;
    use proptest::prelude::*;
    use tyreopt::mission::RoadProfile;

    fn road_strategy() -> impl Strategy<Value = RoadProfile> {
        prop::collection::vec(
            (
                200.0f64..3000.0,
                0.0f64..90.0,
                -6.0f64..6.0,
                prop::bool::weighted(0.3),
                0.0f64..30.0,
            ),
            2..7,
        )
        .prop_map(|rows| {
            let mut r = RoadProfile {
                name: "random".into(),
                ..Default::default()
            };
            let mut s = 0.0;
            for (i, (ds, v, g, stop, t)) in rows.into_iter().enumerate() {
                r.distance_m.push(s);
                let v = if i == 0 || stop { 0.0 } else { v.max(5.0) };
                r.target_speed_kmh.push(v);
                r.grade_pct.push(g);
                r.stop_s.push(if v == 0.0 { t } else { 0.0 });
                r.curvature_per_m.push(0.0);
                s += ds;
            }
            r
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

        /// Any valid road either evaluates with a closed energy balance and finite results, or
        /// fails with a clean error — never a panic, never a NaN in the report.
        #[test]
        fn random_roads_balance_or_fail_cleanly(road in road_strategy()) {
            let dir = std::env::temp_dir().join(format!("tyreopt-prop-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let path = dir.join(format!("r{}.csv", road.distance_m.len()));
            std::fs::write(&path, tyreopt::formats::write_road_csv(&road)).unwrap();
            let mut s = base();
            s.mission.road = path.display().to_string();
            s.mission.driver.step_m = 20.0;
            match tyreopt::evaluate(&s) {
                Ok(r) => {
                    let e = &r.energy_kwh;
                    prop_assert!((e.engine_positive - e.demand_sum()).abs() <= 1e-6 * e.engine_positive.max(1e-9));
                    let mut v = serde_json::to_value(&r).unwrap();
                    // keys documented as optional (no annual_km, no class-only label)
                    v["cost"].as_object_mut().unwrap().retain(|k, _| k != "annual_km" && k != "per_year");
                    for a in ["front", "rear"] {
                        v["subject"]["tyre_data"][a]
                            .as_object_mut()
                            .unwrap()
                            .retain(|k, _| k != "rrc_band_kg_per_t");
                    }
                    let text = v.to_string();
                    // serde_json writes NaN/inf as null: no other field may be null here
                    // (payload > 0, toe > 0 so every life is finite)
                    prop_assert!(!text.contains("null"), "{text}");
                    prop_assert!(r.fuel.l_per_100km.is_finite() && r.fuel.l_per_100km > 0.0);
                    prop_assert!(r.duration_s.is_finite() && r.duration_s > 0.0);
                }
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
        }
    }
}

#[test]
fn truck_files_resolve_engine_paths_relative_to_themselves() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");
    let dir = std::env::temp_dir().join(format!("tyreopt-rel-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("engine")).unwrap();
    let src = format!("{root}/vecto/generic-40t-longhaul-truck_vecto3.0.1/40t_Long_Haul_Truck");
    std::fs::copy(format!("{src}.vmap"), dir.join("engine/map.vmap")).unwrap();
    std::fs::copy(format!("{src}.vfld"), dir.join("engine/fl.vfld")).unwrap();
    let text = std::fs::read_to_string(format!("{root}/truck.toml"))
        .unwrap()
        .replace(
            "fuel_map = \"embedded:vecto-12.7l\"",
            "fuel_map = \"engine/map.vmap\"",
        )
        .replace(
            "full_load_curve = \"embedded:vecto-12.7l\"",
            "full_load_curve = \"engine/fl.vfld\"",
        );
    std::fs::write(dir.join("truck.toml"), text).unwrap();
    let mut s = base();
    s.truck = tyreopt::scenario::read_truck(&dir.join("truck.toml")).unwrap();
    let a = tyreopt::evaluate(&s).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let b = tyreopt::evaluate(&base()).unwrap();
    assert_eq!(
        a.fuel.l_per_100km, b.fuel.l_per_100km,
        "same map, same fuel"
    );
}
