//! One-parameter sweeps (docs/MODEL.md §8, thesis Figures 15–22): a base scenario, one input varied
//! over a list of values, six responses per value.
//!
//! Values are in the units of the input files' keys (`payload_kg`, `constant_speed_kmh`,
//! `pressure_kpa`, `diameter_mm`, `width_mm`, `groove_depth_mm`, `wheelbase_m`,
//! `road_height_scale`). A tyre property (pressure, diameter, width, groove, or any `tyre.*`
//! path) changes only the fitment, so the mission is compiled once and every value is a new
//! [`Fitment`] on the same [`crate::Compiled`] (the base tyre stays the driver's reference tyre, so every
//! value is driven on exactly the same speed trace). Any other parameter changes the compiled
//! mission: each value is compiled once and evaluated once. Either way the values run in
//! parallel (rayon) and come back in input order, so results do not depend on the thread count.
//!
//! The generic path (`truck.cd_a_m2`, `mission.air_density_kg_m3`, `tyre.price`, …) works on
//! the serialised scenario: the [`Scenario`] becomes a `serde_json::Value`, the field is set and
//! the value is deserialised back, so every numeric input is reachable and the usual
//! validation applies. `tyre.X` sets the field on every position's tyre (steer, drive, and the
//! semitrailer's when the fitment names one); `fitment.front.X` / `fitment.rear.X` on one.
//! [`run_with_progress_at`] / [`SweepParam::apply_at`] / [`markers_at`] act on chosen
//! positions only, the other positions keeping the base fitment's tyres.

use crate::error::{Error, Result};
use crate::formats::load::Loader;
use crate::model::compile;
use crate::report::Report;
use crate::scenario::Scenario;
use crate::study::select::Position;
use crate::study::{RESPONSE_COLUMNS, Responses};
use crate::tyre::{Fitment, FitmentSpec, TyreSpec};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The parameter a sweep varies.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SweepParam {
    /// Payload \[kg\] (`mission.payload_kg`; liquid or solid by `mission.load_type`).
    Payload,
    /// Constant speed over the whole road [km/h] (`mission.constant_speed_kmh`, thesis Fig 17).
    Speed,
    /// Inflation pressure of every tyre \[kPa\] (`tyre.pressure_kpa`).
    Pressure,
    /// Outer diameter of every tyre \[mm\] (`tyre.diameter_mm`).
    Diameter,
    /// Section width of every tyre \[mm\] (`tyre.width_mm`).
    Width,
    /// New tread (groove) depth \[mm\] (`tyre.tread_depth_mm`); RRC, grip and wear see its
    /// life average (new + minimum)/2.
    Groove,
    /// Wheelbase \[m\] (`truck.wheelbase_m`; the front axle stays, the rear axle moves, thesis 4.4.1).
    Wheelbase,
    /// Factor on road height [-] (`mission.road_height_scale`, thesis Table 6).
    Height,
    /// Any numeric input by its dotted path in the scenario, e.g. `truck.cd_a_m2`.
    Path(String),
}

/// The named parameters, as accepted by [`SweepParam::parse`].
pub const NAMED_PARAMS: [&str; 8] = [
    "payload",
    "speed",
    "pressure",
    "diameter",
    "width",
    "groove",
    "wheelbase",
    "height",
];

impl SweepParam {
    /// Parse a parameter name (`payload`, `speed`, `pressure`, `diameter`, `width`, `groove`,
    /// `wheelbase`, `height`) or a dotted path starting with `truck.`, `mission.`, `tyre.`,
    /// `fitment.` or `options.`.
    pub fn parse(name: &str) -> Result<Self> {
        Ok(match name {
            "payload" => SweepParam::Payload,
            "speed" => SweepParam::Speed,
            "pressure" => SweepParam::Pressure,
            "diameter" => SweepParam::Diameter,
            "width" => SweepParam::Width,
            "groove" => SweepParam::Groove,
            "wheelbase" => SweepParam::Wheelbase,
            "height" => SweepParam::Height,
            p if ["truck.", "mission.", "tyre.", "fitment.", "options."]
                .iter()
                .any(|pre| p.starts_with(pre) && p.len() > pre.len()) =>
            {
                SweepParam::Path(p.to_string())
            }
            other => {
                return Err(Error::invalid(
                    "sweep.param",
                    format!(
                        "unknown parameter {other:?}; use one of {} or a path like truck.cd_a_m2, mission.air_density_kg_m3, tyre.price",
                        NAMED_PARAMS.join(", ")
                    ),
                ));
            }
        })
    }

    /// The input-file key the values are in (also the CSV column name), e.g. `pressure_kpa`.
    pub fn key(&self) -> String {
        match self {
            SweepParam::Payload => "payload_kg".into(),
            SweepParam::Speed => "constant_speed_kmh".into(),
            SweepParam::Pressure => "pressure_kpa".into(),
            SweepParam::Diameter => "diameter_mm".into(),
            SweepParam::Width => "width_mm".into(),
            SweepParam::Groove => "tread_depth_mm".into(),
            SweepParam::Wheelbase => "wheelbase_m".into(),
            SweepParam::Height => "road_height_scale".into(),
            SweepParam::Path(p) => p.clone(),
        }
    }

    /// The unit of the values, from the key's suffix (the project's units-in-names rule);
    /// `-` when dimensionless, `as in the input file` when the key carries no unit.
    pub fn unit(&self) -> &'static str {
        let key = self.key();
        let last = key.rsplit('.').next().unwrap_or("");
        unit_of_key(last)
    }

    /// A human label for axes, e.g. `inflation pressure [kPa]`.
    pub fn label(&self) -> String {
        let what = match self {
            SweepParam::Payload => "payload",
            SweepParam::Speed => "constant speed",
            SweepParam::Pressure => "inflation pressure",
            SweepParam::Diameter => "tyre outer diameter",
            SweepParam::Width => "tyre section width",
            SweepParam::Groove => "groove depth",
            SweepParam::Wheelbase => "wheelbase",
            SweepParam::Height => "road height scale",
            SweepParam::Path(p) => p.as_str(),
        };
        format!("{what} [{}]", self.unit())
    }

    /// Whether the parameter is a property of the tyre (changes only the fitment).
    pub fn is_tyre_property(&self) -> bool {
        match self {
            SweepParam::Pressure
            | SweepParam::Diameter
            | SweepParam::Width
            | SweepParam::Groove => true,
            SweepParam::Path(p) => p.starts_with("tyre.") || p.starts_with("fitment."),
            _ => false,
        }
    }

    /// Set the parameter to `value` in a scenario. Errors name the parameter (or path) and what
    /// is allowed; out-of-range values are caught later by the model's own validation.
    pub fn apply(&self, s: &mut Scenario, value: f64) -> Result<()> {
        self.apply_inner(s, value, None)
    }

    /// [`Self::apply`], a tyre property set only at the positions `at` (the others keep the
    /// base fitment's tyres; the semitrailer's tyre is written out first when the fitment
    /// leaves it to the drive tyre, so a drive-only sweep leaves the trailer as it was). Other
    /// parameters ignore `at`.
    pub fn apply_at(&self, s: &mut Scenario, value: f64, at: &[Position]) -> Result<()> {
        self.apply_inner(s, value, Some(at))
    }

    fn apply_inner(&self, s: &mut Scenario, value: f64, at: Option<&[Position]>) -> Result<()> {
        if !value.is_finite() {
            return Err(Error::invalid(
                self.key(),
                format!("sweep value must be a finite number, got {value}"),
            ));
        }
        match self {
            SweepParam::Payload => s.mission.payload_kg = value,
            SweepParam::Speed => s.mission.constant_speed_kmh = Some(value),
            SweepParam::Wheelbase => s.truck.wheelbase_m = value,
            SweepParam::Height => s.mission.road_height_scale = value,
            SweepParam::Pressure
            | SweepParam::Diameter
            | SweepParam::Width
            | SweepParam::Groove => {
                for p in tyre_targets(s, at) {
                    set_tyre(self, position_tyre(&mut s.fitment, p), value);
                }
            }
            SweepParam::Path(p) => {
                let targets = if p.starts_with("tyre.") {
                    tyre_targets(s, at)
                } else {
                    Vec::new()
                };
                set_path(s, p, value, &targets)?
            }
        }
        Ok(())
    }

    /// The parameter's value for a given tyre (for the catalogue markers of thesis Figures 18
    /// and 20); errors for parameters that are not tyre properties.
    pub fn tyre_value(&self, t: &TyreSpec) -> Result<f64> {
        let g = || t.geometry().map_err(|e| e.prefixed("tyre"));
        match self {
            SweepParam::Pressure => Ok(t.pressure_kpa),
            SweepParam::Diameter => Ok(g()?.diameter_mm),
            SweepParam::Width => Ok(g()?.width_mm),
            SweepParam::Groove => Ok(g()?.new_groove_mm),
            SweepParam::Path(p) if p.starts_with("tyre.") => {
                let v = serde_json::to_value(t).map_err(|e| Error::invalid(p, e.to_string()))?;
                let mut cur = &v;
                for seg in p["tyre.".len()..].split('.') {
                    cur = cur.get(seg).ok_or_else(|| no_field(p))?;
                }
                cur.as_f64()
                    .ok_or_else(|| Error::invalid(p, "is not set to a number for this tyre"))
            }
            _ => Err(Error::invalid(
                self.key(),
                "not a tyre property: catalogue markers need pressure, diameter, width, groove or tyre.*",
            )),
        }
    }

    /// The thesis's range for this parameter (chapter 4) in the key's units: payload 0–11 000 kg
    /// (empty to full, the default truck's capacity), speed 10–100 km/h (Fig 17, below 10 km/h
    /// is invalid there), pressure 55–165 psi = 379.2–1137.6 kPa, diameter 917–1120 mm, width
    /// 228–455 mm, new tread depth 4–24 mm (Table 1's groove range above the 3 mm minimum), wheelbase 5–6 m (Fig 22), height ×0.25–×4 (Table 6).
    /// `None` for paths.
    pub fn thesis_range(&self) -> Option<(f64, f64)> {
        use crate::tyre::rrc_surrogate::{VALIDITY_LOWER, VALIDITY_UPPER};
        let psi = crate::units::psi_to_kpa;
        Some(match self {
            SweepParam::Payload => (0.0, 11_000.0),
            SweepParam::Speed => (10.0, 100.0),
            SweepParam::Pressure => (
                psi(VALIDITY_LOWER[2]) + crate::study::optimize::PSI_ROUNDING_KPA,
                psi(VALIDITY_UPPER[2]) - crate::study::optimize::PSI_ROUNDING_KPA,
            ),
            SweepParam::Diameter => (VALIDITY_LOWER[3], VALIDITY_UPPER[3]),
            SweepParam::Width => (VALIDITY_LOWER[4], VALIDITY_UPPER[4]),
            // New tread depth: from 4 mm (above the default 3 mm minimum) to Table 1's 24 mm.
            SweepParam::Groove => (4.0, VALIDITY_UPPER[5]),
            SweepParam::Wheelbase => (5.0, 6.0),
            SweepParam::Height => (0.25, 4.0),
            SweepParam::Path(_) => return None,
        })
    }
}

impl std::str::FromStr for SweepParam {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        SweepParam::parse(s)
    }
}

impl std::fmt::Display for SweepParam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SweepParam::Path(p) => f.write_str(p),
            o => f.write_str(NAMED_PARAMS[o.named_index()]),
        }
    }
}

impl SweepParam {
    fn named_index(&self) -> usize {
        match self {
            SweepParam::Payload => 0,
            SweepParam::Speed => 1,
            SweepParam::Pressure => 2,
            SweepParam::Diameter => 3,
            SweepParam::Width => 4,
            SweepParam::Groove => 5,
            SweepParam::Wheelbase => 6,
            SweepParam::Height => 7,
            SweepParam::Path(_) => 0,
        }
    }
}

/// Unit of an input-file key from its suffix (e.g. `pressure_kpa` → `kPa`).
pub fn unit_of_key(key: &str) -> &'static str {
    const SUFFIXES: [(&str, &str); 22] = [
        ("_kg_per_t", "kg/t"),
        ("_kg_per_l", "kg/L"),
        ("_kg_per_kg_fuel", "kg/kg"),
        ("_per_l", "currency/L"),
        ("_kg_m3", "kg/m³"),
        ("_kg_m2", "kg·m²"),
        ("_m_s2", "m/s²"),
        ("_deg_per_g", "deg/g"),
        ("_kmh", "km/h"),
        ("_kpa", "kPa"),
        ("_rpm", "rpm"),
        ("_pct", "%"),
        ("_deg", "deg"),
        ("_kw", "kW"),
        ("_kg", "kg"),
        ("_mm", "mm"),
        ("_m2", "m²"),
        ("_in", "inch"),
        ("_m", "m"),
        ("_n", "N"),
        ("_c", "°C"),
        ("_l", "L"),
    ];
    if key == "price" {
        return "currency";
    }
    if key.ends_with("_scale") || key.ends_with("_fraction") || key.ends_with("_rrc") {
        return "-";
    }
    SUFFIXES
        .iter()
        .find(|(s, _)| key.ends_with(s))
        .map(|(_, u)| *u)
        .unwrap_or("as in the input file")
}

/// The positions a tyre property is set at: `at`, or every position of the fitment (steer,
/// drive, and the trailer when the fitment names its tyre; otherwise it follows the drive
/// tyre). With `at`, a trailer left to the drive tyre is written out first on a truck with a
/// semitrailer (or when `at` names it), so only the positions in `at` change.
fn tyre_targets(s: &mut Scenario, at: Option<&[Position]>) -> Vec<Position> {
    match at {
        None => {
            let mut v = vec![Position::Steer, Position::Drive];
            if s.fitment.trailer.is_some() {
                v.push(Position::Trailer);
            }
            v
        }
        Some(at) => {
            if s.fitment.trailer.is_none()
                && (s.truck.semitrailer.is_some() || at.contains(&Position::Trailer))
            {
                s.fitment.trailer = Some(s.fitment.rear.clone());
            }
            at.to_vec()
        }
    }
}

/// The tyre spec at a position (the trailer's written out when absent).
fn position_tyre(f: &mut FitmentSpec, p: Position) -> &mut TyreSpec {
    match p {
        Position::Steer => &mut f.front,
        Position::Drive => &mut f.rear,
        Position::Trailer => f.trailer.get_or_insert_with(|| f.rear.clone()),
    }
}

fn set_tyre(p: &SweepParam, t: &mut TyreSpec, v: f64) {
    match p {
        SweepParam::Pressure => t.pressure_kpa = v,
        SweepParam::Diameter => t.diameter_mm = Some(v),
        SweepParam::Width => t.width_mm = Some(v),
        SweepParam::Groove => t.tread_depth_mm = v,
        _ => {}
    }
}

fn no_field(path: &str) -> Error {
    Error::invalid(
        path,
        "no such numeric input in the scenario (paths are the input files' keys, e.g. truck.cd_a_m2, mission.economics.fuel_price_per_l, tyre.price)",
    )
}

fn set_json(
    root: &mut serde_json::Value,
    segs: &[&str],
    path: &str,
    new: serde_json::Value,
) -> Result<()> {
    let mut cur = root;
    for seg in segs {
        cur = match cur {
            serde_json::Value::Object(m) => m.get_mut(*seg).ok_or_else(|| no_field(path))?,
            serde_json::Value::Array(a) => {
                let i: usize = seg.parse().map_err(|_| no_field(path))?;
                a.get_mut(i).ok_or_else(|| {
                    Error::invalid(path, format!("index {i} is past the end of the list"))
                })?
            }
            _ => return Err(no_field(path)),
        };
    }
    match cur {
        serde_json::Value::Number(_) | serde_json::Value::Null => {
            *cur = new;
            Ok(())
        }
        _ => Err(Error::invalid(
            path,
            "is not a numeric input (only numbers can be swept)",
        )),
    }
}

/// Set a numeric field by dotted path through the serialised scenario.
/// `tyre.X` is set at the positions `tyres`.
fn set_path(s: &mut Scenario, path: &str, v: f64, tyres: &[Position]) -> Result<()> {
    let root = serde_json::to_value(&*s).map_err(|e| Error::invalid(path, e.to_string()))?;
    let segs: Vec<&str> = path.split('.').collect();
    let targets: Vec<Vec<&str>> = if segs[0] == "tyre" {
        tyres
            .iter()
            .map(|p| {
                let key = match p {
                    Position::Steer => "front",
                    Position::Drive => "rear",
                    Position::Trailer => "trailer",
                };
                [&["fitment", key], &segs[1..]].concat()
            })
            .collect()
    } else {
        vec![segs.clone()]
    };
    let with = |new: serde_json::Value| -> Result<serde_json::Value> {
        let mut r = root.clone();
        for t in &targets {
            set_json(&mut r, t, path, new.clone())?;
        }
        Ok(r)
    };
    let num = serde_json::Number::from_f64(v)
        .ok_or_else(|| Error::invalid(path, "must be a finite number"))?;
    let first = serde_json::from_value::<Scenario>(with(serde_json::Value::Number(num))?);
    *s = match first {
        Ok(x) => x,
        // Integer fields (e.g. truck.tyres_rear) reject 2.0 as a float: retry as an integer.
        Err(e) if v.fract() == 0.0 && v.abs() < 9.0e15 => {
            serde_json::from_value(with(serde_json::Value::from(v as i64))?)
                .map_err(|_| Error::invalid(path, format!("cannot take the value {v}: {e}")))?
        }
        Err(e) => {
            return Err(Error::invalid(
                path,
                format!("cannot take the value {v}: {e}"),
            ));
        }
    };
    Ok(())
}

/// `steps` evenly spaced values from `from` to `to` inclusive (`steps = 1`: just `from`).
/// Errors: `steps = 0` or above 100 000, non-finite ends.
pub fn linspace(from: f64, to: f64, steps: usize) -> Result<Vec<f64>> {
    if steps == 0 || steps > 100_000 {
        return Err(Error::invalid(
            "sweep.steps",
            format!("must be between 1 and 100000, got {steps}"),
        ));
    }
    if !from.is_finite() || !to.is_finite() {
        return Err(Error::invalid(
            "sweep.from/to",
            format!("must be finite numbers, got {from} and {to}"),
        ));
    }
    if steps == 1 {
        return Ok(vec![from]);
    }
    let n = (steps - 1) as f64;
    Ok((0..steps)
        .map(|i| {
            if i == steps - 1 {
                to
            } else {
                from + (to - from) * (i as f64 / n)
            }
        })
        .collect())
}

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The parameter's value, in the units of [`SweepParam::unit`].
    pub value: f64,
    /// The full report at that value.
    pub report: Report,
}

/// A catalogue tyre evaluated at its own value of the swept tyre property (thesis Figs 18, 20).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    /// Tyre name.
    pub tyre: String,
    /// The tyre's own value of the swept parameter, in the parameter's units.
    pub value: f64,
    /// The tyre's report on the base mission.
    pub report: Report,
}

/// Run a sweep: `base` with `param` set to each of `values`. Parallel, results in input order.
/// The first failing value (in input order) aborts the sweep with its error.
pub fn run(base: &Scenario, param: &SweepParam, values: &[f64]) -> Result<Vec<SweepPoint>> {
    run_with_progress(base, param, values, &|| {})
}

/// [`run`], calling `done()` once after each value is evaluated (from worker threads, in
/// completion order — for progress bars only; the results are still in input order).
pub fn run_with_progress(
    base: &Scenario,
    param: &SweepParam,
    values: &[f64],
    done: &(dyn Fn() + Sync),
) -> Result<Vec<SweepPoint>> {
    run_inner(base, param, values, None, done)
}

/// [`run_with_progress`] with a tyre property set only at the positions `at`
/// ([`SweepParam::apply_at`]).
pub fn run_with_progress_at(
    base: &Scenario,
    param: &SweepParam,
    values: &[f64],
    at: &[Position],
    done: &(dyn Fn() + Sync),
) -> Result<Vec<SweepPoint>> {
    run_inner(base, param, values, Some(at), done)
}

fn run_inner(
    base: &Scenario,
    param: &SweepParam,
    values: &[f64],
    at: Option<&[Position]>,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<SweepPoint>> {
    if values.is_empty() {
        return Err(Error::invalid("sweep.values", "needs at least one value"));
    }
    let scenarios: Vec<Scenario> = values
        .iter()
        .map(|&v| {
            let mut s = base.clone();
            param.apply_inner(&mut s, v, at)?;
            Ok(s)
        })
        .collect::<Result<_>>()?;
    // One loader for the sweep: every file is read once, the RRC surrogate fitted once and the
    // truck-only tables built once per distinct truck.
    let loader = Loader::new();
    let results: Vec<Result<Report>> = if param.is_tyre_property() {
        let inputs = base.load_with(&loader)?;
        let c = compile(&inputs.truck, &inputs.mission)?;
        scenarios
            .par_iter()
            .map(|s| {
                let r = Fitment::new(&s.fitment, &inputs.rrc).and_then(|f| c.evaluate(&f));
                done();
                r
            })
            .collect()
    } else {
        scenarios
            .par_iter()
            .map(|s| {
                let r = s
                    .load_with(&loader)
                    .and_then(|i| compile(&i.truck, &i.mission)?.evaluate(&i.fitment));
                done();
                r
            })
            .collect()
    };
    let reports: Vec<Report> = results.into_iter().collect::<Result<_>>()?;
    Ok(values
        .iter()
        .zip(reports)
        .map(|(&value, report)| SweepPoint { value, report })
        .collect())
}

/// Evaluate each tyre (same tyre on both axles) on the base mission at its own value of the
/// swept tyre property. Errors when `param` is not a tyre property.
pub fn markers(base: &Scenario, param: &SweepParam, tyres: &[TyreSpec]) -> Result<Vec<Marker>> {
    markers_inner(base, param, tyres, None)
}

/// [`markers`] with each tyre at the positions `at` only, the others keeping the base
/// fitment's tyres (as [`run_with_progress_at`] sweeps them).
pub fn markers_at(
    base: &Scenario,
    param: &SweepParam,
    tyres: &[TyreSpec],
    at: &[Position],
) -> Result<Vec<Marker>> {
    markers_inner(base, param, tyres, Some(at))
}

fn markers_inner(
    base: &Scenario,
    param: &SweepParam,
    tyres: &[TyreSpec],
    at: Option<&[Position]>,
) -> Result<Vec<Marker>> {
    if !param.is_tyre_property() {
        return Err(Error::invalid(
            param.key(),
            "catalogue markers exist only for tyre properties (pressure, diameter, width, groove, tyre.*)",
        ));
    }
    let values: Vec<f64> = tyres
        .iter()
        .map(|t| param.tyre_value(t))
        .collect::<Result<_>>()?;
    let inputs = base.load()?;
    let c = compile(&inputs.truck, &inputs.mission)?;
    let fits: Vec<FitmentSpec> = match at {
        None => tyres.iter().cloned().map(FitmentSpec::same).collect(),
        Some(at) => tyres
            .iter()
            .map(|t| {
                let mut s = base.clone();
                for p in tyre_targets(&mut s, Some(at)) {
                    *position_tyre(&mut s.fitment, p) = t.clone();
                }
                s.fitment
            })
            .collect(),
    };
    let reports = crate::study::batch::evaluate_specs(&c, &inputs.rrc, &fits)
        .into_iter()
        .collect::<Result<Vec<_>>>()?;
    Ok(tyres
        .iter()
        .zip(values)
        .zip(reports)
        .map(|((t, value), report)| Marker {
            tyre: t.name.clone(),
            value,
            report,
        })
        .collect())
}

/// The sweep as CSV: the parameter's key (values in its units), the six responses and
/// feasibility (columns [`RESPONSE_COLUMNS`]). Numbers are written in Rust's shortest
/// round-trip form, so parsing them back gives the reports' values exactly.
pub fn csv(param: &SweepParam, points: &[SweepPoint]) -> String {
    let mut out = String::new();
    out.push_str(&csv_field(&param.key()));
    for c in RESPONSE_COLUMNS {
        out.push(',');
        out.push_str(c);
    }
    out.push('\n');
    for p in points {
        let r = Responses::of(&p.report);
        out.push_str(&format!("{}", p.value));
        for v in r.values() {
            out.push_str(&format!(",{v}"));
        }
        out.push_str(if r.feasible { ",true\n" } else { ",false\n" });
    }
    out
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_names_units_and_errors() {
        assert_eq!(SweepParam::parse("pressure").unwrap(), SweepParam::Pressure);
        assert_eq!(SweepParam::Pressure.unit(), "kPa");
        assert_eq!(SweepParam::Speed.unit(), "km/h");
        assert_eq!(SweepParam::Height.unit(), "-");
        assert_eq!(SweepParam::parse("truck.cd_a_m2").unwrap().unit(), "m²");
        assert_eq!(
            SweepParam::parse("mission.air_density_kg_m3")
                .unwrap()
                .unit(),
            "kg/m³"
        );
        assert_eq!(SweepParam::parse("tyre.price").unwrap().unit(), "currency");
        let e = SweepParam::parse("presure").unwrap_err().to_string();
        assert!(e.contains("presure") && e.contains("pressure"), "{e}");
        assert!(SweepParam::parse("truck.").is_err());
    }

    #[test]
    fn linspace_ends_and_errors() {
        let v = linspace(1.0, 2.0, 5).unwrap();
        assert_eq!(v, vec![1.0, 1.25, 1.5, 1.75, 2.0]);
        assert_eq!(linspace(3.0, 9.0, 1).unwrap(), vec![3.0]);
        assert!(linspace(0.0, 1.0, 0).is_err());
        assert!(linspace(f64::NAN, 1.0, 3).is_err());
    }

    #[test]
    fn generic_path_sets_fields_and_names_bad_paths() {
        let mut s = Scenario::default_scenario().unwrap();
        SweepParam::parse("truck.cd_a_m2")
            .unwrap()
            .apply(&mut s, 4.25)
            .unwrap();
        assert_eq!(s.truck.cd_a_m2, 4.25);
        SweepParam::parse("tyre.price")
            .unwrap()
            .apply(&mut s, 1234.0)
            .unwrap();
        assert_eq!(
            (s.fitment.front.price, s.fitment.rear.price),
            (1234.0, 1234.0)
        );
        // An Option field that is unset (null) can be swept too.
        SweepParam::parse("tyre.diameter_mm")
            .unwrap()
            .apply(&mut s, 1000.0)
            .unwrap();
        assert_eq!(s.fitment.front.diameter_mm, Some(1000.0));
        // Integer field.
        SweepParam::parse("truck.tyres_rear")
            .unwrap()
            .apply(&mut s, 2.0)
            .unwrap();
        assert_eq!(s.truck.tyres_rear, 2);
        // List element.
        SweepParam::parse("truck.powertrain.gear_ratios.0")
            .unwrap()
            .apply(&mut s, 15.5)
            .unwrap();
        assert_eq!(s.truck.powertrain.gear_ratios[0], 15.5);
        let e = SweepParam::parse("truck.no_such_key")
            .unwrap()
            .apply(&mut s, 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("truck.no_such_key"), "{e}");
        let e = SweepParam::parse("mission.name")
            .unwrap()
            .apply(&mut s, 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("mission.name") && e.contains("numeric"), "{e}");
        let e = SweepParam::parse("truck.tyres_rear")
            .unwrap()
            .apply(&mut s, 2.5)
            .unwrap_err()
            .to_string();
        assert!(e.contains("truck.tyres_rear"), "{e}");
    }
}
