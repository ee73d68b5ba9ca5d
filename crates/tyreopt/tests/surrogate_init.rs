//! Regression test, alone in its own process so that the shipped RRC surrogate is not fitted yet:
//! validating tyres on every rayon worker while another thread fits the shipped surrogate must
//! not deadlock. (The fit runs rayon jobs; if it ran inside a `OnceLock` initialiser, workers
//! blocked on that lock could never run those jobs.)

use std::sync::mpsc;
use std::time::{Duration, Instant};
use tyreopt::{Tyre, TyreSpec};

#[test]
fn first_surrogate_fit_while_rayon_workers_validate_tyres_does_not_deadlock() {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let t0 = Instant::now();
        // a non-worker thread starts the first fit …
        let fitter = std::thread::spawn(|| Tyre::try_from(TyreSpec::default()).map(|_| ()));
        std::thread::sleep(Duration::from_millis(2));
        // … while every worker of the global pool validates a tyre (needs the surrogate)
        let on_workers: Vec<bool> =
            rayon::broadcast(|_| Tyre::try_from(TyreSpec::default()).is_ok());
        let first = fitter.join().unwrap();
        let _ = tx.send((first.is_ok(), on_workers, t0.elapsed()));
    });
    let (first_ok, on_workers, took) = rx
        .recv_timeout(Duration::from_secs(60))
        .expect("deadlock: no result within 60 s from the first surrogate fit");
    assert!(first_ok);
    assert!(on_workers.iter().all(|ok| *ok), "{on_workers:?}");
    eprintln!("first fit with concurrent validation: {took:?}");
}
