//! The tyre rolling-resistance-coefficient (RRC) surrogate (thesis section 2.2 and Table 1;
//! docs/MODEL.md section 3).
//!
//! RRC = f(load per tyre, speed, inflation pressure, outer diameter, section width, groove depth)
//! as a radial-basis-function interpolant ([`crate::surrogate::Rbf`], linear kernel φ(r) = r by
//! default, linear polynomial tail) of sample points. In the thesis the samples came from an FEA
//! tyre model that is not public; this project ships a sample set generated from the documented
//! published-trend function [`reference_rrc`] instead (`data/rrc/README.md`), and users can fit
//! their own FEA samples from a CSV file ([`RrcSurrogate::from_csv`]).
//!
//! # Units
//!
//! The surrogate's inputs are in the units of thesis Table 1 ([`RrcPoint`], [`RrcSample`]):
//! load per tyre in pounds-force \[lbf, "lbs"\], speed \[km/h\], inflation pressure \[psi\], outer
//! diameter \[mm\], section width \[mm\], groove depth \[mm\]. The rest of the model is SI; its
//! queries are [`RrcInputs`] (load in N, pressure in kPa), converted in exactly one place,
//! [`RrcInputs::to_point`]. The RRC itself is dimensionless (rolling-resistance force over
//! vertical load, N/N, thesis eq 5), e.g. `0.0055` (= 5.5 kg/t = 5.5 N/kN on the EU label).
//!
//! # Regions (thesis Table 1)
//!
//! - **Inside** the validity region: load 3000–9000 lbs, speed 10–100 km/h, pressure 55–165 psi,
//!   diameter 917–1120 mm, width 228–455 mm (the thesis's 227.66–455.31 rounded as in its
//!   Table 1), groove depth 0–24 mm. The interpolant is evaluated directly.
//! - **Extended**: load down to 1000 lbs and speed up to 120 km/h (Table 1's extended region)
//!   and — our choice, so that start-up and standstill steps of a drive cycle can be evaluated —
//!   speed down to 0 km/h. As in the thesis, by one-dimensional linear extrapolation from the
//!   validity region's edge along load and along speed: `s(edge) + (x − edge) · slope`, where the
//!   slope is the secant of the interpolant over the step [`EXTRAPOLATION_STEP_LBS`] (load) or
//!   [`EXTRAPOLATION_STEP_KMH`] (speed) inward from the edge (a secant rather than a derivative,
//!   because the linear-kernel interpolant has kinks at its centres). When both load and speed are
//!   outside, both terms are added (each slope taken at the other input's clamped value). The
//!   result is continuous at the edges by construction. Its accuracy is lower (thesis 2.2).
//! - **Outside** both: [`OutsidePolicy::Error`] returns [`Error::OutOfRange`] naming the input,
//!   its value and the allowed range; [`OutsidePolicy::Clamp`] clamps every input into the
//!   extended region, evaluates there, and reports [`Region::Outside`] so that the caller counts a
//!   warning. Never a silent number.
//!
//! ```
//! use tyreopt::tyre::rrc_surrogate::{OutsidePolicy, Region, RrcInputs, RrcSurrogate};
//! let rrc = RrcSurrogate::embedded()?; // the shipped reference samples, linear kernel
//! let q = RrcInputs {
//!     load_per_tyre_n: 26_000.0, // ≈ 5845 lbs
//!     speed_kmh: 80.0,
//!     pressure_kpa: 800.0, // ≈ 116 psi
//!     diameter_mm: 1050.0,
//!     width_mm: 315.0,
//!     groove_mm: 12.0,
//! };
//! let e = rrc.eval(&q, OutsidePolicy::Error)?;
//! assert_eq!(e.region, Region::Inside);
//! assert!(e.rrc > 0.004 && e.rrc < 0.006);
//! # Ok::<(), tyreopt::Error>(())
//! ```
//!
//! Inputs within 1e-12 of the axis range of an edge (e.g. 3000 lbs after a round trip through
//! newtons) are treated as on the edge.

use crate::error::{Error, Result};
use crate::surrogate::design::scrambled_halton;
use crate::surrogate::{Domain, Kernel, Rbf};
use crate::units::{kpa_to_psi, lbf_to_n, n_to_lbf, psi_to_kpa};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, OnceLock};

/// Number of surrogate inputs.
pub const N_INPUTS: usize = 6;

/// The surrogate's inputs in Table-1 units, in the order used by every array in this module and
/// by the CSV columns.
pub const INPUT_NAMES: [&str; N_INPUTS] = [
    "load_lbs",
    "speed_kmh",
    "pressure_psi",
    "diameter_mm",
    "width_mm",
    "groove_mm",
];

/// Unit of each input, for messages.
pub const INPUT_UNITS: [&str; N_INPUTS] = ["lbs", "km/h", "psi", "mm", "mm", "mm"];

/// The CSV header of a sample file, exactly.
pub const SAMPLES_CSV_HEADER: &str =
    "load_lbs,speed_kmh,pressure_psi,diameter_mm,width_mm,groove_mm,rrc";

/// Lower bounds of the validity region (thesis Table 1), Table-1 units.
pub const VALIDITY_LOWER: [f64; N_INPUTS] = [3000.0, 10.0, 55.0, 917.0, 228.0, 0.0];
/// Upper bounds of the validity region (thesis Table 1), Table-1 units.
pub const VALIDITY_UPPER: [f64; N_INPUTS] = [9000.0, 100.0, 165.0, 1120.0, 455.0, 24.0];
/// Lower bounds of the extended region: Table 1 (load 1000 lbs) plus our choice of 0 km/h.
pub const EXTENDED_LOWER: [f64; N_INPUTS] = [1000.0, 0.0, 55.0, 917.0, 228.0, 0.0];
/// Upper bounds of the extended region: Table 1 (speed 120 km/h).
pub const EXTENDED_UPPER: [f64; N_INPUTS] = [9000.0, 120.0, 165.0, 1120.0, 455.0, 24.0];

/// Secant step \[lbs\] inward from the 3000 lbs edge for the load extrapolation slope (10 % of the
/// load range: wide enough to average over the kinks of a linear-kernel interpolant).
pub const EXTRAPOLATION_STEP_LBS: f64 = 600.0;
/// Secant step \[km/h\] inward from the 10 and 100 km/h edges for the speed extrapolation slope
/// (10 % of the speed range).
pub const EXTRAPOLATION_STEP_KMH: f64 = 9.0;

/// Relative (to the axis range) distance within which an input is snapped onto an edge.
const EDGE_SNAP: f64 = 1e-12;

/// Number of points of the shipped reference sample set.
pub const REFERENCE_N: usize = 400;
/// Seed of the shipped reference sample set (the thesis's year).
pub const REFERENCE_SEED: u64 = 2013;
/// The shipped reference sample set (`data/rrc/reference_samples.csv`).
pub const EMBEDDED_SAMPLES_CSV: &str = include_str!("../../../../data/rrc/reference_samples.csv");
/// Source name used in errors about the embedded sample set.
pub const EMBEDDED_SOURCE_NAME: &str = "<embedded:data/rrc/reference_samples.csv>";

/// A query point in thesis Table-1 units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RrcPoint {
    /// Vertical load per tyre \[lbf\] ("lbs" in the thesis). Valid 3000–9000, extended 1000–9000.
    pub load_lbs: f64,
    /// Vehicle speed \[km/h\]. Valid 10–100, extended 0–120.
    pub speed_kmh: f64,
    /// Inflation pressure \[psi\]. Valid 55–165.
    pub pressure_psi: f64,
    /// Outer diameter \[mm\]. Valid 917–1120.
    pub diameter_mm: f64,
    /// Section width \[mm\]. Valid 228–455.
    pub width_mm: f64,
    /// Groove (tread) depth \[mm\]. Valid 0–24.
    pub groove_mm: f64,
}

impl RrcPoint {
    /// The inputs in the order of [`INPUT_NAMES`].
    pub fn to_array(&self) -> [f64; N_INPUTS] {
        [
            self.load_lbs,
            self.speed_kmh,
            self.pressure_psi,
            self.diameter_mm,
            self.width_mm,
            self.groove_mm,
        ]
    }

    /// From inputs in the order of [`INPUT_NAMES`].
    pub fn from_array(x: [f64; N_INPUTS]) -> Self {
        RrcPoint {
            load_lbs: x[0],
            speed_kmh: x[1],
            pressure_psi: x[2],
            diameter_mm: x[3],
            width_mm: x[4],
            groove_mm: x[5],
        }
    }
}

/// A query in the model's SI-side units (what the drive loop has at hand).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RrcInputs {
    /// Vertical load per tyre \[N\]. Valid 13 345–40 034 N (3000–9000 lbf), extended from 4448 N.
    pub load_per_tyre_n: f64,
    /// Vehicle speed \[km/h\]. Valid 10–100, extended 0–120.
    pub speed_kmh: f64,
    /// Inflation pressure \[kPa\]. Valid 379.2–1137.6 kPa (55–165 psi).
    pub pressure_kpa: f64,
    /// Outer diameter \[mm\]. Valid 917–1120.
    pub diameter_mm: f64,
    /// Section width \[mm\]. Valid 228–455.
    pub width_mm: f64,
    /// Groove (tread) depth \[mm\]. Valid 0–24.
    pub groove_mm: f64,
}

impl RrcInputs {
    /// SI → Table-1 units: the one place the surrogate's unit conversion happens
    /// (N → lbf and kPa → psi via [`crate::units`]).
    pub fn to_point(&self) -> RrcPoint {
        RrcPoint {
            load_lbs: n_to_lbf(self.load_per_tyre_n),
            speed_kmh: self.speed_kmh,
            pressure_psi: kpa_to_psi(self.pressure_kpa),
            diameter_mm: self.diameter_mm,
            width_mm: self.width_mm,
            groove_mm: self.groove_mm,
        }
    }

    /// Table-1 units → SI (the inverse of [`RrcInputs::to_point`]).
    pub fn from_point(p: &RrcPoint) -> Self {
        RrcInputs {
            load_per_tyre_n: lbf_to_n(p.load_lbs),
            speed_kmh: p.speed_kmh,
            pressure_kpa: psi_to_kpa(p.pressure_psi),
            diameter_mm: p.diameter_mm,
            width_mm: p.width_mm,
            groove_mm: p.groove_mm,
        }
    }
}

/// Field names of [`RrcInputs`] (for errors about SI-side queries).
const SI_FIELD_NAMES: [&str; N_INPUTS] = [
    "load_per_tyre_n",
    "speed_kmh",
    "pressure_kpa",
    "diameter_mm",
    "width_mm",
    "groove_mm",
];

/// One sample of the RRC function (one FEA run, or one point of the reference function).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RrcSample {
    /// Vertical load per tyre \[lbf\] ("lbs"), 3000–9000.
    pub load_lbs: f64,
    /// Speed \[km/h\], 10–100.
    pub speed_kmh: f64,
    /// Inflation pressure \[psi\], 55–165.
    pub pressure_psi: f64,
    /// Outer diameter \[mm\], 917–1120.
    pub diameter_mm: f64,
    /// Section width \[mm\], 228–455.
    pub width_mm: f64,
    /// Groove depth \[mm\], 0–24.
    pub groove_mm: f64,
    /// Rolling-resistance coefficient, dimensionless \[N/N\] (thesis eq 5), e.g. 0.0055
    /// (= 5.5 kg/t on the EU label); must be > 0 and < 0.1.
    pub rrc: f64,
}

impl RrcSample {
    /// The sample's input point.
    pub fn point(&self) -> RrcPoint {
        RrcPoint {
            load_lbs: self.load_lbs,
            speed_kmh: self.speed_kmh,
            pressure_psi: self.pressure_psi,
            diameter_mm: self.diameter_mm,
            width_mm: self.width_mm,
            groove_mm: self.groove_mm,
        }
    }
}

/// Where a query lies relative to thesis Table 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Region {
    /// Inside the validity region: the interpolant itself.
    Inside,
    /// In the extended region (load 1000–3000 lbs, speed 0–10 or 100–120 km/h): 1-D linear
    /// extrapolation, lower accuracy.
    Extended,
    /// Outside both; only returned under [`OutsidePolicy::Clamp`] (the value is that of the
    /// clamped point). The caller should count a warning.
    Outside,
}

impl Region {
    /// `inside`, `extended` or `outside`.
    pub fn name(self) -> &'static str {
        match self {
            Region::Inside => "inside",
            Region::Extended => "extended",
            Region::Outside => "outside",
        }
    }
}

impl std::fmt::Display for Region {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What to do with a query outside the extended region.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OutsidePolicy {
    /// Return [`Error::OutOfRange`] (the default).
    #[default]
    Error,
    /// Clamp each input into the extended region and report [`Region::Outside`].
    Clamp,
}

impl std::str::FromStr for OutsidePolicy {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "error" => Ok(OutsidePolicy::Error),
            "clamp" => Ok(OutsidePolicy::Clamp),
            other => Err(Error::invalid(
                "policy",
                format!("unknown policy `{other}`; allowed: error, clamp"),
            )),
        }
    }
}

/// The result of one surrogate evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RrcEval {
    /// Rolling-resistance coefficient, dimensionless \[N/N\].
    pub rrc: f64,
    /// Where the query was (see [`Region`]).
    pub region: Region,
}

/// Fit quality by leave-one-out cross-validation (Rippa's closed form).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FitQuality {
    /// Number of samples fitted.
    pub n_samples: usize,
    /// RMS over samples of `e_i / rrc_i`, `e_i` the leave-one-out residual (dimensionless).
    pub loocv_rms_rel: f64,
    /// Largest `|e_i / rrc_i|` (dimensionless).
    pub loocv_max_rel: f64,
}

/// Error of the surrogate on held-out samples (not used in the fit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HeldOutError {
    /// RMS of `(s(x_i) − rrc_i) / rrc_i` (dimensionless).
    pub rms_rel: f64,
    /// Largest `|s(x_i) − rrc_i| / rrc_i` (dimensionless).
    pub max_rel: f64,
    /// Number of held-out samples.
    pub n: usize,
}

#[derive(Debug)]
struct Inner {
    rbf: Rbf,
    rrc: Vec<f64>,
}

/// A fitted RRC surrogate. Cloning is cheap (an `Arc`), and evaluation takes `&self`, so one
/// surrogate can be shared by every thread of a study.
#[derive(Debug, Clone)]
pub struct RrcSurrogate {
    inner: Arc<Inner>,
}

impl RrcSurrogate {
    /// Fit the surrogate to `samples` (all inside the validity region, finite, `0 < rrc < 0.1`,
    /// no duplicates) with `kernel`. The normalisation domain is the validity region. Errors
    /// name `samples[i].field`.
    pub fn fit(samples: &[RrcSample], kernel: Kernel) -> Result<Self> {
        FITS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        for (i, s) in samples.iter().enumerate() {
            validate_sample(s).map_err(|(col, msg)| {
                Error::invalid(format!("samples[{i}].{}", INPUT_OR_RRC[col]), msg)
            })?;
        }
        let mut points = Vec::with_capacity(samples.len() * N_INPUTS);
        for s in samples {
            points.extend_from_slice(&s.point().to_array());
        }
        let rrc: Vec<f64> = samples.iter().map(|s| s.rrc).collect();
        let domain = validity_domain();
        let rbf = Rbf::fit(&points, N_INPUTS, &rrc, &domain, kernel).map_err(|e| match e {
            Error::Invalid { field, message } => Error::Invalid {
                field: field.replacen("points", "samples", 1),
                message: message.replace("points[", "samples["),
            },
            other => other,
        })?;
        Ok(RrcSurrogate {
            inner: Arc::new(Inner { rbf, rrc }),
        })
    }

    /// Parse a sample CSV ([`read_samples_csv`]) and fit it with the default (linear) kernel.
    /// Errors point at the file and line.
    pub fn from_csv(text: &str, source_name: &str) -> Result<Self> {
        Self::from_csv_with_kernel(text, source_name, Kernel::default())
    }

    /// As [`RrcSurrogate::from_csv`] with a chosen kernel.
    pub fn from_csv_with_kernel(text: &str, source_name: &str, kernel: Kernel) -> Result<Self> {
        let rows = parse_sample_rows(text, source_name)?;
        check_sample_count(rows.len(), source_name, |i| rows[i].0)?;
        for (line, s) in &rows {
            validate_sample(s).map_err(|(col, msg)| {
                Error::parse(
                    source_name,
                    *line,
                    format!("column `{}`: {msg}", INPUT_OR_RRC[col]),
                )
            })?;
        }
        let samples: Vec<RrcSample> = rows.iter().map(|(_, s)| *s).collect();
        Self::fit(&samples, kernel).map_err(|e| match e {
            Error::Invalid { field, message } => match sample_index(&field) {
                Some(i) if i < rows.len() => Error::parse(source_name, rows[i].0, message),
                _ => Error::Invalid { field, message },
            },
            other => other,
        })
    }

    /// The surrogate of the shipped reference sample set (`data/rrc/reference_samples.csv`,
    /// generated by [`generate_reference_samples`]`(REFERENCE_N, REFERENCE_SEED)`), linear
    /// kernel. Fitted once per process and then shared (cheap clone).
    pub fn embedded() -> Result<Self> {
        static CELL: OnceLock<RrcSurrogate> = OnceLock::new();
        if let Some(s) = CELL.get() {
            return Ok(s.clone());
        }
        let s = Self::from_csv(EMBEDDED_SAMPLES_CSV, EMBEDDED_SOURCE_NAME)?;
        Ok(CELL.get_or_init(|| s).clone())
    }

    /// The underlying interpolant (inputs in Table-1 units, order [`INPUT_NAMES`]).
    pub fn rbf(&self) -> &Rbf {
        &self.inner.rbf
    }

    /// Number of fitted samples.
    pub fn n_samples(&self) -> usize {
        self.inner.rrc.len()
    }

    /// The kernel the surrogate was fitted with.
    pub fn kernel(&self) -> Kernel {
        self.inner.rbf.kernel()
    }

    /// Region of an SI-side query (NaN inputs count as [`Region::Outside`]).
    pub fn region(q: &RrcInputs) -> Region {
        region_of(&q.to_point().to_array())
    }

    /// Evaluate at an SI-side query. Errors: a non-finite input ([`Error::Invalid`] naming the
    /// `RrcInputs` field, under either policy); outside the extended region under
    /// [`OutsidePolicy::Error`] ([`Error::OutOfRange`]).
    pub fn eval(&self, q: &RrcInputs, policy: OutsidePolicy) -> Result<RrcEval> {
        self.eval_array(q.to_point().to_array(), policy, &SI_FIELD_NAMES)
    }

    /// [`RrcSurrogate::eval`] at `q` for each speed of `speeds_kmh` (q's own speed ignored),
    /// sharing the work along the speed axis ([`Rbf::predict_axis`]). Equal to calling `eval`
    /// per speed up to rounding (tested); falls back to exactly that whenever a non-speed input
    /// is outside the validity region or a speed is outside the extended region.
    pub fn eval_speeds(
        &self,
        q: &RrcInputs,
        speeds_kmh: &[f64],
        policy: OutsidePolicy,
    ) -> Result<Vec<RrcEval>> {
        let mut x = q.to_point().to_array();
        let per_point = |x: [f64; N_INPUTS]| -> Result<Vec<RrcEval>> {
            speeds_kmh
                .iter()
                .map(|&v| {
                    let mut p = x;
                    p[1] = v;
                    self.eval_array(p, policy, &SI_FIELD_NAMES)
                })
                .collect()
        };
        let mut fast = true;
        for k in 0..N_INPUTS {
            if k == 1 {
                continue;
            }
            if !x[k].is_finite() {
                return per_point(x);
            }
            x[k] = snap(k, x[k]);
            fast &= x[k] >= VALIDITY_LOWER[k] && x[k] <= VALIDITY_UPPER[k];
        }
        let speeds: Vec<f64> = speeds_kmh.iter().map(|&v| snap(1, v)).collect();
        fast &= speeds
            .iter()
            .all(|v| v.is_finite() && *v >= EXTENDED_LOWER[1] && *v <= EXTENDED_UPPER[1]);
        if !fast {
            return per_point(x);
        }
        let (v_lo, v_hi) = (VALIDITY_LOWER[1], VALIDITY_UPPER[1]);
        // The line holds each distinct speed the answer needs once: the speeds inside the
        // validity range, and the two anchors of an edge only if some speed lies beyond it
        // (every point is computed independently, so sharing a value changes nothing).
        let mut line: Vec<f64> = Vec::with_capacity(speeds.len() + 4);
        let slot = |v: f64, line: &mut Vec<f64>| -> usize {
            match line.iter().position(|&u| u == v) {
                Some(k) => k,
                None => {
                    line.push(v);
                    line.len() - 1
                }
            }
        };
        let at: Vec<usize> = speeds
            .iter()
            .map(|&v| {
                if (v_lo..=v_hi).contains(&v) {
                    slot(v, &mut line)
                } else {
                    usize::MAX
                }
            })
            .collect();
        let none = usize::MAX;
        let (mut lo, mut lo_in, mut hi, mut hi_in) = (none, none, none, none);
        if speeds.iter().any(|&v| v < v_lo) {
            lo = slot(v_lo, &mut line);
            lo_in = slot(v_lo + EXTRAPOLATION_STEP_KMH, &mut line);
        }
        if speeds.iter().any(|&v| v > v_hi) {
            hi = slot(v_hi, &mut line);
            hi_in = slot(v_hi - EXTRAPOLATION_STEP_KMH, &mut line);
        }
        let f = self.inner.rbf.predict_axis(&x, 1, &line);
        let get = |k: usize| if k == none { f64::NAN } else { f[k] };
        let (f_lo, f_lo_in, f_hi, f_hi_in) = (get(lo), get(lo_in), get(hi), get(hi_in));
        Ok(speeds
            .iter()
            .enumerate()
            .map(|(i, &v)| {
                if v < v_lo {
                    let slope = (f_lo_in - f_lo) / EXTRAPOLATION_STEP_KMH;
                    RrcEval {
                        rrc: f_lo + (v - v_lo) * slope,
                        region: Region::Extended,
                    }
                } else if v > v_hi {
                    let slope = (f_hi_in - f_hi) / -EXTRAPOLATION_STEP_KMH;
                    RrcEval {
                        rrc: f_hi + (v - v_hi) * slope,
                        region: Region::Extended,
                    }
                } else {
                    RrcEval {
                        rrc: f[at[i]],
                        region: Region::Inside,
                    }
                }
            })
            .collect())
    }

    /// Evaluate at a query in Table-1 units (as [`RrcSurrogate::eval`]; errors name the
    /// Table-1 input, e.g. `load_lbs`).
    pub fn eval_point(&self, p: &RrcPoint, policy: OutsidePolicy) -> Result<RrcEval> {
        self.eval_array(p.to_array(), policy, &INPUT_NAMES)
    }

    fn eval_array(
        &self,
        mut x: [f64; N_INPUTS],
        policy: OutsidePolicy,
        field_names: &[&str; N_INPUTS],
    ) -> Result<RrcEval> {
        let mut extended = false;
        let mut outside = false;
        for k in 0..N_INPUTS {
            let v = x[k];
            if !v.is_finite() {
                return Err(Error::invalid(
                    field_names[k],
                    format!("RRC surrogate input must be finite, got {v}"),
                ));
            }
            let v = snap(k, v);
            x[k] = v;
            if v < EXTENDED_LOWER[k] || v > EXTENDED_UPPER[k] {
                match policy {
                    OutsidePolicy::Error => return Err(out_of_range(k, v, field_names[k])),
                    OutsidePolicy::Clamp => {
                        x[k] = v.clamp(EXTENDED_LOWER[k], EXTENDED_UPPER[k]);
                        outside = true;
                        if x[k] < VALIDITY_LOWER[k] || x[k] > VALIDITY_UPPER[k] {
                            extended = true;
                        }
                    }
                }
            } else if v < VALIDITY_LOWER[k] || v > VALIDITY_UPPER[k] {
                extended = true;
            }
        }
        let rrc = if extended {
            self.extrapolate(&x)
        } else {
            self.inner.rbf.predict(&x)
        };
        let region = if outside {
            Region::Outside
        } else if extended {
            Region::Extended
        } else {
            Region::Inside
        };
        Ok(RrcEval { rrc, region })
    }

    /// 1-D linear extrapolation along load and speed from the validity region's edge; `x` lies
    /// in the extended region (module docs).
    fn extrapolate(&self, x: &[f64; N_INPUTS]) -> f64 {
        let rbf = &self.inner.rbf;
        let (l_lo, v_lo, v_hi) = (VALIDITY_LOWER[0], VALIDITY_LOWER[1], VALIDITY_UPPER[1]);
        let mut edge = *x;
        edge[0] = x[0].max(l_lo);
        edge[1] = x[1].clamp(v_lo, v_hi);
        let mut value = rbf.predict(&edge);
        if x[0] < l_lo {
            let mut inner = edge;
            inner[0] = l_lo + EXTRAPOLATION_STEP_LBS;
            let slope = (rbf.predict(&inner) - rbf.predict(&edge)) / EXTRAPOLATION_STEP_LBS;
            value += (x[0] - l_lo) * slope;
        }
        if x[1] != edge[1] {
            let mut inner = edge;
            let step = if x[1] < v_lo {
                EXTRAPOLATION_STEP_KMH
            } else {
                -EXTRAPOLATION_STEP_KMH
            };
            inner[1] = edge[1] + step;
            let slope = (rbf.predict(&inner) - rbf.predict(&edge)) / step;
            value += (x[1] - edge[1]) * slope;
        }
        value
    }

    /// Leave-one-out relative errors of the fit (Rippa's closed form; costs about three fits).
    pub fn fit_quality(&self) -> Result<FitQuality> {
        let e = self.inner.rbf.loocv_residuals()?;
        let rel: Vec<f64> = e.iter().zip(&self.inner.rrc).map(|(e, f)| e / f).collect();
        let (rms, max) = rms_max(&rel);
        Ok(FitQuality {
            n_samples: rel.len(),
            loocv_rms_rel: rms,
            loocv_max_rel: max,
        })
    }

    /// Relative error on samples not used in the fit. They may lie in the extended region;
    /// errors as [`RrcSurrogate::eval_point`] with [`OutsidePolicy::Error`], or if `samples` is
    /// empty or holds a non-positive `rrc`.
    pub fn held_out_error(&self, samples: &[RrcSample]) -> Result<HeldOutError> {
        if samples.is_empty() {
            return Err(Error::invalid("samples", "no held-out samples"));
        }
        let mut rel = Vec::with_capacity(samples.len());
        for (i, s) in samples.iter().enumerate() {
            if !(s.rrc.is_finite() && s.rrc > 0.0) {
                return Err(Error::invalid(
                    format!("samples[{i}].rrc"),
                    format!("must be a finite number > 0, got {}", s.rrc),
                ));
            }
            let v = self.eval_point(&s.point(), OutsidePolicy::Error)?;
            rel.push((v.rrc - s.rrc) / s.rrc);
        }
        let (rms_rel, max_rel) = rms_max(&rel);
        Ok(HeldOutError {
            rms_rel,
            max_rel,
            n: rel.len(),
        })
    }
}

/// Region of a Table-1 point (NaN counts as outside).
pub fn region_of(x: &[f64; N_INPUTS]) -> Region {
    let mut region = Region::Inside;
    for k in 0..N_INPUTS {
        let v = snap(k, x[k]);
        if !(v >= EXTENDED_LOWER[k] && v <= EXTENDED_UPPER[k]) {
            return Region::Outside;
        }
        if v < VALIDITY_LOWER[k] || v > VALIDITY_UPPER[k] {
            region = Region::Extended;
        }
    }
    region
}

/// The validity region as a normalisation [`Domain`] (Table-1 units).
pub fn validity_domain() -> Domain {
    Domain {
        lower: VALIDITY_LOWER.to_vec(),
        upper: VALIDITY_UPPER.to_vec(),
    }
}

fn snap(k: usize, v: f64) -> f64 {
    let tol = EDGE_SNAP * (VALIDITY_UPPER[k] - VALIDITY_LOWER[k]);
    for edge in [
        VALIDITY_LOWER[k],
        VALIDITY_UPPER[k],
        EXTENDED_LOWER[k],
        EXTENDED_UPPER[k],
    ] {
        if (v - edge).abs() <= tol {
            return edge;
        }
    }
    v
}

fn out_of_range(k: usize, v: f64, field: &str) -> Error {
    let (lo, hi, unit) = (EXTENDED_LOWER[k], EXTENDED_UPPER[k], INPUT_UNITS[k]);
    let si = match k {
        0 => format!(
            " (load_per_tyre_n {:.1} N; allowed {:.1}–{:.1} N)",
            lbf_to_n(v),
            lbf_to_n(lo),
            lbf_to_n(hi)
        ),
        2 => format!(
            " (pressure_kpa {:.1} kPa; allowed {:.1}–{:.1} kPa)",
            psi_to_kpa(v),
            psi_to_kpa(lo),
            psi_to_kpa(hi)
        ),
        _ => String::new(),
    };
    let prefix = if field == INPUT_NAMES[k] {
        String::new()
    } else {
        format!("{field}: ")
    };
    Error::OutOfRange {
        what: "rrc surrogate".to_string(),
        message: format!(
            "{prefix}{} = {v} {unit} is outside the allowed range {lo}–{hi} {unit} (thesis Table 1, extended region){si}",
            INPUT_NAMES[k]
        ),
    }
}

fn rms_max(rel: &[f64]) -> (f64, f64) {
    let n = rel.len().max(1) as f64;
    let rms = (rel.iter().map(|r| r * r).sum::<f64>() / n).sqrt();
    let max = rel.iter().map(|r| r.abs()).fold(0.0, f64::max);
    (rms, max)
}

/// Column names of a sample row: the inputs, then `rrc`.
const INPUT_OR_RRC: [&str; N_INPUTS + 1] = [
    "load_lbs",
    "speed_kmh",
    "pressure_psi",
    "diameter_mm",
    "width_mm",
    "groove_mm",
    "rrc",
];

/// Check a sample: inputs inside the validity region, `0 < rrc < 0.1`. `Err((column, message))`.
fn validate_sample(s: &RrcSample) -> std::result::Result<(), (usize, String)> {
    let x = s.point().to_array();
    for k in 0..N_INPUTS {
        let v = x[k];
        if !(v.is_finite() && v >= VALIDITY_LOWER[k] && v <= VALIDITY_UPPER[k]) {
            return Err((
                k,
                format!(
                    "{v} {} is outside the validity region {}–{} {} of thesis Table 1; samples must lie inside it",
                    INPUT_UNITS[k], VALIDITY_LOWER[k], VALIDITY_UPPER[k], INPUT_UNITS[k]
                ),
            ));
        }
    }
    check_rrc_value(s.rrc).map_err(|m| (N_INPUTS, m))
}

fn check_rrc_value(rrc: f64) -> std::result::Result<(), String> {
    if !(rrc.is_finite() && rrc > 0.0) {
        return Err(format!(
            "rrc must be a finite number > 0 (dimensionless N/N, e.g. 0.0055), got {rrc}"
        ));
    }
    if rrc >= 0.1 {
        return Err(format!(
            "rrc {rrc} is implausibly large for N/N; if it is in kg/t (N/kN), divide by 1000 (e.g. 5.5 kg/t → 0.0055)"
        ));
    }
    Ok(())
}

/// `samples[12]…` → 12.
fn sample_index(field: &str) -> Option<usize> {
    let rest = field.strip_prefix("samples[")?;
    rest[..rest.find(']')?].parse().ok()
}

/// Parse a numeric CSV with a header line: returns `(line, values in the order of `required`)`
/// per data row. Blank lines and lines starting with `#` are skipped; extra columns are ignored;
/// column order is free.
fn parse_numeric_csv(
    text: &str,
    source_name: &str,
    required: &[&str],
) -> Result<Vec<(usize, Vec<f64>)>> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_start_matches('\u{feff}').trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((header_line, header)) = lines.next() else {
        return Err(Error::parse(
            source_name,
            1,
            format!("empty file; expected a header with {}", required.join(",")),
        ));
    };
    let names: Vec<&str> = header.split(',').map(|s| s.trim()).collect();
    let mut index = Vec::with_capacity(required.len());
    for &col in required {
        let hits: Vec<usize> = (0..names.len()).filter(|&i| names[i] == col).collect();
        match hits.as_slice() {
            [i] => index.push(*i),
            [] => {
                return Err(Error::parse(
                    source_name,
                    header_line,
                    format!(
                        "missing column `{col}`; the header must contain {}",
                        required.join(",")
                    ),
                ));
            }
            _ => {
                return Err(Error::parse(
                    source_name,
                    header_line,
                    format!("column `{col}` appears more than once"),
                ));
            }
        }
    }
    let mut rows = Vec::new();
    for (line, text) in lines {
        let fields: Vec<&str> = text.split(',').map(|s| s.trim()).collect();
        if fields.len() != names.len() {
            return Err(Error::parse(
                source_name,
                line,
                format!(
                    "expected {} fields (as in the header), got {}",
                    names.len(),
                    fields.len()
                ),
            ));
        }
        let mut values = Vec::with_capacity(required.len());
        for (c, &i) in index.iter().enumerate() {
            let raw = fields[i];
            let v: f64 = raw.parse().map_err(|_| {
                Error::parse(
                    source_name,
                    line,
                    format!("column `{}`: `{raw}` is not a number", required[c]),
                )
            })?;
            if !v.is_finite() {
                return Err(Error::parse(
                    source_name,
                    line,
                    format!("column `{}`: must be finite, got {raw}", required[c]),
                ));
            }
            values.push(v);
        }
        rows.push((line, values));
    }
    if rows.is_empty() {
        return Err(Error::parse(source_name, header_line, "no data rows"));
    }
    Ok(rows)
}

fn parse_sample_rows(text: &str, source_name: &str) -> Result<Vec<(usize, RrcSample)>> {
    let rows = parse_numeric_csv(text, source_name, &INPUT_OR_RRC)?;
    let mut out = Vec::with_capacity(rows.len());
    for (line, v) in rows {
        check_rrc_value(v[6])
            .map_err(|m| Error::parse(source_name, line, format!("column `rrc`: {m}")))?;
        out.push((
            line,
            RrcSample {
                load_lbs: v[0],
                speed_kmh: v[1],
                pressure_psi: v[2],
                diameter_mm: v[3],
                width_mm: v[4],
                groove_mm: v[5],
                rrc: v[6],
            },
        ));
    }
    Ok(out)
}

/// Read a sample CSV: a header naming (in any order; extra columns ignored)
/// `load_lbs,speed_kmh,pressure_psi,diameter_mm,width_mm,groove_mm,rrc`, then one sample per
/// line. Blank lines and `#` comment lines are skipped. Errors ([`Error::Parse`] with the
/// 1-based line and the column): missing/duplicate column, wrong field count, non-numeric or
/// non-finite value, `rrc <= 0` or `>= 0.1` (N/N expected). Region checks happen in the fit.
pub fn read_samples_csv(text: &str, source_name: &str) -> Result<Vec<RrcSample>> {
    Ok(parse_sample_rows(text, source_name)?
        .into_iter()
        .map(|(_, s)| s)
        .collect())
}

/// Read query points in Table-1 units: a CSV whose header names the six input columns
/// ([`INPUT_NAMES`], any order, extra columns ignored). Errors as [`read_samples_csv`].
pub fn read_points_csv(text: &str, source_name: &str) -> Result<Vec<RrcPoint>> {
    Ok(parse_numeric_csv(text, source_name, &INPUT_NAMES)?
        .into_iter()
        .map(|(_, v)| RrcPoint::from_array([v[0], v[1], v[2], v[3], v[4], v[5]]))
        .collect())
}

/// Write samples as CSV with the header [`SAMPLES_CSV_HEADER`]; numbers in Rust's shortest
/// round-trip form, so [`read_samples_csv`] gives back exactly the same values.
pub fn write_samples_csv(samples: &[RrcSample]) -> String {
    use std::fmt::Write;
    let mut out = String::with_capacity(64 * (samples.len() + 1));
    out.push_str(SAMPLES_CSV_HEADER);
    out.push('\n');
    for s in samples {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{}",
            s.load_lbs, s.speed_kmh, s.pressure_psi, s.diameter_mm, s.width_mm, s.groove_mm, s.rrc
        );
    }
    out
}

// ---------------------------------------------------------------------------------------------
// The reference function (stands in for the thesis's non-public FEA data).
// ---------------------------------------------------------------------------------------------

/// RRC \[N/N\] of a new tyre (24 mm groove) at the reference point below and 0 km/h. Chosen so
/// the function spans ≈ 0.0033–0.0084 over the validity region (mid-region ≈ 0.0050, a new
/// tyre at mid-region ≈ 0.0057): EU label C3 classes A–E are ≤ 4.0 … 8.0 kg/t
/// (Reg. (EC) 1222/2009 Annex I; docs/PHYSICS-NOTES.md 5.2), and the extended region stays inside
/// 0.003–0.010.
pub const REF_RRC0: f64 = 0.0056;
/// Reference load per tyre \[lbs\] (middle of Table 1's load range).
pub const REF_LOAD_LBS: f64 = 6000.0;
/// Reference pressure \[psi\] (middle of Table 1's pressure range).
pub const REF_PRESSURE_PSI: f64 = 110.0;
/// Reference outer diameter \[mm\] (middle of Table 1's diameter range).
pub const REF_DIAMETER_MM: f64 = 1018.5;
/// Reference section width \[mm\] (middle of Table 1's width range).
pub const REF_WIDTH_MM: f64 = 341.5;
/// Groove depth of a new tyre \[mm\] (top of Table 1's groove range).
pub const NEW_GROOVE_MM: f64 = 24.0;

/// Pressure exponent α in RRC ∝ P^α. SAE J2452-type models are `Fr = P^α Z^β (a + bV + cV²)`
/// (docs/PHYSICS-NOTES.md 5.1); passenger fits have α ≈ −0.4, truck coefficients are unpublished, so we
/// take a milder −0.25 (inside the −0.2…−0.4 band). Check: 10 psi under-inflation at 110 psi
/// raises RRC by 2.4 %, ≈ 0.7 % fuel at a 30 % rolling-resistance share — the order of the
/// "10 psi low ≈ 1 % fuel" rule (docs/PHYSICS-NOTES.md 5.3).
pub const ALPHA_PRESSURE: f64 = -0.25;
/// Load exponent β in Fr ∝ Fz^β, hence RRC ∝ Fz^(β−1): β = 0.9 as in VECTO's mass law
/// (docs/MODEL.md 3; docs/PHYSICS-NOTES.md 5.1 passenger β ≈ 0.85–0.9).
pub const BETA_LOAD: f64 = 0.9;
/// Diameter exponent in RRC ∝ D^γ: −0.6, from the −4.8 % RRC for +8.3 % diameter of the model
/// quoted in docs/PHYSICS-NOTES.md 5.3 (ln 0.952 / ln 1.083 = −0.62; not truck-specific).
pub const GAMMA_DIAMETER: f64 = -0.6;
/// Width exponent in RRC ∝ W^γ: −0.15 (≈ −10 % from 228 to 455 mm). Assumption, direction
/// chosen because at equal load and pressure a wider section has a shorter contact patch and
/// less tread deflection, and wide-base singles are reported to roll easier than the duals they
/// replace. Kept mild because the extra tread rubber of a wider tyre works the other way. \[U\]
pub const GAMMA_WIDTH: f64 = -0.15;
/// Fractional RRC drop from a new (24 mm) to a fully worn (0 mm) tread, linear in groove depth:
/// 25 %, the middle of the "worn tyres roll 20–30 % easier" figure (docs/PHYSICS-NOTES.md 5.3, \[U\];
/// stated assumption).
pub const WEAR_DROP: f64 = 0.25;
/// Linear speed coefficient b \[1/(km/h)\] of the speed factor `1 + b V + c V²` (J2452 form).
pub const SPEED_B_PER_KMH: f64 = 3.0e-4;
/// Quadratic speed coefficient c \[1/(km/h)²\]. With b, RRC rises 4.2 % from 10 to 100 km/h
/// ("slightly higher with speed", docs/MODEL.md 3; a few per cent as in J2452-type fits).
pub const SPEED_C_PER_KMH2: f64 = 1.5e-6;

/// The published-trend reference RRC \[N/N\] that generates the shipped sample set (it stands in
/// for the thesis's non-public FEA data). Inputs in Table-1 units: load per tyre \[lbs\], speed
/// \[km/h\], pressure \[psi\], outer diameter \[mm\], section width \[mm\], groove depth \[mm\]; meant for
/// the validity region (finite positive inputs give a finite positive value anywhere).
///
/// ```text
/// rrc = REF_RRC0 · (P/110)^α · (Fz/6000)^(β−1) · (D/1018.5)^γD · (W/341.5)^γW
///       · (1 − WEAR_DROP · (1 − t/24)) · (1 + b V + c V²)
/// ```
///
/// Every coefficient is documented at its constant and in `data/rrc/README.md`.
pub fn reference_rrc(
    load_lbs: f64,
    speed_kmh: f64,
    pressure_psi: f64,
    diameter_mm: f64,
    width_mm: f64,
    groove_mm: f64,
) -> f64 {
    let pressure = (pressure_psi / REF_PRESSURE_PSI).powf(ALPHA_PRESSURE);
    let load = (load_lbs / REF_LOAD_LBS).powf(BETA_LOAD - 1.0);
    let diameter = (diameter_mm / REF_DIAMETER_MM).powf(GAMMA_DIAMETER);
    let width = (width_mm / REF_WIDTH_MM).powf(GAMMA_WIDTH);
    let tread = 1.0 - WEAR_DROP * (1.0 - groove_mm / NEW_GROOVE_MM);
    let speed = 1.0 + SPEED_B_PER_KMH * speed_kmh + SPEED_C_PER_KMH2 * speed_kmh * speed_kmh;
    REF_RRC0 * pressure * load * diameter * width * tread * speed
}

/// `n` samples of [`reference_rrc`] on a space-filling design over the validity region:
/// a digit-permuted Halton sequence ([`scrambled_halton`], seeded by `seed`) mapped to the
/// Table-1 box, inputs rounded to 0.001 of their unit (so the CSV is readable), `rrc` computed
/// at the rounded inputs and rounded to 10 significant digits (so the file does not depend on
/// the last bit of the platform's `pow`). Deterministic for `(n, seed)`.
pub fn generate_reference_samples(n: usize, seed: u64) -> Vec<RrcSample> {
    let u = scrambled_halton(n, N_INPUTS, seed);
    u.chunks_exact(N_INPUTS)
        .map(|row| {
            let mut x = [0.0; N_INPUTS];
            for k in 0..N_INPUTS {
                let v = VALIDITY_LOWER[k] + row[k] * (VALIDITY_UPPER[k] - VALIDITY_LOWER[k]);
                x[k] = ((v * 1000.0).round() / 1000.0).clamp(VALIDITY_LOWER[k], VALIDITY_UPPER[k]);
            }
            let rrc = reference_rrc(x[0], x[1], x[2], x[3], x[4], x[5]);
            RrcSample {
                load_lbs: x[0],
                speed_kmh: x[1],
                pressure_psi: x[2],
                diameter_mm: x[3],
                width_mm: x[4],
                groove_mm: x[5],
                rrc: round_significant(rrc, 10),
            }
        })
        .collect()
}

/// Round to `digits` significant decimal digits (via the decimal formatter, exact and portable).
fn round_significant(v: f64, digits: usize) -> f64 {
    format!("{:.*e}", digits.saturating_sub(1), v)
        .parse()
        .unwrap_or(v)
}

/// Refuse more than [`crate::limits::MAX_RBF_SAMPLES`] samples in `source` (`line_of(i)`: the line of sample
/// `i`), naming the line of the first sample beyond the limit.
fn check_sample_count(n: usize, source: &str, line_of: impl Fn(usize) -> usize) -> Result<()> {
    if n > crate::limits::MAX_RBF_SAMPLES {
        return Err(Error::parse(
            source,
            line_of(crate::limits::MAX_RBF_SAMPLES),
            format!(
                "{n} samples are more than the {} one RBF fit takes (its dense system needs ~16·n² bytes); thin the set or split the domain",
                crate::limits::MAX_RBF_SAMPLES
            ),
        ));
    }
    Ok(())
}

/// Surrogate fits so far in this process ([`RrcSurrogate::fit`] calls), a diagnostic: a study
/// fits each sample set once however many points it has (tested).
pub fn fits_performed() -> usize {
    FITS.load(std::sync::atomic::Ordering::Relaxed)
}

static FITS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

#[cfg(test)]
mod tests {
    use super::*;

    fn mid() -> [f64; 6] {
        [6000.0, 55.0, 110.0, 1018.5, 341.5, 12.0]
    }

    fn r(x: [f64; 6]) -> f64 {
        reference_rrc(x[0], x[1], x[2], x[3], x[4], x[5])
    }

    #[test]
    fn reference_follows_its_stated_laws() {
        let base = r(mid());
        // Reference point, new tread, 0 km/h: exactly REF_RRC0.
        assert!((r([6000.0, 0.0, 110.0, 1018.5, 341.5, 24.0]) - REF_RRC0).abs() < 1e-18);
        // Power laws as closed-form ratios.
        let mut x = mid();
        x[2] = 55.0;
        assert!((r(x) / base - 0.5f64.powf(-0.25)).abs() < 1e-12);
        let mut x = mid();
        x[0] = 3000.0;
        assert!((r(x) / base - 0.5f64.powf(-0.1)).abs() < 1e-12);
        // Force law: Fr ∝ Fz^0.9.
        let mut x = mid();
        x[0] = 9000.0;
        assert!((r(x) * 9000.0 / (base * 6000.0) - 1.5f64.powf(0.9)).abs() < 1e-12);
        // Worn tread 25 % lower than new.
        let (mut worn, mut new) = (mid(), mid());
        worn[5] = 0.0;
        new[5] = 24.0;
        assert!((r(worn) / r(new) - 0.75).abs() < 1e-12);
        // Speed: +4.2 % from 10 to 100 km/h (1.045 / 1.00315).
        let (mut slow, mut fast) = (mid(), mid());
        slow[1] = 10.0;
        fast[1] = 100.0;
        assert!((r(fast) / r(slow) - 1.045 / 1.00315).abs() < 1e-12);
    }

    #[test]
    fn reference_spans_c3_label_range() {
        // Corners of the validity region (2^6): min and max against the closed-form extremes.
        let mut lo = f64::INFINITY;
        let mut hi: f64 = 0.0;
        for mask in 0..64u32 {
            let x: [f64; 6] = std::array::from_fn(|k| {
                if mask & (1 << k) != 0 {
                    VALIDITY_UPPER[k]
                } else {
                    VALIDITY_LOWER[k]
                }
            });
            let v = r(x);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        // Closed form of the extreme corners (every factor is monotone):
        // 0.0056 · 1.5^-0.25 · 1.5^-0.1 · (1120/1018.5)^-0.6 · (455/341.5)^-0.15 · 0.75 · 1.00315
        // = 0.003308 and 0.0056 · 0.5^-0.25 · 0.5^-0.1 · (917/1018.5)^-0.6 · (228/341.5)^-0.15
        // · 1 · 1.045 = 0.008440.
        assert!((lo - 0.003308).abs() < 2e-6, "{lo}");
        assert!((hi - 0.008440).abs() < 2e-6, "{hi}");
        let m = r(mid());
        assert!((0.0045..0.0055).contains(&m), "{m}");
    }

    #[test]
    fn si_conversion_is_exact_enough_and_in_one_place() {
        let p = RrcPoint::from_array([3000.0, 50.0, 55.0, 1000.0, 300.0, 10.0]);
        let q = RrcInputs::from_point(&p);
        // docs/PHYSICS-NOTES.md 5.3: 3000 lbf = 13.34 kN, 55 psi = 379.2 kPa.
        assert!((q.load_per_tyre_n - 13_344.66).abs() < 0.01);
        assert!((q.pressure_kpa - 379.21).abs() < 0.01);
        let back = q.to_point();
        assert!((back.load_lbs - 3000.0).abs() < 1e-9);
        assert!((back.pressure_psi - 55.0).abs() < 1e-12);
        // Round-trip noise at an edge still classifies as inside.
        assert_eq!(RrcSurrogate::region(&q), Region::Inside);
    }

    #[test]
    fn regions_follow_table_1() {
        let inside = mid();
        assert_eq!(region_of(&inside), Region::Inside);
        for (k, v, want) in [
            (0, 2999.0, Region::Extended),
            (0, 1000.0, Region::Extended),
            (0, 999.0, Region::Outside),
            (0, 9000.5, Region::Outside),
            (1, 5.0, Region::Extended),
            (1, 0.0, Region::Extended),
            (1, -0.1, Region::Outside),
            (1, 120.0, Region::Extended),
            (1, 120.5, Region::Outside),
            (2, 54.9, Region::Outside),
            (3, 1121.0, Region::Outside),
            (4, 227.0, Region::Outside),
            (5, 24.1, Region::Outside),
            (5, f64::NAN, Region::Outside),
        ] {
            let mut x = inside;
            x[k] = v;
            assert_eq!(region_of(&x), want, "{} = {v}", INPUT_NAMES[k]);
        }
    }

    #[test]
    fn csv_round_trip_is_exact() {
        let s = generate_reference_samples(25, 5);
        let text = write_samples_csv(&s);
        assert!(text.starts_with(SAMPLES_CSV_HEADER));
        assert_eq!(read_samples_csv(&text, "t").unwrap(), s);
    }

    #[test]
    fn generated_samples_lie_in_the_region_and_match_the_function() {
        for s in generate_reference_samples(100, 9) {
            let x = s.point().to_array();
            assert_eq!(region_of(&x), Region::Inside);
            let f = r(x);
            assert!((s.rrc - f).abs() <= 1e-9 * f);
        }
    }

    fn parse_err(text: &str) -> (usize, String) {
        match read_samples_csv(text, "f.csv") {
            Err(Error::Parse {
                source_name,
                line,
                message,
            }) => {
                assert_eq!(source_name, "f.csv");
                (line, message)
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    #[test]
    fn bad_sample_files_give_clear_errors() {
        let h = SAMPLES_CSV_HEADER;
        let good = "6000,50,100,1000,300,10,0.005";
        let (l, m) = parse_err(&format!("{h}\n{good}\n6000,abc,100,1000,300,10,0.005\n"));
        assert_eq!(l, 3);
        assert!(m.contains("speed_kmh") && m.contains("abc"), "{m}");
        let (l, m) =
            parse_err("load_lbs,speed_kmh,pressure_psi,diameter_mm,width_mm,rrc\n1,2,3,4,5,6\n");
        assert_eq!(l, 1);
        assert!(m.contains("missing column `groove_mm`"), "{m}");
        let (l, m) = parse_err(&format!("{h}\n{good}\n6000,50,100,1000,300,10,-0.001\n"));
        assert_eq!(l, 3);
        assert!(m.contains("rrc"), "{m}");
        let (_, m) = parse_err(&format!("{h}\n6000,50,100,1000,300,10,0\n"));
        assert!(m.contains("> 0"), "{m}");
        let (_, m) = parse_err(&format!("{h}\n6000,50,100,1000,300,10,5.5\n"));
        assert!(m.contains("kg/t"), "{m}");
        let (l, m) = parse_err(&format!(
            "{h}\n# comment\n\n6000,NaN,100,1000,300,10,0.005\n"
        ));
        assert_eq!(l, 4);
        assert!(m.contains("speed_kmh") && m.contains("finite"), "{m}");
        let (l, m) = parse_err(&format!("{h}\n6000,50,100,1000,300,0.005\n"));
        assert_eq!(l, 2);
        assert!(m.contains("expected 7 fields"), "{m}");
        let (l, _) = parse_err(h);
        assert_eq!(l, 1);
        let (l, _) = parse_err("");
        assert_eq!(l, 1); // lines are 1-based: an empty file's error is on its first line
        // Columns in another order plus an extra column are accepted.
        let s = read_samples_csv(
            "rrc,groove_mm,width_mm,diameter_mm,pressure_psi,speed_kmh,load_lbs,note\n0.005,10,300,1000,100,50,6000,x\n",
            "f.csv",
        )
        .unwrap();
        assert_eq!(
            s[0].point().to_array(),
            [6000.0, 50.0, 100.0, 1000.0, 300.0, 10.0]
        );
    }

    #[test]
    fn fit_errors_point_at_the_line() {
        let samples = generate_reference_samples(12, 3);
        let mut text = write_samples_csv(&samples);
        // A sample outside the validity region (line 3 = second sample) …
        let mut bad = samples.clone();
        bad[1].load_lbs = 2500.0;
        let e = RrcSurrogate::from_csv(&write_samples_csv(&bad), "f.csv").unwrap_err();
        assert!(
            matches!(&e, Error::Parse { line: 3, message, .. } if message.contains("load_lbs")),
            "{e}"
        );
        // … and a duplicate of the first sample appended as line 14.
        text.push_str(&write_samples_csv(&samples[..1])[SAMPLES_CSV_HEADER.len() + 1..]);
        let e = RrcSurrogate::from_csv(&text, "f.csv").unwrap_err();
        assert!(
            matches!(&e, Error::Parse { line: 14, message, .. } if message.contains("duplicate")),
            "{e}"
        );
        // Direct fit errors name the sample field.
        let e = RrcSurrogate::fit(&bad, Kernel::Linear).unwrap_err();
        assert!(matches!(&e, Error::Invalid { field, .. } if field == "samples[1].load_lbs"));
    }

    #[test]
    fn policy_parses() {
        assert_eq!(
            "clamp".parse::<OutsidePolicy>().unwrap(),
            OutsidePolicy::Clamp
        );
        assert_eq!(
            "Error".parse::<OutsidePolicy>().unwrap(),
            OutsidePolicy::Error
        );
        assert!("ignore".parse::<OutsidePolicy>().is_err());
        assert_eq!(
            serde_json::to_string(&OutsidePolicy::Clamp).unwrap(),
            "\"clamp\""
        );
        assert_eq!(
            serde_json::to_string(&Region::Extended).unwrap(),
            "\"extended\""
        );
    }
}
