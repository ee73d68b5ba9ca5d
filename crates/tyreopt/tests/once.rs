//! Work a study must do once however many points it has (issue 9): a 50-point payload sweep
//! with a user RRC sample file fits the surrogate once and resamples the road once. Its own
//! test binary, so no other test moves the process-wide counters meanwhile.

use tyreopt::Scenario;
use tyreopt::mission::driver::resamples_performed;
use tyreopt::study::sweep::{self, SweepParam};
use tyreopt::tyre::rrc_surrogate::fits_performed;

#[test]
fn a_payload_sweep_with_a_sample_file_fits_once_and_resamples_once() {
    let samples = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/rrc/reference_samples.csv"
    );
    let mut s = Scenario::default_scenario().unwrap();
    s.options.rrc_samples = Some(samples.to_string());
    let values: Vec<f64> = (0..50).map(|i| 11_000.0 * f64::from(i) / 49.0).collect();
    let (fits, resamples) = (fits_performed(), resamples_performed());
    let points = sweep::run(&s, &SweepParam::Payload, &values).unwrap();
    assert_eq!(points.len(), 50);
    assert_eq!(fits_performed() - fits, 1, "surrogate fits in the sweep");
    assert_eq!(
        resamples_performed() - resamples,
        1,
        "road resamples in the sweep"
    );
    // and the points are the one-by-one evaluations (heavier is thirstier)
    let l: Vec<f64> = points.iter().map(|p| p.report.fuel.l_per_100km).collect();
    assert!(l.windows(2).all(|w| w[1] > w[0]), "{l:?}");
    let mut one = s.clone();
    one.mission.payload_kg = values[17];
    assert_eq!(tyreopt::evaluate(&one).unwrap(), points[17].report);
}
