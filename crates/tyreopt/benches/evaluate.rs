//! Criterion benches of the evaluation path on the default LongHaul scenario: hot evaluate (per
//! fitment, what optimisers and fleets pay), its parts (prepare, the drive loop), compile (per
//! mission, inputs in memory, truck tables cached), cold (compile + prepare + evaluate of a new
//! mission), and the studies (100-point tyre sweep, 50-point payload sweep, 1000-tyre select,
//! 16-start optimize). `cargo bench -p tyreopt --bench evaluate -- parts` for the parts only.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tyreopt::{FitmentSpec, Scenario, compile};

fn bench_evaluate(c: &mut Criterion) {
    let s = Scenario::default_scenario().expect("default scenario");
    let i = s.load().expect("load");
    let comp = i.compile().expect("compile");
    c.bench_function("evaluate_default_longhaul", |b| {
        b.iter(|| black_box(comp.evaluate(black_box(&i.fitment)).expect("evaluate")))
    });
    let mut g = c.benchmark_group("parts");
    g.bench_function("prepare", |b| {
        b.iter(|| {
            black_box(
                comp.prepare(&i.fitment)
                    .expect("prepare")
                    .drive()
                    .effective_mass_kg,
            )
        })
    });
    let p = comp.prepare(&i.fitment).expect("prepare");
    g.bench_function("simulate", |b| {
        b.iter(|| {
            black_box(tyreopt::drive::simulate(
                comp.cycle(),
                comp.vehicle(),
                &comp.tables().driveline,
                comp.tables().optimal.as_ref(),
                None,
                p.drive(),
                &mut (),
            ))
        })
    });
    g.finish();
    let mut g = c.benchmark_group("compile");
    g.sample_size(20);
    g.bench_function("compile_default_longhaul", |b| {
        b.iter(|| black_box(compile(&i.truck, &i.mission).expect("compile")))
    });
    let mut k = 0u32;
    g.bench_function("cold_new_mission", |b| {
        b.iter(|| {
            k += 1;
            let mut m = i.mission.spec().clone();
            m.payload_kg = 5000.0 + f64::from(k % 97) * 50.0;
            let mission = i.mission.with_spec(m).expect("mission");
            black_box(
                compile(&i.truck, &mission)
                    .expect("compile")
                    .evaluate(&i.fitment),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench_evaluate);

fn bench_studies(c: &mut Criterion) {
    use tyreopt::study::{optimize, select, sweep};
    let s = Scenario::default_scenario().expect("default scenario");
    let i = s.load().expect("load");
    let mut g = c.benchmark_group("studies");
    g.sample_size(10);
    let values = sweep::linspace(400.0, 1100.0, 100).expect("values");
    g.bench_function("sweep_pressure_100_points", |b| {
        b.iter(|| black_box(sweep::run(&s, &sweep::SweepParam::Pressure, &values).expect("sweep")))
    });
    let payloads = sweep::linspace(0.0, 11000.0, 50).expect("values");
    g.bench_function("sweep_payload_50_points", |b| {
        b.iter(|| black_box(sweep::run(&s, &sweep::SweepParam::Payload, &payloads).expect("sweep")))
    });
    let comp = i.compile().expect("compile");
    let cat: Vec<_> = select::default_catalogue()
        .expect("catalogue")
        .into_iter()
        .filter(|t| {
            i.fitment_of(&FitmentSpec::same(t.clone()))
                .and_then(|f| comp.evaluate(&f))
                .is_ok()
        })
        .collect();
    let thousand: Vec<_> = (0..1000).map(|k| cat[k % cat.len()].clone()).collect();
    g.bench_function("select_1000_tyres", |b| {
        b.iter(|| black_box(select::rank(&comp, &i.rrc, &thousand, false).expect("rank")))
    });
    let st = optimize::OptimizeSettings::for_base(&i.fitment.front).expect("settings");
    g.bench_function("optimize_16_starts", |b| {
        b.iter(|| black_box(optimize::optimize(&comp, &i.fitment.front, &st).expect("optimize")))
    });
    g.finish();
}

criterion_group!(studies, bench_studies);
criterion_main!(benches, studies);
