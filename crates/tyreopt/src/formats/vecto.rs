//! Readers of VECTO input files (docs/VECTO-NOTES.md §3): `.vdri` cycles, `.vmap` fuel maps, `.vfld`
//! full-load/drag curves, `.vtlm` loss maps, `.vacc` driver limits (VECTO-CSV), and the JSON
//! component files `.vgbx`, `.vveh`, `.veng` (`{"Header": {...}, "Body": {...}}`).
//!
//! VECTO is © European Commission (EUPL); these readers are written from the file format as
//! documented in docs/VECTO-NOTES.md §3 and the shipped example files, not from VECTO's code.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{
    RoadLabels, Table, check_no_duplicates, check_road_row, profile_name, read_file_bytes,
};
use crate::error::{Error, Result};
use crate::mission::road::RoadProfile;

// =============================================================================================
// .vdri — distance-based driving cycle
// =============================================================================================

const VDRI_LABELS: RoadLabels = RoadLabels {
    distance: "<s>",
    speed: "<v>",
    grade: "<grad>",
    stop: "<stop>",
};

/// Parse a VECTO distance-based cycle (`.vdri`): columns `<s>` distance \[m\], `<v>` target speed
/// [km/h], optional `<grad>` road gradient [%] (0 when absent) and optional `<stop>` stop
/// duration \[s\] (0 when absent), found by header name (case-insensitive, a unit suffix such as
/// `<s> [m]` allowed). Other columns (`<Padd>`, `HW`, ...) are ignored. An empty optional cell
/// reads as 0. The curvature is 0 (VECTO cycles have none).
///
/// Checks: at least 2 rows; `<s>` strictly increasing; `<v>` >= 0; `<stop>` >= 0;
/// `|<grad>|` <= [`super::MAX_GRADE_PCT`] %; all cells finite. A time-based cycle (`<t>` without
/// `<s>`) is rejected with a message saying so.
///
/// ```
/// let p = tyreopt::formats::parse_vdri(b"<s>,<v>,<grad>,<stop>\n0,0,0,5\n100,80,1.5,0\n", "c.vdri")?;
/// assert_eq!(p.distance_m, vec![0.0, 100.0]);
/// assert_eq!(p.stop_s, vec![5.0, 0.0]);
/// # Ok::<(), tyreopt::Error>(())
/// ```
pub fn parse_vdri(bytes: &[u8], source_name: &str) -> Result<RoadProfile> {
    let mut t = Table::open(bytes, source_name)?;
    let s_col = match t.find(&["<s>"]) {
        Some(c) => c,
        None if t.find(&["<t>"]).is_some() => {
            return Err(t.header_error(
                "time-based cycle (`<t>` column): only distance-based cycles with an `<s>` column are supported",
            ));
        }
        None => t.require(&["<s>"], "<s>")?,
    };
    let v_col = t.require(&["<v>"], "<v>")?;
    let g_col = t.find(&["<grad>"]);
    let stop_col = t.find(&["<stop>"]);

    // ~12 bytes per LongHaul row; over-reserving a little is cheaper than regrowing.
    let cap = (bytes.len() / 12 + 2).min(crate::limits::MAX_ROAD_ROWS);
    let mut p = RoadProfile {
        name: profile_name(source_name),
        distance_m: Vec::with_capacity(cap),
        target_speed_kmh: Vec::with_capacity(cap),
        grade_pct: Vec::with_capacity(cap),
        stop_s: Vec::with_capacity(cap),
        curvature_per_m: Vec::new(),
    };
    let mut prev = None;
    while t.next_row() {
        let s = t.num(s_col, "<s>")?;
        let v = t.num(v_col, "<v>")?;
        let g = match g_col {
            Some(c) => t.opt_num(c, "<grad>")?.unwrap_or(0.0),
            None => 0.0,
        };
        let stop = match stop_col {
            Some(c) => t.opt_num(c, "<stop>")?.unwrap_or(0.0),
            None => 0.0,
        };
        let first = p.distance_m.first().copied();
        let row = p.distance_m.len() + 1;
        check_road_row(&t, &VDRI_LABELS, row, first, prev, s, v, Some(g), stop)?;
        prev = Some(s);
        p.distance_m.push(s);
        p.target_speed_kmh.push(v);
        p.grade_pct.push(g);
        p.stop_s.push(stop);
    }
    if p.distance_m.len() < 2 {
        return Err(t.error(format!(
            "a cycle needs at least 2 rows, found {}",
            p.distance_m.len()
        )));
    }
    p.curvature_per_m = vec![0.0; p.distance_m.len()];
    Ok(p)
}

/// Read a `.vdri` file; see [`parse_vdri`].
pub fn read_vdri_file(path: &Path) -> Result<RoadProfile> {
    parse_vdri(&read_file_bytes(path)?, &path.display().to_string())
}

// =============================================================================================
// .vmap — engine fuel map
// =============================================================================================

/// Scattered engine fuel-map points (VECTO `.vmap`, or converted from mg/stroke). All vectors
/// have the same length, at least 3; no `(speed, torque)` pair appears twice.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FuelMapPoints {
    /// Engine speed \[rpm\], finite, >= 0.
    pub speed_rpm: Vec<f64>,
    /// Engine torque [N·m], finite (negative on the drag curve).
    pub torque_nm: Vec<f64>,
    /// Fuel mass flow [g/h], finite, >= 0.
    pub fuel_g_per_h: Vec<f64>,
}

impl FuelMapPoints {
    /// Check the invariants of a fuel map: equal lengths, >= 3 points, finite values, speed >= 0,
    /// fuel >= 0, no duplicate `(speed, torque)` pair. `lines[i]` (file line of point `i`, or
    /// `i + 1` for data not from a file) is used in the [`Error::Parse`] it returns.
    pub(crate) fn validate(&self, source_name: &str, lines: &[usize]) -> Result<()> {
        let n = self.speed_rpm.len();
        let last_line = lines.last().copied().unwrap_or(1);
        if n < 3 {
            return Err(Error::parse(
                source_name,
                last_line,
                format!("a fuel map needs at least 3 points, found {n}"),
            ));
        }
        check_no_duplicates(
            &self.speed_rpm,
            &self.torque_nm,
            lines,
            source_name,
            ("engine speed [rpm]", "torque [Nm]"),
        )
    }
}

/// Parse a VECTO fuel map (`.vmap`): engine speed \[rpm\], torque [N·m], fuel consumption [g/h].
/// Columns by name (`engine speed`, `torque`, `fuel consumption`, in any order) when all are
/// recognised, otherwise the first three columns in that order (as VECTO does).
///
/// Checks: >= 3 points; speed >= 0; fuel >= 0; finite cells; no duplicate (speed, torque).
pub fn parse_vmap(bytes: &[u8], source_name: &str) -> Result<FuelMapPoints> {
    let mut t = Table::open(bytes, source_name)?;
    let [cn, ct, cf] = t.columns_by_name_or_position(
        [
            &["engine speed", "n", "speed", "n_eng"],
            &["torque", "tq", "t", "m"],
            &["fuel consumption", "fc", "fuel", "fuel rate"],
        ],
        [
            "engine speed [rpm]",
            "torque [Nm]",
            "fuel consumption [g/h]",
        ],
    )?;
    let mut m = FuelMapPoints {
        speed_rpm: Vec::new(),
        torque_nm: Vec::new(),
        fuel_g_per_h: Vec::new(),
    };
    let mut lines = Vec::new();
    while t.next_row() {
        let n = t.num(cn, "engine speed [rpm]")?;
        let tq = t.num(ct, "torque [Nm]")?;
        let fc = t.num(cf, "fuel consumption [g/h]")?;
        if n < 0.0 {
            return Err(t.error(format!(
                "column `engine speed [rpm]`: must be >= 0, got {n}"
            )));
        }
        if fc < 0.0 {
            return Err(t.error(format!(
                "column `fuel consumption [g/h]`: must be >= 0, got {fc}"
            )));
        }
        m.speed_rpm.push(n);
        m.torque_nm.push(tq);
        m.fuel_g_per_h.push(fc);
        lines.push(t.line());
    }
    if lines.is_empty() {
        lines.push(t.line());
    }
    m.validate(source_name, &lines)?;
    Ok(m)
}

/// Read a `.vmap` file; see [`parse_vmap`].
pub fn read_vmap_file(path: &Path) -> Result<FuelMapPoints> {
    parse_vmap(&read_file_bytes(path)?, &path.display().to_string())
}

// =============================================================================================
// .vfld — full-load and drag curve
// =============================================================================================

/// Engine full-load and drag (motoring) torque over engine speed (VECTO `.vfld`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FullLoadCurve {
    /// Engine speed \[rpm\], strictly increasing, >= 0.
    pub speed_rpm: Vec<f64>,
    /// Full-load (maximum) torque [N·m], >= 0 (0 allowed at the governor cut-off; at least one
    /// point > 0).
    pub full_load_nm: Vec<f64>,
    /// Drag (motoring) torque [N·m], <= 0 (VECTO convention: negative).
    pub drag_nm: Vec<f64>,
}

/// Parse a VECTO full-load curve (`.vfld`): engine speed \[rpm\], full-load torque [N·m], drag
/// (motoring) torque [N·m], optional PT1 time constant \[s\] (ignored). Columns by name
/// (`engine speed`/`n`, `full load torque`/`Mfull`, `motoring torque`/`Mdrag`) when all are
/// recognised, otherwise the first three columns.
///
/// Checks: >= 2 rows; speed strictly increasing and >= 0; full load >= 0 and > 0 somewhere
/// (the shipped VECTO curves end with 0 N·m at the cut-off speed); drag <= 0 — a file with positive
/// drag (a magnitude rather than VECTO's negative torque) is rejected with a message saying so.
pub fn parse_vfld(bytes: &[u8], source_name: &str) -> Result<FullLoadCurve> {
    let mut t = Table::open(bytes, source_name)?;
    let [cn, cfull, cdrag] = t.columns_by_name_or_position(
        [
            &["engine speed", "n", "speed", "n_eng"],
            &[
                "full load torque",
                "mfull",
                "m_max",
                "full load",
                "max torque",
            ],
            &["motoring torque", "mdrag", "m_min", "drag torque", "drag"],
        ],
        [
            "engine speed [rpm]",
            "full load torque [Nm]",
            "motoring torque [Nm]",
        ],
    )?;
    let mut c = FullLoadCurve {
        speed_rpm: Vec::new(),
        full_load_nm: Vec::new(),
        drag_nm: Vec::new(),
    };
    while t.next_row() {
        let n = t.num(cn, "engine speed [rpm]")?;
        let full = t.num(cfull, "full load torque [Nm]")?;
        let drag = t.num(cdrag, "motoring torque [Nm]")?;
        if n < 0.0 {
            return Err(t.error(format!(
                "column `engine speed [rpm]`: must be >= 0, got {n}"
            )));
        }
        if let Some(&prev) = c.speed_rpm.last()
            && n <= prev
        {
            return Err(t.error(format!(
                "column `engine speed [rpm]`: must be strictly increasing, got {n} after {prev}"
            )));
        }
        if full < 0.0 {
            return Err(t.error(format!(
                "column `full load torque [Nm]`: must be >= 0, got {full}"
            )));
        }
        if drag > 0.0 {
            return Err(t.error(format!(
                "column `motoring torque [Nm]`: drag torque must be <= 0 (VECTO gives it as a negative torque), got {drag}; negate the column if it holds magnitudes"
            )));
        }
        c.speed_rpm.push(n);
        c.full_load_nm.push(full);
        c.drag_nm.push(drag);
    }
    if c.speed_rpm.len() < 2 {
        return Err(t.error(format!(
            "a full-load curve needs at least 2 rows, found {}",
            c.speed_rpm.len()
        )));
    }
    if !c.full_load_nm.iter().any(|&x| x > 0.0) {
        return Err(t.error(
            "column `full load torque [Nm]`: every value is 0; the curve must be > 0 somewhere",
        ));
    }
    Ok(c)
}

/// Read a `.vfld` file; see [`parse_vfld`].
pub fn read_vfld_file(path: &Path) -> Result<FullLoadCurve> {
    parse_vfld(&read_file_bytes(path)?, &path.display().to_string())
}

// =============================================================================================
// .vtlm — transmission loss map
// =============================================================================================

/// A transmission (gear or axle) torque-loss map (VECTO `.vtlm`): scattered or gridded points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LossMap {
    /// Input (engine-side) speed \[rpm\], >= 0.
    pub input_speed_rpm: Vec<f64>,
    /// Input torque [N·m] (negative when dragging).
    pub input_torque_nm: Vec<f64>,
    /// Torque loss [N·m], >= 0.
    pub torque_loss_nm: Vec<f64>,
}

/// Parse a VECTO loss map (`.vtlm`): input speed \[rpm\], input torque [N·m], torque loss [N·m];
/// the efficiency column of old files (4th, often empty) is ignored. Columns by name
/// (`input speed`, `input torque`, `torque loss`) when all are recognised, otherwise the first
/// three columns.
///
/// Checks: >= 3 points; speed >= 0; loss >= 0; finite cells; no duplicate (speed, torque).
pub fn parse_vtlm(bytes: &[u8], source_name: &str) -> Result<LossMap> {
    let mut t = Table::open(bytes, source_name)?;
    let [cn, ct, cl] = t.columns_by_name_or_position(
        [&["input speed"], &["input torque"], &["torque loss"]],
        ["input speed [rpm]", "input torque [Nm]", "torque loss [Nm]"],
    )?;
    let mut m = LossMap {
        input_speed_rpm: Vec::new(),
        input_torque_nm: Vec::new(),
        torque_loss_nm: Vec::new(),
    };
    let mut lines = Vec::new();
    while t.next_row() {
        let n = t.num(cn, "input speed [rpm]")?;
        let tq = t.num(ct, "input torque [Nm]")?;
        let loss = t.num(cl, "torque loss [Nm]")?;
        if n < 0.0 {
            return Err(t.error(format!("column `input speed [rpm]`: must be >= 0, got {n}")));
        }
        if loss < 0.0 {
            return Err(t.error(format!(
                "column `torque loss [Nm]`: must be >= 0, got {loss}"
            )));
        }
        m.input_speed_rpm.push(n);
        m.input_torque_nm.push(tq);
        m.torque_loss_nm.push(loss);
        lines.push(t.line());
    }
    if lines.len() < 3 {
        return Err(t.error(format!(
            "a loss map needs at least 3 points, found {}",
            lines.len()
        )));
    }
    check_no_duplicates(
        &m.input_speed_rpm,
        &m.input_torque_nm,
        &lines,
        source_name,
        ("input speed [rpm]", "input torque [Nm]"),
    )?;
    Ok(m)
}

/// Read a `.vtlm` file; see [`parse_vtlm`].
pub fn read_vtlm_file(path: &Path) -> Result<LossMap> {
    parse_vtlm(&read_file_bytes(path)?, &path.display().to_string())
}

/// A retarder's idling-drag map (VECTO `.vrlm`): retarder speed \[rpm\] against loss torque
/// [N·m], speeds increasing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RetarderLossMap {
    /// Retarder speed \[rpm\], strictly increasing, >= 0.
    pub speed_rpm: Vec<f64>,
    /// Loss (drag) torque [N·m], >= 0.
    pub loss_nm: Vec<f64>,
}

/// Parse a VECTO retarder loss map (`.vrlm`): retarder speed \[rpm\], loss torque [N·m] (by
/// name when recognised, else the first two columns). Checks: >= 2 rows, speeds >= 0 and
/// strictly increasing, losses >= 0.
pub fn parse_vrlm(bytes: &[u8], source_name: &str) -> Result<RetarderLossMap> {
    let mut t = Table::open(bytes, source_name)?;
    let [cn, cl] = t.columns_by_name_or_position(
        [&["retarder speed"], &["loss torque", "torque loss"]],
        ["retarder speed [rpm]", "loss torque [Nm]"],
    )?;
    let mut m = RetarderLossMap {
        speed_rpm: Vec::new(),
        loss_nm: Vec::new(),
    };
    while t.next_row() {
        let n = t.num(cn, "retarder speed [rpm]")?;
        let l = t.num(cl, "loss torque [Nm]")?;
        if n < 0.0 || m.speed_rpm.last().is_some_and(|&p| n <= p) {
            return Err(t.error(format!(
                "column `retarder speed [rpm]`: must be >= 0 and increase row by row, got {n}"
            )));
        }
        if l < 0.0 {
            return Err(t.error(format!("column `loss torque [Nm]`: must be >= 0, got {l}")));
        }
        m.speed_rpm.push(n);
        m.loss_nm.push(l);
    }
    if m.speed_rpm.len() < 2 {
        return Err(t.error("a retarder loss map needs at least 2 rows".to_string()));
    }
    Ok(m)
}

// =============================================================================================
// .vacc — driver acceleration / deceleration limits
// =============================================================================================

/// Driver acceleration and deceleration limits over vehicle speed (VECTO `.vacc`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AccelerationLimits {
    /// Vehicle speed [km/h], strictly increasing, >= 0.
    pub speed_kmh: Vec<f64>,
    /// Maximum acceleration [m/s²], >= 0.
    pub acc_mps2: Vec<f64>,
    /// Maximum deceleration [m/s²], < 0 (negative, VECTO convention).
    pub dec_mps2: Vec<f64>,
}

impl AccelerationLimits {
    /// The limits `(acc [m/s²], dec [m/s²])` at `speed_kmh` [km/h], linearly interpolated
    /// between the table rows and held constant beyond the first and last row (VECTO's `.vacc`
    /// lookup). Returns `(NaN, NaN)` for a NaN speed or an empty table.
    pub fn limits_at(&self, speed_kmh: f64) -> (f64, f64) {
        let n = self
            .speed_kmh
            .len()
            .min(self.acc_mps2.len())
            .min(self.dec_mps2.len());
        if n == 0 || speed_kmh.is_nan() {
            return (f64::NAN, f64::NAN);
        }
        let v = &self.speed_kmh[..n];
        if speed_kmh <= v[0] {
            return (self.acc_mps2[0], self.dec_mps2[0]);
        }
        if speed_kmh >= v[n - 1] {
            return (self.acc_mps2[n - 1], self.dec_mps2[n - 1]);
        }
        // v[0] < speed < v[n-1], so 1 <= i <= n-1 for a sorted table; the clamp and the
        // zero-width check only keep a hand-built, unsorted table from panicking.
        let i = v.partition_point(|&x| x <= speed_kmh).clamp(1, n - 1);
        let (v0, v1) = (v[i - 1], v[i]);
        if v1 <= v0 {
            return (self.acc_mps2[i], self.dec_mps2[i]);
        }
        let w = (speed_kmh - v0) / (v1 - v0);
        let lerp = |y: &[f64]| y[i - 1] + w * (y[i] - y[i - 1]);
        (lerp(&self.acc_mps2), lerp(&self.dec_mps2))
    }
}

/// Parse a VECTO driver-limits table (`.vacc`): v [km/h], acc [m/s²], dec [m/s²]. Columns by
/// name (`v`, `acc`, `dec`) when all are recognised, otherwise the first three columns. The
/// header's unit text is decoded lossily (VECTO's `Truck.vacc` has a Latin-1 `²`).
///
/// Checks: >= 1 row; speed strictly increasing and >= 0; acc >= 0; dec < 0.
pub fn parse_vacc(bytes: &[u8], source_name: &str) -> Result<AccelerationLimits> {
    let mut t = Table::open(bytes, source_name)?;
    let [cv, ca, cd] = t.columns_by_name_or_position(
        [&["v"], &["acc"], &["dec"]],
        ["v [km/h]", "acc [m/s²]", "dec [m/s²]"],
    )?;
    let mut a = AccelerationLimits {
        speed_kmh: Vec::new(),
        acc_mps2: Vec::new(),
        dec_mps2: Vec::new(),
    };
    while t.next_row() {
        let v = t.num(cv, "v [km/h]")?;
        let acc = t.num(ca, "acc [m/s²]")?;
        let dec = t.num(cd, "dec [m/s²]")?;
        if v < 0.0 {
            return Err(t.error(format!("column `v [km/h]`: must be >= 0, got {v}")));
        }
        if let Some(&prev) = a.speed_kmh.last()
            && v <= prev
        {
            return Err(t.error(format!(
                "column `v [km/h]`: must be strictly increasing, got {v} after {prev}"
            )));
        }
        if acc < 0.0 {
            return Err(t.error(format!("column `acc [m/s²]`: must be >= 0, got {acc}")));
        }
        if dec >= 0.0 {
            return Err(t.error(format!(
                "column `dec [m/s²]`: deceleration must be negative (VECTO convention), got {dec}"
            )));
        }
        a.speed_kmh.push(v);
        a.acc_mps2.push(acc);
        a.dec_mps2.push(dec);
    }
    if a.speed_kmh.is_empty() {
        return Err(t.error("an acceleration table needs at least 1 row, found 0"));
    }
    Ok(a)
}

/// Read a `.vacc` file; see [`parse_vacc`].
pub fn read_vacc_file(path: &Path) -> Result<AccelerationLimits> {
    parse_vacc(&read_file_bytes(path)?, &path.display().to_string())
}

// =============================================================================================
// JSON component files
// =============================================================================================

/// A JSON number, or a string holding one (`"Displacement": "6871"` in newer files).
#[derive(Deserialize)]
#[serde(untagged)]
enum NumOrString {
    Num(f64),
    Str(String),
}

/// A JSON string, or a number written where a file name is expected (old files).
#[derive(Deserialize)]
#[serde(untagged)]
enum StringOrNum {
    Str(String),
    Num(f64),
}

impl StringOrNum {
    fn into_string(self) -> String {
        match self {
            StringOrNum::Str(s) => s,
            StringOrNum::Num(x) => x.to_string(),
        }
    }
}

#[derive(Deserialize)]
struct Document<B> {
    #[serde(rename = "Body")]
    body: B,
}

/// Decode a VECTO JSON document (BOM stripped, text decoded lossily) and return its `Body`.
fn parse_json_body<B: for<'de> Deserialize<'de>>(bytes: &[u8], source_name: &str) -> Result<B> {
    let text = String::from_utf8_lossy(super::strip_bom(bytes));
    if text.trim().is_empty() {
        return Err(Error::parse(
            source_name,
            1,
            "empty file: expected a JSON document",
        ));
    }
    serde_json::from_str::<Document<B>>(&text)
        .map(|d| d.body)
        .map_err(|e| {
            // serde_json's message ends with " at line L column C"; keep the column, the line
            // goes into the error's line field.
            let msg = e.to_string();
            let msg = match msg.rfind(" at line ") {
                Some(i) if e.column() > 0 => format!("{} (column {})", &msg[..i], e.column()),
                Some(i) => msg[..i].to_string(),
                None => msg,
            };
            Error::parse(source_name, e.line(), msg)
        })
}

fn json_invalid(source_name: &str, path: &str, message: impl Into<String>) -> Error {
    Error::invalid(format!("{source_name}: Body.{path}"), message)
}

fn json_positive(source_name: &str, path: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(json_invalid(
            source_name,
            path,
            format!("must be a finite number > 0, got {v}"),
        ))
    }
}

fn json_non_negative(source_name: &str, path: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(json_invalid(
            source_name,
            path,
            format!("must be a finite number >= 0, got {v}"),
        ))
    }
}

// ---------------------------------------------------------------------------------------------
// .vgbx
// ---------------------------------------------------------------------------------------------

/// Default traction interruption during a shift \[s\] when `TracInt` is absent: 1.0 s for AMT,
/// 2.0 s otherwise (the values of VECTO's generic AMT and MT example gearboxes).
pub fn default_traction_interruption_s(gearbox_type: &str) -> f64 {
    if gearbox_type.eq_ignore_ascii_case("AMT") {
        1.0
    } else {
        2.0
    }
}
/// Default torque reserve [%] when `TqReserve` is absent (VECTO example gearboxes: 20 %).
pub const DEFAULT_TORQUE_RESERVE_PCT: f64 = 20.0;
/// Default start speed [m/s] when `StartSpeed` is absent (VECTO example gearboxes: 2.0 m/s).
pub const DEFAULT_START_SPEED_MPS: f64 = 2.0;
/// Default start acceleration [m/s²] when `StartAcc` is absent (VECTO example gearboxes: 0.6).
pub const DEFAULT_START_ACC_MPS2: f64 = 0.6;
/// Default gearbox type when `GearboxType` is absent.
pub const DEFAULT_GEARBOX_TYPE: &str = "AMT";

/// A gearbox and axle (VECTO `.vgbx`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GearboxSpec {
    /// `ModelName` (empty when absent).
    pub model_name: String,
    /// Axle (final drive) ratio [-], `Gears[0].Ratio`, > 0.
    pub axle_ratio: f64,
    /// Gear ratios [-] from 1st to top gear (`Gears[1..]`), each > 0; at least one gear.
    pub gear_ratios: Vec<f64>,
    /// `GearboxType`, e.g. `AMT`, `MT`, `ATSerial` (default [`DEFAULT_GEARBOX_TYPE`]).
    pub gearbox_type: String,
    /// Traction interruption during a shift \[s\], `TracInt`, >= 0
    /// (default [`default_traction_interruption_s`]).
    pub traction_interruption_s: f64,
    /// Torque reserve for up-shifts [%], `TqReserve`, 0–100 (default 20).
    pub torque_reserve_pct: f64,
    /// Vehicle speed at the end of the start gear phase [m/s], `StartSpeed`, > 0 (default 2.0).
    pub start_speed_mps: f64,
    /// Acceleration used to choose the start gear [m/s²], `StartAcc`, > 0 (default 0.6).
    pub start_acc_mps2: f64,
    /// The `LossMap` entry of every `Gears[]` element, index 0 = axle (file names relative to the
    /// `.vgbx`, or a number as text in old files; empty when absent).
    pub loss_map_files: Vec<String>,
}

#[derive(Deserialize)]
struct GearRaw {
    #[serde(rename = "Ratio")]
    ratio: f64,
    #[serde(rename = "LossMap", default)]
    loss_map: Option<StringOrNum>,
}

#[derive(Deserialize)]
struct GbxBody {
    #[serde(rename = "ModelName", default)]
    model_name: Option<String>,
    #[serde(rename = "Gears")]
    gears: Vec<GearRaw>,
    #[serde(rename = "GearboxType", default)]
    gearbox_type: Option<String>,
    #[serde(rename = "TracInt", default)]
    trac_int: Option<f64>,
    #[serde(rename = "TqReserve", default)]
    tq_reserve: Option<f64>,
    #[serde(rename = "StartSpeed", default)]
    start_speed: Option<f64>,
    #[serde(rename = "StartAcc", default)]
    start_acc: Option<f64>,
}

/// Parse a VECTO gearbox file (`.vgbx`, JSON). `Gears[0]` is the axle; `Gears[1..]` are the
/// gears from 1st to top. Missing optional fields get the documented defaults
/// ([`default_traction_interruption_s`], [`DEFAULT_TORQUE_RESERVE_PCT`],
/// [`DEFAULT_START_SPEED_MPS`], [`DEFAULT_START_ACC_MPS2`], [`DEFAULT_GEARBOX_TYPE`]).
///
/// Errors: malformed JSON or a wrong type → [`Error::Parse`] with serde_json's line; a ratio
/// <= 0, fewer than 2 `Gears` entries or an out-of-range setting → [`Error::Invalid`].
pub fn parse_vgbx(bytes: &[u8], source_name: &str) -> Result<GearboxSpec> {
    let b: GbxBody = parse_json_body(bytes, source_name)?;
    if b.gears.len() < 2 {
        return Err(json_invalid(
            source_name,
            "Gears",
            format!(
                "needs the axle (Gears[0]) and at least one gear, found {} entries",
                b.gears.len()
            ),
        ));
    }
    for (i, g) in b.gears.iter().enumerate() {
        json_positive(source_name, &format!("Gears[{i}].Ratio"), g.ratio)?;
    }
    let gearbox_type = b
        .gearbox_type
        .unwrap_or_else(|| DEFAULT_GEARBOX_TYPE.to_string());
    let traction_interruption_s = json_non_negative(
        source_name,
        "TracInt",
        b.trac_int
            .unwrap_or_else(|| default_traction_interruption_s(&gearbox_type)),
    )?;
    let torque_reserve_pct = b.tq_reserve.unwrap_or(DEFAULT_TORQUE_RESERVE_PCT);
    if !(torque_reserve_pct.is_finite() && (0.0..=100.0).contains(&torque_reserve_pct)) {
        return Err(json_invalid(
            source_name,
            "TqReserve",
            format!("must be between 0 and 100 %, got {torque_reserve_pct}"),
        ));
    }
    let start_speed_mps = json_positive(
        source_name,
        "StartSpeed",
        b.start_speed.unwrap_or(DEFAULT_START_SPEED_MPS),
    )?;
    let start_acc_mps2 = json_positive(
        source_name,
        "StartAcc",
        b.start_acc.unwrap_or(DEFAULT_START_ACC_MPS2),
    )?;
    let axle_ratio = b.gears[0].ratio;
    let gear_ratios = b.gears[1..].iter().map(|g| g.ratio).collect();
    let loss_map_files = b
        .gears
        .into_iter()
        .map(|g| g.loss_map.map(StringOrNum::into_string).unwrap_or_default())
        .collect();
    Ok(GearboxSpec {
        model_name: b.model_name.unwrap_or_default(),
        axle_ratio,
        gear_ratios,
        gearbox_type,
        traction_interruption_s,
        torque_reserve_pct,
        start_speed_mps,
        start_acc_mps2,
        loss_map_files,
    })
}

/// Read a `.vgbx` file; see [`parse_vgbx`].
pub fn read_vgbx_file(path: &Path) -> Result<GearboxSpec> {
    parse_vgbx(&read_file_bytes(path)?, &path.display().to_string())
}

// ---------------------------------------------------------------------------------------------
// .vveh
// ---------------------------------------------------------------------------------------------

/// One axle of a VECTO vehicle (`AxleConfig.Axles[]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxleSpec {
    /// Tyre size text, `Wheels` (e.g. `315/70 R22.5`; see [`crate::tyre::parse_tyre_size`]).
    pub wheels: String,
    /// Twin tyres on this axle, `TwinTyres` (default false).
    pub twin_tyres: bool,
    /// Declared rolling resistance coefficient at `fz_iso_n` [-] (N/N), `RRCISO`, 0 < rrc < 0.05.
    pub rrc_iso: f64,
    /// Tyre test load of the declared RRC \[N\], `FzISO`, > 0.
    pub fz_iso_n: f64,
    /// Rotational inertia of the wheels of this axle [kg·m²], `Inertia`, >= 0.
    pub inertia_kg_m2: f64,
    /// Share of the vehicle mass on this axle [-], `AxleWeightShare`, 0–1 (0 in declaration
    /// files, where the segment table provides it).
    pub weight_share: f64,
    /// Axle `Type`, e.g. `VehicleNonDriven`, `VehicleDriven`, `Trailer` (empty when absent).
    pub axle_type: String,
}

/// A VECTO vehicle (`.vveh`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehicleSpec {
    /// Vehicle category, `VehCat` (e.g. `Tractor`, `RigidTruck`; empty when absent).
    pub vehicle_category: String,
    /// Curb mass \[kg\], `CurbWeight`, > 0.
    pub curb_mass_kg: f64,
    /// Extra curb mass (body, trailer) \[kg\], `CurbWeightExtra`, >= 0 (default 0).
    pub curb_mass_extra_kg: f64,
    /// Loading \[kg\], `Loading`, >= 0 (default 0).
    pub loading_kg: f64,
    /// Technically permissible maximum laden mass \[kg\] (`MassMax` is in tonnes; ×1000), > 0.
    pub max_mass_kg: f64,
    /// Drag coefficient × frontal area \[m²\], `CdA` (or `Cd`·`CrossSecArea` in old files), > 0.
    pub cda_m2: f64,
    /// Dynamic rolling radius \[mm\], `rdyn`; `None` when the file gives 0 or nothing (VECTO then
    /// derives it from the tyre size).
    pub rdyn_mm: Option<f64>,
    /// The axles, front to rear (at least one).
    pub axles: Vec<AxleSpec>,
    /// The retarder, `Retarder` (`None` when absent or of type `None`).
    pub retarder: Option<RetarderRef>,
}

/// A `.vveh`'s retarder entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RetarderRef {
    /// `secondary` or `primary` (`Type`, lower case).
    pub kind: String,
    /// Retarder speed / shaft speed [-], `Ratio`, > 0.
    pub ratio: f64,
    /// The `.vrlm` loss-map file name, `File`.
    pub file: String,
}

#[derive(Deserialize)]
struct RetarderRaw {
    #[serde(rename = "Type", default)]
    kind: Option<String>,
    #[serde(rename = "Ratio", default)]
    ratio: Option<f64>,
    #[serde(rename = "File", default)]
    file: Option<String>,
}

#[derive(Deserialize)]
struct AxleRaw {
    #[serde(rename = "Wheels", default)]
    wheels: Option<String>,
    #[serde(rename = "TwinTyres", default)]
    twin_tyres: Option<bool>,
    #[serde(rename = "RRCISO")]
    rrc_iso: f64,
    #[serde(rename = "FzISO")]
    fz_iso: f64,
    #[serde(rename = "Inertia", default)]
    inertia: Option<f64>,
    #[serde(rename = "AxleWeightShare", default)]
    weight_share: Option<f64>,
    #[serde(rename = "Type", default)]
    axle_type: Option<String>,
}

#[derive(Deserialize)]
struct AxleConfigRaw {
    #[serde(rename = "Axles")]
    axles: Vec<AxleRaw>,
}

#[derive(Deserialize)]
struct VehBody {
    #[serde(rename = "VehCat", default)]
    veh_cat: Option<String>,
    #[serde(rename = "CurbWeight")]
    curb_weight: f64,
    #[serde(rename = "CurbWeightExtra", default)]
    curb_weight_extra: Option<f64>,
    #[serde(rename = "Loading", default)]
    loading: Option<f64>,
    #[serde(rename = "MassMax")]
    mass_max_t: f64,
    #[serde(rename = "CdA", default)]
    cda: Option<f64>,
    #[serde(rename = "Cd", default)]
    cd: Option<f64>,
    #[serde(rename = "CrossSecArea", default)]
    cross_sec_area: Option<f64>,
    #[serde(rename = "rdyn", default)]
    rdyn: Option<f64>,
    #[serde(rename = "AxleConfig")]
    axle_config: AxleConfigRaw,
    #[serde(rename = "Retarder", default)]
    retarder: Option<RetarderRaw>,
}

/// Parse a VECTO vehicle file (`.vveh`, JSON): masses, CdA, rdyn and the axles.
///
/// Errors: malformed JSON, a missing required key (`CurbWeight`, `MassMax`, `AxleConfig.Axles`,
/// `RRCISO`, `FzISO`) or a wrong type → [`Error::Parse`] with serde_json's line; values outside
/// the documented ranges (and no `CdA` nor `Cd` + `CrossSecArea`) → [`Error::Invalid`].
pub fn parse_vveh(bytes: &[u8], source_name: &str) -> Result<VehicleSpec> {
    let b: VehBody = parse_json_body(bytes, source_name)?;
    let curb_mass_kg = json_positive(source_name, "CurbWeight", b.curb_weight)?;
    let curb_mass_extra_kg = json_non_negative(
        source_name,
        "CurbWeightExtra",
        b.curb_weight_extra.unwrap_or(0.0),
    )?;
    let loading_kg = json_non_negative(source_name, "Loading", b.loading.unwrap_or(0.0))?;
    let max_mass_kg = json_positive(source_name, "MassMax", b.mass_max_t)? * 1000.0;
    let cda_m2 = match (b.cda, b.cd, b.cross_sec_area) {
        (Some(cda), _, _) => json_positive(source_name, "CdA", cda)?,
        (None, Some(cd), Some(a)) => {
            json_positive(source_name, "Cd", cd)? * json_positive(source_name, "CrossSecArea", a)?
        }
        _ => {
            return Err(json_invalid(
                source_name,
                "CdA",
                "missing: give `CdA` [m²] (or `Cd` and `CrossSecArea`)",
            ));
        }
    };
    let rdyn_mm = match b.rdyn {
        None => None,
        Some(0.0) => None,
        Some(r) => Some(json_positive(source_name, "rdyn", r)?),
    };
    if b.axle_config.axles.is_empty() {
        return Err(json_invalid(
            source_name,
            "AxleConfig.Axles",
            "needs at least one axle",
        ));
    }
    let mut axles = Vec::with_capacity(b.axle_config.axles.len());
    for (i, a) in b.axle_config.axles.into_iter().enumerate() {
        let p = |k: &str| format!("AxleConfig.Axles[{i}].{k}");
        if !(a.rrc_iso.is_finite() && a.rrc_iso > 0.0 && a.rrc_iso < 0.05) {
            return Err(json_invalid(
                source_name,
                &p("RRCISO"),
                format!("must be between 0 and 0.05 (N/N), got {}", a.rrc_iso),
            ));
        }
        let fz_iso_n = json_positive(source_name, &p("FzISO"), a.fz_iso)?;
        let inertia_kg_m2 =
            json_non_negative(source_name, &p("Inertia"), a.inertia.unwrap_or(0.0))?;
        let weight_share = a.weight_share.unwrap_or(0.0);
        if !(weight_share.is_finite() && (0.0..=1.0).contains(&weight_share)) {
            return Err(json_invalid(
                source_name,
                &p("AxleWeightShare"),
                format!("must be between 0 and 1, got {weight_share}"),
            ));
        }
        axles.push(AxleSpec {
            wheels: a.wheels.unwrap_or_default(),
            twin_tyres: a.twin_tyres.unwrap_or(false),
            rrc_iso: a.rrc_iso,
            fz_iso_n,
            inertia_kg_m2,
            weight_share,
            axle_type: a.axle_type.unwrap_or_default(),
        });
    }
    let retarder = match b.retarder {
        None => None,
        Some(r) => {
            let kind = r.kind.unwrap_or_default().to_ascii_lowercase();
            match kind.as_str() {
                "" | "none" => None,
                "secondary" | "primary" => Some(RetarderRef {
                    ratio: json_positive(source_name, "Retarder.Ratio", r.ratio.unwrap_or(1.0))?,
                    file: r.file.unwrap_or_default(),
                    kind,
                }),
                other => {
                    return Err(json_invalid(
                        source_name,
                        "Retarder.Type",
                        format!("must be None, secondary or primary, got {other:?}"),
                    ));
                }
            }
        }
    };
    Ok(VehicleSpec {
        vehicle_category: b.veh_cat.unwrap_or_default(),
        curb_mass_kg,
        curb_mass_extra_kg,
        loading_kg,
        max_mass_kg,
        cda_m2,
        rdyn_mm,
        axles,
        retarder,
    })
}

/// Read a `.vveh` file; see [`parse_vveh`].
pub fn read_vveh_file(path: &Path) -> Result<VehicleSpec> {
    parse_vveh(&read_file_bytes(path)?, &path.display().to_string())
}

// ---------------------------------------------------------------------------------------------
// .veng
// ---------------------------------------------------------------------------------------------

/// A VECTO engine (`.veng`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EngineSpec {
    /// `ModelName` (empty when absent).
    pub model_name: String,
    /// Displacement \[cm³\], `Displacement` (a number or a numeric string), > 0.
    pub displacement_ccm: f64,
    /// Idle speed \[rpm\], `IdlingSpeed`, > 0.
    pub idle_speed_rpm: f64,
    /// Engine rotational inertia [kg·m²], `Inertia`, >= 0 (default 0).
    pub inertia_kg_m2: f64,
    /// The `.vfld` file name, `FullLoadCurve`, relative to the `.veng` (empty when absent).
    pub full_load_curve_file: String,
    /// The `.vmap` file name, `FuelMap`, relative to the `.veng` (empty when absent).
    pub fuel_map_file: String,
}

#[derive(Deserialize)]
struct EngBody {
    #[serde(rename = "ModelName", default)]
    model_name: Option<String>,
    #[serde(rename = "Displacement")]
    displacement: NumOrString,
    #[serde(rename = "IdlingSpeed")]
    idling_speed: f64,
    #[serde(rename = "Inertia", default)]
    inertia: Option<f64>,
    #[serde(rename = "FullLoadCurve", default)]
    full_load_curve: Option<String>,
    #[serde(rename = "FuelMap", default)]
    fuel_map: Option<String>,
}

/// Parse a VECTO engine file (`.veng`, JSON).
///
/// Errors: malformed JSON, a missing `Displacement` / `IdlingSpeed` or a wrong type →
/// [`Error::Parse`]; a displacement that is not a number > 0, idle speed <= 0 or negative
/// inertia → [`Error::Invalid`].
pub fn parse_veng(bytes: &[u8], source_name: &str) -> Result<EngineSpec> {
    let b: EngBody = parse_json_body(bytes, source_name)?;
    let displacement = match b.displacement {
        NumOrString::Num(x) => x,
        NumOrString::Str(s) => s.trim().parse::<f64>().map_err(|_| {
            json_invalid(
                source_name,
                "Displacement",
                format!("must be a number of cm³, got `{s}`"),
            )
        })?,
    };
    Ok(EngineSpec {
        model_name: b.model_name.unwrap_or_default(),
        displacement_ccm: json_positive(source_name, "Displacement", displacement)?,
        idle_speed_rpm: json_positive(source_name, "IdlingSpeed", b.idling_speed)?,
        inertia_kg_m2: json_non_negative(source_name, "Inertia", b.inertia.unwrap_or(0.0))?,
        full_load_curve_file: b.full_load_curve.unwrap_or_default(),
        fuel_map_file: b.fuel_map.unwrap_or_default(),
    })
}

/// Read a `.veng` file; see [`parse_veng`].
pub fn read_veng_file(path: &Path) -> Result<EngineSpec> {
    parse_veng(&read_file_bytes(path)?, &path.display().to_string())
}

// ---------------------------------------------------------------------------------------------
// .vecto (job)
// ---------------------------------------------------------------------------------------------

/// A VECTO job (`.vecto`): the component files it names (relative to the job) and its
/// auxiliaries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobSpec {
    /// `VehicleFile` (`.vveh`).
    pub vehicle_file: String,
    /// `EngineFile` (`.veng`).
    pub engine_file: String,
    /// `GearboxFile` (`.vgbx`).
    pub gearbox_file: String,
    /// `SavedInDeclMode`.
    pub declaration_mode: bool,
    /// `EngineOnlyMode`.
    pub engine_only: bool,
    /// `Aux[]`: (ID, technologies).
    pub aux: Vec<(String, Vec<String>)>,
    /// `OverSpeedEcoRoll.Mode` (`Overspeed`, `EcoRoll` or `Off`), if given.
    pub overspeed_mode: Option<String>,
}

#[derive(Deserialize)]
struct JobAux {
    #[serde(rename = "ID")]
    id: String,
    /// A list in VECTO 3.x job files, one string in VECTO 2.x's (`FileVersion` 2).
    #[serde(rename = "Technology", default, deserialize_with = "one_or_many")]
    technology: Vec<String>,
}

/// A JSON string or list of strings as a list.
fn one_or_many<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Vec<String>, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum OneOrMany {
        One(String),
        Many(Vec<String>),
    }
    Ok(match OneOrMany::deserialize(d)? {
        OneOrMany::One(s) => vec![s],
        OneOrMany::Many(v) => v,
    })
}

#[derive(Deserialize)]
struct JobOverSpeed {
    #[serde(rename = "Mode", default)]
    mode: Option<String>,
}

#[derive(Deserialize)]
struct JobBody {
    #[serde(rename = "SavedInDeclMode", default)]
    decl: bool,
    #[serde(rename = "EngineOnlyMode", default)]
    engine_only: bool,
    #[serde(rename = "VehicleFile", default)]
    vehicle: Option<String>,
    #[serde(rename = "EngineFile", default)]
    engine: Option<String>,
    #[serde(rename = "GearboxFile", default)]
    gearbox: Option<String>,
    #[serde(rename = "Aux", default)]
    aux: Vec<JobAux>,
    #[serde(rename = "OverSpeedEcoRoll", default)]
    overspeed: Option<JobOverSpeed>,
}

/// Parse a VECTO job file (`.vecto`, JSON). Errors: malformed JSON → [`Error::Parse`]; a
/// missing component file name → [`Error::Invalid`] naming `Body.VehicleFile` etc.
pub fn parse_vecto_job(bytes: &[u8], source_name: &str) -> Result<JobSpec> {
    let b: JobBody = parse_json_body(bytes, source_name)?;
    let need = |v: Option<String>, key: &str| -> Result<String> {
        match v {
            Some(s) if !s.trim().is_empty() => Ok(s.trim().to_string()),
            _ => Err(json_invalid(
                source_name,
                key,
                "missing: the component file name",
            )),
        }
    };
    Ok(JobSpec {
        vehicle_file: need(b.vehicle, "VehicleFile")?,
        engine_file: need(b.engine, "EngineFile")?,
        gearbox_file: need(b.gearbox, "GearboxFile")?,
        declaration_mode: b.decl,
        engine_only: b.engine_only,
        aux: b.aux.into_iter().map(|a| (a.id, a.technology)).collect(),
        overspeed_mode: b.overspeed.and_then(|o| o.mode),
    })
}

/// Read a `.vecto` file; see [`parse_vecto_job`].
pub fn read_vecto_job_file(path: &Path) -> Result<JobSpec> {
    parse_vecto_job(&read_file_bytes(path)?, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_line(r: Result<impl std::fmt::Debug>) -> (usize, String) {
        match r {
            Err(Error::Parse { line, message, .. }) => (line, message),
            other => panic!("expected Error::Parse, got {other:?}"),
        }
    }

    #[test]
    fn vdri_optional_columns_default_to_zero() {
        let p = parse_vdri(b"<v>,<s> [m],HW\n80,0,1\n60,10,1\n", "x.vdri").unwrap();
        assert_eq!(p.distance_m, vec![0.0, 10.0]);
        assert_eq!(p.target_speed_kmh, vec![80.0, 60.0]);
        assert_eq!(p.grade_pct, vec![0.0, 0.0]);
        assert_eq!(p.stop_s, vec![0.0, 0.0]);
        assert_eq!(p.curvature_per_m, vec![0.0, 0.0]);
        assert_eq!(p.name, "x");
    }

    #[test]
    fn vdri_rejects_bad_rows_with_line_numbers() {
        let (l, m) = parse_line(parse_vdri(b"<s>,<v>\n0,10\n5,10\n5,10\n", "x"));
        assert_eq!(l, 4);
        assert!(
            m.contains("strictly increasing") && m.contains("5 after 5"),
            "{m}"
        );
        let (l, m) = parse_line(parse_vdri(b"<s>,<v>,<grad>\n0,10,0\n5,10,51\n", "x"));
        assert_eq!(l, 3);
        assert!(m.contains("<grad>"), "{m}");
        let (l, m) = parse_line(parse_vdri(b"<t>,<v>\n0,10\n5,10\n", "x"));
        assert_eq!(l, 1);
        assert!(m.contains("time-based"), "{m}");
        let (l, _) = parse_line(parse_vdri(b"<s>,<v>\n0,10\n", "x"));
        assert_eq!(l, 2);
        let (l, m) = parse_line(parse_vdri(b"<s>,<v>\n0,-1\n5,10\n", "x"));
        assert_eq!(l, 2);
        assert!(m.contains("<v>"), "{m}");
    }

    #[test]
    fn vacc_interpolates_and_clamps() {
        let a = AccelerationLimits {
            speed_kmh: vec![0.0, 25.0, 50.0, 60.0],
            acc_mps2: vec![1.0, 1.0, 0.6, 0.5],
            dec_mps2: vec![-1.0, -1.0, -1.0, -0.5],
        };
        assert_eq!(a.limits_at(-5.0), (1.0, -1.0));
        assert_eq!(a.limits_at(200.0), (0.5, -0.5));
        let (acc, dec) = a.limits_at(55.0);
        assert!((acc - 0.55).abs() < 1e-12 && (dec + 0.75).abs() < 1e-12);
        let (acc, _) = a.limits_at(37.5);
        assert!((acc - 0.8).abs() < 1e-12);
        assert_eq!(a.limits_at(25.0), (1.0, -1.0));
        assert!(a.limits_at(f64::NAN).0.is_nan());
        let empty = AccelerationLimits {
            speed_kmh: vec![],
            acc_mps2: vec![],
            dec_mps2: vec![],
        };
        assert!(empty.limits_at(10.0).1.is_nan());
        // A hand-built unsorted table must not panic.
        let unsorted = AccelerationLimits {
            speed_kmh: vec![0.0, 50.0, 10.0, 60.0],
            acc_mps2: vec![1.0; 4],
            dec_mps2: vec![-1.0; 4],
        };
        for v in [5.0, 20.0, 55.0] {
            assert_eq!(unsorted.limits_at(v), (1.0, -1.0));
        }
    }

    #[test]
    fn vfld_rejects_positive_drag_and_unsorted_speed() {
        let (l, m) = parse_line(parse_vfld(
            b"n,Mfull,Mdrag\n600,1000,-100\n800,1200,50\n",
            "f",
        ));
        assert_eq!(l, 3);
        assert!(m.contains("negative"), "{m}");
        let (l, _) = parse_line(parse_vfld(
            b"n,Mfull,Mdrag\n600,1000,-100\n600,1200,-50\n",
            "f",
        ));
        assert_eq!(l, 3);
    }

    #[test]
    fn vmap_duplicate_points_name_both_lines() {
        let (l, m) = parse_line(parse_vmap(
            b"engine speed [rpm],torque [Nm],fuel consumption [g/h]\n600,0,1\n800,0,2\n600,0,3\n",
            "m",
        ));
        assert_eq!(l, 4);
        assert!(m.contains("line 2"), "{m}");
    }

    #[test]
    fn vmap_columns_by_name_in_any_order() {
        let m = parse_vmap(
            b"fuel consumption [g/h],engine speed [rpm],torque [Nm]\n1,600,0\n2,800,0\n3,800,100\n",
            "m",
        )
        .unwrap();
        assert_eq!(m.speed_rpm, vec![600.0, 800.0, 800.0]);
        assert_eq!(m.fuel_g_per_h, vec![1.0, 2.0, 3.0]);
    }

    #[test]
    fn vgbx_defaults_and_invalid_ratio() {
        let g = parse_vgbx(
            br#"{"Body": {"Gears": [{"Ratio": 3.0}, {"Ratio": 10.0, "LossMap": "g.vtlm"}], "GearboxType": "MT"}}"#,
            "g",
        )
        .unwrap();
        assert_eq!(g.axle_ratio, 3.0);
        assert_eq!(g.gear_ratios, vec![10.0]);
        assert_eq!(g.traction_interruption_s, 2.0);
        assert_eq!(g.torque_reserve_pct, DEFAULT_TORQUE_RESERVE_PCT);
        assert_eq!(g.loss_map_files, vec![String::new(), "g.vtlm".to_string()]);
        match parse_vgbx(
            br#"{"Body": {"Gears": [{"Ratio": 3.0}, {"Ratio": -1}]}}"#,
            "g",
        ) {
            Err(Error::Invalid { field, .. }) => assert_eq!(field, "g: Body.Gears[1].Ratio"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn veng_displacement_as_string_or_number() {
        let e = parse_veng(
            br#"{"Body": {"Displacement": "6871", "IdlingSpeed": 600}}"#,
            "e",
        )
        .unwrap();
        assert_eq!(e.displacement_ccm, 6871.0);
        let e = parse_veng(
            br#"{"Body": {"Displacement": 7700.0, "IdlingSpeed": 600}}"#,
            "e",
        )
        .unwrap();
        assert_eq!(e.displacement_ccm, 7700.0);
        assert!(matches!(
            parse_veng(
                br#"{"Body": {"Displacement": "big", "IdlingSpeed": 600}}"#,
                "e"
            ),
            Err(Error::Invalid { .. })
        ));
    }
}
