//! Self-contained HTML reports: one file, inline CSS and inline SVG figures, no script, no
//! external resource (no fonts, images or styles fetched), so it opens offline and prints.
//!
//! Every figure is an `<svg>` inside `<figure class="fig">`; the browser test
//! (`.ci/browser-test.sh`) checks that each one renders non-blank pixels.

use crate::term::{fixed, grouped, km_per_mm};
use anyhow::Result;
use std::fmt::Write as _;
use std::path::Path;
use tyreopt::Report;

/// Escape text for HTML element content and attribute values.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c => o.push(c),
        }
    }
    o
}

const CSS: &str = "body{font-family:sans-serif;margin:1.5em auto;max-width:1200px;padding:0 1em;\
color:#222;line-height:1.4}h1{font-size:1.6em}h2{font-size:1.25em;margin-top:1.8em;\
border-bottom:1px solid #ccc}table{border-collapse:collapse;margin:.6em 0;font-size:.92em}\
th,td{border:1px solid #bbb;padding:.25em .5em}td.n,td:nth-child(2){white-space:nowrap}th{background:#f0f0f0}td.n{text-align:right;\
font-variant-numeric:tabular-nums}tr.bad td{background:#fde8e8}.fig{margin:1em 0}\
.fig svg{max-width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:.9em;color:#555}\
.rec{background:#eef7ee;border:1px solid #9c9;padding:.6em 1em}.note{color:#555;font-size:.9em}";

/// An HTML page under construction.
#[derive(Debug, Default)]
pub struct Page {
    title: String,
    body: String,
}

impl Page {
    /// A page with this title (also the first heading).
    pub fn new(title: &str) -> Page {
        Page {
            title: title.to_string(),
            body: String::new(),
        }
    }

    /// A section heading.
    pub fn h2(&mut self, text: &str) {
        let _ = writeln!(self.body, "<h2>{}</h2>", esc(text));
    }

    /// A paragraph of plain text.
    pub fn p(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p>{}</p>", esc(text));
    }

    /// A paragraph in a CSS class (`rec`, `note`).
    pub fn p_class(&mut self, class: &str, text: &str) {
        let _ = writeln!(self.body, "<p class=\"{}\">{}</p>", esc(class), esc(text));
    }

    /// A figure: an inline SVG document and its caption.
    pub fn figure(&mut self, svg: &str, caption: &str) {
        // Inline SVG needs no XML prolog.
        let svg = match svg.find("<svg") {
            Some(i) => &svg[i..],
            None => svg,
        };
        let _ = writeln!(
            self.body,
            "<figure class=\"fig\">\n{svg}\n<figcaption>{}</figcaption></figure>",
            esc(caption)
        );
    }

    /// A table; cells that look numeric are right-aligned; rows flagged `bad` are tinted.
    pub fn table(&mut self, header: &[String], rows: &[(Vec<String>, bool)]) {
        self.table_grouped(&[], header, rows);
    }

    /// A table whose columns are grouped under a first header row: `groups` gives each group's
    /// title and width in columns (empty: no group row; the widths must cover `header`).
    pub fn table_grouped(
        &mut self,
        groups: &[(String, usize)],
        header: &[String],
        rows: &[(Vec<String>, bool)],
    ) {
        let mut t = String::from("<table>\n");
        if !groups.is_empty() {
            t.push_str("<tr>");
            for (g, n) in groups {
                let _ = write!(t, "<th colspan=\"{n}\">{}</th>", esc(g));
            }
            t.push_str("</tr>\n");
        }
        t.push_str("<tr>");
        for h in header {
            let _ = write!(t, "<th>{}</th>", esc(h));
        }
        t.push_str("</tr>\n");
        for (r, bad) in rows {
            t.push_str(if *bad { "<tr class=\"bad\">" } else { "<tr>" });
            for c in r {
                let num = c
                    .trim_start_matches(['-', '+'])
                    .starts_with(|ch: char| ch.is_ascii_digit());
                let _ = write!(
                    t,
                    "<td{}>{}</td>",
                    if num { " class=\"n\"" } else { "" },
                    esc(c)
                );
            }
            t.push_str("</tr>\n");
        }
        t.push_str("</table>\n");
        self.body.push_str(&t);
    }

    /// The complete document.
    pub fn finish(&self) -> String {
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{t}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<h1>{t}</h1>\n{b}\
             <p class=\"note\">Written by tyreopt {v}. Self-contained: no scripts, no external \
             resources.</p>\n</body>\n</html>\n",
            t = esc(&self.title),
            b = self.body,
            v = env!("CARGO_PKG_VERSION"),
        )
    }

    /// Write `DIR/report.html` atomically (the folder is created if missing); returns its path.
    pub fn write(&self, dir: &Path) -> Result<std::path::PathBuf> {
        std::fs::create_dir_all(dir).map_err(|e| tyreopt::Error::Io {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
        let path = dir.join("report.html");
        crate::output::write_atomic(&path, self.finish().as_bytes())?;
        Ok(path)
    }
}

/// One bar of a bar chart.
#[derive(Debug, Clone)]
pub struct Bar {
    /// Label left of the bar.
    pub label: String,
    /// Value (may be negative).
    pub value: f64,
    /// Text right of the bar (value with unit).
    pub text: String,
    /// Drawn red (e.g. a violated constraint).
    pub bad: bool,
}

/// A horizontal bar chart as an SVG document: bars from a zero line, negative bars to its left.
pub fn bar_chart(title: &str, bars: &[Bar]) -> String {
    let (w, label_w, text_w, row_h, top) = (760.0, 230.0, 150.0, 26.0, 34.0);
    let h = top + row_h * bars.len().max(1) as f64 + 14.0;
    let lo = bars.iter().map(|b| b.value).fold(0.0f64, f64::min);
    let hi = bars.iter().map(|b| b.value).fold(0.0f64, f64::max);
    let span = if hi - lo > 0.0 { hi - lo } else { 1.0 };
    let plot_w = w - label_w - text_w;
    let x = |v: f64| label_w + (v - lo) / span * plot_w;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"13\">\n\
         <rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"#fff\"/>\n\
         <text x=\"{}\" y=\"20\" text-anchor=\"middle\" font-size=\"15\">{}</text>\n",
        w / 2.0,
        esc(title)
    );
    for (i, b) in bars.iter().enumerate() {
        let y = top + row_h * i as f64;
        let (x0, x1) = if b.value >= 0.0 {
            (x(0.0), x(b.value))
        } else {
            (x(b.value), x(0.0))
        };
        let colour = if b.bad { "#d62728" } else { "#1f77b4" };
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>\
             <rect x=\"{x0:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{colour}\"/>\
             <text x=\"{:.1}\" y=\"{}\">{}</text>",
            label_w - 8.0,
            y + 17.0,
            esc(&b.label),
            y + 4.0,
            (x1 - x0).max(1.0),
            row_h - 8.0,
            x(hi) + 6.0,
            y + 17.0,
            esc(&b.text)
        );
    }
    let _ = writeln!(
        s,
        "<line x1=\"{z:.1}\" y1=\"{}\" x2=\"{z:.1}\" y2=\"{}\" stroke=\"#000\"/>\n</svg>",
        top - 4.0,
        h - 10.0,
        z = x(0.0)
    );
    s
}

/// The recommendation among `rs` (one mission's reports, ranked): the cheapest feasible tyre and
/// its saving against each other tyre per 100 km and, with `annual_km`, per year.
pub fn recommendation(rs: &[&Report], annual_km: Option<f64>) -> String {
    let Some(best) = rs.iter().find(|r| r.feasible) else {
        return "No tyre meets all three constraints on this mission.".into();
    };
    let cur = &best.cost.currency;
    let mut text = format!(
        "Recommended: {} at {} {cur}/100 km (fuel {} L/100 km, front tyre {} km per mm).",
        best.subject.tyre,
        fixed(best.cost.total_per_100km, 2),
        fixed(best.fuel.l_per_100km, 2),
        grouped(km_per_mm(best.wear.front_mm_per_100km))
    );
    for r in rs.iter().filter(|r| r.subject.tyre != best.subject.tyre) {
        let d = r.cost.total_per_100km - best.cost.total_per_100km;
        let _ = write!(
            text,
            " Saves {} {cur}/100 km against {}",
            fixed(d, 2),
            r.subject.tyre
        );
        if let Some(km) = annual_km {
            let _ = write!(
                text,
                " ({} {cur} per year at {} km/year)",
                grouped(d * km / 100.0),
                grouped(km)
            );
        }
        text.push('.');
    }
    if annual_km.is_none() {
        text.push_str(" (Give --annual-km for savings per year.)");
    }
    text
}

/// The axle groups of a vehicle, in the order its reports list them: (position, unit) —
/// `steer`/`drive`/`trailer` and `rigid`/`tractor`/`semitrailer`.
fn axle_groups(r: &Report) -> Vec<(String, String)> {
    r.axles
        .iter()
        .map(|a| (a.position.clone(), a.unit.clone()))
        .collect()
}

/// A column group's title: the position, with its unit when the vehicle has several units.
fn group_title(position: &str, unit: &str, units: usize) -> String {
    if units > 1 {
        format!("{position} ({unit})")
    } else {
        position.to_string()
    }
}

/// The ranked comparison of one mission's reports as a table: totals, then one column group
/// per axle position (its tyre, RRC, tread life and wear cost; the tread life per millimetre
/// is in [`wear_figure`]), then the constraints.
pub fn ranking_table(page: &mut Page, rs: &[&Report]) {
    let Some(r0) = rs.first() else { return };
    let cur = &r0.cost.currency;
    let groups = axle_groups(r0);
    let units = {
        let mut u: Vec<&str> = groups.iter().map(|(_, u)| u.as_str()).collect();
        u.dedup();
        u.len()
    };
    let mut header: Vec<String> = vec![
        "rank".into(),
        "tyres".into(),
        format!("total [{cur}/100 km]"),
        format!("fuel cost [{cur}/100 km]"),
        format!("wear cost [{cur}/100 km]"),
        "fuel [L/100 km]".into(),
    ];
    let mut col_groups = vec![(String::new(), header.len())];
    for (pos, unit) in &groups {
        header.extend([
            "tyre".into(),
            "RRC [kg/t]".into(),
            "life [km]".into(),
            format!("wear cost [{cur}/100 km]"),
        ]);
        col_groups.push((group_title(pos, unit, units), 4));
    }
    header.extend([
        "start grade [%]".into(),
        "understeer [deg/g]".into(),
        "ride a_w [m/s²]".into(),
        "feasible".into(),
    ]);
    col_groups.push(("constraints".into(), 4));
    let rows: Vec<(Vec<String>, bool)> = rs
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let mut row = vec![
                (i + 1).to_string(),
                r.subject.tyre.clone(),
                fixed(r.cost.total_per_100km, 2),
                fixed(r.cost.fuel_per_100km, 2),
                fixed(r.cost.tyre_per_100km, 2),
                fixed(r.fuel.l_per_100km, 2),
            ];
            for (pos, unit) in &groups {
                match r
                    .axles
                    .iter()
                    .find(|a| &a.position == pos && &a.unit == unit)
                {
                    Some(a) => row.extend([
                        a.tyre.clone(),
                        fixed(a.rrc_mean * 1000.0, 2),
                        grouped(a.life_km),
                        fixed(a.tyre_cost_per_100km, 2),
                    ]),
                    None => row.extend(std::iter::repeat_n("–".to_string(), 4)),
                }
            }
            row.extend([
                fixed(r.constraints.startability.max_grade_pct, 1),
                fixed(r.constraints.handling.k_us_deg_per_g, 2),
                fixed(r.constraints.ride.aw_rms_m_s2, 3),
                (if r.feasible { "yes" } else { "NO" }).into(),
            ]);
            (row, !r.feasible)
        })
        .collect();
    page.table_grouped(&col_groups, &header, &rows);
}

/// Constraint margins of each report as three bar charts (one per constraint, one bar per tyre).
pub fn margin_figures(page: &mut Page, rs: &[&Report]) {
    let mk = |f: &dyn Fn(&Report) -> (f64, bool), unit: &str| -> Vec<Bar> {
        rs.iter()
            .map(|r| {
                let (v, ok) = f(r);
                Bar {
                    label: r.subject.tyre.clone(),
                    value: v,
                    text: format!("{} {unit}", crate::term::sig(v, 3, 1.0)),
                    bad: !ok,
                }
            })
            .collect()
    };
    let charts = [
        (
            "Startability margin: max start grade − required [% grade]",
            mk(
                &|r| {
                    let s = &r.constraints.startability;
                    (s.margin_pct, s.ok)
                },
                "%",
            ),
        ),
        (
            "Handling margin: distance to the nearest understeer bound [deg/g]",
            mk(
                &|r| {
                    let h = &r.constraints.handling;
                    (h.margin_deg_per_g, h.ok)
                },
                "deg/g",
            ),
        ),
        (
            "Ride margin: limit − seat a_w [m/s²]",
            mk(
                &|r| {
                    let d = &r.constraints.ride;
                    (d.margin_m_s2, d.ok)
                },
                "m/s²",
            ),
        ),
    ];
    for (title, bars) in charts {
        page.figure(
            &bar_chart(title, &bars),
            "Positive: the constraint is met with this much to spare; red: violated.",
        );
    }
}

/// The energy bookkeeping of one report as a bar chart \[kWh\].
pub fn energy_figure(page: &mut Page, r: &Report) {
    let e = &r.energy_kwh;
    let terms = [
        ("rolling resistance, steer", e.roll_steer),
        ("rolling resistance, drive", e.roll_drive),
        ("rolling resistance, trailer", e.roll_trailer),
        ("air drag", e.air),
        ("grade (net potential)", e.grade),
        ("inertia (net kinetic)", e.inertia),
        ("service brakes", e.brake),
        ("engine drag (motored)", e.engine_drag),
        ("retarder drag", e.retarder),
        ("driveline losses", e.driveline_loss),
        ("  of which drive-tyre slip", e.tyre_slip),
        ("auxiliaries", e.aux),
        ("= positive engine work", e.engine_positive),
    ];
    let scale = e.engine_positive.abs().max(1.0);
    let bars: Vec<Bar> = terms
        .iter()
        .map(|&(l, v)| {
            let v = if v.abs() < 1e-9 * scale { 0.0 } else { v };
            Bar {
                label: l.into(),
                value: v,
                text: format!("{} kWh ({} %)", fixed(v, 2), fixed(100.0 * v / scale, 1)),
                bad: false,
            }
        })
        .collect();
    page.figure(
        &bar_chart(
            &format!(
                "Energy over the mission, {} on {} [kWh]",
                r.subject.tyre, r.subject.mission
            ),
            &bars,
        ),
        "The demand and loss terms sum to the positive engine work; shares in % of it.",
    );
}

/// Wear per axle group of each report as a bar chart [km per mm of tread].
pub fn wear_figure(page: &mut Page, rs: &[&Report]) {
    let mut bars = Vec::new();
    for r in rs {
        for a in &r.axles {
            let k = km_per_mm(a.wear_mm_per_100km);
            bars.push(Bar {
                label: format!("{} {}", r.subject.tyre, a.position),
                value: k,
                text: format!("{} km/mm", grouped(k)),
                bad: false,
            });
        }
    }
    page.figure(
        &bar_chart("Tread life per millimetre [km per mm]", &bars),
        "Kilometres driven per millimetre of tread worn (100 / wear rate in mm/100 km).",
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_and_is_self_contained() {
        assert_eq!(
            esc("<a href=\"x\">&'"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;"
        );
        let mut p = Page::new("T <1>");
        p.figure(
            &bar_chart(
                "b",
                &[Bar {
                    label: "x".into(),
                    value: -1.0,
                    text: "-1".into(),
                    bad: true,
                }],
            ),
            "c",
        );
        let html = p.finish();
        assert!(html.contains("<title>T &lt;1&gt;</title>"));
        assert!(html.contains("<figure class=\"fig\">\n<svg"));
        for bad in ["<script", "http://", "https://", "<link", "@import", "url("] {
            let hits: Vec<_> = html.match_indices(bad).collect();
            // The SVG namespace URI is an identifier, not a request.
            let ok = hits
                .iter()
                .all(|(i, _)| html[*i..].starts_with("http://www.w3.org/2000/svg"));
            assert!(ok, "{bad} in page");
        }
    }
}
