//! Terminal output: tables that fit the terminal width and numbers with meaningful digits.
//!
//! The width is `COLUMNS` (default 100). A table that does not fit is printed transposed (one
//! column per row of data, e.g. per tyre) when that fits, otherwise as column groups that each
//! repeat the key columns (rank, tyre). Cells are never wrapped, so no number is split.

use comfy_table::{Cell, CellAlignment, ContentArrangement, Table, presets::UTF8_FULL_CONDENSED};

/// The terminal width in characters: `COLUMNS` when it is a number ≥ 40, else 100.
pub fn width() -> usize {
    std::env::var("COLUMNS")
        .ok()
        .and_then(|s| s.trim().parse::<usize>().ok())
        .filter(|&w| w >= 40)
        .unwrap_or(100)
}

/// A table of text cells: a header (name and unit), rows, and how many leading columns identify a
/// row (repeated in every column group).
#[derive(Debug, Clone, Default)]
pub struct Grid {
    /// Column headers: (name, unit); the unit goes on a second header line.
    pub header: Vec<(String, String)>,
    /// Rows of cells, one per header column.
    pub rows: Vec<Vec<String>>,
    /// Leading key columns (at least 1 when there are columns).
    pub keys: usize,
    /// A group label per column (e.g. the axle position), printed above the column names on
    /// the first column of each group; empty: no group line.
    pub groups: Vec<String>,
}

impl Grid {
    /// A grid with these headers and `keys` key columns.
    pub fn new(header: Vec<(String, String)>, keys: usize) -> Self {
        Grid {
            header,
            rows: Vec::new(),
            keys,
            groups: Vec::new(),
        }
    }

    /// A grid whose columns carry a group label each: (group, name, unit); "" for none.
    pub fn new_grouped(header: Vec<(String, String, String)>, keys: usize) -> Self {
        let groups = header.iter().map(|(g, _, _)| g.clone()).collect();
        let header = header.into_iter().map(|(_, n, u)| (n, u)).collect();
        Grid {
            groups,
            ..Grid::new(header, keys)
        }
    }

    fn group(&self, c: usize) -> &str {
        self.groups.get(c).map(String::as_str).unwrap_or("")
    }

    fn grouped(&self) -> bool {
        self.groups.iter().any(|g| !g.is_empty())
    }

    /// Append a row.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    fn table(&self, cols: &[usize]) -> Table {
        let mut t = Table::new();
        t.load_style(UTF8_FULL_CONDENSED)
            .set_content_arrangement(ContentArrangement::Disabled);
        let grouped = self.grouped();
        t.set_header(cols.iter().enumerate().map(|(i, &c)| {
            let (n, u) = &self.header[c];
            let text = if u.is_empty() {
                n.clone()
            } else {
                format!("{n}\n{u}")
            };
            if grouped {
                // the group's label over its first column (in this table)
                let g = self.group(c);
                let first = i == 0 || self.group(cols[i - 1]) != g;
                let label = if first && !g.is_empty() {
                    format!("{} ", g.to_uppercase())
                } else {
                    String::new()
                };
                Cell::new(format!("{label}\n{text}"))
            } else {
                Cell::new(text)
            }
        }));
        for r in &self.rows {
            t.add_row(cols.iter().map(|&c| {
                let s = r.get(c).map(String::as_str).unwrap_or("");
                let cell = Cell::new(s);
                if c >= self.keys && looks_numeric(s) {
                    cell.set_alignment(CellAlignment::Right)
                } else {
                    cell
                }
            }));
        }
        t
    }

    fn transposed(&self) -> Table {
        let mut t = Table::new();
        t.load_style(UTF8_FULL_CONDENSED)
            .set_content_arrangement(ContentArrangement::Disabled);
        let mut head = vec![Cell::new("quantity")];
        for r in &self.rows {
            let key: Vec<&str> = r.iter().take(self.keys).map(String::as_str).collect();
            head.push(Cell::new(key.join(" ")));
        }
        t.set_header(head);
        for c in self.keys..self.header.len() {
            let (n, u) = &self.header[c];
            let g = self.group(c);
            let n = if g.is_empty() {
                n.clone()
            } else {
                format!("{g} {n}")
            };
            let label = if u.is_empty() {
                n
            } else {
                format!("{n} [{u}]")
            };
            let mut cells = vec![Cell::new(label)];
            for r in &self.rows {
                let s = r.get(c).map(String::as_str).unwrap_or("");
                cells.push(Cell::new(s).set_alignment(CellAlignment::Right));
            }
            t.add_row(cells);
        }
        t
    }

    /// Render within `width` characters: whole, transposed, or in column groups.
    pub fn render(&self, width: usize) -> String {
        let all: Vec<usize> = (0..self.header.len()).collect();
        let whole = self.table(&all).to_string();
        if max_line(&whole) <= width {
            return whole;
        }
        let tr = self.transposed().to_string();
        if max_line(&tr) <= width {
            return tr;
        }
        // Column groups: the key columns and as many further columns as fit.
        let keys: Vec<usize> = (0..self.keys.min(self.header.len())).collect();
        let mut out = Vec::new();
        let mut group = keys.clone();
        for c in self.keys..self.header.len() {
            let mut trial = group.clone();
            trial.push(c);
            if group.len() > keys.len() && max_line(&self.table(&trial).to_string()) > width {
                // Keep a labelled group (a position's columns) together: move its columns
                // already in this table to the next one, unless the group began it.
                let g = self.group(c);
                let mut cut = group.len();
                while !g.is_empty() && cut > keys.len() && self.group(group[cut - 1]) == g {
                    cut -= 1;
                }
                if cut == keys.len() {
                    cut = group.len();
                }
                out.push(self.table(&group[..cut]).to_string());
                let moved = group[cut..].to_vec();
                group = keys.clone();
                group.extend(moved);
                group.push(c);
            } else {
                group = trial;
            }
        }
        if group.len() > keys.len() {
            out.push(self.table(&group).to_string());
        }
        out.join("\n")
    }
}

/// The axle positions of a report, in order (steer, drive, and trailer with a semitrailer).
pub fn positions(r: &tyreopt::Report) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for a in &r.axles {
        if !v.contains(&a.position) {
            v.push(a.position.clone());
        }
    }
    v
}

/// The per-position column headers (group = position): tyre, RRC, wear life (km per mm of
/// tread, and to the minimum depth) and tyre cost per 100 km.
pub fn position_header(positions: &[String], currency: &str) -> Vec<(String, String, String)> {
    let mut h = Vec::new();
    for p in positions {
        for (n, u) in [
            ("tyre", String::new()),
            ("RRC", "kg/t".to_string()),
            ("wear", "km per mm".to_string()),
            ("life", "km".to_string()),
            ("tyre cost", format!("{currency}/100km")),
        ] {
            h.push((p.clone(), n.to_string(), u));
        }
    }
    h
}

/// The cells of [`position_header`] for a report (`—` for a position it does not have).
pub fn position_cells(r: &tyreopt::Report, positions: &[String]) -> Vec<String> {
    let mut v = Vec::new();
    for p in positions {
        match r.axles.iter().find(|a| &a.position == p) {
            Some(a) => v.extend([
                a.tyre.clone(),
                fixed(a.rrc_mean * 1000.0, 2),
                grouped(km_per_mm(a.wear_mm_per_100km)),
                grouped(a.life_km),
                fixed(a.tyre_cost_per_100km, 2),
            ]),
            None => v.extend((0..5).map(|_| "—".to_string())),
        }
    }
    v
}

/// [`position_cells`] for a fitment that could not be evaluated: the tyre names, `—` else.
pub fn position_names(names: &[Option<String>]) -> Vec<String> {
    let mut v = Vec::new();
    for n in names {
        v.push(n.clone().unwrap_or_else(|| "—".into()));
        v.extend((0..4).map(|_| "—".to_string()));
    }
    v
}

fn looks_numeric(s: &str) -> bool {
    let t = s.trim_start_matches(['-', '+', '−']);
    t.chars().next().is_some_and(|c| c.is_ascii_digit())
}

/// The longest line in characters.
pub fn max_line(s: &str) -> usize {
    s.lines().map(|l| l.chars().count()).max().unwrap_or(0)
}

/// `x` with `sig` significant digits in plain (not scientific) notation, no more than 6 decimals;
/// values below 1e-9 of `scale` in magnitude print as 0 (rounding noise such as `-3e-15 kWh`).
pub fn sig(x: f64, digits: usize, scale: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 || x.abs() < 1e-9 * scale.abs() {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    let dec = (digits as i32 - 1 - mag).clamp(0, 6) as usize;
    let s = format!("{x:.dec$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".into()
    } else {
        s
    }
}

/// `x` with a fixed number of decimals.
pub fn fixed(x: f64, dec: usize) -> String {
    let s = format!("{x:.dec$}");
    // No "-0.00".
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// An integer-valued quantity with thousands separated by narrow no-break spaces (U+202F, the
/// SI digit-group separator, which never breaks a line): `199 801`.
pub fn grouped(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let n = x.round() as i64;
    let digits = n.unsigned_abs().to_string();
    let mut out = String::new();
    for (i, ch) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push('\u{202f}');
        }
        out.push(ch);
    }
    if n < 0 { format!("-{out}") } else { out }
}

/// `label` padded to `indent`, then `text` wrapped at spaces to `width` with a hanging indent.
pub fn hang(label: &str, text: &str, indent: usize, width: usize) -> String {
    let avail = width.saturating_sub(indent).max(20);
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    // A number and its unit stay on one line: "58.9 kg/100 km".
    let mut words: Vec<String> = Vec::new();
    // Split at ASCII spaces only: no-break spaces inside numbers stay.
    for w in text.split(' ').filter(|w| !w.is_empty()) {
        let glue = words.last().is_some_and(|p: &String| {
            p.ends_with(|c: char| c.is_ascii_digit())
                && !w.starts_with(|c: char| c.is_ascii_digit())
        }) && w.chars().count() <= 12;
        match words.last_mut() {
            Some(p) if glue => {
                p.push(' ');
                p.push_str(w);
            }
            _ => words.push(w.to_string()),
        }
    }
    for word in &words {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > avail {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    lines.push(line);
    let mut out = String::new();
    for (i, l) in lines.iter().enumerate() {
        let head = if i == 0 { label } else { "" };
        out.push_str(&format!("{head:<indent$}{l}\n"));
    }
    out
}

/// A serde enum's JSON word (`friction`, `per-axle`).
pub fn word<T: serde::Serialize>(x: &T) -> String {
    match serde_json::to_value(x) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(v) => v.to_string(),
        Err(_) => String::new(),
    }
}

/// Tyre life per millimetre of tread [km/mm] from a wear rate [mm/100 km].
pub fn km_per_mm(mm_per_100km: f64) -> f64 {
    if mm_per_100km > 0.0 {
        100.0 / mm_per_100km
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(sig(0.0063, 3, 1.0), "0.00630");
        assert_eq!(sig(0.006406378, 3, 1.0), "0.00641");
        assert_eq!(sig(313.7355, 4, 1.0), "313.7");
        assert_eq!(sig(-3.1e-15, 3, 95.0), "0");
        assert_eq!(sig(199800.88, 3, 1.0), "199801");
        assert_eq!(fixed(-0.001, 2), "0.00");
        assert_eq!(grouped(199800.88), "199\u{202f}801");
        assert_eq!(grouped(-1234.0), "-1\u{202f}234");
        assert!((km_per_mm(0.0064) - 15625.0).abs() < 1e-9);
    }

    #[test]
    fn wide_grid_fits_by_transposing_or_grouping() {
        let header: Vec<(String, String)> = (0..18)
            .map(|i| (format!("quantity number {i}"), "unit/100km".to_string()))
            .collect();
        let mut g = Grid::new(header, 2);
        for r in 0..3 {
            g.row(
                (0..18)
                    .map(|c| format!("{}", 1000.25 * (r * c) as f64))
                    .collect(),
            );
        }
        let wide = g.table(&(0..18).collect::<Vec<_>>()).to_string();
        assert!(max_line(&wide) > 100);
        let t = g.render(100);
        assert!(max_line(&t) <= 100, "{t}");
        assert!(t.contains("17004.25"), "every value is shown: {t}");
        // Too many rows to transpose at 70 columns: column groups, each with the key columns.
        for r in 3..12 {
            g.row(
                (0..18)
                    .map(|c| format!("{}", 1000.25 * (r * c) as f64))
                    .collect(),
            );
        }
        let t = g.render(70);
        assert!(max_line(&t) <= 70, "{t}");
        assert!(t.matches("quantity number 0").count() >= 2);
        assert!(t.contains("187046.75"));
    }
}
