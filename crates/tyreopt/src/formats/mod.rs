//! Input file readers: VECTO files, our road CSV, mg/stroke engine maps, tyre size strings.
//!
//! Every reader takes the file *content* (`&[u8]`) plus a `source_name` used in errors, so the
//! same code reads user files and `include_bytes!` data; `read_*_file(path)` wrappers add the
//! file I/O and map failures to [`Error::Io`].
//!
//! Conventions shared by all CSV-like readers (VECTO-CSV, docs/VECTO-NOTES.md §3):
//! - the content is taken as bytes; a UTF-8 byte-order mark is stripped, and header text is decoded
//!   lossily (VECTO's `Truck.vacc` has a Latin-1 `²` in its header);
//! - the first non-blank, non-comment line is the header; lines starting with `#` and blank lines
//!   (or lines with only empty cells) are skipped;
//! - header names are compared case-insensitively, ignoring surrounding spaces and a unit suffix in
//!   `[...]` or after ` in ` (`engine speed [rpm]`, `n in rpm`);
//! - every malformed row gives [`Error::Parse`] with the 1-based line number (the header line
//!   counts; comment and blank lines count too) and a message naming the column and what is
//!   allowed. Non-finite cells (`NaN`, `inf`) are malformed cells and give [`Error::Parse`] as
//!   well, since the line is the most useful thing to report.
//!
//! JSON readers (`.vgbx`, `.vveh`, `.veng`) report syntax and type errors as [`Error::Parse`] with
//! serde_json's line, and values that parse but are not allowed (a negative ratio) as
//! [`Error::Invalid`] whose field is `"<source_name>: Body.<path>"`.

pub mod embedded;
pub mod engine_csv;
pub mod load;
pub mod road_csv;
pub mod vecto;
pub mod vecto_vehicle;
pub mod vsum;

use std::path::Path;

use crate::error::{Error, Result};

pub use engine_csv::{parse_fuel_mg_per_stroke_csv, read_fuel_mg_per_stroke_csv_file};
pub use road_csv::{parse_road_csv, read_road_csv_file, write_road_csv};
pub use vecto::{
    AccelerationLimits, AxleSpec, EngineSpec, FuelMapPoints, FullLoadCurve, GearboxSpec, LossMap,
    VehicleSpec, parse_vacc, parse_vdri, parse_veng, parse_vfld, parse_vgbx, parse_vmap,
    parse_vtlm, parse_vveh, read_vacc_file, read_vdri_file, read_veng_file, read_vfld_file,
    read_vgbx_file, read_vmap_file, read_vtlm_file, read_vveh_file,
};

// ---------------------------------------------------------------------------------------------
// File access and names
// ---------------------------------------------------------------------------------------------

/// Read a whole file, mapping an I/O failure to [`Error::Io`] with the path as given.
pub(crate) fn read_file_bytes(path: &Path) -> Result<Vec<u8>> {
    load::read_bytes(path)
}

/// The content without a leading UTF-8 byte-order mark.
pub(crate) fn strip_bom(bytes: &[u8]) -> &[u8] {
    bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes)
}

/// A short name for reports from a source name: the file stem of a path, or `NAME` of
/// `<embedded:NAME>` (its stem, if it has an extension).
pub(crate) fn profile_name(source_name: &str) -> String {
    let s = source_name
        .strip_prefix("<embedded:")
        .and_then(|r| r.strip_suffix('>'))
        .unwrap_or(source_name);
    let file = s.rsplit(['/', '\\']).next().unwrap_or(s);
    let stem = match file.rfind('.') {
        Some(i) if i > 0 => &file[..i],
        _ => file,
    };
    stem.to_string()
}

// ---------------------------------------------------------------------------------------------
// The shared CSV table reader
// ---------------------------------------------------------------------------------------------

/// Normalise a header cell: lowercase, trimmed, inner whitespace collapsed, and the unit suffix
/// (`[...]`, `(...)` or ` in ...`) removed. `"Engine Speed [1/min]"` → `"engine speed"`.
pub(crate) fn header_stem(raw: &str) -> String {
    let lower = raw.trim().to_lowercase();
    let mut s: &str = &lower;
    if let Some(i) = s.find('[') {
        s = &s[..i];
    }
    if let Some(i) = s.find(" in ") {
        s = &s[..i];
    }
    if let Some(i) = s.find(" (") {
        s = &s[..i];
    }
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A forward-only reader of a numeric CSV table (header + rows), with exact line numbers.
///
/// Lines end with `\n` (a trailing `\r` is dropped); cells are separated by `,` and trimmed of
/// ASCII whitespace and of one pair of surrounding double quotes. Quoted cells containing commas
/// are not supported (VECTO-CSV does not use them).
pub(crate) struct Table<'a> {
    /// The rest of the content, not yet read.
    rest: &'a [u8],
    /// The current line (without its terminator).
    current: &'a [u8],
    /// Cell byte ranges of the current line.
    cells: Vec<(usize, usize)>,
    /// Header stems (see [`header_stem`]), one per header cell.
    stems: Vec<String>,
    /// Header cells as written (trimmed), for messages.
    raw: Vec<String>,
    header_line: usize,
    line: usize,
    source_name: &'a str,
}

impl<'a> Table<'a> {
    /// Open a table: strip the BOM and read the header. An empty file (nothing but blank lines
    /// and comments) is an [`Error::Parse`] at line 1.
    pub(crate) fn open(bytes: &'a [u8], source_name: &'a str) -> Result<Self> {
        let mut t = Table {
            rest: strip_bom(bytes),
            current: &[],
            cells: Vec::with_capacity(8),
            stems: Vec::new(),
            raw: Vec::new(),
            header_line: 1,
            line: 0,
            source_name,
        };
        if !t.next_record() {
            return Err(Error::parse(
                source_name,
                1,
                "empty file: expected a header line with column names",
            ));
        }
        t.header_line = t.line;
        t.raw = (0..t.cells.len())
            .map(|k| String::from_utf8_lossy(t.cell(k).unwrap_or_default()).into_owned())
            .collect();
        t.stems = t.raw.iter().map(|c| header_stem(c)).collect();
        Ok(t)
    }

    /// Read the next line that is not a comment and has at least one non-empty cell.
    /// `false` at the end.
    fn next_record(&mut self) -> bool {
        while !self.rest.is_empty() {
            let (line, rest) = match self.rest.iter().position(|&b| b == b'\n') {
                Some(i) => (&self.rest[..i], &self.rest[i + 1..]),
                None => (self.rest, &self.rest[self.rest.len()..]),
            };
            self.rest = rest;
            self.line += 1;
            let line = line.strip_suffix(b"\r").unwrap_or(line);
            if line.trim_ascii_start().starts_with(b"#") {
                continue;
            }
            self.current = line;
            self.cells.clear();
            let mut start = 0;
            let mut any = false;
            for (i, &b) in line.iter().enumerate() {
                if b == b',' {
                    any |= self.push_cell(start, i);
                    start = i + 1;
                }
            }
            any |= self.push_cell(start, line.len());
            if any {
                return true;
            }
        }
        false
    }

    /// Store the trimmed range of `current[start..end]`; whether it is non-empty.
    fn push_cell(&mut self, mut start: usize, mut end: usize) -> bool {
        let c = self.current;
        while start < end && c[start].is_ascii_whitespace() {
            start += 1;
        }
        while end > start && c[end - 1].is_ascii_whitespace() {
            end -= 1;
        }
        if end - start >= 2 && c[start] == b'"' && c[end - 1] == b'"' {
            start += 1;
            end -= 1;
        }
        self.cells.push((start, end));
        end > start
    }

    /// Advance to the next data row; `false` at the end of the file.
    pub(crate) fn next_row(&mut self) -> bool {
        self.next_record()
    }

    /// The 1-based line of the current row (or of the header before the first row).
    pub(crate) fn line(&self) -> usize {
        self.line
    }

    /// The line of the header.
    #[cfg(test)]
    pub(crate) fn header_line(&self) -> usize {
        self.header_line
    }

    /// The header cells as written.
    pub(crate) fn header(&self) -> &[String] {
        &self.raw
    }

    /// The index of the first column whose header stem equals one of `names` (lowercase stems).
    pub(crate) fn find(&self, names: &[&str]) -> Option<usize> {
        self.stems.iter().position(|s| names.contains(&s.as_str()))
    }

    /// Like [`Table::find`] but for a column that must exist: a clear error at the header line.
    pub(crate) fn require(&self, names: &[&str], label: &str) -> Result<usize> {
        self.find(names).ok_or_else(|| {
            self.header_error(format!(
                "missing column `{label}` (accepted names: {}); the header has: {}",
                names.join(", "),
                self.header_list()
            ))
        })
    }

    /// Columns for a VECTO map whose header names vary between files: each column by name when
    /// every one is recognised, otherwise by position (what VECTO does), which needs at least
    /// `names.len()` header cells.
    pub(crate) fn columns_by_name_or_position<const N: usize>(
        &self,
        names: [&[&str]; N],
        labels: [&str; N],
    ) -> Result<[usize; N]> {
        let mut out = [0usize; N];
        let mut all = true;
        for (k, n) in names.iter().enumerate() {
            match self.find(n) {
                Some(i) => out[k] = i,
                None => all = false,
            }
        }
        if all {
            return Ok(out);
        }
        if self.raw.len() < N {
            return Err(self.header_error(format!(
                "expected at least {N} columns ({}), the header has {}: {}",
                labels.join(", "),
                self.raw.len(),
                self.header_list()
            )));
        }
        Ok(std::array::from_fn(|k| k))
    }

    fn header_list(&self) -> String {
        let mut cells: Vec<String> = self
            .raw
            .iter()
            .take(8)
            .map(|c| format!("`{}`", crate::limits::token(c.as_bytes())))
            .collect();
        if self.raw.len() > 8 {
            cells.push(format!("… ({} columns)", self.raw.len()));
        }
        cells.join(", ")
    }

    /// An [`Error::Parse`] at the header line.
    pub(crate) fn header_error(&self, message: impl Into<String>) -> Error {
        Error::parse(self.source_name, self.header_line, message)
    }

    /// An [`Error::Parse`] at the current line.
    pub(crate) fn error(&self, message: impl Into<String>) -> Error {
        Error::parse(self.source_name, self.line, message)
    }

    /// The trimmed bytes of cell `col` of the current row, `None` if the row is shorter.
    fn cell(&self, col: usize) -> Option<&'a [u8]> {
        let current: &'a [u8] = self.current;
        self.cells.get(col).map(|&(a, b)| &current[a..b])
    }

    /// The text of column `col` in the current row (empty when the row is too short).
    pub(crate) fn text(&self, col: usize) -> String {
        self.cell(col)
            .map(|c| String::from_utf8_lossy(c).into_owned())
            .unwrap_or_default()
    }

    /// A required finite number in column `col`, labelled `label` in errors.
    pub(crate) fn num(&self, col: usize, label: &str) -> Result<f64> {
        match self.opt_num(col, label)? {
            Some(v) => Ok(v),
            None => Err(self.error(format!(
                "column `{label}` is empty or missing (the row has {} cells); a number is required",
                self.cells.len()
            ))),
        }
    }

    /// An optional finite number: `None` when the cell is empty or the row is too short.
    pub(crate) fn opt_num(&self, col: usize, label: &str) -> Result<Option<f64>> {
        let Some(cell) = self.cell(col) else {
            return Ok(None);
        };
        if cell.is_empty() {
            return Ok(None);
        }
        let parsed = parse_f64(cell);
        match parsed {
            Some(v) if v.is_finite() => Ok(Some(v)),
            Some(v) => Err(self.error(format!(
                "column `{label}`: must be a finite number, got `{v}`"
            ))),
            None => Err(self.error(format!(
                "column `{label}`: cannot read `{}` as a number",
                crate::limits::token(cell)
            ))),
        }
    }
}

/// Powers of ten exactly representable as f64 (10^0 … 10^22).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Parse a number cell. Plain decimals (`-12.345`, at most 15 significant digits, no exponent)
/// take Clinger's fast path: the integer mantissa (< 2^53) and 10^k (k <= 22) are both exact in
/// f64, so one division is correctly rounded and the result equals `str::parse::<f64>`. Anything
/// else (exponents, long mantissas, `NaN`, `inf`) goes to `str::parse`.
pub(crate) fn parse_f64(cell: &[u8]) -> Option<f64> {
    let (neg, digits) = match cell.first() {
        Some(b'-') => (true, &cell[1..]),
        Some(b'+') => (false, &cell[1..]),
        _ => (false, cell),
    };
    let mut mantissa: u64 = 0;
    let mut n_digits = 0u32;
    let mut frac_digits: Option<u32> = None;
    let mut fast = !digits.is_empty() && digits != b".";
    for &b in digits {
        match b {
            b'0'..=b'9' => {
                // Leading zeros do not count towards the significant digits.
                if mantissa != 0 || b != b'0' {
                    n_digits += 1;
                }
                mantissa = mantissa.wrapping_mul(10).wrapping_add(u64::from(b - b'0'));
                if let Some(f) = frac_digits.as_mut() {
                    *f += 1;
                }
            }
            b'.' if frac_digits.is_none() => frac_digits = Some(0),
            _ => {
                fast = false;
                break;
            }
        }
    }
    let k = frac_digits.unwrap_or(0) as usize;
    if fast && n_digits <= 15 && k < POW10.len() {
        let v = mantissa as f64 / POW10[k];
        return Some(if neg { -v } else { v });
    }
    std::str::from_utf8(cell).ok()?.parse::<f64>().ok()
}

/// Reject duplicate `(a, b)` points of a scattered map, naming both lines.
/// `lines[i]` is the file line of point `i`.
pub(crate) fn check_no_duplicates(
    a: &[f64],
    b: &[f64],
    lines: &[usize],
    source_name: &str,
    what: (&str, &str),
) -> Result<()> {
    let mut idx: Vec<usize> = (0..a.len()).collect();
    idx.sort_by(|&i, &j| {
        a[i].total_cmp(&a[j])
            .then(b[i].total_cmp(&b[j]))
            .then(lines[i].cmp(&lines[j]))
    });
    for w in idx.windows(2) {
        let (i, j) = (w[0], w[1]);
        if a[i] == a[j] && b[i] == b[j] {
            return Err(Error::parse(
                source_name,
                lines[j],
                format!(
                    "duplicate point ({} = {}, {} = {}): already given at line {}; each point may appear once",
                    what.0, a[j], what.1, b[j], lines[i]
                ),
            ));
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Road rows (shared by .vdri and road CSV)
// ---------------------------------------------------------------------------------------------

/// Largest road grade magnitude accepted [%]. Public roads rarely exceed ~25 %; 50 % (26.6°) is a
/// generous sanity bound that catches unit mix-ups (degrees or fractions ×100).
pub const MAX_GRADE_PCT: f64 = 50.0;

/// Column labels used in road-row error messages.
pub(crate) struct RoadLabels {
    pub distance: &'static str,
    pub speed: &'static str,
    pub grade: &'static str,
    pub stop: &'static str,
}

/// Check one road row: distance strictly increasing, within ±[`crate::limits::MAX_ROAD_DISTANCE_M`]
/// and at most that far from the first row (`first_distance_m`); speed 0 (a stop) or within
/// [`crate::limits::MIN_MOVING_SPEED_KMH`]…[`crate::limits::MAX_ROAD_SPEED_KMH`]; stop within
/// 0…[`crate::limits::MAX_STOP_S`]; |grade| <= 50 %; at most [`crate::limits::MAX_ROAD_ROWS`]
/// rows (`row` is the 1-based row count). `grade_pct` is `None` when it is computed later (from
/// altitudes).
#[allow(clippy::too_many_arguments)]
pub(crate) fn check_road_row(
    t: &Table<'_>,
    labels: &RoadLabels,
    row: usize,
    first_distance_m: Option<f64>,
    prev_distance_m: Option<f64>,
    distance_m: f64,
    speed_kmh: f64,
    grade_pct: Option<f64>,
    stop_s: f64,
) -> Result<()> {
    use crate::limits::{
        MAX_ROAD_DISTANCE_M, MAX_ROAD_ROWS, MAX_ROAD_SPEED_KMH, MAX_STOP_S, MIN_MOVING_SPEED_KMH,
        short,
    };
    if row > MAX_ROAD_ROWS {
        return Err(t.error(format!(
            "a road profile may have at most {MAX_ROAD_ROWS} rows"
        )));
    }
    if distance_m.abs() > MAX_ROAD_DISTANCE_M
        || first_distance_m.is_some_and(|f| distance_m - f > MAX_ROAD_DISTANCE_M)
    {
        return Err(t.error(format!(
            "column `{}`: distance {} m is beyond the limit: a road may be at most {} km long",
            labels.distance,
            short(distance_m),
            short(MAX_ROAD_DISTANCE_M / 1000.0)
        )));
    }
    if let Some(prev) = prev_distance_m
        && distance_m <= prev
    {
        return Err(t.error(format!(
            "column `{}`: distance must be strictly increasing, got {} after {} on the previous row",
            labels.distance,
            short(distance_m),
            short(prev)
        )));
    }
    if !(speed_kmh == 0.0 || (MIN_MOVING_SPEED_KMH..=MAX_ROAD_SPEED_KMH).contains(&speed_kmh)) {
        return Err(t.error(format!(
            "column `{}`: target speed must be 0 (a stop) or {} to {} km/h, got {}",
            labels.speed,
            short(MIN_MOVING_SPEED_KMH),
            short(MAX_ROAD_SPEED_KMH),
            short(speed_kmh)
        )));
    }
    if !(0.0..=MAX_STOP_S).contains(&stop_s) {
        return Err(t.error(format!(
            "column `{}`: stop duration must be 0 to {} s, got {}",
            labels.stop,
            short(MAX_STOP_S),
            short(stop_s)
        )));
    }
    if let Some(g) = grade_pct
        && g.abs() > MAX_GRADE_PCT
    {
        return Err(t.error(format!(
            "column `{}`: grade must be within ±{MAX_GRADE_PCT} %, got {}",
            labels.grade,
            short(g)
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_stems_drop_units() {
        assert_eq!(header_stem(" Engine Speed [1/min]"), "engine speed");
        assert_eq!(header_stem("n in rpm"), "n");
        assert_eq!(header_stem("<PT1> [s]"), "<pt1>");
        assert_eq!(header_stem("acc [m/s\u{fffd}]"), "acc");
        assert_eq!(header_stem("<s>"), "<s>");
    }

    #[test]
    fn profile_names() {
        assert_eq!(profile_name("../data/LongHaul.vdri"), "LongHaul");
        assert_eq!(profile_name("<embedded:LongHaul.vdri>"), "LongHaul");
        assert_eq!(profile_name("C:\\x\\road.csv"), "road");
        assert_eq!(profile_name("road"), "road");
    }

    #[test]
    fn table_line_numbers_count_comments_and_blank_lines() {
        let src = b"\xEF\xBB\xBF# comment\na,b\n\n1,2\n# c\n ,\n3,x\n";
        let mut t = Table::open(src, "t.csv").unwrap();
        assert_eq!(t.header_line(), 2);
        assert!(t.next_row());
        assert_eq!(t.line(), 4);
        assert_eq!(t.num(1, "b").unwrap(), 2.0);
        assert!(t.next_row());
        assert_eq!(t.line(), 7);
        match t.num(1, "b") {
            Err(Error::Parse { line, message, .. }) => {
                assert_eq!(line, 7);
                assert!(
                    message.contains("`b`") && message.contains("`x`"),
                    "{message}"
                );
            }
            other => panic!("{other:?}"),
        }
        assert!(!t.next_row());
    }

    #[test]
    fn fast_number_parse_equals_std() {
        for s in [
            "0",
            "-0",
            "1",
            "-1",
            "0.1",
            "-0.8925",
            "100185",
            "0.977517106549365",
            "799.9999999",
            "+3.5",
            ".5",
            "5.",
            "000123.4500",
            "1e3",
            "-2.5E-3",
            "123456789012345678",
            "NaN",
            "inf",
            "-infinity",
            "0.000000000000000000001",
            "9007199254740993",
        ] {
            let std = s.parse::<f64>().ok();
            let ours = parse_f64(s.as_bytes());
            assert_eq!(std.map(f64::to_bits), ours.map(f64::to_bits), "{s}");
        }
        for s in ["", ".", "-", "1.2.3", "1,5", "abc", "--1", "1-"] {
            assert_eq!(parse_f64(s.as_bytes()), None, "{s}");
        }
    }

    proptest::proptest! {
        /// Every decimal text parses to exactly the same bits as `str::parse`.
        #[test]
        fn fast_parse_is_exact(m in 0u64..10_000_000_000_000_000, k in 0usize..24, neg: bool) {
            let digits = m.to_string();
            let s = if k == 0 || k > digits.len() {
                digits
            } else {
                format!("{}.{}", &digits[..digits.len() - k], &digits[digits.len() - k..])
            };
            let s = if neg { format!("-{s}") } else { s };
            let ours = parse_f64(s.as_bytes()).map(f64::to_bits);
            proptest::prop_assert_eq!(ours, s.parse::<f64>().ok().map(f64::to_bits), "{}", s);
        }
    }

    #[test]
    fn crlf_and_no_trailing_newline() {
        let mut t = Table::open(b"a,b\r\n1,2\r\n3,4", "t").unwrap();
        assert!(t.next_row());
        assert!(t.next_row());
        assert_eq!((t.line(), t.num(1, "b").unwrap()), (3, 4.0));
        assert!(!t.next_row());
    }
}
