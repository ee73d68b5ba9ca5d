//! Constrained tyre design (docs/MODEL.md §8 "optimize"): minimise the total cost of operation over
//! four continuous tyre parameters — inflation pressure \[kPa\], outer diameter \[mm\], section
//! width \[mm\], groove depth \[mm\] — inside the RRC surrogate's validity region (thesis Table 1),
//! subject to the three constraints of docs/MODEL.md §1 (startability margin ≥ 0, understeer
//! gradient inside the handling band, ride r.m.s. ≤ the comfort limit).
//!
//! Method: COBYLA (Powell 1994; the `cobyla` crate, a Rust translation of NLopt 2.7.1) on the
//! variables scaled to [0, 1], constraints as `g(x) ≥ 0` (each margin divided by a typical
//! scale), multi-start from a seeded scrambled-Halton design (`surrogate::design`), starts in
//! parallel (rayon) and collected in start order, so the result does not depend on the thread
//! count. Each start returns the best *feasible* point it evaluated (a point whose report is
//! feasible and whose three margins are ≥ 0), never COBYLA's last iterate, so a design that
//! ends a hair outside an active constraint is never reported as feasible. The final design is
//! re-evaluated with [`Compiled::evaluate`] and its own `feasible` is what is reported.
//!
//! # Assumptions (stated, not from the thesis)
//! - **Price model** ([`PriceModel`]): the price of a tyre design scales with a rubber-volume
//!   proxy, `price = fixed + k · W · (D − d_rim) · tread` \[mm³\], fitted by least squares on a
//!   catalogue (by default the shipped one). Without it a bigger tyre would cost nothing and
//!   the design would run to the bounds.
//! - The design's new tread depth equals its groove depth (a new tyre), the rest of the tyre
//!   (rim, minimum depth, wheel inertia, label RRC, ISO load) is the base tyre's, its name is
//!   `optimum`. The groove-depth lower bound is `min_tread_depth_mm + 1 mm` so the design has
//!   usable tread.
//! - The same design runs on both axles (the thesis uses one tyre everywhere); with a
//!   [`Placement`] ([`optimize_at`], [`pareto_at`]) it runs at chosen positions only, the
//!   others keeping a fixed fitment's tyres.

use crate::error::{Error, Result};
use crate::model::Compiled;
use crate::report::Report;
use crate::study::select::Position;
use crate::surrogate::design::scrambled_halton;
use crate::tyre::rrc_surrogate::{VALIDITY_LOWER, VALIDITY_UPPER};
use crate::tyre::{Fitment, Tyre, TyreSpec};
use crate::units::psi_to_kpa;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::cell::{Cell, RefCell};

/// A continuous tyre design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// Inflation pressure \[kPa\].
    pub pressure_kpa: f64,
    /// Outer diameter \[mm\].
    pub diameter_mm: f64,
    /// Section width \[mm\].
    pub width_mm: f64,
    /// Groove (= new tread) depth \[mm\].
    pub groove_mm: f64,
}

impl Design {
    fn to_array(self) -> [f64; 4] {
        [
            self.pressure_kpa,
            self.diameter_mm,
            self.width_mm,
            self.groove_mm,
        ]
    }
    fn from_array(x: [f64; 4]) -> Self {
        Design {
            pressure_kpa: x[0],
            diameter_mm: x[1],
            width_mm: x[2],
            groove_mm: x[3],
        }
    }
}

/// Inset \[kPa\] of the pressure bounds from the exact psi conversion, so that the kPa → psi
/// round trip never lands a hair outside Table 1.
pub const PSI_ROUNDING_KPA: f64 = 1e-6;

/// Names of the design variables, in [`Design`] order.
pub const VARIABLE_NAMES: [&str; 4] = ["pressure_kpa", "diameter_mm", "width_mm", "groove_mm"];

/// Box bounds of the design variables.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DesignBounds {
    /// Lower bounds.
    pub lower: Design,
    /// Upper bounds.
    pub upper: Design,
}

impl DesignBounds {
    /// Thesis Table 1 converted to the design's units: pressure 55–165 psi = 379.2–1137.6 kPa,
    /// diameter 917–1120 mm, width 228–455 mm, groove 0–24 mm, the groove's lower bound raised to
    /// `min_tread_depth_mm + 1` mm (usable tread, module docs).
    pub fn table1(min_tread_depth_mm: f64) -> Self {
        DesignBounds {
            lower: Design {
                pressure_kpa: psi_to_kpa(VALIDITY_LOWER[2]) + PSI_ROUNDING_KPA,
                diameter_mm: VALIDITY_LOWER[3],
                width_mm: VALIDITY_LOWER[4],
                groove_mm: VALIDITY_LOWER[5].max(min_tread_depth_mm + 1.0),
            },
            upper: Design {
                pressure_kpa: psi_to_kpa(VALIDITY_UPPER[2]) - PSI_ROUNDING_KPA,
                diameter_mm: VALIDITY_UPPER[3],
                width_mm: VALIDITY_UPPER[4],
                groove_mm: VALIDITY_UPPER[5],
            },
        }
    }

    fn validate(&self) -> Result<()> {
        let (l, u) = (self.lower.to_array(), self.upper.to_array());
        for i in 0..4 {
            if !(l[i].is_finite() && u[i].is_finite() && l[i] < u[i]) {
                return Err(Error::invalid(
                    format!("optimize.bounds.{}", VARIABLE_NAMES[i]),
                    format!("need finite lower < upper, got {} and {}", l[i], u[i]),
                ));
            }
        }
        Ok(())
    }

    fn design_at(&self, u: &[f64]) -> Design {
        let (l, h) = (self.lower.to_array(), self.upper.to_array());
        let mut x = [0.0; 4];
        for i in 0..4 {
            x[i] = l[i] + u[i].clamp(0.0, 1.0) * (h[i] - l[i]);
        }
        Design::from_array(x)
    }
}

/// Tyre price model `price = fixed + per_mm3 · W·(D − d_rim)·tread` (module docs; assumption).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PriceModel {
    /// Fixed part \[currency\].
    pub fixed: f64,
    /// Price per mm³ of the volume proxy W·(D − d_rim)·tread [currency/mm³].
    pub per_mm3: f64,
}

impl PriceModel {
    /// The volume proxy W·(D − d_rim)·tread \[mm³\] (W, D, tread in mm, rim in inch).
    pub fn volume_mm3(width_mm: f64, diameter_mm: f64, rim_in: f64, tread_mm: f64) -> f64 {
        width_mm * (diameter_mm - rim_in * 25.4) * tread_mm
    }

    /// Price of a design \[currency\].
    pub fn price(&self, width_mm: f64, diameter_mm: f64, rim_in: f64, tread_mm: f64) -> f64 {
        (self.fixed + self.per_mm3 * Self::volume_mm3(width_mm, diameter_mm, rim_in, tread_mm))
            .max(0.0)
    }

    /// Least-squares fit on tyres (price against the volume proxy, with intercept). If the
    /// intercept comes out negative the fit is redone through the origin (fixed = 0). Errors:
    /// fewer than two tyres with distinct volumes, or a non-positive slope.
    pub fn fit(tyres: &[TyreSpec]) -> Result<Self> {
        let mut pts = Vec::with_capacity(tyres.len());
        for (i, t) in tyres.iter().enumerate() {
            let g = t
                .geometry()
                .map_err(|e| e.prefixed(&format!("catalogue[{i}]")))?;
            pts.push((
                Self::volume_mm3(
                    g.width_mm,
                    g.diameter_mm,
                    g.rim_diameter_in,
                    t.tread_depth_mm,
                ),
                t.price,
            ));
        }
        let n = pts.len() as f64;
        let mx = pts.iter().map(|p| p.0).sum::<f64>() / n.max(1.0);
        let my = pts.iter().map(|p| p.1).sum::<f64>() / n.max(1.0);
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        if pts.len() < 2 || sxx <= 0.0 {
            return Err(Error::invalid(
                "catalogue",
                "the price model needs at least two tyres of different size or tread depth",
            ));
        }
        let mut m = PriceModel {
            per_mm3: sxy / sxx,
            fixed: my - sxy / sxx * mx,
        };
        if m.fixed < 0.0 {
            let s2: f64 = pts.iter().map(|p| p.0 * p.0).sum();
            let sp: f64 = pts.iter().map(|p| p.0 * p.1).sum();
            m = PriceModel {
                fixed: 0.0,
                per_mm3: sp / s2,
            };
        }
        if !(m.per_mm3 > 0.0 && m.per_mm3.is_finite()) {
            return Err(Error::invalid(
                "catalogue",
                "prices do not rise with tyre size: cannot fit the price model",
            ));
        }
        Ok(m)
    }
}

/// Tolerances within which a constraint counts as active (margin ≤ tolerance).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ActiveTolerances {
    /// Startability [%].
    pub startability_pct: f64,
    /// Handling [deg/g].
    pub handling_deg_per_g: f64,
    /// Ride [m/s²].
    pub ride_m_s2: f64,
}

impl Default for ActiveTolerances {
    fn default() -> Self {
        ActiveTolerances {
            startability_pct: 0.1,
            handling_deg_per_g: 0.05,
            ride_m_s2: 0.005,
        }
    }
}

/// Optimiser settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OptimizeSettings {
    /// Number of starts (space-filling, seeded) [-], ≥ 1.
    pub starts: usize,
    /// Seed of the start design.
    pub seed: u64,
    /// COBYLA evaluation budget per start [-].
    pub max_evals_per_start: usize,
    /// Variable bounds.
    pub bounds: DesignBounds,
    /// Price model for designs.
    pub price: PriceModel,
    /// Active-constraint tolerances.
    pub active: ActiveTolerances,
}

impl OptimizeSettings {
    /// Defaults for a base tyre: 16 starts, seed 2013, 150 evaluations per start, Table-1 bounds,
    /// the price model fitted on the shipped catalogue.
    pub fn for_base(base: &TyreSpec) -> Result<Self> {
        Ok(OptimizeSettings {
            starts: 16,
            seed: 2013,
            max_evals_per_start: 150,
            bounds: DesignBounds::table1(base.min_tread_depth_mm),
            price: PriceModel::fit(&crate::study::select::default_catalogue()?)?,
            active: ActiveTolerances::default(),
        })
    }

    fn validate(&self) -> Result<()> {
        if self.starts == 0 || self.starts > 10_000 {
            return Err(Error::invalid(
                "optimize.starts",
                format!("must be between 1 and 10000, got {}", self.starts),
            ));
        }
        if self.max_evals_per_start < 10 {
            return Err(Error::invalid(
                "optimize.max_evals_per_start",
                format!("must be at least 10, got {}", self.max_evals_per_start),
            ));
        }
        self.bounds.validate()
    }
}

/// What the optimiser needs from one evaluation of a design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// Total cost [currency/100 km].
    pub cost_per_100km: f64,
    /// Constraint margins, ≥ 0 when met: startability [%], handling [deg/g], ride [m/s²], and
    /// the real limits, each the tighter axle: load capacity [kg per tyre], rated pressure
    /// \[kPa\], envelope diameter \[mm\] and width \[mm\] (see [`MARGIN_NAMES`]).
    pub margins: [f64; N_MARGINS],
    /// Ride r.m.s. [m/s²] (for a cost–ride front).
    pub ride_m_s2: f64,
    /// Highest grade the loaded truck starts on when the road is wet [%] (for the cost–wet
    /// startability front).
    pub wet_grade_pct: f64,
    /// Fuel [L/100 km] (for the cost–fuel front).
    pub fuel_l_per_100km: f64,
    /// The model's own verdict (the report's `feasible`).
    pub feasible: bool,
}

impl Outcome {
    /// The optimiser's view of a report.
    pub fn of(r: &Report) -> Self {
        let c = &r.constraints;
        let lim = |f: fn(&crate::constraints::AxleLimits) -> f64| {
            f(&c.limits.front).min(f(&c.limits.rear))
        };
        Outcome {
            cost_per_100km: r.cost.total_per_100km,
            margins: [
                c.startability.margin_pct,
                c.handling.margin_deg_per_g,
                c.ride.margin_m_s2,
                lim(|a| a.tyre_load_kg.margin),
                lim(|a| a.pressure_kpa.margin),
                lim(|a| a.diameter_mm.margin),
                lim(|a| a.width_mm.margin),
            ],
            ride_m_s2: c.ride.aw_rms_m_s2,
            wet_grade_pct: c.startability_wet.max_grade_pct,
            fuel_l_per_100km: r.fuel.l_per_100km,
            feasible: r.feasible,
        }
    }

    /// Feasible by the model and by every margin (≥ 0), and within an optional ride limit.
    pub fn is_feasible(&self, eps: Option<Epsilon>) -> bool {
        self.feasible
            && self.margins.iter().all(|m| *m >= 0.0)
            && eps.is_none_or(|e| e.slack(self) >= 0.0)
    }

    fn violation(&self, eps: Option<Epsilon>) -> f64 {
        let mut v: f64 = self.margins.iter().map(|m| (-m).max(0.0)).sum();
        if let Some(e) = eps {
            v += (-e.slack(self)).max(0.0);
        }
        if !self.feasible && v == 0.0 {
            v = f64::MIN_POSITIVE;
        }
        v
    }
}

/// What to minimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Objective {
    /// Total cost of operation.
    Cost,
    /// Ride r.m.s. acceleration (a cost–ride front's comfort end).
    Ride,
    /// The wet startability, maximised.
    WetStart,
    /// Fuel (and so CO2), the cost–fuel front's frugal end.
    Fuel,
}

/// The ε-constraint of a Pareto front.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Epsilon {
    /// Ride r.m.s. at most this [m/s²].
    RideMax(f64),
    /// Wet startability at least this [%].
    WetStartMin(f64),
    /// Fuel at most this [L/100 km].
    FuelMax(f64),
}

impl Epsilon {
    /// How far the outcome is inside the ε-constraint (≥ 0 when met), in the quantity's unit.
    pub fn slack(&self, o: &Outcome) -> f64 {
        match *self {
            Epsilon::RideMax(e) => e - o.ride_m_s2,
            Epsilon::WetStartMin(g) => o.wet_grade_pct - g,
            Epsilon::FuelMax(f) => f - o.fuel_l_per_100km,
        }
    }

    fn scale(&self) -> f64 {
        match self {
            Epsilon::RideMax(_) => MARGIN_SCALES[2],
            Epsilon::WetStartMin(_) => MARGIN_SCALES[0],
            Epsilon::FuelMax(_) => 0.01,
        }
    }
}

/// The result of the generic solver.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// Best design.
    pub design: Design,
    /// Its outcome.
    pub outcome: Outcome,
    /// Whether it is feasible (see [`Outcome::is_feasible`]).
    pub feasible: bool,
    /// Model evaluations used (all starts) [-].
    pub evaluations: usize,
    /// Starts that found a feasible point [-].
    pub feasible_starts: usize,
}

/// Typical scales dividing the margins in COBYLA's constraints: 1 %, 1 deg/g, 0.05 m/s².
const MARGIN_SCALES: [f64; N_MARGINS] = [1.0, 1.0, 0.05, 100.0, 25.0, 10.0, 5.0];

/// Weight of the scaled limit violations in COBYLA's objective [-].
const LIMIT_PENALTY: f64 = 10.0;

/// Number of constraint margins the optimiser keeps ≥ 0.
pub const N_MARGINS: usize = 7;

/// Names of the margins as reported in `active_constraints`.
pub const MARGIN_NAMES: [&str; N_MARGINS] = [
    "startability",
    "handling",
    "ride",
    "load capacity",
    "rated pressure",
    "packaging diameter",
    "packaging width",
];

struct StartResult {
    best_feasible: Option<(f64, Design, Outcome)>,
    best_any: Option<(f64, f64, Design, Outcome)>,
    evals: usize,
    first_error: Option<Error>,
}

/// Minimise `objective` over the box `settings.bounds` subject to the outcome's margins ≥ 0
/// (and the ε-constraint `eps` when given), with `eval` the model. Generic so that tests can
/// solve problems with known optima; [`optimize`] and [`pareto`] call it with the real model.
/// Errors: invalid settings; every evaluation failing (the first error is returned).
pub fn solve<F>(
    eval: F,
    settings: &OptimizeSettings,
    objective: Objective,
    eps: Option<Epsilon>,
) -> Result<Solution>
where
    F: Fn(&Design) -> Result<Outcome> + Sync,
{
    settings.validate()?;
    let b = &settings.bounds;
    // Reference point (box centre) for objective scaling: f = (obj − obj0) / (1 % of |obj0|).
    let centre = b.design_at(&[0.5; 4]);
    let (ref_val, centre_evals) = match eval(&centre) {
        Ok(o) => (value(&o, objective), 1),
        Err(_) => (1.0, 1),
    };
    let scale = (0.01 * ref_val.abs()).max(1e-9);
    let starts = scrambled_halton(settings.starts, 4, settings.seed);
    let results: Vec<StartResult> = (0..settings.starts)
        .into_par_iter()
        .map(|k| {
            run_start(
                &eval,
                b,
                &starts[4 * k..4 * k + 4],
                settings,
                objective,
                eps,
                ref_val,
                scale,
            )
        })
        .collect();
    let evaluations = centre_evals + results.iter().map(|r| r.evals).sum::<usize>();
    let feasible_starts = results.iter().filter(|r| r.best_feasible.is_some()).count();
    // Best feasible over starts (ties: earlier start); else the least-violating point.
    let best_feasible = results
        .iter()
        .filter_map(|r| r.best_feasible)
        .reduce(|a, c| if c.0 < a.0 { c } else { a });
    if let Some((_, d, o)) = best_feasible {
        return Ok(Solution {
            design: d,
            outcome: o,
            feasible: true,
            evaluations,
            feasible_starts,
        });
    }
    let best_any = results
        .iter()
        .filter_map(|r| r.best_any)
        .reduce(|a, c| if (c.0, c.1) < (a.0, a.1) { c } else { a });
    match best_any {
        Some((_, _, d, o)) => Ok(Solution {
            design: d,
            outcome: o,
            feasible: false,
            evaluations,
            feasible_starts,
        }),
        None => Err(results
            .into_iter()
            .find_map(|r| r.first_error)
            .unwrap_or_else(|| Error::Numerical("optimizer: no evaluation succeeded".into()))),
    }
}

fn value(o: &Outcome, objective: Objective) -> f64 {
    match objective {
        Objective::Cost => o.cost_per_100km,
        Objective::Ride => o.ride_m_s2,
        Objective::WetStart => -o.wet_grade_pct,
        Objective::Fuel => o.fuel_l_per_100km,
    }
}

#[allow(clippy::too_many_arguments)]
fn run_start<F>(
    eval: &F,
    b: &DesignBounds,
    u0: &[f64],
    settings: &OptimizeSettings,
    objective: Objective,
    eps: Option<Epsilon>,
    ref_val: f64,
    scale: f64,
) -> StartResult
where
    F: Fn(&Design) -> Result<Outcome> + Sync,
{
    // The objective and the constraints are evaluated at the same point one after another:
    // one model evaluation per point, cached.
    type Cached = Option<(Vec<f64>, Option<Outcome>)>;
    let cache: RefCell<Cached> = RefCell::new(None);
    let evals = Cell::new(0usize);
    let state = RefCell::new(StartResult {
        best_feasible: None,
        best_any: None,
        evals: 0,
        first_error: None,
    });
    let at = |u: &[f64]| -> Option<Outcome> {
        if let Some((x, o)) = &*cache.borrow()
            && x.as_slice() == u
        {
            return *o;
        }
        let d = b.design_at(u);
        evals.set(evals.get() + 1);
        let o = match eval(&d) {
            Ok(o) if o.cost_per_100km.is_finite() && o.margins.iter().all(|m| m.is_finite()) => {
                let v = value(&o, objective);
                let mut s = state.borrow_mut();
                if o.is_feasible(eps) && s.best_feasible.is_none_or(|(bv, _, _)| v < bv) {
                    s.best_feasible = Some((v, d, o));
                }
                let viol = o.violation(eps);
                if s.best_any
                    .is_none_or(|(bvi, bv, _, _)| (viol, v) < (bvi, bv))
                {
                    s.best_any = Some((viol, v, d, o));
                }
                Some(o)
            }
            Ok(_) => None,
            Err(e) => {
                let mut s = state.borrow_mut();
                if s.first_error.is_none() {
                    s.first_error = Some(e);
                }
                None
            }
        };
        *cache.borrow_mut() = Some((u.to_vec(), o));
        o
    };
    // Failed evaluations: a high objective and violated constraints, so COBYLA moves away.
    // The real limits (load capacity, rated pressure, envelope) enter COBYLA as an exact
    // penalty on their scaled violation (as extra constraints they slowed its convergence); the
    // best-feasible filter then only keeps points that respect them.
    let f = |u: &[f64], _: &mut ()| match at(u) {
        Some(o) => {
            let pen: f64 = (3..N_MARGINS)
                .map(|i| (-o.margins[i] / MARGIN_SCALES[i]).max(0.0))
                .sum();
            (value(&o, objective) - ref_val) / scale + LIMIT_PENALTY * pen
        }
        None => 1.0e3,
    };
    let g0 = |u: &[f64], _: &mut ()| at(u).map_or(-10.0, |o| o.margins[0] / MARGIN_SCALES[0]);
    let g1 = |u: &[f64], _: &mut ()| at(u).map_or(-10.0, |o| o.margins[1] / MARGIN_SCALES[1]);
    let g2 = |u: &[f64], _: &mut ()| at(u).map_or(-10.0, |o| o.margins[2] / MARGIN_SCALES[2]);
    let g3 = move |u: &[f64], _: &mut ()| {
        at(u).map_or(-10.0, |o| eps.map_or(1.0, |e| e.slack(&o) / e.scale()))
    };
    let mut cons: Vec<&dyn cobyla::Func<()>> = vec![&g0, &g1, &g2];
    if eps.is_some() {
        cons.push(&g3);
    }
    let tols = cobyla::StopTols {
        xtol_abs: vec![1e-4; 4],
        ftol_rel: 0.0,
        ..cobyla::StopTols::default()
    };
    // Whatever COBYLA's status, the best points it evaluated are in `state`.
    let _ = cobyla::minimize(
        f,
        u0,
        &[(0.0, 1.0); 4],
        &cons,
        (),
        settings.max_evals_per_start,
        cobyla::RhoBeg::All(0.25),
        Some(tols),
    );
    drop(cons);
    let mut s = state.into_inner();
    s.evals = evals.get();
    s
}

/// The tyre for a design: the base tyre with the design's pressure, diameter, width and groove
/// (= new tread) depth, its rim, the price from the model, named `optimum`.
/// The spec is validated with the base tyre's RRC setup.
pub fn design_tyre(base: &Tyre, d: &Design, price: &PriceModel) -> Result<Tyre> {
    let g = base.geometry();
    let mut t = base.spec().clone();
    t.name = "optimum".into();
    // A design is not a catalogue product: no size, service description or label of its own.
    // Its load capacity comes from the volume law (`tyre::rating::design_capacity_kg`), its RRC
    // from the surrogate alone.
    t.size = None;
    t.load_index = None;
    t.speed_symbol = None;
    t.max_pressure_kpa = None;
    t.mass_kg = None;
    t.wheel_inertia_kg_m2 = None;
    t.declared_rrc_kg_per_t = None;
    t.rrc_class = None;
    t.fz_iso_n = None;
    t.pressure_kpa = d.pressure_kpa;
    t.diameter_mm = Some(d.diameter_mm);
    t.width_mm = Some(d.width_mm);
    t.rim_diameter_in = Some(g.rim_diameter_in);
    t.tread_depth_mm = d.groove_mm;
    t.rolling_radius_mm = None;
    t.price = price.price(d.width_mm, d.diameter_mm, g.rim_diameter_in, d.groove_mm);
    base.with_spec(t).map_err(|e| e.prefixed("tyre"))
}

/// The optimum of [`optimize`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Optimum {
    /// The design.
    pub design: Design,
    /// The design as a tyre (price from the price model).
    pub tyre: TyreSpec,
    /// The re-evaluated report of the design on both axles.
    pub report: Report,
    /// Total cost [currency/100 km] (`report.cost.total_per_100km`).
    pub total_per_100km: f64,
    /// The re-evaluated design's feasibility (report feasible and all margins ≥ 0).
    pub feasible: bool,
    /// Constraints whose margin is within the active tolerance: `startability`, `handling`,
    /// `ride`.
    pub active_constraints: Vec<String>,
    /// Variables at a bound (within 0.1 % of the range), e.g. `pressure_kpa=upper`.
    pub active_bounds: Vec<String>,
    /// Model evaluations used [-].
    pub evaluations: usize,
    /// Starts run [-].
    pub starts: usize,
    /// Starts that found a feasible point [-].
    pub feasible_starts: usize,
    /// The design rounded to a buildable ETRTO size, pressure step and tread step, evaluated
    /// (`null` when no size of the table fits the truck's axle positions).
    pub buildable: Option<Buildable>,
}

/// Where a design runs: the positions `at`, the other positions keeping `fixed`'s tyres. A
/// `fixed` without a trailer tyre leaves the trailer to the drive tyre (the design's, when
/// `at` has the drive); give it one to keep the semitrailer's tyre.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    /// The fitment at the positions the design does not take.
    pub fixed: Fitment,
    /// The positions the design takes.
    pub at: Vec<Position>,
}

impl Placement {
    /// The fitment with `t` at the placement's positions.
    pub fn fitment(&self, t: Tyre) -> Fitment {
        let mut f = self.fixed.clone();
        for p in &self.at {
            match p {
                Position::Steer => f.front = t.clone(),
                Position::Drive => f.rear = t.clone(),
                Position::Trailer => f.trailer = Some(t.clone()),
            }
        }
        f
    }
}

/// The design tyre's fitment: `place`'s, or the same tyre everywhere.
fn fit(place: Option<&Placement>, t: Tyre) -> Fitment {
    match place {
        Some(p) => p.fitment(t),
        None => Fitment::same(t),
    }
}

/// The real model as the solver's `eval`.
fn model_eval<'a>(
    compiled: &'a Compiled,
    base: &'a Tyre,
    price: &'a PriceModel,
    place: Option<&'a Placement>,
) -> impl Fn(&Design) -> Result<Outcome> + Sync + 'a {
    move |d: &Design| {
        let t = design_tyre(base, d, price)?;
        Ok(Outcome::of(&compiled.evaluate(&fit(place, t))?))
    }
}

fn finish(
    compiled: &Compiled,
    base: &Tyre,
    settings: &OptimizeSettings,
    sol: &Solution,
    eps: Option<Epsilon>,
    place: Option<&Placement>,
) -> Result<Optimum> {
    let tyre = design_tyre(base, &sol.design, &settings.price)?;
    let report = compiled.evaluate(&fit(place, tyre.clone()))?;
    let o = Outcome::of(&report);
    let tol = settings.active;
    let mut active = Vec::new();
    // limits: 1 kg per tyre, 1 kPa, 1 mm, 1 mm
    let tols = [
        tol.startability_pct,
        tol.handling_deg_per_g,
        tol.ride_m_s2,
        1.0,
        1.0,
        1.0,
        1.0,
    ];
    for i in 0..N_MARGINS {
        if o.margins[i] <= tols[i] {
            active.push(MARGIN_NAMES[i].to_string());
        }
    }
    if let Some(e) = eps
        && e.slack(&o) <= e.scale() * 0.1
    {
        active.push(
            match e {
                Epsilon::RideMax(_) => "ride_epsilon",
                Epsilon::WetStartMin(_) => "wet_startability_epsilon",
                Epsilon::FuelMax(_) => "fuel_epsilon",
            }
            .into(),
        );
    }
    let (l, u, x) = (
        settings.bounds.lower.to_array(),
        settings.bounds.upper.to_array(),
        sol.design.to_array(),
    );
    let mut bounds = Vec::new();
    for i in 0..4 {
        let r = u[i] - l[i];
        if x[i] - l[i] <= 1e-3 * r {
            bounds.push(format!("{}=lower", VARIABLE_NAMES[i]));
        } else if u[i] - x[i] <= 1e-3 * r {
            bounds.push(format!("{}=upper", VARIABLE_NAMES[i]));
        }
    }
    let buildable = buildable_at(compiled, base, &sol.design, &settings.price, place)?;
    Ok(Optimum {
        design: sol.design,
        total_per_100km: report.cost.total_per_100km,
        feasible: o.is_feasible(eps),
        tyre: tyre.spec().clone(),
        report,
        active_constraints: active,
        active_bounds: bounds,
        evaluations: sol.evaluations + 1,
        starts: settings.starts,
        feasible_starts: sol.feasible_starts,
        buildable,
    })
}

/// Pressure step of ETRTO load/inflation tables \[kPa\] (tables are printed in 25 kPa steps).
pub const PRESSURE_STEP_KPA: f64 = 25.0;
/// Tread-depth step of a buildable design \[mm\].
pub const TREAD_STEP_MM: f64 = 0.5;

/// The design rounded to a tyre one can buy or build, and its evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Buildable {
    /// ETRTO size nearest to the design that the axle positions take (rim, envelope).
    pub size: String,
    /// Its load index (size table).
    pub load_index: String,
    /// Pressure on the 25 kPa ladder: the design's pressure rounded, raised to the lowest step
    /// that carries the heavier axle's load, never above the rated pressure \[kPa\].
    pub pressure_kpa: f64,
    /// New tread depth rounded to 0.5 mm \[mm\].
    pub tread_depth_mm: f64,
    /// The rounded tyre.
    pub tyre: TyreSpec,
    /// Its report (same tyre on both axles).
    pub report: Report,
    /// Its total cost [currency/100 km].
    pub total_per_100km: f64,
    /// Whether it meets every limit and constraint.
    pub feasible: bool,
    /// What binds it: the violated limits when infeasible, else the limits within their
    /// tolerance (load capacity 50 kg per tyre, rated pressure, envelope 10 mm).
    pub binding: Vec<String>,
}

/// Round `d` to the nearest size of the size table that both axle positions take (rim and
/// envelope, twin spacing on twin axles), with the pressure on the ETRTO 25 kPa ladder and the
/// tread to 0.5 mm, and evaluate that tyre. `None` when no size of the table fits the truck.
pub fn buildable(
    compiled: &Compiled,
    base: &Tyre,
    d: &Design,
    price: &PriceModel,
) -> Result<Option<Buildable>> {
    buildable_at(compiled, base, d, price, None)
}

/// One axle position a buildable size must fit: its envelope (`None`: the semitrailer's,
/// which the truck file does not describe), twin or single, tyres, the load on them \[N\].
struct Slot<'a> {
    name: &'static str,
    envelope: Option<&'a crate::truck::Envelope>,
    twin: bool,
    tyres: u32,
    position: Position,
}

impl Slot<'_> {
    fn load_n(&self, t: &crate::truck::TruckSpec, l: &crate::truck::AxleLoads) -> f64 {
        match self.position {
            Position::Steer => l.front_n,
            // a rear group: the most loaded tyre of its axles, as if on the drive axle
            Position::Drive if t.rear_axles.is_empty() => l.rear_n,
            Position::Drive => t
                .rear_group()
                .iter()
                .map(|a| l.rear_n * a.share * f64::from(t.tyres_rear) / f64::from(a.tyres))
                .fold(0.0, f64::max),
            Position::Trailer => l.trailer_n,
        }
    }
}

/// [`buildable`] for a design at `place`'s positions (`None`: steer and drive, as
/// [`buildable`]): the size must fit, carry and be rated at those positions only.
pub fn buildable_at(
    compiled: &Compiled,
    base: &Tyre,
    d: &Design,
    price: &PriceModel,
    place: Option<&Placement>,
) -> Result<Option<Buildable>> {
    use crate::tyre::rating::{SIZE_TABLE, capacity_at_pressure_kg, load_index_kg};
    let t = compiled.truck();
    let at: Vec<Position> = match place {
        Some(p) => p.at.clone(),
        None => vec![Position::Steer, Position::Drive],
    };
    let slots: Vec<Slot> = at
        .iter()
        .filter_map(|&p| {
            Some(match p {
                Position::Steer => Slot {
                    name: "front",
                    envelope: Some(&t.packaging.front),
                    twin: false,
                    tyres: t.tyres_front,
                    position: p,
                },
                Position::Drive => Slot {
                    name: "rear",
                    envelope: Some(&t.packaging.rear),
                    twin: t.tyres_rear >= 4,
                    tyres: t.tyres_rear,
                    position: p,
                },
                Position::Trailer => Slot {
                    name: "trailer",
                    envelope: None,
                    twin: t.semitrailer.as_ref()?.tyres_per_axle >= 4,
                    tyres: t.tyres_trailer(),
                    position: p,
                },
            })
        })
        .collect();
    let fits = |env: &crate::truck::Envelope, dia: f64, w: f64, rim: f64, twin: bool| {
        let max_w = match (twin, env.dual_spacing_mm) {
            (true, Some(sp)) => env
                .max_width_mm
                .min(sp / crate::truck::chassis::DUAL_SPACING_PER_WIDTH),
            _ => env.max_width_mm,
        };
        dia <= env.max_diameter_mm
            && w <= max_w + 1e-9
            && env.rims_in.iter().any(|r| (r - rim).abs() < 1e-6)
    };
    let loads = compiled.loads();
    let m0 = t
        .curb_tyre_mass_kg
        .unwrap_or(crate::model::DEFAULT_CURB_TYRE_MASS_KG);
    let per_tyre_kg = |s: &Slot, l: &crate::truck::AxleLoads| {
        s.load_n(t, l) / crate::units::G / f64::from(s.tyres)
    };
    let li_of = |s: &Slot, r: &crate::tyre::rating::SizeRating| {
        if s.twin {
            r.load_index.dual.unwrap_or(r.load_index.single)
        } else {
            r.load_index.single
        }
    };
    let mut best: Option<(f64, &crate::tyre::rating::SizeRating, crate::tyre::TyreSize)> = None;
    // without an envelope (the semitrailer's) the RRC model's box bounds the size
    let boxed = slots.iter().any(|s| s.envelope.is_none());
    'sizes: for r in &SIZE_TABLE {
        let z = crate::tyre::parse_tyre_size(r.size)?;
        if boxed
            && !((VALIDITY_LOWER[3]..=VALIDITY_UPPER[3]).contains(&z.diameter_mm)
                && (VALIDITY_LOWER[4]..=VALIDITY_UPPER[4]).contains(&z.width_mm))
        {
            continue;
        }
        for s in &slots {
            if let Some(env) = s.envelope
                && !fits(env, z.diameter_mm, z.width_mm, z.rim_in, s.twin)
            {
                continue 'sizes;
            }
            if s.twin && r.load_index.dual.is_none() {
                continue 'sizes;
            }
            // a size that cannot carry its axle's per-tyre load even at its rated pressure
            // (its own mass included) is not a candidate
            let dm = r.mass_kg - m0;
            if load_index_kg(li_of(s, r))? < per_tyre_kg(s, loads) + dm {
                continue 'sizes;
            }
        }
        let dist = ((z.diameter_mm - d.diameter_mm) / 50.0).powi(2)
            + ((z.width_mm - d.width_mm) / 20.0).powi(2);
        if best.as_ref().is_none_or(|(b, _, _)| dist < *b) {
            best = Some((dist, r, z));
        }
    }
    let Some((_, r, z)) = best else {
        return Ok(None);
    };
    // The lowest 25 kPa step that carries each axle's per-tyre load, at least the design's
    // rounded pressure, at most the rating.
    let p_rated = r.rated_pressure_kpa;
    let need = |load_kg: f64, li: u16| -> Result<f64> {
        let rated = load_index_kg(li)?;
        let mut p = PRESSURE_STEP_KPA;
        while p < p_rated && capacity_at_pressure_kg(rated, p, p_rated) < load_kg {
            p += PRESSURE_STEP_KPA;
        }
        Ok(p.min(p_rated))
    };
    let p_round = (d.pressure_kpa / PRESSURE_STEP_KPA).round() * PRESSURE_STEP_KPA;
    let tread =
        ((d.groove_mm / TREAD_STEP_MM).round() * TREAD_STEP_MM).max(base.min_tread_depth_mm + 1.0);
    let mut spec = base.spec().clone();
    spec.name = format!("buildable {}", r.size);
    spec.size = Some(r.size.to_string());
    spec.diameter_mm = None;
    spec.width_mm = None;
    spec.rim_diameter_in = None;
    spec.rolling_radius_mm = None;
    spec.load_index = None;
    spec.speed_symbol = None;
    spec.max_pressure_kpa = None;
    spec.mass_kg = None;
    spec.wheel_inertia_kg_m2 = None;
    spec.declared_rrc_kg_per_t = None;
    spec.rrc_class = None;
    spec.fz_iso_n = None;
    spec.pressure_kpa = p_round.min(p_rated);
    spec.tread_depth_mm = tread;
    spec.price = price.price(z.width_mm, z.diameter_mm, z.rim_in, tread);
    // The axle loads with this size's own mass (not the curb's tyres), then the pressure
    let provisional = base
        .with_spec(spec.clone())
        .map_err(|e| e.prefixed("tyre"))?;
    let l = compiled.loads_with(&fit(place, provisional));
    let mut p_need = 0.0_f64;
    for s in &slots {
        p_need = p_need.max(need(per_tyre_kg(s, &l), li_of(s, r))?);
    }
    let pressure_kpa = p_round.max(p_need).min(p_rated);
    spec.pressure_kpa = pressure_kpa;
    let tyre = base.with_spec(spec).map_err(|e| e.prefixed("tyre"))?;
    let report = compiled.evaluate(&fit(place, tyre.clone()))?;
    let binding = if report.feasible {
        let l = &report.constraints.limits;
        let mut b = Vec::new();
        for s in &slots {
            let a = match s.position {
                Position::Steer => Some(&l.front),
                Position::Drive => Some(&l.rear),
                Position::Trailer => l.trailer.as_ref(),
            };
            let Some(a) = a else { continue };
            let axle = s.name;
            if a.tyre_load_kg.margin <= 50.0 {
                b.push(format!(
                    "{axle} load capacity ({:.0} kg spare)",
                    a.tyre_load_kg.margin
                ));
            }
            if a.pressure_kpa.margin <= 0.5 {
                b.push(format!("{axle} rated pressure"));
            }
            if a.diameter_mm.margin <= 10.0 {
                b.push(format!("{axle} envelope diameter"));
            }
            if a.width_mm.margin <= 10.0 {
                b.push(format!("{axle} envelope width"));
            }
        }
        b
    } else {
        report.violations.clone()
    };
    Ok(Some(Buildable {
        size: r.size.to_string(),
        load_index: r.load_index.to_string(),
        pressure_kpa,
        tread_depth_mm: tread,
        tyre: tyre.spec().clone(),
        total_per_100km: report.cost.total_per_100km,
        feasible: report.feasible,
        report,
        binding,
    }))
}

/// Minimise total cost over the design for the compiled mission (module docs). `base` supplies
/// everything that is not a design variable. The result's `feasible` is that of the
/// re-evaluated design.
pub fn optimize(compiled: &Compiled, base: &Tyre, settings: &OptimizeSettings) -> Result<Optimum> {
    optimize_at(compiled, base, settings, None)
}

/// [`optimize`] with the design at `place`'s positions only (`None`: everywhere).
pub fn optimize_at(
    compiled: &Compiled,
    base: &Tyre,
    settings: &OptimizeSettings,
    place: Option<&Placement>,
) -> Result<Optimum> {
    let eval = model_eval(compiled, base, &settings.price, place);
    let sol = solve(&eval, settings, Objective::Cost, None)?;
    finish(compiled, base, settings, &sol, None, place)
}

/// One point of the cost–fuel Pareto front.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoPoint {
    /// The fuel limit ε imposed for this point [L/100 km].
    pub fuel_max_l_per_100km: f64,
    /// The cheapest design found with fuel ≤ ε.
    pub optimum: Optimum,
}

/// A cost–fuel (CO2) Pareto front by the ε-constraint method. The cost optimum balances fuel
/// against tyre wear; lower fuel needs a lower-RRC design — shallower tread, higher pressure —
/// that wears out sooner, so each litre saved costs tyre money. The cost optimum gives the
/// front's cheap end (fuel f*), minimising fuel under every constraint its frugal end (f_min);
/// then for `points` values of ε evenly from f* down to f_min, minimise cost with fuel ≤ ε.
/// Points are returned by ascending fuel, dominated ones dropped. (Ride barely depends on the
/// tyre on a good road — 0.1797–0.1798 m/s² over the design box on the defaults — and wet
/// startability saturates once the tread is deep enough, so those fronts collapse to a point.)
/// When f* − f_min is below 1e-9 L/100 km the front is the single cost optimum.
pub fn pareto(
    compiled: &Compiled,
    base: &Tyre,
    settings: &OptimizeSettings,
    points: usize,
) -> Result<Vec<ParetoPoint>> {
    pareto_at(compiled, base, settings, points, None)
}

/// [`pareto`] with the design at `place`'s positions only (`None`: everywhere).
pub fn pareto_at(
    compiled: &Compiled,
    base: &Tyre,
    settings: &OptimizeSettings,
    points: usize,
    place: Option<&Placement>,
) -> Result<Vec<ParetoPoint>> {
    if !(2..=200).contains(&points) {
        return Err(Error::invalid(
            "optimize.pareto_points",
            format!("must be between 2 and 200, got {points}"),
        ));
    }
    let eval = model_eval(compiled, base, &settings.price, place);
    let cheap = solve(&eval, settings, Objective::Cost, None)?;
    let frugal = solve(&eval, settings, Objective::Fuel, None)?;
    let (f_hi, f_lo) = (
        cheap.outcome.fuel_l_per_100km,
        frugal.outcome.fuel_l_per_100km,
    );
    let mut out = vec![ParetoPoint {
        fuel_max_l_per_100km: f_hi,
        optimum: finish(compiled, base, settings, &cheap, None, place)?,
    }];
    if f_hi - f_lo > 1e-9 {
        for k in 1..points {
            let eps = f_hi - (f_hi - f_lo) * k as f64 / (points - 1) as f64;
            let eps = if k == points - 1 { f_lo } else { eps };
            let e = Some(Epsilon::FuelMax(eps));
            let s = solve(&eval, settings, Objective::Cost, e)?;
            out.push(ParetoPoint {
                fuel_max_l_per_100km: eps,
                optimum: finish(compiled, base, settings, &s, e, place)?,
            });
        }
    }
    let fuel = |p: &ParetoPoint| p.optimum.report.fuel.l_per_100km;
    out.sort_by(|a, b| {
        fuel(a).total_cmp(&fuel(b)).then(
            a.optimum
                .total_per_100km
                .total_cmp(&b.optimum.total_per_100km),
        )
    });
    // Keep non-dominated points: with fuel ascending, cost must strictly fall.
    let mut kept: Vec<ParetoPoint> = Vec::new();
    for p in out {
        if kept
            .last()
            .is_none_or(|q| p.optimum.total_per_100km < q.optimum.total_per_100km)
        {
            kept.push(p);
        }
    }
    Ok(kept)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> OptimizeSettings {
        OptimizeSettings {
            starts: 6,
            seed: 7,
            max_evals_per_start: 200,
            bounds: DesignBounds::table1(3.0),
            price: PriceModel {
                fixed: 900.0,
                per_mm3: 9.0e-4,
            },
            active: ActiveTolerances::default(),
        }
    }

    #[test]
    fn price_model_recovers_a_linear_law() {
        let base = crate::scenario::default_tyres().unwrap()[0].clone();
        let mut ts = Vec::new();
        for (i, (w, d, tr)) in [
            (300.0, 1000.0, 15.0),
            (350.0, 1050.0, 18.0),
            (280.0, 960.0, 13.0),
        ]
        .iter()
        .enumerate()
        {
            let mut t = base.clone();
            t.name = format!("t{i}");
            t.size = None;
            t.width_mm = Some(*w);
            t.diameter_mm = Some(*d);
            t.rim_diameter_in = Some(22.5);
            t.tread_depth_mm = *tr;
            t.price = 500.0 + 1.0e-3 * w * (d - 571.5) * tr;
            ts.push(t);
        }
        let m = PriceModel::fit(&ts).unwrap();
        assert!(
            (m.fixed - 500.0).abs() < 1e-6 && (m.per_mm3 - 1.0e-3).abs() < 1e-12,
            "{m:?}"
        );
        assert!(PriceModel::fit(&ts[..1]).is_err());
    }

    #[test]
    fn analytic_problem_with_one_active_constraint() {
        // cost = (p − 1000)² / 1000 + (D − 1000)²/100 + …: unconstrained optimum p = 1000 kPa;
        // the "ride" margin 800 − p [kPa as m/s² units/1000] makes p ≤ 800 active.
        let eval = |d: &Design| -> Result<Outcome> {
            let c = (d.pressure_kpa - 1000.0).powi(2) / 1000.0
                + (d.diameter_mm - 1000.0).powi(2) / 100.0
                + (d.width_mm - 300.0).powi(2) / 100.0
                + (d.groove_mm - 10.0).powi(2)
                + 100.0;
            Ok(Outcome {
                cost_per_100km: c,
                margins: [
                    1.0,
                    1.0,
                    (800.0 - d.pressure_kpa) / 1000.0,
                    100.0,
                    25.0,
                    10.0,
                    5.0,
                ],
                ride_m_s2: d.pressure_kpa / 1000.0,
                wet_grade_pct: 30.0,
                fuel_l_per_100km: 20.0,
                feasible: true,
            })
        };
        let s = solve(eval, &settings(), Objective::Cost, None).unwrap();
        assert!(s.feasible);
        assert!(s.outcome.margins[2] >= 0.0);
        assert!(
            (s.design.pressure_kpa - 800.0).abs() < 1.0,
            "{:?}",
            s.design
        );
        assert!(
            (s.design.diameter_mm - 1000.0).abs() < 2.0,
            "{:?}",
            s.design
        );
        assert!((s.design.width_mm - 300.0).abs() < 2.0, "{:?}", s.design);
        assert!((s.design.groove_mm - 10.0).abs() < 0.3, "{:?}", s.design);
        // ε-constraint on ride (p/1000 ≤ 0.7) moves the optimum to p = 700.
        let s = solve(
            eval,
            &settings(),
            Objective::Cost,
            Some(Epsilon::RideMax(0.7)),
        )
        .unwrap();
        assert!(
            (s.design.pressure_kpa - 700.0).abs() < 1.0,
            "{:?}",
            s.design
        );
        assert!(s.outcome.ride_m_s2 <= 0.7);
    }

    #[test]
    fn infeasible_problem_is_reported_infeasible() {
        let eval = |d: &Design| -> Result<Outcome> {
            Ok(Outcome {
                cost_per_100km: d.pressure_kpa,
                margins: [-1.0 - d.width_mm / 1000.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0],
                ride_m_s2: 0.0,
                wet_grade_pct: 30.0,
                fuel_l_per_100km: 20.0,
                feasible: false,
            })
        };
        let s = solve(eval, &settings(), Objective::Cost, None).unwrap();
        assert!(!s.feasible);
        // The least-violating point has the smallest width.
        assert!(s.design.width_mm < 240.0, "{:?}", s.design);
    }

    #[test]
    fn all_failures_return_the_error_and_bad_settings_are_named() {
        let eval = |_: &Design| -> Result<Outcome> { Err(Error::invalid("x", "always fails")) };
        let e = solve(eval, &settings(), Objective::Cost, None).unwrap_err();
        assert!(e.to_string().contains("always fails"));
        let mut s = settings();
        s.starts = 0;
        let ok = |_: &Design| -> Result<Outcome> { unreachable!() };
        let e = solve(ok, &s, Objective::Cost, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("optimize.starts"), "{e}");
    }
}

/// The best tyre of a catalogue on the same compiled mission, for comparison with an optimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CatalogueBest {
    /// Fitment name.
    pub name: String,
    /// Its total cost [currency/100 km].
    pub total_per_100km: f64,
    /// Whether it meets every constraint.
    pub feasible: bool,
}

/// The best catalogue tyre (each on both axles) on `compiled`: the cheapest feasible one, or
/// the cheapest evaluable one when none is feasible; `None` when none can be evaluated.
pub fn best_catalogue(
    compiled: &Compiled,
    rrc: &crate::tyre::RrcSetup,
    catalogue: &[TyreSpec],
) -> Result<Option<CatalogueBest>> {
    let ranked = crate::study::select::rank(compiled, rrc, catalogue, false)?;
    let best = ranked
        .iter()
        .find(|r| r.feasible())
        .or_else(|| ranked.iter().find(|r| r.report.is_some()));
    Ok(best.and_then(|r| {
        Some(CatalogueBest {
            name: r.name.clone(),
            total_per_100km: r.total_per_100km()?,
            feasible: r.feasible(),
        })
    }))
}
