//! Criterion benches of the spine: one `Compiled::evaluate` of the default LongHaul scenario
//! (per-tyre cost, the number optimisers and fleets pay), and one compile (per mission).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tyreopt::drive::{OptimalTable, simulate};
use tyreopt::mission::driver::VehicleForDriver;
use tyreopt::truck::Curve;
use tyreopt::{Scenario, compile};

fn bench_evaluate(c: &mut Criterion) {
    let s = Scenario::default_scenario().expect("default scenario");
    let comp = compile(&s.truck, &s.mission, &s.fitment.rear, &s.options).expect("compile");
    c.bench_function("evaluate_default_longhaul", |b| {
        b.iter(|| black_box(comp.evaluate(black_box(&s.fitment)).expect("evaluate")))
    });
    let mut g = c.benchmark_group("compile");
    g.sample_size(20);
    g.bench_function("compile_default_longhaul", |b| {
        b.iter(|| {
            black_box(compile(&s.truck, &s.mission, &s.fitment.rear, &s.options).expect("compile"))
        })
    });
    g.finish();
}

criterion_group!(benches, bench_evaluate);

/// The studies' targets (issue 6): a 100-point tyre sweep (one compile + 100 evaluations), a
/// 1000-tyre catalogue ranked on the machine's threads, and `optimize` with 16 starts.
fn bench_studies(c: &mut Criterion) {
    use tyreopt::study::{optimize, select, sweep};
    let s = Scenario::default_scenario().expect("default scenario");
    let mut g = c.benchmark_group("studies");
    g.sample_size(10);
    let values = sweep::linspace(400.0, 1100.0, 100).expect("values");
    g.bench_function("sweep_pressure_100_points", |b| {
        b.iter(|| black_box(sweep::run(&s, &sweep::SweepParam::Pressure, &values).expect("sweep")))
    });
    let comp = compile(&s.truck, &s.mission, &s.fitment.rear, &s.options).expect("compile");
    let cat: Vec<_> = select::default_catalogue()
        .expect("catalogue")
        .into_iter()
        .filter(|t| comp.evaluate(&tyreopt::Fitment::same(t.clone())).is_ok())
        .collect();
    let thousand: Vec<_> = (0..1000).map(|i| cat[i % cat.len()].clone()).collect();
    g.bench_function("select_1000_tyres", |b| {
        b.iter(|| black_box(select::rank(&comp, &thousand, false).expect("rank")))
    });
    let st = optimize::OptimizeSettings::for_base(&s.fitment.front).expect("settings");
    g.bench_function("optimize_16_starts", |b| {
        b.iter(|| black_box(optimize::optimize(&comp, &s.fitment.front, &st).expect("optimize")))
    });
    g.finish();
}

criterion_group!(studies, bench_studies);
/// The parts of one evaluate (preparation, the drive loop alone, the constraints) and the
/// per-mission pieces of compile (driver model, ride grid) and the per-truck engine table.
fn bench_parts(c: &mut Criterion) {
    let s = Scenario::default_scenario().expect("default scenario");
    let comp = compile(&s.truck, &s.mission, &s.fitment.rear, &s.options).expect("compile");
    let (fa, ra, prep) = comp.prepare(&s.fitment).expect("prepare");
    let mut g = c.benchmark_group("parts");
    g.bench_function("prepare", |b| {
        b.iter(|| black_box(comp.prepare(black_box(&s.fitment)).expect("prepare")))
    });
    let table = comp.table.as_deref();
    g.bench_function("simulate", |b| {
        b.iter(|| {
            black_box(simulate(
                black_box(&comp.cycle),
                &comp.vehicle,
                &comp.driveline,
                table,
                black_box(&prep),
                &mut (),
            ))
        })
    });
    g.bench_function("constraints", |b| {
        b.iter(|| {
            black_box(
                tyreopt::constraints::assemble::evaluate_constraints(
                    &comp,
                    black_box(&s.fitment),
                    &fa,
                    &ra,
                )
                .expect("constraints"),
            )
        })
    });
    // Per-mission pieces of compile.
    let road = tyreopt::scenario::load_road(&s.mission.road).expect("road");
    let limits = tyreopt::scenario::load_accel_limits(&s.mission.driver.acceleration_limits)
        .expect("limits");
    let dl = &comp.driveline;
    let r = s
        .fitment
        .rear
        .geometry("tyre")
        .expect("geometry")
        .rolling_radius_m;
    let (v, f): (Vec<f64>, Vec<f64>) = (0..=200)
        .map(|k| {
            let vk = k as f64 * 0.2;
            let best = (0..dl.total_ratio.len())
                .map(|g| {
                    let i = dl.total_ratio[g];
                    let n = (vk / r * i * 60.0 / (2.0 * std::f64::consts::PI))
                        .max(dl.engine.idle_speed_rpm);
                    dl.engine.full_load_nm(n) * i * dl.efficiency[g] / r
                })
                .fold(0.0f64, f64::max);
            (vk, best)
        })
        .unzip();
    let m = comp.loads.mass_kg;
    let drv = VehicleForDriver {
        mass_kg: m,
        effective_mass_kg: m * 1.04,
        cd_a_m2: s.truck.cd_a_m2,
        air_density_kg_m3: s.mission.air_density_kg_m3,
        max_traction_n: Curve::new("max traction", v, f).expect("curve"),
    };
    g.bench_function("driver_compile", |b| {
        b.iter(|| {
            black_box(
                tyreopt::mission::driver::compile(
                    black_box(&road),
                    &s.mission.driver,
                    &limits,
                    &drv,
                    s.mission.constant_speed_kmh,
                    s.mission.road_height_scale,
                    s.mission.lateral_accel_rms_m_s2,
                )
                .expect("driver"),
            )
        })
    });
    g.bench_function("ride_grid", |b| {
        b.iter(|| {
            black_box(
                tyreopt::constraints::RideSettings::default()
                    .grid()
                    .expect("grid"),
            )
        })
    });
    g.sample_size(10);
    g.bench_function("optimal_table", |b| {
        b.iter(|| black_box(OptimalTable::new(black_box(dl))))
    });
    g.finish();
}

criterion_group!(parts, bench_parts);
criterion_main!(benches, studies, parts);
