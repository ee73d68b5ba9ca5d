//! VECTO's driver (`[driver] model = "vecto"`): look-ahead coasting with its decision factor,
//! overspeed on descents, and VECTO's grade convention (the grade is a tangent), against hand
//! arithmetic, energy identities and VECTO's own `.vsum` for its generic Class 5 tractor.
//!
//! The `.vsum` comparison uses VECTO's own definitions (its `ModalDataContainer` extensions
//! `DecelerationTimeShare` and `AccelerationsNegative`): the share of the **total** time with
//! a < −0.125 m/s², and the mean of those accelerations (VECTO averages its ~0.5 s steps; on
//! our distance grid the analogue is the time-weighted mean). The shares at a < −0.05 m/s² of
//! the driving time are printed as well.

use std::path::{Path, PathBuf};

use tyreopt::formats::vecto_vehicle::*;
use tyreopt::mission::driver::{VehicleForDriver, compile, grade_sin_cos};
use tyreopt::mission::lookahead::{coasting_distance_m, decision_factor};
use tyreopt::mission::{AccelLimits, Cycle, DriverModel, DriverSettings, MissionSpec, RoadProfile};
use tyreopt::truck::Curve;
use tyreopt::tyre::RrcChoice;
use tyreopt::units::{G, kmh_to_mps};
use tyreopt::{Options, Scenario};

const KMH: f64 = 1.0 / 3.6;

/// VECTO's declaration `Truck.vacc` (VECTO 3.0.1), speeds in m/s.
fn vacc() -> AccelLimits {
    let v: Vec<f64> = [0.0, 25.0, 50.0, 60.0, 120.0]
        .iter()
        .map(|x| x * KMH)
        .collect();
    AccelLimits {
        acc: Curve::new("acc", v.clone(), vec![1.0, 1.0, 0.642857143, 0.5, 0.5]).unwrap(),
        dec: Curve::new("dec", v, vec![-1.0, -1.0, -1.0, -0.5, -0.5]).unwrap(),
    }
}

/// A 36 t combination with plenty of traction; the coasting drag rises linearly with speed.
fn veh() -> VehicleForDriver {
    VehicleForDriver {
        mass_kg: 36_000.0,
        effective_mass_kg: 37_100.0,
        cd_a_m2: 6.0,
        air_density_kg_m3: 1.188,
        max_traction_n: Curve::new("t", vec![0.0, 5.0, 30.0], vec![150e3, 100e3, 40e3]).unwrap(),
        coast_drag_n: Curve::new("c", vec![10.0, 30.0], vec![600.0, 1400.0]).unwrap(),
    }
}

fn settings(model: DriverModel, overspeed_kmh: f64) -> DriverSettings {
    DriverSettings {
        model,
        overspeed_kmh,
        ..DriverSettings::default()
    }
}

/// A road of rows (distance [m], target [km/h], grade [%]), no stops.
fn road(rows: &[(f64, f64, f64)]) -> RoadProfile {
    RoadProfile {
        name: "test".into(),
        distance_m: rows.iter().map(|r| r.0).collect(),
        target_speed_kmh: rows.iter().map(|r| r.1).collect(),
        grade_pct: rows.iter().map(|r| r.2).collect(),
        stop_s: vec![0.0; rows.len()],
        curvature_per_m: vec![0.0; rows.len()],
    }
}

fn run(r: &RoadProfile, s: &DriverSettings) -> Cycle {
    compile(r, s, &vacc(), &veh(), None, 1.0, 0.0).unwrap()
}

/// Node positions [m] of a cycle.
fn nodes_s(c: &Cycle) -> Vec<f64> {
    let mut s = vec![0.0];
    for d in &c.ds_m {
        s.push(s.last().unwrap() + d);
    }
    s
}

// ---------------------------------------------------------------------------------------------
// Grade convention
// ---------------------------------------------------------------------------------------------

#[test]
fn a_constant_6_pct_road_uses_sin_and_cos_of_atan() {
    let r = road(&[(0.0, 60.0, 6.0), (3000.0, 60.0, 6.0)]);
    let c = run(&r, &DriverSettings::default());
    // closed form: sin(atan 0.06) = 0.06/√1.0036, cos = 1/√1.0036
    let (s, k) = (0.06 / 1.0036f64.sqrt(), 1.0 / 1.0036f64.sqrt());
    assert!((s - 0.059_892_3).abs() < 1e-7);
    for i in 0..c.len() {
        assert!((c.sin_a[i] - s).abs() < 1e-14, "cell {i}: {}", c.sin_a[i]);
        assert!((c.cos_a[i] - k).abs() < 1e-14);
    }
    assert!((c.altitude_change_m - 180.0).abs() < 1e-9);
    // the grade work per metre of road: m·g·sin(atan g)
    let rise: f64 = c.sin_a.iter().zip(&c.ds_m).map(|(a, d)| a * d).sum();
    assert!((rise - 3000.0 * s).abs() < 1e-9);
    assert_eq!(
        grade_sin_cos(0.06),
        (0.06f64.atan().sin(), 0.06f64.atan().cos())
    );
}

#[test]
fn altitude_change_is_the_sum_of_row_length_times_grade() {
    // rows not on the 10 m grid, grades of both signs
    let rows = [
        (0.0, 80.0, 2.5),
        (1234.5, 80.0, -4.0),
        (2017.0, 70.0, 6.6),
        (2650.3, 70.0, -1.2),
        (4004.0, 70.0, 0.0),
    ];
    let by_hand = 1234.5 * 0.025
        + (2017.0 - 1234.5) * -0.04
        + (2650.3 - 2017.0) * 0.066
        + (4004.0 - 2650.3) * -0.012;
    for model in [DriverModel::Simple, DriverModel::Vecto] {
        let c = run(&road(&rows), &settings(model, 0.0));
        assert!(
            (c.altitude_change_m - by_hand).abs() < 1e-9,
            "{} vs {by_hand}",
            c.altitude_change_m
        );
        // merged cruise cells keep Σ sin α·ds and Σ cos α·ds of the fine cells
        let mut unmerged = settings(model, 0.0);
        unmerged.max_merged_step_m = 0.0;
        let f = run(&road(&rows), &unmerged);
        assert!(c.len() < f.len());
        let sum = |c: &Cycle, x: &[f64]| x.iter().zip(&c.ds_m).map(|(a, d)| a * d).sum::<f64>();
        assert!((sum(&c, &c.sin_a) - sum(&f, &f.sin_a)).abs() < 1e-9);
        assert!((sum(&c, &c.cos_a) - sum(&f, &f.cos_a)).abs() < 1e-9);
    }
}

// ---------------------------------------------------------------------------------------------
// Settings
// ---------------------------------------------------------------------------------------------

#[test]
fn model_and_overspeed_parse_and_validate() {
    let toml = "name = \"m\"\nroad = \"embedded:longhaul\"\npayload_kg = 1000.0\n\
                [driver]\nmodel = \"vecto\"\noverspeed_kmh = 2.5\n";
    let m: MissionSpec = tyreopt::formats::load::from_toml(toml, "m.toml").unwrap();
    assert_eq!(m.driver.model, DriverModel::Vecto);
    assert_eq!(m.driver.overspeed_kmh, 2.5);
    m.validate().unwrap();
    // defaults: the simple driver without overspeed
    let d = DriverSettings::default();
    assert_eq!((d.model, d.overspeed_kmh), (DriverModel::Simple, 0.0));
    let bad = toml.replace("\"vecto\"", "\"VECTO\"");
    assert!(tyreopt::formats::load::from_toml::<MissionSpec>(&bad, "m.toml").is_err());
    let key = |s: DriverSettings| match s.validate() {
        Err(tyreopt::Error::Invalid { field, .. }) => field,
        other => panic!("expected Invalid, got {other:?}"),
    };
    assert_eq!(
        key(settings(DriverModel::Simple, 5.0)),
        "mission.driver.overspeed_kmh"
    );
    assert_eq!(
        key(settings(DriverModel::Vecto, -1.0)),
        "mission.driver.overspeed_kmh"
    );
    assert_eq!(
        key(settings(DriverModel::Vecto, f64::NAN)),
        "mission.driver.overspeed_kmh"
    );
}

// ---------------------------------------------------------------------------------------------
// Look-ahead coasting
// ---------------------------------------------------------------------------------------------

#[test]
fn decision_factor_table_points_and_between() {
    // DF = 2.5 − 1.5·f_vel·f_vdrop; f_vel: (48, 0) (52, 1); f_vdrop: (9, 1) (11, 0) [km/h]
    let df = |vt: f64, drop: f64| decision_factor(vt * KMH, drop * KMH);
    assert!((df(80.0, 5.0) - 1.0).abs() < 1e-12);
    assert!((df(52.0, 9.0) - 1.0).abs() < 1e-12);
    assert!((df(48.0, 0.0) - 2.5).abs() < 1e-12);
    assert!((df(80.0, 11.0) - 2.5).abs() < 1e-12);
    assert!((df(50.0, 0.0) - 1.75).abs() < 1e-12); // f_vel = 0.5
    assert!((df(80.0, 10.0) - 1.75).abs() < 1e-12); // f_vdrop = 0.5
    assert!((df(51.0, 9.5) - (2.5 - 1.5 * 0.75 * 0.75)).abs() < 1e-12);
}

/// Coasting starts at the grid node nearest to s_drop − ΔE/(DF·F_coast), hand-computed.
#[test]
fn coasting_starts_where_the_energy_rule_says_on_a_flat_road() {
    let v = veh();
    let ds = 10.0;
    let k_air = 0.5 * 1.188 * 6.0;
    for (v_to, df_hand) in [(75.0, 1.0), (70.0, 1.75), (60.0, 2.5)] {
        let r = road(&[(0.0, 80.0, 0.0), (5000.0, v_to, 0.0), (7000.0, v_to, 0.0)]);
        let c = run(&r, &settings(DriverModel::Vecto, 0.0));
        let (v0, vj) = (80.0 * KMH, v_to * KMH);
        let de = 0.5 * v.effective_mass_kg * (v0 * v0 - vj * vj);
        // coast drag 600 + 40·(v − 10) N
        let f =
            k_air * 0.5 * (v0 * v0 + vj * vj) + v.mass_kg * G * 0.0065 + 600.0 + 40.0 * (v0 - 10.0);
        assert!((decision_factor(vj, v0 - vj) - df_hand).abs() < 1e-12);
        let d = de / (df_hand * f);
        assert!((coasting_distance_m(de, df_hand, f).unwrap() - d).abs() < 1e-9 * d);
        let s = nodes_s(&c);
        let first = c.coast.iter().position(|&x| x).expect("coasts");
        let start = s[first];
        println!("80 -> {v_to} km/h: DF {df_hand}, d_coast {d:.1} m, starts at {start} m");
        assert!(
            (start - (5000.0 - d)).abs() <= 0.5 * ds + 1e-9,
            "coasting starts at {start} m, rule says {} m",
            5000.0 - d
        );
        // before it the truck cruises at 80 km/h; at the drop it is at (or below) the target
        assert!(
            c.v_node_mps[..=first]
                .iter()
                .all(|x| (x - v0).abs() < 1e-12)
        );
        for (x, v) in s.iter().zip(&c.v_node_mps) {
            if *x >= 5000.0 - 1e-6 {
                assert!(*v <= vj + 1e-12, "{v} m/s at {x} m");
            }
        }
        // never above the target anywhere
        for i in 0..c.len() {
            assert!(c.v_node_mps[i + 1] <= c.v_target_mps[i] + 1e-12);
        }
    }
}

/// In every coasting cell the kinetic energy lost equals the work of the resisting forces:
/// ½·m_eff·(v0² − v1²) = (m·g·(RRC·cos α + sin α) + F_coast_drag(v0) + ½ρCdA·mean v²)·ds.
#[test]
fn coasting_cells_balance_kinetic_energy_and_resisting_work() {
    let v = veh();
    let k_air = 0.5 * 1.188 * 6.0;
    // a drop at the end of a gentle descent and one on a climb
    let r = road(&[
        (0.0, 80.0, 0.0),
        (2000.0, 80.0, -0.8),
        (5000.0, 62.0, 1.5),
        (8000.0, 80.0, 0.0),
        (9000.0, 55.0, 0.0),
        (11000.0, 55.0, 0.0),
    ]);
    let c = run(&r, &settings(DriverModel::Vecto, 0.0));
    let mut n = 0;
    for i in 0..c.len() {
        if !c.coast[i] {
            continue;
        }
        n += 1;
        let (v0, v1) = (c.v_node_mps[i], c.v_node_mps[i + 1]);
        let lost = 0.5 * v.effective_mass_kg * (v0 * v0 - v1 * v1);
        let work = (v.mass_kg * G * (0.0065 * c.cos_a[i] + c.sin_a[i])
            + v.coast_drag_n.at(v0)
            + k_air * c.v2_mean[i])
            * c.ds_m[i];
        assert!(
            (lost - work).abs() <= 1e-9 * work.abs(),
            "cell {i}: ΔKE {lost} J vs work {work} J"
        );
    }
    assert!(n > 20, "{n} coasting cells");
}

#[test]
fn below_50_kmh_there_is_no_coasting() {
    let r = road(&[
        (0.0, 45.0, 0.0),
        (3000.0, 20.0, 0.0),
        (4000.0, 45.0, -3.0),
        (8000.0, 45.0, 0.0),
    ]);
    let simple = run(&r, &DriverSettings::default());
    for os in [0.0, 5.0] {
        let c = run(&r, &settings(DriverModel::Vecto, os));
        assert!(c.coast.iter().all(|x| !x));
        // nothing to decide: the trace is the simple driver's, bit for bit (no overspeed below
        // 50 km/h either)
        assert_eq!(c.v_node_mps, simple.v_node_mps);
    }
}

// ---------------------------------------------------------------------------------------------
// Overspeed
// ---------------------------------------------------------------------------------------------

#[test]
fn overspeed_is_reached_on_a_long_descent_and_never_exceeded() {
    let r = road(&[
        (0.0, 80.0, 0.0),
        (1000.0, 80.0, -5.0),
        (9000.0, 80.0, 0.0),
        (15000.0, 80.0, 0.0),
    ]);
    let cap = 85.0 * KMH;
    let c = run(&r, &settings(DriverModel::Vecto, 5.0));
    let vmax = c.v_node_mps.iter().cloned().fold(0.0, f64::max);
    assert!(vmax <= cap + 1e-12, "{} km/h", vmax * 3.6);
    assert!(
        vmax >= cap - 1e-9,
        "the cap is reached: {} km/h",
        vmax * 3.6
    );
    // the speed gained is given back by coasting after the descent, not by braking: the truck
    // is above 80 km/h for a while after the descent ends and decelerates gently
    let s = nodes_s(&c);
    let end = s.iter().position(|x| *x >= 9000.0 - 1e-6).unwrap();
    assert!(c.v_node_mps[end + 5] > 80.0 * KMH + 0.1);
    for i in end..c.len() {
        assert!(c.accel_mps2[i] > -0.2, "cell {i}: {}", c.accel_mps2[i]);
    }
    // without overspeed, and for the simple driver, the target holds
    for c in [
        run(&r, &settings(DriverModel::Vecto, 0.0)),
        run(&r, &DriverSettings::default()),
    ] {
        let vmax = c.v_node_mps.iter().cloned().fold(0.0, f64::max);
        assert!(vmax <= 80.0 * KMH + 1e-12);
    }
    // a target of 50 km/h or less allows none
    let slow = road(&[(0.0, 50.0, 0.0), (1000.0, 50.0, -5.0), (9000.0, 50.0, 0.0)]);
    let c = run(&slow, &settings(DriverModel::Vecto, 5.0));
    assert!(c.v_node_mps.iter().all(|v| *v <= 50.0 * KMH + 1e-12));
}

// ---------------------------------------------------------------------------------------------
// The simple driver is what it was
// ---------------------------------------------------------------------------------------------

/// On a flat road the grade law does not enter: the simple trace is the documented envelope —
/// the node limit, the `.vacc` braking curve back from every lower limit, and the forward pass
/// at min(.vacc, traction − resistances) — recomputed here from the module docs, bit for bit.
#[test]
fn simple_trace_on_a_flat_road_is_the_documented_envelope() {
    let r = road(&[
        (0.0, 60.0, 0.0),
        (800.0, 85.0, 0.0),
        (4000.0, 40.0, 0.0),
        (4500.0, 70.0, 0.0),
        (7000.0, 70.0, 0.0),
    ]);
    let s = DriverSettings {
        max_merged_step_m: 0.0, // compare node by node
        ..DriverSettings::default()
    };
    let c = run(&r, &s);
    let (lim, v) = (vacc(), veh());
    let n = c.len();
    let ds = 7000.0 / n as f64;
    // node limits: the lower of the neighbouring cells' targets (rows hold to the next row)
    let target = |x: f64| {
        let k = r.distance_m.iter().rposition(|d| *d <= x).unwrap();
        kmh_to_mps(r.target_speed_kmh[k])
    };
    let cell_t: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b) = (i as f64 * ds, (i + 1) as f64 * ds);
            // lowest target among rows overlapping [a, b)
            let mut t = target(a);
            for (k, d) in r.distance_m.iter().enumerate() {
                if *d > a && *d < b {
                    t = t.min(kmh_to_mps(r.target_speed_kmh[k]));
                }
            }
            t
        })
        .collect();
    let mut w: Vec<f64> = (0..=n)
        .map(|j| {
            let l = if j > 0 { cell_t[j - 1] } else { f64::INFINITY };
            let rr = if j < n { cell_t[j] } else { f64::INFINITY };
            l.min(rr)
        })
        .collect();
    for i in (0..n).rev() {
        let dec = -lim.dec.at(w[i + 1]).min(-1e-3);
        w[i] = w[i].min((w[i + 1] * w[i + 1] + 2.0 * dec * ds).sqrt());
    }
    let k_air = 0.5 * v.air_density_kg_m3 * v.cd_a_m2;
    for i in 0..n {
        let vq = w[i].max(1.0);
        let f_res = v.mass_kg * G * (0.0065 * 1.0 + 0.0) + k_air * vq * vq;
        let a_trac = ((1.0 - 10.0 / 100.0) * v.max_traction_n.at(vq) - f_res) / v.effective_mass_kg;
        let a = lim.acc.at(w[i]).min(a_trac);
        let v1 = (w[i] * w[i] + 2.0 * a * ds).max(0.0).sqrt();
        w[i + 1] = w[i + 1].min(v1);
    }
    assert_eq!(c.v_node_mps.len(), w.len());
    for (j, (a, b)) in c.v_node_mps.iter().zip(&w).enumerate() {
        assert_eq!(a.to_bits(), b.to_bits(), "node {j}: {a} vs {b}");
    }
}

// ---------------------------------------------------------------------------------------------
// VECTO's generic Class 5 on LongHaul at the reference load, vs its .vsum
// ---------------------------------------------------------------------------------------------

fn c5_job() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/vecto/class5-tractor-4x2_vecto3.x/Class5_Tractor_DECL.vecto")
}

/// VECTO's `.vsum` row 3-1 (LongHaul, 19 300 kg): DecelerationTimeShare [%], a_neg [m/s²].
const VSUM_DEC_SHARE_PCT: f64 = 4.6476;
const VSUM_A_NEG: f64 = -0.4221;

/// The Class 5 job's compiled drive on mission `m`, as `evaluate --vecto-job` builds it (the
/// cross-wind CdA weighted over the drive).
fn class5(m: &MissionSpec) -> tyreopt::Compiled {
    class5_with_fitment(m).0
}

/// [`class5`] with the job's fitment.
fn class5_with_fitment(m: &MissionSpec) -> (tyreopt::Compiled, tyreopt::Fitment) {
    let opts = Options {
        rrc_model: RrcChoice::Declared,
        ..Options::default()
    };
    let compiled = |v: &VectoVehicle| {
        let i = Scenario {
            truck: v.truck.clone(),
            fitment: v.fitment.clone(),
            mission: m.clone(),
            options: opts.clone(),
        }
        .load()
        .unwrap();
        (i.compile().unwrap(), i.fitment)
    };
    let v0 = load_vecto_job(&c5_job(), 19_300.0, None, CrossWind::None).unwrap();
    let cda = cycle_weighted_crosswind_cda_m2(
        compiled(&v0).0.cycle(),
        v0.declared_cd_a_m2,
        &CROSSWIND_TRACTOR_SEMITRAILER,
    )
    .unwrap();
    let v = load_vecto_job(
        &c5_job(),
        19_300.0,
        None,
        CrossWind::Effective { cd_a_m2: cda },
    )
    .unwrap();
    compiled(&v)
}

/// (share of `of_total` or driving time with a < `th` [%], its time-weighted mean a [m/s²]).
fn decel_share(c: &Cycle, th: f64, of_total: bool) -> (f64, f64) {
    let (mut t, mut at) = (0.0, 0.0);
    for i in 0..c.len() {
        if c.accel_mps2[i] < th {
            t += c.dt_s[i];
            at += c.accel_mps2[i] * c.dt_s[i];
        }
    }
    let base = if of_total {
        c.duration_s
    } else {
        c.duration_s - c.standstill_s
    };
    (100.0 * t / base, at / t)
}

#[test]
fn class5_longhaul_decelerates_like_vecto() {
    let before = vecto_mission("LongHaul (VECTO)", "embedded:longhaul", 19_300.0).unwrap();
    let after =
        vecto_job_mission("LongHaul (VECTO)", "embedded:longhaul", 19_300.0, &c5_job()).unwrap();
    assert_eq!(before.driver.model, DriverModel::Simple);
    assert_eq!(after.driver.model, DriverModel::Vecto);
    assert_eq!(after.driver.overspeed_kmh, 5.0); // the job's mode is "Overspeed"
    let (cb, ca) = (class5(&before), class5(&after));
    let (b, a) = (cb.cycle(), ca.cycle());
    let (sb, mb) = decel_share(b, -0.125, true);
    let (sa, ma) = decel_share(a, -0.125, true);
    let (sb5, mb5) = decel_share(b, -0.05, false);
    let (sa5, ma5) = decel_share(a, -0.05, false);
    println!(
        "VECTO .vsum: a < -0.125 m/s² {VSUM_DEC_SHARE_PCT:.2} % of the time at {VSUM_A_NEG:.3} m/s²"
    );
    println!(
        "simple: {sb:.2} % at {mb:.3} m/s² (a < -0.05: {sb5:.2} % of driving time at {mb5:.3}), total {:.1} s",
        b.duration_s
    );
    println!(
        "vecto:  {sa:.2} % at {ma:.3} m/s² (a < -0.05: {sa5:.2} % of driving time at {ma5:.3}), total {:.1} s, {} coasting cells",
        a.duration_s,
        a.coast.iter().filter(|x| **x).count()
    );
    // the simple driver brakes late and hard; VECTO's coasts early and gently
    let near = |share: f64, mean: f64| {
        (share - VSUM_DEC_SHARE_PCT).abs() < 0.6 && (mean - VSUM_A_NEG).abs() < 0.06
    };
    assert!(!near(sb, mb), "the simple driver: {sb} % at {mb}");
    assert!(near(sa, ma), "the vecto driver: {sa} % at {ma}");
    assert!((sa - VSUM_DEC_SHARE_PCT).abs() < (sb - VSUM_DEC_SHARE_PCT).abs());
    assert!((ma - VSUM_A_NEG).abs() < (mb - VSUM_A_NEG).abs());
    // the trace stays drivable: within the .vacc limits, never above target + 5 km/h
    let lim = ca.mission().limits().clone();
    for i in 0..a.len() {
        let (v0, v1) = (a.v_node_mps[i], a.v_node_mps[i + 1]);
        assert!(a.accel_mps2[i] <= lim.acc.at(v0) + 1e-9, "cell {i}");
        assert!(
            a.accel_mps2[i] >= lim.dec.at(v0).min(lim.dec.at(v1)) - 1e-9,
            "cell {i}"
        );
        assert!(v1 <= a.v_target_mps[i] + 5.0 * KMH + 1e-9, "cell {i}");
    }
}

/// The coasting drag of the Class 5 at 80 km/h: top gear (its engine speed is above
/// 1.1 × idle), −(T_drag − P_aux/ω)·i/(η·r) from the engine's drag curve; none at standstill.
#[test]
fn class5_coasting_drag_is_the_motored_engine_through_the_top_gear() {
    let m = vecto_job_mission("LH", "embedded:longhaul", 19_300.0, &c5_job()).unwrap();
    let c = class5(&m);
    let dl = &c.tables().driveline;
    let (r, _) = c.truck().planning_wheel();
    let curve = tyreopt::mission::lookahead::coast_drag_curve(
        &dl.engine,
        &dl.total_ratio,
        &dl.efficiency,
        dl.aux_w,
        r,
    )
    .unwrap();
    let v = 80.0 * KMH;
    let top = dl.total_ratio.len() - 1;
    let w_eng = v / r * dl.total_ratio[top]; // rad/s
    let n = w_eng * 30.0 / std::f64::consts::PI;
    assert!(n > 1.1 * dl.engine.idle_speed_rpm);
    let by_hand =
        -(dl.engine.drag_nm(n) - dl.aux_w / w_eng) * dl.total_ratio[top] / (dl.efficiency[top] * r);
    println!("Class 5 coasting drag at 80 km/h: {by_hand:.0} N at {n:.0} rpm");
    // the curve is tabulated every 0.2 m/s: compare at a node
    let v_node = (v / 0.2).round() * 0.2;
    let w2 = v_node / r * dl.total_ratio[top];
    let n2 = w2 * 30.0 / std::f64::consts::PI;
    let at_node =
        -(dl.engine.drag_nm(n2) - dl.aux_w / w2) * dl.total_ratio[top] / (dl.efficiency[top] * r);
    assert!((curve.at(v_node) - at_node).abs() < 1e-6 * at_node);
    assert!(by_hand > 500.0 && by_hand < 3000.0);
    assert_eq!(curve.at(0.0), 0.0);
}

/// Every shipped road compiles under the vecto driver into a drivable trace.
#[test]
fn every_embedded_road_gives_a_drivable_vecto_trace() {
    for road in ["embedded:longhaul", "embedded:regional", "embedded:urban"] {
        let mut m = vecto_job_mission("m", road, 19_300.0, &c5_job()).unwrap();
        m.driver.overspeed_kmh = 5.0;
        let (c, fit) = class5_with_fitment(&m);
        let cy = c.cycle();
        let lim = c.mission().limits().clone();
        for i in 0..cy.len() {
            let (v0, v1) = (cy.v_node_mps[i], cy.v_node_mps[i + 1]);
            assert!(
                cy.dt_s[i].is_finite() && cy.dt_s[i] > 0.0,
                "{road} cell {i}"
            );
            assert!(cy.accel_mps2[i] <= lim.acc.at(v0) + 1e-9, "{road} cell {i}");
            // no harder than the .vacc deceleration (on climbs the traction may slow it more)
            assert!(
                cy.sin_a[i] > 0.0 || cy.accel_mps2[i] >= lim.dec.at(v0).min(lim.dec.at(v1)) - 1e-9,
                "{road} cell {i}"
            );
            assert!(
                v1 <= cy.v_target_mps[i] + 5.0 * KMH + 1e-9,
                "{road} cell {i}"
            );
        }
        // and the drive loop drives it
        let r = c.evaluate(&fit).unwrap();
        assert!(r.energy_kwh.engine_positive > 0.0);
    }
}
