//! Rear axle groups (issue 11): a 6x2 tractor with a tag axle and a 6x4, against independent
//! values — statics by hand, the energy identity, the per-axle split against the loop, the
//! equivalent wheelbase of the research notes' worked examples, startability with and without
//! the lifted tag.

use tyreopt::truck::{LoadType, RearAxleSpec, TruckSpec};
use tyreopt::units::G;
use tyreopt::{Report, Scenario};

const TAG: &str = "tractor-6x2-tag-semitrailer";

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn eval(s: &Scenario) -> Report {
    let i = s.load().unwrap();
    i.compile().unwrap().evaluate(&i.fitment).unwrap()
}

fn scenario(truck: TruckSpec, payload_kg: f64) -> Scenario {
    let mut s = Scenario::default_scenario().unwrap();
    s.truck = truck;
    s.mission.payload_kg = payload_kg;
    s
}

fn tag_tractor() -> TruckSpec {
    tyreopt::scenario::embedded_vehicle(TAG).unwrap()
}

/// The default 18 t rigid made a 6x4: its drive axle becomes the front axle of a tandem of
/// equal axles 1.36 m apart, centred where the drive axle was.
fn rigid_6x4() -> TruckSpec {
    let mut t = tyreopt::scenario::embedded_vehicle("rigid-18t").unwrap();
    let centre = t.wheelbase_m;
    t.wheelbase_m = centre - 0.68;
    t.limits.rear_axle_kg = 9_500.0;
    t.limits.gross_kg = 26_000.0;
    t.rear_axles = vec![RearAxleSpec {
        x_m: centre + 0.68,
        tyres: 4,
        driven: true,
        liftable: false,
        lifted: false,
        permitted_kg: 9_500.0,
    }];
    t
}

#[test]
fn statics_of_the_tag_tractor_balance_and_share_by_permitted_load() {
    let t = tag_tractor();
    let st = t.semitrailer.clone().unwrap();
    let g = t.rear_group();
    assert_eq!(g.len(), 2);
    assert!(g[0].driven && !g[1].driven && g[1].liftable);
    // shares in proportion to the permitted loads 11.5 t : 7.5 t
    assert!(rel(g[0].share, 11.5 / 19.0) < 1e-12 && rel(g[1].share, 7.5 / 19.0) < 1e-12);
    let x_r = (11.5 * 3.70 + 7.5 * 5.05) / 19.0;
    assert!(rel(t.rear_load_x_m(), x_r) < 1e-12);
    for p in [0.0, 19_300.0, t.payload_capacity()] {
        let l = t.axle_loads(p, LoadType::Liquid);
        let tl = l.trailer.unwrap();
        // vertical balance: every axle's load adds up to the combination's weight
        assert!(rel(l.front_n + l.rear_n + l.trailer_n, l.mass_kg * G) < 1e-12);
        // tractor moments about its front axle, each rear axle at its own place:
        // N_drive·3.70 + N_tag·5.05 = m1·g·a1 + Fk·x_k
        let (nd, nt) = (g[0].share * l.rear_n, g[1].share * l.rear_n);
        assert!(
            rel(
                nd * 3.70 + nt * 5.05,
                t.curb_mass_kg * G * t.curb_cog_x_m + tl.kingpin_n * st.fifth_wheel_x_m
            ) < 1e-12
        );
        // equalising suspension: the loads stand in the permitted ratio
        assert!(rel(nd / nt, 11.5 / 7.5) < 1e-12);
    }
    // fully loaded: 40 t and every axle within its permitted load
    let l = t.axle_loads(t.payload_capacity(), LoadType::Liquid);
    assert!((l.mass_kg - 40_000.0).abs() < 1e-6);
    assert!(l.front_n / G <= t.limits.front_axle_kg);
    for a in &g {
        assert!(a.share * l.rear_n / G <= a.permitted_kg, "{a:?}");
    }
    assert!(l.trailer_n / G <= st.permitted_group_kg);
}

#[test]
fn a_tag_axle_takes_load_off_the_drive_axle() {
    let tag = tag_tractor();
    let mut no_tag = tag.clone();
    no_tag.rear_axles.clear();
    for p in [0.0, 19_300.0] {
        let with = tag.axle_loads(p, LoadType::Liquid);
        let without = no_tag.axle_loads(p, LoadType::Liquid);
        let drive_with = tag.rear_group()[0].share * with.rear_n;
        assert!(
            drive_with < 0.75 * without.rear_n,
            "{drive_with} vs {}",
            without.rear_n
        );
        // the group's load centre lies behind the drive axle, so the steer axle carries more
        assert!(with.front_n > without.front_n);
    }
}

#[test]
fn invalid_rear_axles_are_one_line_errors_naming_the_key() {
    type Edit = Box<dyn Fn(&mut RearAxleSpec)>;
    let cases: [(&str, Edit); 6] = [
        (
            "truck.rear_axles[0].x_m: must be > 0, got -1",
            Box::new(|a| a.x_m = -1.0),
        ),
        ("truck.rear_axles[0].x_m", Box::new(|a| a.x_m = 3.9)),
        ("truck.rear_axles[0].tyres", Box::new(|a| a.tyres = 3)),
        (
            "truck.rear_axles[0].liftable",
            Box::new(|a| a.driven = true),
        ),
        (
            "truck.rear_axles[0].lifted",
            Box::new(|a| {
                a.liftable = false;
                a.lifted = true
            }),
        ),
        (
            "truck.rear_axles[0].permitted_kg",
            Box::new(|a| a.permitted_kg = 0.0),
        ),
    ];
    for (want, f) in cases {
        let mut t = tag_tractor();
        f(&mut t.rear_axles[0]);
        let e = t.validate().unwrap_err().to_string();
        assert!(e.contains(want), "{e}");
        assert!(!e.contains('\n'), "{e}");
    }
}

#[test]
fn tag_tractor_energy_identity_and_axle_table() {
    let s = scenario(tag_tractor(), 19_300.0);
    let r = eval(&s);
    let e = &r.energy_kwh;
    assert!(rel(e.engine_positive, e.demand_sum()) < 1e-6);
    let pos: Vec<&str> = r.axles.iter().map(|a| a.position.as_str()).collect();
    assert_eq!(pos, ["steer", "drive", "tag", "trailer"]);
    let sum: f64 = r.axles.iter().map(|a| a.load_kg).sum();
    assert!(rel(sum, r.subject.mass_kg) < 1e-9);
    assert_eq!(r.axles[2].tyres, 2);
    assert!(rel(r.axles[1].load_kg / r.axles[2].load_kg, 11.5 / 7.5) < 1e-9);
    // the tag's tyres cost and wear; the rear position's cost is drive + tag
    assert!(r.axles[2].tyre_cost_per_100km > 0.0 && r.axles[2].wear_mm_per_100km > 0.0);
    let c = &r.cost.breakdown;
    assert!(
        rel(
            c.tyre_rear_per_100km,
            r.axles[1].tyre_cost_per_100km + r.axles[2].tyre_cost_per_100km
        ) < 1e-12
    );
    let tyres: f64 = r.axles.iter().map(|a| a.tyre_cost_per_100km).sum();
    assert!(rel(c.tyre_per_100km, tyres) < 1e-12);
    // a free-rolling tag wears less per tyre than the drive tyres that push the combination
    assert!(r.axles[2].wear_mm_per_100km < r.axles[1].wear_mm_per_100km);
}

/// Under the declared model the RRC is constant over speed, so each axle's rolling work is
/// RRC(its load) × its load × Σ cos α·ds: the split of `roll_drive` and `roll_trailer` over
/// drive, tag and semitrailer must follow the axles' RRC × load exactly.
#[test]
fn rolling_work_splits_by_rrc_times_load() {
    let mut s = scenario(tag_tractor(), 19_300.0);
    s.options.rrc_model = tyreopt::tyre::RrcChoice::Declared;
    let r = eval(&s);
    let work = |i: usize| r.axles[i].rrc_mean * r.axles[i].load_kg;
    let e = &r.energy_kwh;
    // roll_drive covers the truck's rear group (drive + tag)
    assert!(rel(e.roll_drive / e.roll_trailer, (work(1) + work(2)) / work(3)) < 1e-9);
    assert!(rel(e.roll_steer / e.roll_trailer, work(0) / work(3)) < 1e-9);
}

/// The per-axle pass against the drive loop: run over the 4x2's own steer and drive axles it
/// must reproduce the loop's wear, RRC and rolling work (same shears, same tyres).
#[test]
fn the_per_axle_pass_reproduces_the_loop_on_a_4x2() {
    use tyreopt::drive::simulate;
    use tyreopt::model::axle_pass::{PassAxle, run};
    let s = scenario(
        tyreopt::scenario::embedded_vehicle("rigid-18t").unwrap(),
        10_000.0,
    );
    let i = s.load().unwrap();
    let c = i.compile().unwrap();
    let p = c.prepare(&i.fitment).unwrap();
    let (fit, veh) = (p.drive(), p.vehicle());
    let mut steps = Vec::new(); // a recorder: the general loop, which looks speeds up as the pass
    let d = simulate(
        c.cycle(),
        veh,
        &c.tables().driveline,
        c.tables().optimal.as_ref(),
        None,
        fit,
        &mut steps,
    );
    let axles = [
        PassAxle {
            tyres: &fit.front,
            load_n: veh.front_load_n,
            driven: false,
        },
        PassAxle {
            tyres: &fit.rear,
            load_n: veh.rear_load_n,
            driven: true,
        },
    ];
    let r = run(c.cycle(), veh, fit, &axles);
    assert!(
        rel(r[0].wear_mm, d.wear_front_mm) < 1e-9,
        "{} vs {}",
        r[0].wear_mm,
        d.wear_front_mm
    );
    assert!(
        rel(r[1].wear_mm, d.wear_rear_mm) < 1e-9,
        "{} vs {}",
        r[1].wear_mm,
        d.wear_rear_mm
    );
    assert!(rel(r[0].roll_j, d.roll_front_j) < 1e-12);
    assert!(rel(r[1].roll_j, d.roll_rear_j) < 1e-12);
    assert!(rel(r[1].rrc_x_m, d.rrc_rear_x_m) < 1e-12);
    assert!(rel(r[1].temp_x_m, d.temp_rear_x_m) < 1e-12);
}

#[test]
fn a_6x4_shares_traction_between_its_drive_axles() {
    let t = rigid_6x4();
    let l = t.axle_loads(10_000.0, LoadType::Liquid);
    // equal tandem: the group acts at its centre, the 4x2's old wheelbase
    assert!(rel(t.rear_load_x_m(), t.wheelbase_m + 0.68) < 1e-12);
    let r = eval(&scenario(t, 10_000.0));
    let pos: Vec<&str> = r.axles.iter().map(|a| a.position.as_str()).collect();
    assert_eq!(pos, ["steer", "drive", "drive"]);
    let (d1, d2) = (&r.axles[1], &r.axles[2]);
    assert!(rel(d1.load_kg, d2.load_kg) < 1e-12);
    assert!(rel(d1.load_kg + d2.load_kg, l.rear_n / G) < 1e-9);
    // equal loads and equal tyres: the traction halves and the RRC is the same; in curves
    // the leading axle scrubs more (the frame turns about a point behind the tandem's centre,
    // docs/MULTI-AXLE.md §9.6), so it wears faster
    assert!(rel(d1.rrc_mean, d2.rrc_mean) < 1e-12);
    assert!(d1.wear_mm_per_100km > d2.wear_mm_per_100km);
    let e = &r.energy_kwh;
    assert!(rel(e.engine_positive, e.demand_sum()) < 1e-6);
}

/// Per-tyre cornering stiffness of the Pacejka-book 315/80 R22.5 curve the research notes use
/// for their worked examples \[N/rad\] at a tyre load \[N\].
fn ky_pac315(fz_n: f64) -> f64 {
    10.289 * 35e3 * (2.0 * (fz_n / (3.3343 * 35e3)).atan()).sin()
}

/// docs/MULTI-AXLE.md §9's worked examples (front 7.5 t on singles): a 6x4 tandem 1.36 m apart
/// centred 3.70 m behind the front axle, 9.5 t per axle on twins → L_c 3.70, L_eq 4.16, 3.83
/// with C_f → ∞; a 6x2, drive 11.5 t twins at 3.70 m and tag 7.5 t singles 1.35 m behind →
/// 4.22 / 4.59 / 4.32 m. The notes print three decimals and round them to two (3.825 → 3.83),
/// hence the 6 mm tolerance.
#[test]
fn equivalent_wheelbase_matches_the_worked_examples() {
    use tyreopt::truck::rear_group::equivalent_wheelbase;
    let cf = 2.0 * ky_pac315(7_500.0 * G / 2.0);
    let drive = 4.0 * ky_pac315(9_500.0 * G / 4.0);
    let tandem = [(3.70 - 0.68, drive), (3.70 + 0.68, drive)];
    let (lc, _, leq) = equivalent_wheelbase(cf, &tandem);
    let (_, _, inf) = equivalent_wheelbase(f64::INFINITY, &tandem);
    for (got, want) in [(lc, 3.70), (leq, 4.16), (inf, 3.83)] {
        assert!((got - want).abs() < 0.006, "6x4: {got} vs {want}");
    }
    let tag = [
        (3.70, 4.0 * ky_pac315(11_500.0 * G / 4.0)),
        (3.70 + 1.35, 2.0 * ky_pac315(7_500.0 * G / 2.0)),
    ];
    let (lc, _, leq) = equivalent_wheelbase(cf, &tag);
    let (_, _, inf) = equivalent_wheelbase(f64::INFINITY, &tag);
    for (got, want) in [(lc, 4.22), (leq, 4.59), (inf, 4.32)] {
        assert!((got - want).abs() < 0.006, "6x2: {got} vs {want}");
    }
}

#[test]
fn the_tag_tractor_reports_its_equivalent_wheelbase() {
    let r = eval(&scenario(tag_tractor(), 19_300.0));
    let h = &r.constraints.handling;
    let (lc, leq) = (
        h.rear_centroid_m.unwrap(),
        h.equivalent_wheelbase_m.unwrap(),
    );
    // the centre lies between the axles, nearer the stiffer twin drive axle than the middle
    assert!(lc > 3.70 && lc < 0.5 * (3.70 + 5.05), "{lc}");
    // L_eq − L_c = σ²/L_c·(1 + C_r/C_f), σ² of two axles = C_d·C_t·s²/C_r²: with the report's
    // own C_f and C_r, σ² must lie in (0, s²/4]
    let ratio = (leq - lc) * lc / (1.0 + h.c_rear_n_per_rad / h.c_front_n_per_rad);
    assert!(
        ratio > 0.0 && ratio <= 1.35f64.powi(2) / 4.0 + 1e-12,
        "{ratio}"
    );
    // a 4x2 reports neither
    let r = eval(&scenario(
        tyreopt::scenario::embedded_vehicle("rigid-18t").unwrap(),
        10_000.0,
    ));
    assert!(r.constraints.handling.equivalent_wheelbase_m.is_none());
    let j = serde_json::to_value(&r.constraints.handling).unwrap();
    assert!(j.get("equivalent_wheelbase_m").is_none());
}

/// Traction-limited start without load transfer and with a constant μ: the balance
/// μ·s·W·cos α·a/L = f·W·cos α + W·sin α gives tan α = μ·s·a/L − f in closed form, s the driven
/// share of the rear load (1 for a 4x2, a 6x2's drive share; 1 again with the tag lifted).
#[test]
fn startability_takes_only_the_driven_share() {
    use tyreopt::constraints::{StartabilityParams, startability};
    use tyreopt::tyre::stiffness::{FrictionParams, Surface};
    let (mu, f, a, l) = (0.3, 0.008, 2.4, 4.23);
    for s in [1.0, 11.5 / 19.0] {
        let p = StartabilityParams {
            mass_kg: 18_000.0,
            cog_x_from_front_m: a,
            cog_height_m: 1.2,
            wheelbase_m: l,
            engine_launch_torque_nm: 1e6,
            first_gear_ratio: 14.93,
            final_drive_ratio: 2.64,
            driveline_efficiency: 0.95,
            wheel_radius_m: 0.49,
            rrc_front: f,
            rrc_rear: f,
            rear_tyre_count: 4,
            rear_groove_mm: 10.0,
            surface: Surface::Dry,
            friction: FrictionParams {
                load_sensitivity: 0.0,
                mu0_dry: mu,
                ..FrictionParams::default()
            },
            load_transfer: false,
            required_grade_pct: 10.0,
            semitrailer: None,
            driven_share: s,
        };
        let r = startability(&p).unwrap();
        let want = (mu * s * a / l - f) * 100.0;
        assert!(
            (r.max_grade_pct - want).abs() < 1e-6,
            "s = {s}: {} vs {want}",
            r.max_grade_pct
        );
    }
}

#[test]
fn lifting_the_tag_helps_the_start_and_the_full_tractor_keeps_its_limits() {
    let t = tag_tractor();
    let cap = t.payload_capacity();
    let r = eval(&scenario(t, cap));
    let c = &r.constraints;
    let lifted = c.startability_tag_lifted.as_ref().unwrap();
    assert!(lifted.max_grade_pct > c.startability.max_grade_pct);
    assert!(lifted.rear_axle_load_n > c.startability.rear_axle_load_n);
    // fully loaded (40 t) every axle is within its permitted load, the tag checked too
    assert_eq!(c.limits.rear_axles.len(), 1);
    assert!(c.limits.front.axle_load_kg.ok && c.limits.rear.axle_load_kg.ok);
    assert!(c.limits.rear_axles[0].axle_load_kg.ok);
    assert!(c.limits.trailer.as_ref().unwrap().axle_load_kg.ok);
    assert!(c.limits.gross_mass_kg.ok);
    // the drive axle is checked with its share, not the group's load
    assert!(rel(c.limits.rear.axle_load_kg.value, r.axles[1].load_kg) < 1e-9);
    // without a liftable axle there is no lifted start
    let mut fixed = tag_tractor();
    fixed.rear_axles[0].liftable = false;
    let r = eval(&scenario(fixed, 19_300.0));
    assert!(r.constraints.startability_tag_lifted.is_none());
}

/// docs/MULTI-AXLE.md §9.6 against the research notes' rigid 6x4 example (two 9.5 t twin axles
/// 1.36 m apart, L_c = 3.7 m, front 7.1 t on singles, Pacejka-book stiffnesses): the steer axle
/// must hold F_y = 9.2 kN at R = 15 m (5.5 kN at 25 m), i.e. 215 J/m (77 J/m) of steer-tyre
/// energy, on top of 2 350 J/m (850 J/m) scrubbed in the tandem.
#[test]
fn tandem_scrub_matches_the_worked_6x4_example() {
    use tyreopt::truck::rear_group::group_scrub_m2;
    let cf = 2.0 * ky_pac315(7_100.0 * G / 2.0);
    let c = 4.0 * ky_pac315(9_500.0 * G / 4.0);
    let (front, rear) = group_scrub_m2(cf, &[(3.7 - 0.68, c), (3.7 + 0.68, c)]);
    for (r_m, fy, e_front, e_group) in [
        (15.0, 9_200.0, 215.0, 2_350.0),
        (25.0, 5_500.0, 77.0, 850.0),
    ] {
        let k2 = 1.0 / (r_m * r_m);
        // F_y,f = C_f·α_f, E = C·α² summed, α² = scrub·κ²
        assert!(rel(cf * (front * k2).sqrt(), fy) < 0.01, "R {r_m}: F_y");
        assert!(
            rel(cf * front * k2, e_front) < 0.01,
            "R {r_m}: steer energy"
        );
        let e: f64 = rear.iter().map(|s| c * s * k2).sum();
        assert!(rel(e, e_group) < 0.01, "R {r_m}: {e} J/m");
    }
    // a single rear axle does not scrub
    assert_eq!(group_scrub_m2(cf, &[(3.7, c)]), (0.0, vec![0.0]));
}

/// The 6x4 built from the 18 t rigid has the 4x2's front load and trace (its tandem is centred
/// where the drive axle was), so the lateral part of its steer tyres' wear differs from the
/// 4x2's only by the tandem's scrub couple: larger wherever the mission turns (here the lateral
/// allowance's curvature), nothing on a straight road without an allowance.
#[test]
fn the_tandem_wears_the_steer_tyres_in_curves_only() {
    let four = tyreopt::scenario::embedded_vehicle("rigid-18t").unwrap();
    let six = rigid_6x4();
    let lateral_mm = |t: &TruckSpec, lat: f64| {
        let mut s = scenario(t.clone(), 10_000.0);
        s.mission.lateral_accel_rms_m_s2 = lat;
        let r = eval(&s);
        let w = r.wear.front_mm_per_100km * r.wear.front_sources.lateral;
        (r.subject.front_axle_kg, r.distance_km, w)
    };
    let (f4, d4, w4) = lateral_mm(&four, 0.5);
    let (f6, d6, w6) = lateral_mm(&six, 0.5);
    assert!(rel(f6, f4) < 1e-9 && d6 == d4, "{f6} vs {f4}");
    // (the allowance's curvature a/v² is small at highway speeds, R ≈ 1 km, so is the scrub)
    assert!(w6 > w4, "{w6} vs {w4}");
    let (_, _, w4) = lateral_mm(&four, 0.0);
    let (_, _, w6) = lateral_mm(&six, 0.0);
    assert!(w4 == 0.0 && w6 == 0.0, "{w6} vs {w4}");
}

/// A tag axle that runs lifted carries nothing: the tractor is then its 4x2 self — the same
/// statics bit for bit, the same drive (fuel) and the same steer, drive and trailer results —
/// and the report says so.
#[test]
fn a_lifted_tag_makes_the_tractor_a_4x2() {
    let mut lifted = tag_tractor();
    lifted.rear_axles[0].lifted = true;
    let mut four = tag_tractor();
    four.rear_axles.clear();
    for p in [0.0, 12_000.0] {
        assert_eq!(
            lifted.axle_loads(p, LoadType::Liquid),
            four.axle_loads(p, LoadType::Liquid)
        );
        let a = eval(&scenario(lifted.clone(), p));
        let b = eval(&scenario(four.clone(), p));
        assert_eq!(a.fuel.l_per_100km, b.fuel.l_per_100km);
        let pos: Vec<&str> = a.axles.iter().map(|x| x.position.as_str()).collect();
        assert_eq!(pos, ["steer", "drive", "trailer"]);
        for (x, y) in a.axles.iter().zip(&b.axles) {
            assert!(rel(x.load_kg, y.load_kg) < 1e-12);
            assert!(rel(x.rrc_mean, y.rrc_mean) < 1e-9);
            assert!(rel(x.wear_mm_per_100km, y.wear_mm_per_100km) < 1e-9);
        }
        assert!(
            a.warnings
                .iter()
                .any(|w| w.contains("rear_axles[0] runs lifted"))
        );
        // already lifted: no second, lifted start
        assert!(a.constraints.startability_tag_lifted.is_none());
    }
}

/// A rigid 6x2 (the 18 t rigid with a tag axle, no semitrailer): the tag rolls in the loop's
/// free-rolling group alone; the report has no trailer and the balance closes.
#[test]
fn a_rigid_with_a_tag_axle() {
    let mut t = tyreopt::scenario::embedded_vehicle("rigid-18t").unwrap();
    t.limits.gross_kg = 26_000.0;
    t.rear_axles = vec![RearAxleSpec {
        x_m: t.wheelbase_m + 1.35,
        tyres: 2,
        driven: false,
        liftable: true,
        lifted: false,
        permitted_kg: 7_500.0,
    }];
    let r = eval(&scenario(t, 11_000.0));
    let pos: Vec<&str> = r.axles.iter().map(|a| a.position.as_str()).collect();
    assert_eq!(pos, ["steer", "drive", "tag"]);
    assert_eq!(r.axles[1].unit, "rigid");
    let e = &r.energy_kwh;
    assert_eq!(e.roll_trailer, 0.0);
    assert!(rel(e.engine_positive, e.demand_sum()) < 1e-6);
    let sum: f64 = r.axles.iter().map(|a| a.load_kg).sum();
    assert!(rel(sum, r.subject.mass_kg) < 1e-9);
    assert_eq!(r.cost.breakdown.tyre_trailer_per_100km, 0.0);
    assert!(r.constraints.limits.trailer.is_none() && r.constraints.limits.rear_axles[0].ok);
}
