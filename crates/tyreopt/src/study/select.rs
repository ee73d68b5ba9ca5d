//! Catalogue selection (docs/MODEL.md §8): rank every tyre of a catalogue (the same tyre on both
//! axles), or every front × rear pair, for one compiled mission.
//!
//! Order: evaluable fitments first, then feasible before infeasible, then total cost
//! ascending, ties by catalogue order (front position, then rear position). A fitment that
//! cannot be evaluated — typically a size outside the RRC surrogate's validity and extended
//! region (thesis Table 1: diameter 917–1120 mm, width 228–455 mm, pressure 55–165 psi, load
//! 1000–9000 lbs per tyre) under the default `error` policy — does not stop the ranking: it is
//! listed last with the reason.
//!
//! # Catalogue CSV
//!
//! Header `name,size,pressure_kpa,tread_depth_mm,price,declared_rrc_kg_per_t`, optionally also
//! `diameter_mm,width_mm,rim_diameter_in,min_tread_depth_mm` (any order; `size` may be empty when
//! the three geometry columns are given). Lines starting with `#` are comments. Units: pressure
//! kPa, depths mm, diameter mm, width mm, rim inch, price in the mission's currency, label RRC
//! kg/t (= N/kN). Every error names the file and the 1-based line.

use crate::error::{Error, Result};
use crate::model::Compiled;
use crate::report::Report;
use crate::tyre::{FitmentSpec, RrcSetup, TyreSpec};
use serde::{Deserialize, Serialize};

/// The shipped illustrative catalogue (`data/catalogue.csv`): 55 C3 tyres on 17.5", 19.5" and
/// 22.5" rims. Real ETRTO sizes; pressures, depths, prices and label RRC are invented but
/// plausible (see `data/README.md`). The 17.5" and small 19.5" / 295/55 R22.5 sizes lie below the
/// surrogate's diameter range (917 mm) and show up as not evaluable under the `error` policy.
pub const EMBEDDED_CATALOGUE_CSV: &str = include_str!("../../../../data/catalogue.csv");

/// Source name of the embedded catalogue in error messages.
pub const EMBEDDED_CATALOGUE_NAME: &str = "embedded:catalogue.csv";

/// Columns a catalogue may have.
pub const CATALOGUE_COLUMNS: [&str; 20] = [
    "name",
    "size",
    "pressure_kpa",
    "tread_depth_mm",
    "price",
    "declared_rrc_kg_per_t",
    "diameter_mm",
    "width_mm",
    "rim_diameter_in",
    "min_tread_depth_mm",
    "currency",
    "rrc_class",
    "wet_grip_class",
    "load_index",
    "speed_symbol",
    "max_pressure_kpa",
    "mass_kg",
    "casing_value",
    "fitting_cost",
    "fz_iso_n",
];

#[derive(Deserialize)]
struct Row {
    name: String,
    #[serde(default)]
    size: Option<String>,
    pressure_kpa: f64,
    tread_depth_mm: f64,
    price: f64,
    #[serde(default)]
    declared_rrc_kg_per_t: Option<f64>,
    #[serde(default)]
    diameter_mm: Option<f64>,
    #[serde(default)]
    width_mm: Option<f64>,
    #[serde(default)]
    rim_diameter_in: Option<f64>,
    #[serde(default)]
    min_tread_depth_mm: Option<f64>,
    #[serde(default)]
    currency: Option<String>,
    #[serde(default)]
    rrc_class: Option<String>,
    #[serde(default)]
    wet_grip_class: Option<String>,
    #[serde(default)]
    load_index: Option<String>,
    #[serde(default)]
    speed_symbol: Option<String>,
    #[serde(default)]
    max_pressure_kpa: Option<f64>,
    #[serde(default)]
    mass_kg: Option<f64>,
    #[serde(default)]
    casing_value: Option<f64>,
    #[serde(default)]
    fitting_cost: Option<f64>,
    #[serde(default)]
    fz_iso_n: Option<f64>,
}

/// Parse a catalogue CSV (format in the module docs) into tyres, validating each row's
/// geometry and values. Errors are [`Error::Parse`] naming `source_name` and the line.
pub fn read_catalogue(text: &str, source_name: &str) -> Result<Vec<TyreSpec>> {
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .flexible(false)
        .from_reader(text.as_bytes());
    // Line of the header: the first line that is neither blank nor a comment.
    let header_line = text
        .lines()
        .position(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .map(|i| i + 1)
        .unwrap_or(1);
    let headers = rdr
        .headers()
        .map_err(|e| Error::parse(source_name, header_line, e.to_string()))?
        .clone();
    if headers.is_empty() || headers.iter().all(|h| h.is_empty()) {
        return Err(Error::parse(source_name, header_line, "empty catalogue"));
    }
    for h in headers.iter() {
        if !CATALOGUE_COLUMNS.contains(&h) {
            return Err(Error::parse(
                source_name,
                header_line,
                format!(
                    "unknown column {h:?}; allowed: {}",
                    CATALOGUE_COLUMNS.join(", ")
                ),
            ));
        }
    }
    for need in ["name", "pressure_kpa", "tread_depth_mm", "price"] {
        if !headers.iter().any(|h| h == need) {
            return Err(Error::parse(
                source_name,
                header_line,
                format!(
                    "missing column {need:?} (header must include name,size,pressure_kpa,tread_depth_mm,price,declared_rrc_kg_per_t)"
                ),
            ));
        }
    }
    let mut tyres = Vec::new();
    let mut rec = csv::StringRecord::new();
    loop {
        let more = rdr.read_record(&mut rec).map_err(|e| {
            let line = e
                .position()
                .map(|p| p.line() as usize)
                .unwrap_or(header_line);
            let msg = match e.kind() {
                csv::ErrorKind::UnequalLengths {
                    expected_len, len, ..
                } => format!("expected {expected_len} fields like the header, found {len}"),
                _ => e.to_string(),
            };
            Error::parse(source_name, line, msg)
        })?;
        if !more {
            break;
        }
        let line = rec
            .position()
            .map(|p| p.line() as usize)
            .unwrap_or(header_line);
        let row: Row = rec.deserialize(Some(&headers)).map_err(|e| {
            let msg = match e.kind() {
                csv::ErrorKind::Deserialize { err, .. } => match err.field() {
                    Some(i) => format!(
                        "column {:?}: {}",
                        headers.get(i as usize).unwrap_or("?"),
                        err.kind()
                    ),
                    None => err.kind().to_string(),
                },
                _ => e.to_string(),
            };
            Error::parse(source_name, line, msg)
        })?;
        if row.name.is_empty() {
            return Err(Error::parse(source_name, line, "column \"name\" is empty"));
        }
        let t = TyreSpec {
            name: row.name,
            size: row.size.filter(|s| !s.is_empty()),
            pressure_kpa: row.pressure_kpa,
            diameter_mm: row.diameter_mm,
            width_mm: row.width_mm,
            rim_diameter_in: row.rim_diameter_in,
            tread_depth_mm: row.tread_depth_mm,
            min_tread_depth_mm: row.min_tread_depth_mm.unwrap_or(3.0),
            price: row.price,
            declared_rrc_kg_per_t: row.declared_rrc_kg_per_t,
            fz_iso_n: row.fz_iso_n,
            wheel_inertia_kg_m2: None,
            rolling_radius_mm: None,
            rrc_model: None,
            currency: row.currency.filter(|s| !s.is_empty()),
            rrc_class: row.rrc_class.filter(|s| !s.is_empty()),
            wet_grip_class: row.wet_grip_class.filter(|s| !s.is_empty()),
            load_index: row.load_index.filter(|s| !s.is_empty()),
            speed_symbol: row.speed_symbol.filter(|s| !s.is_empty()),
            max_pressure_kpa: row.max_pressure_kpa,
            mass_kg: row.mass_kg,
            casing_value: row.casing_value.unwrap_or(0.0),
            fitting_cost: row.fitting_cost.unwrap_or(0.0),
            ..TyreSpec::default()
        };
        t.check().map_err(|e| match e {
            Error::Invalid { field, message } => {
                Error::parse(source_name, line, format!("{field}: {message}"))
            }
            other => Error::parse(source_name, line, other.to_string()),
        })?;
        tyres.push(t);
    }
    if tyres.is_empty() {
        return Err(Error::parse(
            source_name,
            header_line,
            "no tyres in the catalogue",
        ));
    }
    Ok(tyres)
}

/// The shipped catalogue, parsed.
pub fn default_catalogue() -> Result<Vec<TyreSpec>> {
    read_catalogue(EMBEDDED_CATALOGUE_CSV, EMBEDDED_CATALOGUE_NAME)
}

/// One ranked fitment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ranked {
    /// 1-based rank (evaluable and feasible fitments first).
    pub rank: usize,
    /// Position of the front tyre in the catalogue (0-based).
    pub front_index: usize,
    /// Position of the rear tyre in the catalogue (0-based; equal to `front_index` unless pairs).
    pub rear_index: usize,
    /// Position of the semitrailer's tyre in the catalogue (`None`: the rear tyre, or no
    /// semitrailer).
    #[serde(default)]
    pub trailer_index: Option<usize>,
    /// Fitment name (`tyre` or `front + rear`).
    pub name: String,
    /// The report, when the fitment could be evaluated.
    pub report: Option<Report>,
    /// Why the fitment could not be evaluated (e.g. outside the RRC surrogate's region).
    pub not_evaluable: Option<String>,
}

impl Ranked {
    /// Total cost [currency/100 km]; `None` when not evaluable.
    pub fn total_per_100km(&self) -> Option<f64> {
        self.report.as_ref().map(|r| r.cost.total_per_100km)
    }

    /// Evaluated and all constraints met.
    pub fn feasible(&self) -> bool {
        self.report.as_ref().is_some_and(|r| r.feasible)
    }
}

/// The ordering key of a ranked fitment: evaluable, feasible, cost, catalogue order.
fn order(a: &Ranked, b: &Ranked) -> std::cmp::Ordering {
    let ka = (a.report.is_none(), !a.feasible());
    let kb = (b.report.is_none(), !b.feasible());
    ka.cmp(&kb)
        .then_with(|| match (a.total_per_100km(), b.total_per_100km()) {
            (Some(x), Some(y)) => x.total_cmp(&y),
            _ => std::cmp::Ordering::Equal,
        })
        .then(a.front_index.cmp(&b.front_index))
        .then(a.rear_index.cmp(&b.rear_index))
        .then(a.trailer_index.cmp(&b.trailer_index))
}

/// Rank `tyres` for the compiled mission: each tyre on both axles, or every front × rear pair
/// when `pairs` (n² fitments). Parallel (rayon); the order is deterministic (module docs).
/// Errors only when `tyres` is empty; a tyre that cannot be evaluated is ranked last with
/// its reason in [`Ranked::not_evaluable`], and so is one that fails validation under `rrc`
/// (e.g. the declared model for a tyre without a label RRC).
pub fn rank(
    compiled: &Compiled,
    rrc: &RrcSetup,
    tyres: &[TyreSpec],
    pairs: bool,
) -> Result<Vec<Ranked>> {
    rank_pinned(compiled, rrc, tyres, pairs, &NO_PINS)
}

/// Catalogue indices pinned per position (steer, drive, trailer); `None`: the position is
/// ranked. A pinned tyre is not a candidate at the free positions.
pub type Pinned = [Option<usize>; 3];

/// Nothing pinned.
pub const NO_PINS: Pinned = [None; 3];

fn pin(mut x: FitmentIndex, pinned: &Pinned) -> FitmentIndex {
    for k in 0..3 {
        if let Some(i) = pinned[k] {
            x[k] = i;
        }
    }
    x
}

/// The candidate tyres: every index that is not pinned somewhere.
fn candidates(n: usize, pinned: &Pinned) -> Vec<usize> {
    (0..n).filter(|i| !pinned.contains(&Some(*i))).collect()
}

fn check_pins(tyres: &[TyreSpec], pinned: &Pinned) -> Result<()> {
    if tyres.is_empty() {
        return Err(Error::invalid("catalogue", "no tyres to rank"));
    }
    if pinned.iter().flatten().any(|&i| i >= tyres.len()) {
        return Err(Error::invalid(
            "pinned tyres",
            "indices must be within the catalogue",
        ));
    }
    Ok(())
}

/// [`rank`] with some positions pinned: each candidate (or pair of candidates) at the free
/// positions, the pinned positions keeping their tyres.
pub fn rank_pinned(
    compiled: &Compiled,
    rrc: &RrcSetup,
    tyres: &[TyreSpec],
    pairs: bool,
    pinned: &Pinned,
) -> Result<Vec<Ranked>> {
    check_pins(tyres, pinned)?;
    let c = candidates(tyres.len(), pinned);
    if c.is_empty() {
        return Err(Error::invalid("catalogue", "no tyres to rank"));
    }
    let mut idx: Vec<FitmentIndex> = if pairs {
        c.iter()
            .flat_map(|&f| c.iter().map(move |&r| [f, r, r]))
            .map(|x| pin(x, pinned))
            .collect()
    } else {
        c.iter().map(|&i| pin([i, i, i], pinned)).collect()
    };
    let mut seen = std::collections::HashSet::new();
    idx.retain(|x| seen.insert(*x));
    Ok(rank_indices(compiled, rrc, tyres, &idx))
}

/// An axle position group of a vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Position {
    /// The steer axle.
    Steer,
    /// The drive axle.
    Drive,
    /// The semitrailer's axles.
    Trailer,
}

impl std::str::FromStr for Position {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "steer" => Ok(Position::Steer),
            "drive" | "rear" => Ok(Position::Drive),
            "trailer" => Ok(Position::Trailer),
            _ => Err(format!(
                "position must be steer, drive or trailer, got {s:?}"
            )),
        }
    }
}

impl std::fmt::Display for Position {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Position::Steer => "steer",
            Position::Drive => "drive",
            Position::Trailer => "trailer",
        })
    }
}

/// Catalogue indices (steer, drive, trailer) of a fitment.
pub type FitmentIndex = [usize; 3];

/// The positions the compiled vehicle has (the trailer only with a semitrailer).
pub fn positions(compiled: &Compiled) -> Vec<Position> {
    let mut p = vec![Position::Steer, Position::Drive];
    if compiled.truck().semitrailer.is_some() {
        p.push(Position::Trailer);
    }
    p
}

/// Evaluate the fitments `idx` (catalogue indices per position) and rank them.
pub fn rank_indices(
    compiled: &Compiled,
    rrc: &RrcSetup,
    tyres: &[TyreSpec],
    idx: &[FitmentIndex],
) -> Vec<Ranked> {
    let trailer = compiled.truck().semitrailer.is_some();
    let specs: Vec<FitmentSpec> = idx
        .iter()
        .map(|&[f, r, t]| FitmentSpec {
            front: tyres[f].clone(),
            rear: tyres[r].clone(),
            trailer: trailer.then(|| tyres[t].clone()),
        })
        .collect();
    let results = crate::study::batch::evaluate_specs(compiled, rrc, &specs);
    let mut out: Vec<Ranked> = idx
        .iter()
        .zip(&specs)
        .zip(results)
        .map(|((&[f, r, t], fit), res)| {
            let (report, not_evaluable) = match res {
                Ok(rep) => (Some(rep), None),
                Err(e) => (None, Some(e.to_string())),
            };
            Ranked {
                rank: 0,
                front_index: f,
                rear_index: r,
                trailer_index: trailer.then_some(t),
                name: fit.name(),
                report,
                not_evaluable,
            }
        })
        .collect();
    sort_ranked(&mut out);
    out
}

/// Evaluate one fitment given by catalogue indices (steer, drive, trailer).
pub fn evaluate_index(
    compiled: &Compiled,
    rrc: &RrcSetup,
    tyres: &[TyreSpec],
    idx: FitmentIndex,
) -> Ranked {
    let mut r = rank_indices(compiled, rrc, tyres, &[idx]);
    r.remove(0)
}

/// The catalogue index at `position` of a ranked fitment.
pub fn index_at(r: &Ranked, position: Position) -> usize {
    match position {
        Position::Steer => r.front_index,
        Position::Drive => r.rear_index,
        Position::Trailer => r.trailer_index.unwrap_or(r.rear_index),
    }
}

/// Rank every tyre of `tyres` at one position, the other positions keeping `base`'s tyres
/// (catalogue indices). The trailer position needs a semitrailer.
pub fn rank_position(
    compiled: &Compiled,
    rrc: &RrcSetup,
    tyres: &[TyreSpec],
    base: FitmentIndex,
    position: Position,
) -> Result<Vec<Ranked>> {
    if tyres.is_empty() {
        return Err(Error::invalid("catalogue", "no tyres to rank"));
    }
    if base.iter().any(|&i| i >= tyres.len()) {
        return Err(Error::invalid(
            "base fitment",
            "indices must be within the catalogue",
        ));
    }
    if position == Position::Trailer && compiled.truck().semitrailer.is_none() {
        return Err(Error::invalid(
            "--position",
            "trailer needs a vehicle with a semitrailer (e.g. --vehicle tractor-semitrailer-40t)",
        ));
    }
    let k = position as usize;
    let idx: Vec<FitmentIndex> = (0..tyres.len())
        .map(|i| {
            let mut x = base;
            x[k] = i;
            x
        })
        .collect();
    let mut r = rank_indices(compiled, rrc, tyres, &idx);
    // A tyre that breaks its own position's limits (load, pressure, speed, packaging) ranks
    // below every tyre that keeps them, whatever the other positions do.
    let own_ok = |x: &Ranked| {
        x.report.as_ref().is_some_and(|rep| {
            let l = &rep.constraints.limits;
            match position {
                Position::Steer => l.front.ok,
                Position::Drive => l.rear.ok,
                Position::Trailer => l.trailer.as_ref().is_some_and(|t| t.ok),
            }
        })
    };
    r.sort_by(|a, b| {
        (a.report.is_none(), !own_ok(a))
            .cmp(&(b.report.is_none(), !own_ok(b)))
            .then_with(|| order(a, b))
    });
    for (i, x) in r.iter_mut().enumerate() {
        x.rank = i + 1;
    }
    Ok(r)
}

/// The best combination of tyres per position without the full cross product (n^positions
/// fitments). Total cost is nearly separable by position (each group's rolling work and tyre
/// wear are its own; the positions couple only through the constraints and the tyres' masses),
/// so: (1) start from the best same-tyre fitment; (2) coordinate descent, each position ranked
/// with the others fixed, until no position changes (at most 4 rounds); (3) the cross product of
/// the `keep` best evaluable tyres of each position from the last round, ranked. About
/// n·(1 + rounds·positions) + keep^positions evaluations instead of n^positions.
pub fn rank_fitment(
    compiled: &Compiled,
    rrc: &RrcSetup,
    tyres: &[TyreSpec],
    keep: usize,
) -> Result<Vec<Ranked>> {
    rank_fitment_pinned(compiled, rrc, tyres, keep, &NO_PINS)
}

/// [`rank_fitment`] over the free positions only, the pinned positions keeping their tyres.
pub fn rank_fitment_pinned(
    compiled: &Compiled,
    rrc: &RrcSetup,
    tyres: &[TyreSpec],
    keep: usize,
    pinned: &Pinned,
) -> Result<Vec<Ranked>> {
    let same = rank_pinned(compiled, rrc, tyres, false, pinned)?;
    let cands = candidates(tyres.len(), pinned);
    let pos: Vec<Position> = positions(compiled)
        .into_iter()
        .filter(|&p| pinned[p as usize].is_none())
        .collect();
    let Some(&p0) = pos.first() else {
        // every position pinned: the one fitment
        return Ok(same);
    };
    let i0 = index_at(&same[0], p0);
    let mut base: FitmentIndex = pin([i0, i0, i0], pinned);
    let mut last: Vec<Vec<Ranked>> = vec![Vec::new(); pos.len()];
    let candidate = |x: &Ranked, p: Position| cands.contains(&index_at(x, p));
    for _round in 0..4 {
        let mut changed = false;
        for (j, &p) in pos.iter().enumerate() {
            let r = rank_position(compiled, rrc, tyres, base, p)?;
            let k = p as usize;
            if let Some(best) = r.iter().find(|x| candidate(x, p)) {
                let bi = index_at(best, p);
                if best.report.is_some() && bi != base[k] {
                    base[k] = bi;
                    changed = true;
                }
            }
            last[j] = r;
        }
        if !changed {
            break;
        }
    }
    let keep = keep.max(1);
    let mut choices: [Vec<usize>; 3] = [vec![base[0]], vec![base[1]], vec![base[2]]];
    for (&p, r) in pos.iter().zip(&last) {
        let k = p as usize;
        let mut v: Vec<usize> = r
            .iter()
            .filter(|x| x.report.is_some() && candidate(x, p))
            .take(keep)
            .map(|x| index_at(x, p))
            .collect();
        if !v.contains(&base[k]) {
            v.push(base[k]);
        }
        choices[k] = v;
    }
    let mut idx: Vec<FitmentIndex> = Vec::new();
    for &f in &choices[0] {
        for &r in &choices[1] {
            for &t in &choices[2] {
                idx.push([f, r, t]);
            }
        }
    }
    Ok(rank_indices(compiled, rrc, tyres, &idx))
}

/// Sort ranked fitments (evaluable first, feasible first, total cost ascending, ties by
/// front then rear catalogue position) and number them 1, 2, … in that order.
pub fn sort_ranked(list: &mut [Ranked]) {
    list.sort_by(order);
    for (i, r) in list.iter_mut().enumerate() {
        r.rank = i + 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_catalogue_parses_with_dozens_of_sizes() {
        let c = default_catalogue().unwrap();
        assert!(c.len() >= 36, "{}", c.len());
        for t in &c {
            let g = t.geometry().unwrap();
            assert!((245.0..=385.0).contains(&g.width_mm), "{}", t.name);
            assert!((12.0..=22.0).contains(&t.tread_depth_mm), "{}", t.name);
            assert!((700.0..=900.0).contains(&t.pressure_kpa), "{}", t.name);
            assert!((1800.0..=4500.0).contains(&t.price), "{}", t.name);
            let rrc = t.declared_rrc_kg_per_t.unwrap();
            assert!((4.0..=8.0).contains(&rrc), "{}", t.name);
        }
        for rim in [17.5, 19.5, 22.5] {
            assert!(
                c.iter()
                    .any(|t| t.geometry().unwrap().rim_diameter_in == rim)
            );
        }
    }

    #[test]
    fn catalogue_errors_name_file_and_line() {
        let head = "# comment\nname,size,pressure_kpa,tread_depth_mm,price,declared_rrc_kg_per_t\n";
        let ok = format!("{head}A,315/70 R22.5,800,15,2800,6.0\n");
        let t = read_catalogue(&ok, "c.csv").unwrap();
        assert_eq!(t[0].geometry().unwrap().diameter_mm, 1012.5);
        let bad_num =
            format!("{head}A,315/70 R22.5,800,15,2800,6.0\nB,315/70 R22.5,eight,15,2800,6\n");
        let e = read_catalogue(&bad_num, "c.csv").unwrap_err().to_string();
        assert!(
            e.starts_with("c.csv:4:") && e.contains("pressure_kpa"),
            "{e}"
        );
        let short = format!("{head}A,315/70 R22.5,800\n");
        let e = read_catalogue(&short, "c.csv").unwrap_err().to_string();
        assert!(e.starts_with("c.csv:3:"), "{e}");
        let neg = format!("{head}A,315/70 R22.5,-800,15,2800,6.0\n");
        let e = read_catalogue(&neg, "c.csv").unwrap_err().to_string();
        assert!(
            e.starts_with("c.csv:3:") && e.contains("pressure_kpa"),
            "{e}"
        );
        let bad_size = format!("{head}A,315-70-22,800,15,2800,6.0\n");
        let e = read_catalogue(&bad_size, "c.csv").unwrap_err().to_string();
        assert!(e.starts_with("c.csv:3:") && e.contains("size"), "{e}");
        let e = read_catalogue("name,colour\n", "c.csv")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("c.csv:1:") && e.contains("colour"), "{e}");
        let e = read_catalogue(head, "c.csv").unwrap_err().to_string();
        assert!(e.contains("no tyres"), "{e}");
        // Geometry columns instead of a size.
        let geo = "name,pressure_kpa,tread_depth_mm,price,diameter_mm,width_mm,rim_diameter_in\nG,800,15,2800,1000,300,22.5\n";
        let t = read_catalogue(geo, "g.csv").unwrap();
        assert_eq!(t[0].geometry().unwrap().width_mm, 300.0);
    }
}
