//! Tests of `truck::shift_polygon` (VECTO 3.x AMT shift polygons and shift strategy) on the
//! Class 5 tractor of `data/vecto/class5-tractor-4x2_vecto3.x/`: its 325 kW engine (`325kW.vfld`,
//! idle 600 rpm from `Engine_325kW_12.7l.veng`) and the 12-gear AMT (`AMT_12.vgbx`, axle 2.64).
//! `Class5_Tractor.vveh` gives `rdyn` 0, so VECTO takes the drive wheel's dynamic radius from the
//! declaration `Wheels.csv`: 315/70 R22.5, D = 1012.5 mm, r_dyn = D·3.03/(2π) = 488.2675 mm.
//!
//! Hand arithmetic on the full-load curve (read off the file):
//! - 1400–1800 rpm: T = 2134 − 1.03·(n − 1400) = 3576 − 1.03·n (8.24 N·m per 8 rpm);
//!   1800–2000 rpm: T = 1722 − 2.345·(n − 1800) = 5943 − 2.345·n (18.76 N·m per 8 rpm);
//!   600–1000 rpm: T = 1188 + 2.365·(n − 600); 1000–1400 rpm: 2134 N·m (T_max);
//!   the most negative drag torque is −312 N·m (at 2200 rpm).
//! - Rated speed: T·n peaks at n = 3576/(2·1.03) = 1735.92 rpm (inside 1400–1800), T = 1788.0,
//!   P = 1735.92·1788·π/30 = 325.03 kW.
//! - n95h: (5943 − 2.345·n)·n = 0.95·1735.92·1788 → n = 1857.33 rpm (the larger root).
//! - n_85 = 85/3.6 / 0.4882675 · 2.64 · 1.0 rad/s = 127.66 rad/s = 1219.08 rpm < n_rated, so
//!   n_vhigh = 1219.08; diffRatio = 1.28/1.0 − 1 = 0.28.
//! - P1 = (300, 0); P2 = (660, 0); P3 = (0.9·1219.08, 2134) = (1097.18, 2134);
//!   P4 = (1219.08·(1 + 0.28/3), 0) = (1332.87, 0); P5 = (1857.33, 2134);
//!   P6 = (660, 2134·(660 − 300)/(1097.18 − 300)) = (660, 963.70);
//!   P7 = (1332.87, 2134·(1332.87 − 660)/(1857.33 − 660)) = (1332.87, 1199.25).
//! - Downshift: slope (2134 − 963.70)/(1097.18 − 660) = 2.6769 N·m/rpm; the line through P3
//!   already lies below 0.98·T_FL at every curve point below 0.95·P3.n = 1042.3 rpm (the
//!   tightest, 1040 rpm: line 2134 − 2.6769·57.18 = 1980.9 < 0.98·2134 = 2091.3), so it is only
//!   extended to 1.1·2134 = 2347.4 N·m at 1097.18 + 213.4/2.6769 = 1176.89 rpm. Line:
//!   (660, −343.2) → (660, 963.70) → (1176.89, 2347.4), the same for gears 2–12.
//! - Upshift: the mapped next-gear line (x·1.07·r, y/r, r = i_g/i_{g+1} ≤ 1.298 here) has slope
//!   2.6769/(1.07·r²) ≥ 1.485 and lies at 1360 N·m or more at P4.n and at 2139 N·m or more at
//!   P5.n, above P7→P5 (1199.25 → 2134), so up to T_max the upshift line is P4 → P7 → P5 for
//!   every gear, its first torque −343.2.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use proptest::prelude::*;
use tyreopt::formats;
use tyreopt::truck::shift_polygon::{
    AmtSettings, AmtShifter, EngineSpeeds, GearOp, ShiftPolygons, ShiftReason, declaration_points,
    n95h_speed_rpm, rated_speed,
};
use tyreopt::truck::{Engine, EngineData};

const R_DYN: f64 = 0.488_267_5;
const AXLE: f64 = 2.64;
const RATIOS: [f64; 12] = [
    14.93, 11.64, 9.02, 7.04, 5.64, 4.4, 3.39, 2.65, 2.05, 1.6, 1.28, 1.0,
];
const IDLE: f64 = 600.0;

fn class5_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/vecto/class5-tractor-4x2_vecto3.x")
}

fn class5_engine() -> Engine {
    let map = formats::read_vmap_file(&class5_dir().join("325kW.vmap")).unwrap();
    let fl = formats::read_vfld_file(&class5_dir().join("325kW.vfld")).unwrap();
    Engine::new(
        &EngineData {
            map_speed_rpm: map.speed_rpm,
            map_torque_nm: map.torque_nm,
            map_fuel_g_per_h: map.fuel_g_per_h,
            curve_speed_rpm: fl.speed_rpm,
            full_load_nm: fl.full_load_nm,
            drag_nm: fl.drag_nm,
            idle_speed_rpm: IDLE,
        },
        "325kW",
    )
    .unwrap()
}

// hand values (module docs)
const N_RATED: f64 = 3576.0 / 2.06;
fn n95h_hand() -> f64 {
    let c = 0.95 * N_RATED * (3576.0 - 1.03 * N_RATED);
    (5943.0 + (5943.0f64.powi(2) - 4.0 * 2.345 * c).sqrt()) / (2.0 * 2.345)
}
fn n85_hand() -> f64 {
    85.0 / 3.6 / R_DYN * AXLE * 1.0 * 30.0 / PI
}
/// Upshift speed of P4 → P7 → P5 at torque t (hand values), t in [0, 2134].
fn upshift_speed_hand(t: f64) -> f64 {
    let n_vhigh = n85_hand();
    let p4 = n_vhigh * (1.0 + 0.28 / 3.0);
    let n95 = n95h_hand();
    let p7 = 2134.0 * (p4 - 660.0) / (n95 - 660.0);
    if t <= p7 {
        p4
    } else {
        p4 + (t - p7) * (n95 - p4) / (2134.0 - p7)
    }
}
/// Downshift torque at n (hand values), 660 < n <= 1176.89.
fn downshift_torque_hand(n: f64) -> f64 {
    let p3x = 0.9 * n85_hand();
    let p6y = 2134.0 * (660.0 - 300.0) / (p3x - 300.0);
    p6y + (2134.0 - p6y) / (p3x - 660.0) * (n - 660.0)
}

fn polygons(engine: &Engine) -> ShiftPolygons {
    ShiftPolygons::declaration(engine, &RATIOS, AXLE, R_DYN, &[]).unwrap()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn the_gearbox_file_has_the_ratios_used_here() {
    let gb = formats::read_vgbx_file(&class5_dir().join("AMT_12.vgbx")).unwrap();
    assert_eq!(gb.gear_ratios, RATIOS.to_vec());
    assert_eq!(gb.axle_ratio, AXLE);
}

#[test]
fn rated_speed_and_n95h_match_the_closed_forms() {
    let e = class5_engine();
    let (n, p) = rated_speed(&e.full_load);
    assert!(close(n, 1735.92, 0.01), "{n}");
    assert!(close(p, 325_032.0, 5.0), "{p}");
    assert!(close(n, N_RATED, 1e-6));
    let n95 = n95h_speed_rpm(&e.full_load).unwrap();
    assert!(close(n95, 1857.33, 0.01), "{n95}");
    assert!(close(n95, n95h_hand(), 1e-6));
    let s = EngineSpeeds::of(&e).unwrap();
    assert_eq!(s.idle_rpm, 600.0);
    // clutch-closing speed 600 + 0.065·(1735.92 − 600) = 673.83 rpm
    assert!(close(s.clutch_closing_rpm(0.065), 673.83, 0.01));
}

#[test]
fn declaration_points_p1_to_p7_for_class5() {
    let e = class5_engine();
    let p = declaration_points(&e, &RATIOS, AXLE, R_DYN).unwrap();
    assert!(close(p.n_85_top_rpm, 1219.08, 0.01), "{}", p.n_85_top_rpm);
    assert!(close(p.n_vhigh_rpm, 1219.08, 0.01));
    assert_eq!(p.p1, (300.0, 0.0));
    assert_eq!(p.p2, (660.0, 0.0));
    assert!(
        close(p.p3.0, 1097.18, 0.01) && close(p.p3.1, 2134.0, 1e-9),
        "{:?}",
        p.p3
    );
    assert!(close(p.p4.0, 1332.87, 0.01) && p.p4.1 == 0.0, "{:?}", p.p4);
    assert!(
        close(p.p5.0, 1857.33, 0.01) && p.p5.1 == 2134.0,
        "{:?}",
        p.p5
    );
    assert!(
        close(p.p6.0, 660.0, 1e-9) && close(p.p6.1, 963.70, 0.01),
        "{:?}",
        p.p6
    );
    assert!(
        close(p.p7.0, 1332.87, 0.01) && close(p.p7.1, 1199.25, 0.01),
        "{:?}",
        p.p7
    );
    assert_eq!(p.t_max_nm, 2134.0);
    assert_eq!(p.t_drag_max_nm, -312.0);
}

#[test]
fn downshift_lines_for_class5() {
    let e = class5_engine();
    let sp = polygons(&e);
    assert_eq!(sp.num_gears(), 12);
    assert!(sp.down(0).is_none(), "first gear has no downshift line");
    for g in 1..12 {
        let pts = sp.down(g).unwrap().points();
        assert_eq!(pts.len(), 3);
        assert!(close(pts[0].0, 660.0, 1e-9) && close(pts[0].1, -343.2, 1e-9));
        assert!(close(pts[1].0, 660.0, 1e-9) && close(pts[1].1, 963.70, 0.01));
        assert!(close(pts[2].0, 1176.89, 0.01) && close(pts[2].1, 2347.4, 1e-9));
    }
}

#[test]
fn downshift_line_lies_below_98_percent_of_full_load() {
    let e = class5_engine();
    let sp = polygons(&e);
    let l = sp.down(5).unwrap();
    let limit = 0.95 * 0.9 * n85_hand();
    for (&n, &t) in e.full_load.x.iter().zip(&e.full_load.y) {
        if n > 660.0 && n < limit {
            assert!(l.torque_at(n) <= 0.98 * t + 1e-9, "{n}: {}", l.torque_at(n));
        }
    }
}

/// A toy engine with a dip at 1000 rpm so that the downshift line has to move down.
#[test]
fn downshift_line_moves_down_by_the_tightest_point() {
    // Full load 600: 700, 1000: 1000 (a dip), 1400: 2000, ...; P3.y = T_FL(1097.18) =
    // 1000 + 1000·97.18/400 = 1242.95; P6.y = 1242.95·360/797.18 = 561.31; slope
    // (1242.95 − 561.31)/437.18 = 1.55917. Offsets T − k·n: through P3 1242.95 − 1710.67 =
    // −467.72; 600 rpm: 686 − 935.50 = −249.50; 1000 rpm: 980 − 1559.17 = −579.17 (tightest).
    // Corrected P6 = (660, 1.55917·660 − 579.17 = 449.88); end at 1.1·2000 = 2200 N·m:
    // (2200 + 579.17)/1.55917 = 1782.46 rpm.
    let xs = vec![600.0, 1000.0, 1400.0, 1800.0, 2000.0, 2200.0];
    let mut d = EngineData {
        map_speed_rpm: vec![],
        map_torque_nm: vec![],
        map_fuel_g_per_h: vec![],
        curve_speed_rpm: xs.clone(),
        full_load_nm: vec![700.0, 1000.0, 2000.0, 1700.0, 1200.0, 0.0],
        drag_nm: vec![-100.0, -120.0, -150.0, -200.0, -250.0, -300.0],
        idle_speed_rpm: 600.0,
    };
    for &s in &xs {
        for &t in &[-300.0, 0.0, 1000.0, 2100.0] {
            d.map_speed_rpm.push(s);
            d.map_torque_nm.push(t);
            d.map_fuel_g_per_h.push(1000.0 + t.max(0.0) * s / 100.0);
        }
    }
    let e = Engine::new(&d, "dip").unwrap();
    let sp = ShiftPolygons::declaration(&e, &RATIOS, AXLE, R_DYN, &[]).unwrap();
    let pts = sp.down(1).unwrap().points();
    assert!(close(pts[0].1, -330.0, 1e-9), "1.1 × −300: {pts:?}");
    assert!(
        close(pts[1].0, 660.0, 1e-9) && close(pts[1].1, 449.88, 0.02),
        "{pts:?}"
    );
    assert!(
        close(pts[2].0, 1782.46, 0.05) && close(pts[2].1, 2200.0, 1e-9),
        "{pts:?}"
    );
}

#[test]
fn upshift_lines_for_class5_follow_p4_p7_p5() {
    let e = class5_engine();
    let sp = polygons(&e);
    assert!(sp.up(11).is_none(), "top gear has no upshift line");
    for g in 0..11 {
        let l = sp.up(g).unwrap();
        let pts = l.points();
        assert!(
            close(pts[0].0, 1332.87, 0.01) && close(pts[0].1, -343.2, 1e-9),
            "{pts:?}"
        );
        for k in 0..=40 {
            let t = 2134.0 * k as f64 / 40.0;
            let n = l.speed_at(t);
            assert!(
                close(n, upshift_speed_hand(t), 1e-6),
                "gear {g} at {t}: {n}"
            );
        }
    }
}

#[test]
fn upshift_line_lies_right_of_the_next_gears_downshift_line() {
    let e = class5_engine();
    let sp = polygons(&e);
    for g in 0..11 {
        let r = RATIOS[g] / RATIOS[g + 1];
        let up = sp.up(g).unwrap();
        let down_next = sp.down(g + 1).unwrap();
        for k in 0..=40 {
            // gear g torque t is t·r in gear g+1; that speed n' is n'·r in gear g
            let t = 2134.0 * k as f64 / 40.0;
            let mapped = r * down_next.speed_at(t * r);
            assert!(up.speed_at(t) > mapped, "gear {g}, {t} N·m");
        }
    }
}

#[test]
fn below_and_above_on_either_side_of_the_lines() {
    let e = class5_engine();
    let sp = polygons(&e);
    let g = 5;
    // downshift line at 800 rpm: 963.70 + 2.6769·140 = 1338.5 N·m
    let t_ds = downshift_torque_hand(800.0);
    assert!(close(t_ds, 1338.47, 0.02), "{t_ds}");
    assert!(sp.below_downshift(g, 800.0, t_ds + 20.0));
    assert!(!sp.below_downshift(g, 800.0, t_ds - 20.0));
    assert!(
        sp.below_downshift(g, 650.0, 0.0),
        "left of the vertical part at 660 rpm"
    );
    assert!(
        !sp.below_downshift(g, 1200.0, 2300.0),
        "beyond the line's end (1176.9 rpm)"
    );
    assert!(
        !sp.below_downshift(0, 500.0, 2000.0),
        "first gear never shifts down"
    );
    // upshift line: vertical at 1332.87 rpm up to 1199.25 N·m, then to P5
    assert!(sp.above_upshift(g, 1400.0, 1000.0));
    assert!(!sp.above_upshift(g, 1300.0, 500.0));
    // at 1600 N·m the line is at 1332.87 + 400.75·524.46/934.75 = 1557.7 rpm
    assert!(close(upshift_speed_hand(1600.0), 1557.72, 0.02));
    assert!(!sp.above_upshift(g, 1540.0, 1600.0));
    assert!(sp.above_upshift(g, 1575.0, 1600.0));
    assert!(
        !sp.above_upshift(11, 2500.0, 0.0),
        "top gear never shifts up"
    );
}

#[test]
fn a_max_input_speed_clips_the_upshift_line() {
    let e = class5_engine();
    let mut max = vec![None; 12];
    max[4] = Some(1500.0);
    let sp = ShiftPolygons::declaration(&e, &RATIOS, AXLE, R_DYN, &max).unwrap();
    let l = sp.up(4).unwrap();
    // below 1500 rpm the line is unchanged (torques up to the line's value at 1500 rpm,
    // 1199.25 + (1500 − 1332.87)·934.75/524.46 = 1497.1 N·m), above it vertical at 1500 rpm
    assert!(close(l.speed_at(1000.0), 1332.87, 0.01));
    assert!(close(l.speed_at(1400.0), upshift_speed_hand(1400.0), 1e-6));
    assert!(close(l.speed_at(2000.0), 1500.0, 1e-9));
    assert!(sp.above_upshift(4, 1510.0, 2000.0));
    assert_eq!(sp.up(5), polygons(&e).up(5));
    assert!(ShiftPolygons::declaration(&e, &RATIOS, AXLE, R_DYN, &[None; 3]).is_err());
}

#[test]
fn bad_gearing_is_an_error_naming_the_field() {
    let e = class5_engine();
    let err = ShiftPolygons::declaration(&e, &[3.0, 4.0], AXLE, R_DYN, &[])
        .unwrap_err()
        .to_string();
    assert!(err.contains("gear_ratios"), "{err}");
    let err = ShiftPolygons::declaration(&e, &RATIOS, -1.0, R_DYN, &[])
        .unwrap_err()
        .to_string();
    assert!(err.contains("axle_ratio"), "{err}");
    let err = ShiftPolygons::declaration(&e, &[2.0], AXLE, R_DYN, &[])
        .unwrap_err()
        .to_string();
    assert!(err.contains("gear_ratios"), "{err}");
}

// =============================================================================================
// A simple vehicle for the shifter: m = 35 t, CdA 6 m², RRC 0.006, driveline efficiency 1.
// =============================================================================================

const M: f64 = 35_000.0;
const CDA: f64 = 6.0;
const RRC: f64 = 0.006;
const RHO: f64 = 1.188; // VECTO's air density [kg/m³]
const GRAV: f64 = 9.806_65;

struct Vehicle {
    engine: Engine,
}

impl Vehicle {
    /// Driving resistance [N] at v [m/s] on grade `s` (rise/run).
    fn resistance(&self, v: f64, s: f64) -> f64 {
        let a = s.atan();
        0.5 * RHO * CDA * v * v + M * GRAV * (RRC * a.cos() + a.sin())
    }
    /// Gearbox input speed [rpm] in gear g at v [m/s].
    fn n_rpm(&self, g: usize, v: f64) -> f64 {
        v / R_DYN * AXLE * RATIOS[g] * 30.0 / PI
    }
    /// Full-load acceleration [m/s²] in gear g at v.
    fn accel_full_load(&self, g: usize, v: f64, s: f64) -> f64 {
        let n = self.n_rpm(g, v);
        let p_fl = self.engine.full_load_nm(n) * n * PI / 30.0;
        (p_fl / v - self.resistance(v, s)) / M
    }
    /// The operating point in gear g when the driver wants acceleration `a_des` [m/s²] at v on
    /// grade s: the acceleration is limited to what full load gives in that gear (the driver
    /// model backs off to full load, as VECTO's does).
    fn op(&self, g: usize, v: f64, a_des: f64, s: f64) -> GearOp {
        let n = self.n_rpm(g, v);
        let w = n * PI / 30.0;
        let a_fl = self.accel_full_load(g, v, s);
        let a = a_des.min(a_fl);
        let f = M * a + self.resistance(v, s);
        let t_in = f * R_DYN / (AXLE * RATIOS[g]);
        GearOp {
            n_rpm: n,
            t_in_nm: t_in,
            p_eng_w: t_in * w,
            p_full_load_w: self.engine.full_load_nm(n) * w,
            accel_possible_mps2: a_fl,
        }
    }
}

fn vehicle() -> Vehicle {
    Vehicle {
        engine: class5_engine(),
    }
}

fn shifter(v: &Vehicle) -> AmtShifter {
    AmtShifter::new(
        polygons(&v.engine),
        AmtSettings::default(),
        EngineSpeeds::of(&v.engine).unwrap(),
    )
    .unwrap()
}

#[test]
fn start_gear_follows_the_start_rule() {
    // At 2 m/s: gear 4 (7.04) turns 2/0.4882675·2.64·7.04·30/π = 727.0 rpm, gear 5 582.4 rpm <
    // the clutch-closing 673.8 rpm, so gear 4 is the highest start gear. On the flat with
    // 0.6 m/s²: P = (35000·0.6 + 2073.7)·2 = 46.1 kW against full load 1488.4 N·m · 76.13 rad/s
    // = 113.3 kW: reserve 0.59 >= 0.2, gear 4 (index 3).
    let veh = vehicle();
    let mut s = shifter(&veh);
    assert_eq!(s.start_gear(0.0, |g| veh.op(g, 2.0, 0.6, 0.0)), 3);
    // On 10 %: + 35000·9.80665·sin(atan 0.1) = 34 152 N, P = 114.5 kW > 113.3 kW in gear 4;
    // gear 3 (9.02) at 931.5 rpm: full load 1972.0 N·m · 97.55 = 192.4 kW, reserve 0.40: index 2.
    assert_eq!(s.start_gear(0.0, |g| veh.op(g, 2.0, 0.6, 0.1)), 2);
    assert_eq!(s.gear(), 2);
}

#[test]
fn emergency_downshift_below_idle_ignores_the_timers() {
    // Upshift 7 -> 10 at t = 100 s (see skip test), then at 100.5 s the vehicle is at 9 m/s:
    // gear 10 (index) turns 9/0.4882675·2.64·1.28·30/π = 594.8 rpm < 600 -> index 9 (743.5 rpm).
    let veh = vehicle();
    let mut s = shifter(&veh);
    s.set_gear(7).unwrap();
    let light = |g: usize| veh.op(g, 12.5, 0.0, 0.0);
    assert_eq!(s.next_gear(100.0, true, light), 10);
    let g = s.next_gear(100.5, true, |g| veh.op(g, 9.0, 0.0, 0.0));
    assert_eq!(g, 9);
    assert_eq!(s.last_shift().unwrap().reason, ShiftReason::Emergency);
    // and in the first gear below idle nothing happens (the clutch slips)
    let mut s = shifter(&veh);
    s.set_gear(0).unwrap();
    assert_eq!(s.next_gear(0.0, true, |g| veh.op(g, 0.5, 0.5, 0.0)), 0);
}

#[test]
fn emergency_upshift_at_n95h() {
    // 80 km/h in gear 7 (3.39): 22.22/0.4882675·2.64·3.39·30/π = 3890 rpm; 2.65: 3040; 2.05:
    // 2352; 1.6: 1835.9 < n95h 1857.3 -> index 9 at once.
    let veh = vehicle();
    let mut s = shifter(&veh);
    s.set_gear(6).unwrap();
    let v = 80.0 / 3.6;
    assert_eq!(s.next_gear(0.0, false, |g| veh.op(g, v, 0.0, 0.0)), 9);
    assert_eq!(s.last_shift().unwrap().reason, ShiftReason::Emergency);
}

#[test]
fn skip_gears_up_at_light_load_and_not_while_coasting() {
    // 45 km/h = 12.5 m/s at constant speed: resistance 0.5·1.188·6·156.25 + 2059.4 = 2616 N.
    // Index 7 (2.65): 1710.4 rpm, 2616·0.4882675/(2.64·2.65) = 182.6 N·m -> right of the
    // upshift line (1710 rpm > 1332.9, 182.6 < its torque there). Skip: index 9 (1.6) at
    // 1032.7 rpm and index 10 (1.28) at 826.1 rpm keep their reserves and are right of their
    // downshift lines (1961 and 1408 N·m there); index 11 at 645.4 rpm is left of the vertical
    // part at 660 rpm -> stop at index 10; no early upshift (index 11 is below its downshift
    // line); full-load acceleration in index 10: (1722.7·86.51/12.5 − 2616)/35000 = 0.266 >= 0.1.
    let veh = vehicle();
    let op = |g: usize| veh.op(g, 12.5, 0.0, 0.0);
    let mut s = shifter(&veh);
    s.set_gear(7).unwrap();
    assert_eq!(
        s.next_gear(100.0, false, op),
        7,
        "no upshift while coasting"
    );
    assert_eq!(s.next_gear(100.0, true, op), 10);
    let ev = s.last_shift().unwrap();
    assert_eq!((ev.from, ev.to, ev.reason), (7, 10, ShiftReason::Up));
}

#[test]
fn skip_gears_down_on_a_strong_acceleration_demand() {
    // 50 km/h = 13.889 m/s in the top gear (717.2 rpm), the driver wants 0.3 m/s² (resistance
    // 0.5·1.188·6·192.9 + 2059.4 = 2747 N, F = 10500 + 2747 = 13247 N, 184 kW). Top gear can give
    // only T_FL(717.2) = 1188 + 117.2·2.365 = 1465.2 N·m, left of the downshift line (1117 N·m at
    // 717 rpm) -> one down, index 10. Skip: index 9 (1.6) at 1147.6 rpm needs 13247·0.4882675/
    // (2.64·1.6) = 1531.3 N·m: reserve 1 − 1531.3/2134 = 0.28 >= 0.2 and left of its upshift line
    // (1147.6 < 1332.9) -> continue; index 8 (2.05) at 1470.3 rpm needs 1195.2 N·m: reserve
    // 1 − 1195.2/2061.6 = 0.42, but the upshift line is at 1199.25 + 1.7823·137.4 = 1444.2 N·m
    // there: right of it -> stop at index 9, skipping index 10.
    let veh = vehicle();
    let mut s = shifter(&veh);
    s.set_gear(11).unwrap();
    let g = s.next_gear(50.0, true, |g| veh.op(g, 13.889, 0.3, 0.0));
    assert_eq!(g, 9);
    assert_eq!(s.last_shift().unwrap().reason, ShiftReason::Down);
    // without skip gears: one gear only
    let mut s = AmtShifter::new(
        polygons(&veh.engine),
        AmtSettings {
            skip_gears: false,
            ..AmtSettings::default()
        },
        EngineSpeeds::of(&veh.engine).unwrap(),
    )
    .unwrap();
    s.set_gear(11).unwrap();
    assert_eq!(s.next_gear(50.0, true, |g| veh.op(g, 13.889, 0.3, 0.0)), 10);
}

#[test]
fn no_downshift_within_ten_seconds_after_an_upshift() {
    // Upshift 7 -> 10 at 100 s (engaged at 101 s). At 12.5 m/s index 10 turns 826.1 rpm; a
    // full-load demand there (1722.7 N·m) is left of the downshift line (1408 N·m at 826 rpm).
    let veh = vehicle();
    let mut s = shifter(&veh);
    s.set_gear(7).unwrap();
    assert_eq!(s.next_gear(100.0, true, |g| veh.op(g, 12.5, 0.0, 0.0)), 10);
    let hard = |g: usize| veh.op(g, 12.5, 1.0, 0.0);
    assert!(
        s.polygons()
            .below_downshift(10, hard(10).n_rpm, hard(10).t_in_nm)
    );
    for t in [104.0, 106.0, 108.0, 110.9] {
        assert_eq!(s.next_gear(t, true, hard), 10, "t = {t}");
    }
    // 101 + 10 = 111 s: now it may
    assert!(s.next_gear(111.0, true, hard) < 10);
    assert_eq!(s.last_shift().unwrap().reason, ShiftReason::Down);
}

#[test]
fn cruise_at_80_kmh_ends_in_the_top_gear() {
    // 80 km/h: resistance 0.5·1.188·6·493.8 + 2059.4 = 3819 N, 84.9 kW; top gear at 1147.4 rpm
    // gives 2134 N·m · 120.2 rad/s = 256 kW: reserve 0.67, above its downshift line.
    let veh = vehicle();
    let v = 80.0 / 3.6;
    let op = |g: usize| veh.op(g, v, 0.0, 0.0);
    let mut s = shifter(&veh);
    assert_eq!(s.init_gear(0.0, op), 11);
    s.set_gear(6).unwrap();
    let mut shifts = 0;
    let mut last = s.gear();
    for k in 0..240 {
        let g = s.next_gear(k as f64 * 0.25, true, op);
        if g != last {
            shifts += 1;
            assert!(g > last, "only upshifts in a cruise");
            last = g;
        }
    }
    assert_eq!(s.gear(), 11);
    assert!(shifts <= 3, "{shifts} shifts");
}

#[test]
fn acceleration_from_standstill_to_85_kmh_shifts_up_through_the_gears() {
    // The driver asks for 1 m/s², limited by full load; the clutch slips up to the start speed
    // (2 m/s, the shifter is not asked while it does); a shift interrupts traction for 1 s
    // (the vehicle rolls against its resistance).
    let veh = vehicle();
    let mut s = shifter(&veh);
    let dt = 0.25;
    let a_des = 1.0;
    let start = s.start_gear(0.0, |g| veh.op(g, 2.0, 0.6, 0.0));
    let (mut t, mut v) = (0.0, 0.0);
    let mut gears = vec![start];
    let mut open_until = f64::NEG_INFINITY;
    let mut min_n = f64::INFINITY;
    while v < 85.0 / 3.6 {
        assert!(
            t < 300.0,
            "did not reach 85 km/h: v = {v} m/s in gear {}",
            s.gear()
        );
        let a = if v < 2.0 {
            a_des
        } else if t < open_until {
            -veh.resistance(v, 0.0) / M
        } else {
            let before = s.gear();
            let g = s.next_gear(t, true, |g| veh.op(g, v, a_des, 0.0));
            if g != before {
                gears.push(g);
                open_until = t + s.settings().traction_interruption_s;
                -veh.resistance(v, 0.0) / M
            } else {
                min_n = min_n.min(veh.n_rpm(g, v));
                a_des.min(veh.accel_full_load(g, v, 0.0))
            }
        };
        v += a * dt;
        t += dt;
    }
    let shifts = gears.len() - 1;
    assert!(shifts <= 12, "{shifts} shifts: {gears:?}");
    assert!(
        gears.windows(2).all(|w| w[1] > w[0]),
        "only upshifts: {gears:?}"
    );
    assert!(*gears.last().unwrap() >= 10, "{gears:?}");
    assert!(min_n >= IDLE, "engine below idle: {min_n} rpm");
}

// =============================================================================================
// Property: timers hold over random sequences of operating points.
// =============================================================================================

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn shifts_respect_the_timers(
        steps in prop::collection::vec(
            (0.1f64..1.5, -0.8f64..0.8, -1.5f64..1.5, -0.06f64..0.08, any::<bool>()),
            1..200,
        ),
        start in 0usize..12,
        v0 in 3.0f64..26.0,
    ) {
        // the speed wanders by up to ±0.8 m/s a step (3–26 m/s); demand, grade and the driver's
        // behaviour are random each step
        let veh = vehicle();
        let set = AmtSettings::default();
        let speeds = EngineSpeeds::of(&veh.engine).unwrap();
        let mut s = AmtShifter::new(polygons(&veh.engine), set, speeds).unwrap();
        s.set_gear(start).unwrap();
        let ti = set.traction_interruption_s;
        let (mut t, mut last_any, mut last_up, mut last_down) =
            (0.0, f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
        let mut v = v0;
        for (dt, dv, a, grade, driving) in steps {
            t += dt;
            v = (v + dv).clamp(3.0, 26.0);
            let op = |g: usize| veh.op(g, v, a, grade);
            let before = s.gear();
            let n_before = op(before).n_rpm;
            let g = s.next_gear(t, driving, op);
            prop_assert!(g < 12);
            if g == before {
                continue;
            }
            let ev = s.last_shift().unwrap();
            prop_assert_eq!((ev.from, ev.to, ev.t_s), (before, g, t));
            match ev.reason {
                ShiftReason::Emergency => {
                    let too_low = n_before < speeds.idle_rpm;
                    let too_high = n_before >= speeds.n95h_rpm;
                    prop_assert!(too_low || too_high, "emergency at {} rpm", n_before);
                    prop_assert_eq!(g < before, too_low);
                }
                ShiftReason::Up => {
                    prop_assert!(g > before && driving);
                    prop_assert!(t >= last_any + ti + set.shift_time_s - 1e-9);
                    prop_assert!(t >= last_down + ti + set.upshift_after_downshift_s - 1e-9);
                }
                ShiftReason::Down => {
                    prop_assert!(g < before);
                    prop_assert!(t >= last_any + ti + set.shift_time_s - 1e-9);
                    prop_assert!(t >= last_up + ti + set.downshift_after_upshift_s - 1e-9);
                }
                ShiftReason::Init => prop_assert!(false, "init from next_gear"),
            }
            last_any = t;
            if g > before { last_up = t } else { last_down = t }
        }
    }
}
