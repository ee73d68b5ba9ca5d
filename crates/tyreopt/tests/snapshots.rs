//! Golden reports: the default scenario and every shipped case (the three default tyres on each
//! mission in `data/missions/`), as JSON with every number rounded to 10 significant digits.
//! A change in any result beyond 1e-9 relative shows up as a snapshot diff to review
//! (`cargo insta review`, or `INSTA_UPDATE=always cargo test --test snapshots` and read the
//! diff of `tests/snapshots/`).

use serde_json::Value;
use tyreopt::scenario::{default_missions, default_tyres};
use tyreopt::{FitmentSpec, Scenario};

/// Round every number to 10 significant digits (keeps integers exact).
fn rounded(v: Value) -> Value {
    match v {
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() && x != 0.0 && x.is_finite() => {
                let s = format!("{x:.9e}");
                Value::from(s.parse::<f64>().unwrap_or(x))
            }
            _ => Value::Number(n),
        },
        Value::Array(a) => Value::Array(a.into_iter().map(rounded).collect()),
        Value::Object(m) => Value::Object(m.into_iter().map(|(k, v)| (k, rounded(v))).collect()),
        other => other,
    }
}

#[test]
fn default_scenario_report() {
    let r = tyreopt::evaluate(&Scenario::default_scenario().unwrap()).unwrap();
    insta::assert_json_snapshot!(
        "default_scenario",
        rounded(serde_json::to_value(&r).unwrap())
    );
}

#[test]
fn shipped_missions_and_tyres() {
    let base = Scenario::default_scenario().unwrap();
    for m in default_missions().unwrap() {
        for t in default_tyres().unwrap() {
            let s = Scenario {
                mission: m.clone(),
                fitment: FitmentSpec::same(t.clone()),
                ..base.clone()
            };
            let r = tyreopt::evaluate(&s).unwrap();
            let name = format!("{}_{}", m.name, t.name).replace(' ', "_");
            insta::assert_json_snapshot!(name, rounded(serde_json::to_value(&r).unwrap()));
        }
    }
}
