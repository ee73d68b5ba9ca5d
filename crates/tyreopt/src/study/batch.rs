//! Batches: many fitments on one compiled (truck, mission), in parallel with rayon.
//!
//! Each fitment's report is a pure function of (compiled mission, fitment), and results are
//! collected in input order, so a batch gives bit-identical reports whatever the size of the
//! rayon pool (tested with 1- and 2-thread pools in `tests/study.rs`).

use crate::error::Result;
use crate::model::Compiled;
use crate::report::Report;
use crate::tyre::{Fitment, FitmentSpec, RrcSetup};
use rayon::prelude::*;

/// Evaluate every fitment on `compiled`, in parallel; one result per fitment, in input order.
/// A fitment that cannot be evaluated (e.g. outside the RRC surrogate's region under the
/// `error` policy) gives its own `Err` without stopping the others.
pub fn evaluate_each(compiled: &Compiled, fitments: &[Fitment]) -> Vec<Result<Report>> {
    fitments.par_iter().map(|f| compiled.evaluate(f)).collect()
}

/// Validate (under `rrc`) and evaluate every fitment spec on `compiled`, in parallel; one result
/// per spec, in input order (a spec that fails validation gives its own `Err`).
pub fn evaluate_specs(
    compiled: &Compiled,
    rrc: &RrcSetup,
    specs: &[FitmentSpec],
) -> Vec<Result<Report>> {
    specs
        .par_iter()
        .map(|s| compiled.evaluate(&Fitment::new(s, rrc)?))
        .collect()
}

/// Evaluate every fitment on `compiled`, in parallel, in input order; the first error (in input
/// order) aborts the batch.
pub fn evaluate_all(compiled: &Compiled, fitments: &[Fitment]) -> Result<Vec<Report>> {
    evaluate_each(compiled, fitments).into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Scenario, default_tyres};

    #[test]
    fn batch_equals_one_by_one() {
        let mut s = Scenario::default_scenario().unwrap();
        s.mission.driver.step_m = 200.0;
        let i = s.load().unwrap();
        let c = crate::compile(&i.truck, &i.mission).unwrap();
        let specs: Vec<FitmentSpec> = default_tyres()
            .unwrap()
            .into_iter()
            .map(FitmentSpec::same)
            .collect();
        let fits: Vec<Fitment> = specs
            .iter()
            .map(|f| Fitment::new(f, &i.rrc).unwrap())
            .collect();
        let batch = evaluate_all(&c, &fits).unwrap();
        for (f, r) in fits.iter().zip(&batch) {
            assert_eq!(&c.evaluate(f).unwrap(), r);
        }
        // A bad fitment errs alone; the others still evaluate.
        let mut bad = specs.clone();
        bad[1].front.pressure_kpa = f64::NAN;
        let each = evaluate_specs(&c, &i.rrc, &bad);
        assert!(each[0].is_ok() && each[1].is_err() && each[2].is_ok());
        for (r, b) in evaluate_specs(&c, &i.rrc, &specs).iter().zip(&batch) {
            assert_eq!(r.as_ref().unwrap(), b);
        }
    }
}
