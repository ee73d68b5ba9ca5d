//! `tyreopt bench`: the cost of each stage of the evaluation path on the default LongHaul
//! scenario (compile once, evaluate many — the way studies use the model). Wall-clock figures
//! on a shared machine are noisy: compare ratios, and prefer `cargo bench` (criterion) for
//! regressions.
//!
//! Keys (`--json`): `us_per_evaluate` (hot: prepare + drive + constraints + report of one
//! fitment on a compiled mission), `ns_per_step` (`us_per_evaluate` per cell of the drive, all
//! stages included), `drive_us` and `drive_ns_per_step` (the drive loop alone, in total and per
//! cell), `prepare_us` (the per-fitment preparation alone, its surrogate RRC tables remembered
//! from the previous call as in a hot evaluate), `prepare_uncached_us` (the same with the
//! tables evaluated again: a tyre or load not seen before), `compile_ms` (compile with every input already in memory and the truck's tables
//! built), `truck_tables_ms` (building the truck-only tables once), `cold_ms` (compile +
//! prepare + evaluate of a new mission on an already loaded truck), `load_ms` (reading and
//! validating the inputs, the RRC surrogate already fitted).

use crate::args::ScenarioArgs;
use anyhow::Result;
use clap::Args;
use std::time::Instant;

#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Minimum measuring time [s].
    #[arg(long, default_value_t = 2.0)]
    pub seconds: f64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Mean time [s] of `f` over at least `min_s` seconds and `min_n` calls.
fn time_it<T>(min_s: f64, min_n: u32, mut f: impl FnMut() -> tyreopt::Result<T>) -> Result<f64> {
    let t = Instant::now();
    let mut n = 0u32;
    while t.elapsed().as_secs_f64() < min_s || n < min_n {
        std::hint::black_box(f()?);
        n += 1;
    }
    Ok(t.elapsed().as_secs_f64() / f64::from(n))
}

pub fn run(a: &BenchArgs) -> Result<()> {
    if !(a.seconds.is_finite() && (0.0..=3600.0).contains(&a.seconds)) {
        return Err(crate::output::usage(format!(
            "--seconds must be between 0 and 3600, got {}",
            a.seconds
        )));
    }
    let inp = crate::output::inputs(&a.scenario, false)?;
    let spec = &inp.missions[0];
    let fit = inp.fitment(&inp.per_position.fitment(&inp.tyres[0]))?;
    let t0 = Instant::now();
    let truck = inp.truck()?;
    let mission = inp.mission(spec)?;
    let load_s = t0.elapsed().as_secs_f64();
    let t0 = Instant::now();
    truck.tables()?;
    let tables_s = t0.elapsed().as_secs_f64();
    let c = tyreopt::compile(&truck, &mission)?;
    let steps = c.cycle().len();
    let budget = (a.seconds / 4.0).max(0.05);
    let compile_s = time_it(budget, 3, || tyreopt::compile(&truck, &mission))?;
    let prep_s = time_it(budget, 10, || {
        c.prepare(&fit).map(|p| p.drive().effective_mass_kg)
    })?;
    let prep_uncached_s = time_it(budget, 10, || {
        c.forget_rrc_tables();
        c.prepare(&fit).map(|p| p.drive().effective_mass_kg)
    })?;
    let p = c.prepare(&fit)?;
    let drive_s = time_it(budget, 10, || {
        Ok(tyreopt::drive::simulate(
            c.cycle(),
            c.vehicle(),
            &c.tables().driveline,
            c.tables().optimal.as_ref(),
            c.tables().amt.as_ref(),
            p.drive(),
            &mut (),
        )
        .fuel_g)
    })?;
    // cold: a new mission (another payload) on the loaded truck, compiled, prepared, evaluated
    let mut k = 0u32;
    let cold_s = time_it(budget, 3, || {
        k += 1;
        let mut m = spec.clone();
        m.payload_kg = spec.payload_kg * (0.5 + 0.5 * f64::from(k % 97) / 97.0);
        let mission = mission.with_spec(m)?;
        tyreopt::compile(&truck, &mission)?.evaluate(&fit)
    })?;
    let mut sink = 0.0;
    for _ in 0..3 {
        sink += c.evaluate(&fit)?.fuel.l_per_100km;
    }
    let mut n = 0u64;
    let t1 = Instant::now();
    while t1.elapsed().as_secs_f64() < a.seconds || n < 10 {
        sink += c.evaluate(&fit)?.fuel.l_per_100km;
        n += 1;
    }
    let el = t1.elapsed().as_secs_f64();
    let us = el / n as f64 * 1e6;
    let out = serde_json::json!({
        "scenario": format!("{} on {}", fit.name(), c.cycle().name),
        "evaluations": n,
        "evaluations_per_s": n as f64 / el,
        "us_per_evaluate": us,
        "ns_per_step": us * 1000.0 / steps as f64,
        "steps": steps,
        "step_m": c.cycle().base_step_m,
        "drive_us": drive_s * 1e6,
        "drive_ns_per_step": drive_s * 1e9 / steps as f64,
        "prepare_us": prep_s * 1e6,
        "prepare_uncached_us": prep_uncached_s * 1e6,
        "compile_ms": compile_s * 1000.0,
        "truck_tables_ms": tables_s * 1000.0,
        "cold_ms": cold_s * 1000.0,
        "load_ms": load_s * 1000.0,
        "threads": 1,
        "l_per_100km": sink / (n + 3) as f64,
    });
    if a.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "evaluate: {:.1} µs per evaluation ({:.0} evaluations/s, one thread), {:.1} ns per step, {} steps of {:.1} m; the drive loop {:.1} µs ({:.1} ns per step); preparing the fitment {:.1} µs ({:.1} µs for a tyre or load not seen before)\ncompile {:.2} ms (inputs in memory); cold {:.2} ms (compile + prepare + evaluate of a new mission); truck tables {:.1} ms once per truck",
            us,
            n as f64 / el,
            us * 1000.0 / steps as f64,
            steps,
            c.cycle().base_step_m,
            drive_s * 1e6,
            drive_s * 1e9 / steps as f64,
            prep_s * 1e6,
            prep_uncached_s * 1e6,
            compile_s * 1000.0,
            cold_s * 1000.0,
            tables_s * 1000.0,
        );
    }
    Ok(())
}
