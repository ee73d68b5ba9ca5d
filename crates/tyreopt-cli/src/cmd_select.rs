//! `tyreopt select`: rank a tyre catalogue for a mission — feasible first, then by total cost;
//! each constraint's margin; tyres the model cannot evaluate listed last with the reason.

use crate::args::{Format, ScenarioArgs};
use crate::output::{self, usage};
use anyhow::Result;
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;
use tyreopt::study::select::{self, Ranked};
use tyreopt::{Compiled, TyreSpec};

#[derive(Args, Debug)]
pub struct SelectArgs {
    /// Catalogue CSV (header name,size,pressure_kpa,tread_depth_mm,price,declared_rrc_kg_per_t);
    /// default: the embedded illustrative catalogue (data/catalogue.csv).
    #[arg(long)]
    pub catalogue: Option<PathBuf>,
    /// Rank every front × rear pair instead of one tyre on both axles.
    #[arg(long, conflicts_with_all = ["position", "fitment"])]
    pub pairs: bool,
    /// Rank the catalogue at one position (steer, drive or trailer); the other positions keep
    /// the --steer-tyre/--drive-tyre/--trailer-tyre given, else the best same-tyre fitment's.
    #[arg(long, conflicts_with = "fitment")]
    pub position: Option<select::Position>,
    /// Find the best combination per position: coordinate descent over the positions, then the
    /// cross product of the --keep best tyres of each (not the full cross product).
    #[arg(long)]
    pub fitment: bool,
    /// With --fitment: tyres kept per position for the final cross product.
    #[arg(long, default_value_t = 3)]
    pub keep: usize,
    /// Show only the best K.
    #[arg(long)]
    pub top: Option<usize>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Also write a self-contained HTML report, DIR/report.html.
    #[arg(long, value_name = "DIR")]
    pub html: Option<PathBuf>,
    /// Distance driven per year [km], for savings per year in the HTML report.
    #[arg(long)]
    pub annual_km: Option<f64>,
    /// Mission, truck and model flags (`--tyre FILE` ranks that TOML tyre list instead of a catalogue).
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

/// The compiled mission and the catalogue the flags select. The speed trace is compiled with the
/// thesis's Tyre 1 as the reference tyre, so every candidate drives the same trace.
pub fn inputs(
    a: &SelectArgs,
) -> Result<(
    Compiled,
    Vec<TyreSpec>,
    tyreopt::tyre::RrcSetup,
    output::PositionTyres,
)> {
    if a.catalogue.is_some() && a.scenario.tyre.is_some() {
        return Err(usage(
            "give either --catalogue (CSV) or --tyre (TOML), not both",
        ));
    }
    let tyres = match (&a.catalogue, &a.scenario.tyre) {
        (Some(p), _) => {
            let text = tyreopt::formats::load::read_text(p)?;
            select::read_catalogue(&text, &p.display().to_string())?
        }
        (None, Some(_)) => output::inputs(&a.scenario, false)?.tyres,
        (None, None) => select::default_catalogue()?,
    };
    let mut sa = a.scenario.clone();
    sa.tyre = None;
    let inp = output::inputs(&sa, false)?;
    let m = inp
        .missions
        .first()
        .ok_or_else(|| usage("no mission given"))?;
    let src = match (&a.catalogue, &a.scenario.tyre) {
        (Some(p), _) | (None, Some(p)) => p.display().to_string(),
        (None, None) => select::EMBEDDED_CATALOGUE_NAME.to_string(),
    };
    output::check_currencies(&tyres, &src, std::slice::from_ref(m), &a.scenario.mission)?;
    let c = inp.compile(m)?;
    Ok((c, tyres, inp.rrc()?, inp.per_position))
}

/// One output row (JSON/CSV): the ranking, costs and the three constraint margins.
#[derive(Serialize)]
pub struct Row {
    pub rank: usize,
    pub name: String,
    pub front: String,
    pub rear: String,
    /// The semitrailer's tyre (a tractor-semitrailer only).
    pub trailer: Option<String>,
    pub evaluable: bool,
    pub feasible: bool,
    pub total_per_100km: Option<f64>,
    pub fuel_l_per_100km: Option<f64>,
    pub front_wear_mm_per_100km: Option<f64>,
    pub tyre_price: Option<f64>,
    pub startability_margin_pct: Option<f64>,
    pub handling_margin_deg_per_g: Option<f64>,
    pub ride_margin_m_s2: Option<f64>,
    /// The front tyre's size, load index, label RRC [kg/t], label class and RRC model.
    pub size: Option<String>,
    pub load_index: Option<String>,
    pub declared_rrc_kg_per_t: Option<f64>,
    pub rrc_class: Option<String>,
    /// The class band [kg/t] when the label RRC is only a class (its middle is used).
    pub rrc_band_kg_per_t: Option<String>,
    pub rrc_model: Option<String>,
    /// The violated limits and constraints (empty when feasible).
    pub violations: String,
    pub note: Option<String>,
}

fn row(r: &Ranked, tyres: &[TyreSpec]) -> Row {
    let rep = r.report.as_ref();
    let c = rep.map(|x| &x.constraints);
    Row {
        rank: r.rank,
        name: r.name.clone(),
        front: tyres[r.front_index].name.clone(),
        rear: tyres[r.rear_index].name.clone(),
        trailer: r.trailer_index.map(|i| tyres[i].name.clone()),
        evaluable: rep.is_some(),
        feasible: r.feasible(),
        total_per_100km: r.total_per_100km(),
        fuel_l_per_100km: rep.map(|x| x.fuel.l_per_100km),
        front_wear_mm_per_100km: rep.map(|x| x.wear.front_mm_per_100km),
        tyre_price: rep.map(|x| x.subject.tyre_price),
        startability_margin_pct: c.map(|c| c.startability.margin_pct),
        handling_margin_deg_per_g: c.map(|c| c.handling.margin_deg_per_g),
        ride_margin_m_s2: c.map(|c| c.ride.margin_m_s2),
        size: tyres[r.front_index].size.clone(),
        load_index: rep
            .and_then(|x| x.subject.tyre_data.front.load_index.clone())
            .or_else(|| tyres[r.front_index].load_index.clone()),
        declared_rrc_kg_per_t: rep
            .and_then(|x| x.subject.tyre_data.front.declared_rrc_kg_per_t)
            .or(tyres[r.front_index].declared_rrc_kg_per_t),
        rrc_class: rep.and_then(|x| x.subject.tyre_data.front.rrc_class.clone()),
        rrc_band_kg_per_t: rep
            .and_then(|x| x.subject.tyre_data.front.rrc_band_kg_per_t)
            .map(|(lo, hi)| format!("{lo}–{hi}")),
        rrc_model: rep.map(|x| x.rrc.model.to_string()),
        violations: rep.map(|x| x.violations.join("; ")).unwrap_or_default(),
        note: r.not_evaluable.clone(),
    }
}

pub fn run(a: &SelectArgs) -> Result<()> {
    crate::sections::check_annual_km(a.annual_km)?;
    let (c, mut tyres, rrc, pt) = inputs(a)?;
    let n = tyres.len();
    let pinned = pin(&pt, &mut tyres, !a.fitment);
    if a.pairs && (pinned[0].is_some() || pinned[1].is_some()) {
        return Err(usage(
            "--pairs ranks steer × drive pairs: it takes --trailer-tyre but not --steer-tyre or              --drive-tyre (rank one position with --position instead)",
        ));
    }
    let ranked = match (a.position, a.fitment) {
        (Some(p), _) => {
            let base = base_fitment(&c, &rrc, &tyres, &pinned, &pt, p)?;
            // the catalogue's tyres at the position (not the flags' tyres appended to it)
            let mut r = select::rank_position(&c, &rrc, &tyres, base, p)?;
            r.retain(|x| select::index_at(x, p) < n);
            for (i, x) in r.iter_mut().enumerate() {
                x.rank = i + 1;
            }
            r
        }
        (None, true) => select::rank_fitment_pinned(&c, &rrc, &tyres, a.keep, &pinned)?,
        (None, false) => {
            pt.varied(None, "the ranked tyres")?;
            select::rank_pinned(&c, &rrc, &tyres, a.pairs, &pinned)?
        }
    };
    let shown = &ranked[..a.top.unwrap_or(ranked.len()).min(ranked.len())];
    match a.format {
        Format::Json => {
            #[derive(Serialize)]
            struct J<'a> {
                #[serde(flatten)]
                row: Row,
                constraints: Option<&'a tyreopt::report::Constraints>,
            }
            let js: Vec<J> = shown
                .iter()
                .map(|r| J {
                    row: row(r, &tyres),
                    constraints: r.report.as_ref().map(|x| &x.constraints),
                })
                .collect();
            println!("{}", serde_json::to_string_pretty(&js)?);
        }
        Format::Csv => {
            let rows: Vec<Row> = shown.iter().map(|r| row(r, &tyres)).collect();
            print!("{}", output::csv_text(&rows)?);
        }
        Format::Table => print!("{}", table(&c, shown, &tyres)),
    }
    if let Some(dir) = &a.html {
        let p = html_page(&c, shown, &tyres, a.annual_km).write(dir)?;
        eprintln!("select: wrote {}", p.display());
    }
    let bad = ranked.iter().filter(|r| r.report.is_none()).count();
    if bad > 0 {
        eprintln!(
            "select: {bad} of {} fitments not evaluable (listed last with the reason; typically outside the RRC surrogate's validity region, thesis Table 1)",
            ranked.len()
        );
    }
    Ok(())
}

/// The per-position flags' tyres appended to the catalogue, as pinned indices: the ranked
/// tyres go where `evaluate --tyre` would put them ([`output::PositionTyres::free`]); the trailer
/// follows a pinned drive tyre unless it has its own (`tie`; not for `--fitment`, which chooses
/// the trailer's tyre itself).
fn pin(pt: &output::PositionTyres, tyres: &mut Vec<TyreSpec>, tie: bool) -> select::Pinned {
    let mut pinned = select::NO_PINS;
    for p in pt.positions() {
        if let Some(t) = pt.at(p) {
            tyres.push(t.clone());
            pinned[p as usize] = Some(tyres.len() - 1);
        }
    }
    if tie && pt.has_trailer && pinned[2].is_none() {
        pinned[2] = pinned[1];
    }
    pinned
}

/// The fitment `--position` keeps at the other positions: the per-position tyres given, else
/// the best fitment of the catalogue with the ranked tyre where `evaluate --tyre` puts it.
fn base_fitment(
    c: &Compiled,
    rrc: &tyreopt::tyre::RrcSetup,
    tyres: &[TyreSpec],
    pinned: &select::Pinned,
    pt: &output::PositionTyres,
    p: select::Position,
) -> Result<select::FitmentIndex> {
    // the one check of --position against the vehicle and the flags
    pt.varied(Some(p), "the ranked tyres")?;
    let mut free = *pinned;
    free[p as usize] = None;
    if p == select::Position::Drive && pt.at(select::Position::Trailer).is_none() {
        free[2] = None;
    }
    let best = &select::rank_pinned(c, rrc, tyres, false, &free)?[0];
    Ok([
        select::index_at(best, select::Position::Steer),
        select::index_at(best, select::Position::Drive),
        select::index_at(best, select::Position::Trailer),
    ])
}

fn table(c: &Compiled, rs: &[Ranked], tyres: &[TyreSpec]) -> String {
    let cur = &c.mission().economics.currency;
    let f = |x: Option<f64>, d: usize| {
        x.map(|v| crate::term::fixed(v, d))
            .unwrap_or_else(|| "—".into())
    };
    let h = |n: &str, u: &str| (String::new(), n.to_string(), u.to_string());
    let positions: Vec<String> = select::positions(c).iter().map(|p| p.to_string()).collect();
    let mut header = vec![
        h("rank", ""),
        h("fitment", ""),
        h("total", &format!("{cur}/100km")),
        h("fuel", "L/100km"),
    ];
    header.extend(crate::term::position_header(&positions, cur));
    header.extend([
        h("start margin", "% grade"),
        h("handling margin", "deg/g"),
        h("ride margin", "m/s²"),
        h("feasible", ""),
    ]);
    let mut g = crate::term::Grid::new_grouped(header, 2);
    for r in rs {
        let x = row(r, tyres);
        let mut cells = vec![
            x.rank.to_string(),
            x.name.clone(),
            f(x.total_per_100km, 2),
            f(x.fuel_l_per_100km, 2),
        ];
        match &r.report {
            Some(rep) => cells.extend(crate::term::position_cells(rep, &positions)),
            None => {
                let names: Vec<Option<String>> = select::positions(c)
                    .into_iter()
                    .map(|p| Some(tyres[select::index_at(r, p)].name.clone()))
                    .collect();
                cells.extend(crate::term::position_names(&names))
            }
        }
        cells.extend([
            f(x.startability_margin_pct, 1),
            f(x.handling_margin_deg_per_g, 2),
            f(x.ride_margin_m_s2, 3),
            match (x.evaluable, x.feasible) {
                (false, _) => "not evaluable",
                (true, true) => "yes",
                (true, false) => "NO",
            }
            .to_string(),
        ]);
        g.row(cells);
    }
    let t = g.render(crate::term::width());
    let mut out = format!(
        "{} — road {}, payload {:.0} kg {}\n{t}\n",
        c.mission().name,
        c.cycle().name,
        c.mission().payload_kg,
        c.mission().load_type
    );
    for r in rs.iter().filter(|r| r.report.is_none()) {
        out.push_str(&format!(
            "  not evaluable: {}: {}\n",
            r.name,
            r.not_evaluable.as_deref().unwrap_or("")
        ));
    }
    out
}

/// The ranking as an HTML page: table, recommendation, margins of the evaluable fitments.
fn html_page(
    c: &Compiled,
    rs: &[Ranked],
    tyres: &[TyreSpec],
    annual_km: Option<f64>,
) -> crate::html::Page {
    let cur = &c.mission().economics.currency;
    let mut page = crate::html::Page::new(&format!("tyreopt select — {}", c.mission().name));
    page.p(&format!(
        "Road {}, payload {:.0} kg {}. Feasible first, then by total cost.",
        c.cycle().name,
        c.mission().payload_kg,
        c.mission().load_type
    ));
    let header: Vec<String> = vec![
        "rank".into(),
        "tyre (front + rear)".into(),
        format!("total [{cur}/100 km]"),
        "fuel [L/100 km]".into(),
        "front wear [mm/100 km]".into(),
        "front life [km per mm]".into(),
        format!("price [{cur}]"),
        "start margin [%]".into(),
        "handling margin [deg/g]".into(),
        "ride margin [m/s²]".into(),
        "feasible".into(),
    ];
    let f = |x: Option<f64>, d: usize| x.map(|v| crate::term::fixed(v, d)).unwrap_or("—".into());
    let rows: Vec<(Vec<String>, bool)> = rs
        .iter()
        .map(|r| {
            let x = row(r, tyres);
            (
                vec![
                    x.rank.to_string(),
                    x.name.clone(),
                    f(x.total_per_100km, 2),
                    f(x.fuel_l_per_100km, 2),
                    f(x.front_wear_mm_per_100km, 4),
                    x.front_wear_mm_per_100km
                        .map(|w| crate::term::grouped(crate::term::km_per_mm(w)))
                        .unwrap_or("—".into()),
                    f(x.tyre_price, 0),
                    f(x.startability_margin_pct, 1),
                    f(x.handling_margin_deg_per_g, 2),
                    f(x.ride_margin_m_s2, 3),
                    match (x.evaluable, x.feasible) {
                        (false, _) => format!("not evaluable: {}", x.note.unwrap_or_default()),
                        (true, true) => "yes".into(),
                        (true, false) => "NO".into(),
                    },
                ],
                !x.feasible,
            )
        })
        .collect();
    page.h2("Ranking");
    page.table(&header, &rows);
    let reports: Vec<&tyreopt::Report> = rs.iter().filter_map(|r| r.report.as_ref()).collect();
    page.p_class("rec", &crate::html::recommendation(&reports, annual_km));
    if !reports.is_empty() {
        page.h2("Constraint margins");
        crate::html::margin_figures(&mut page, &reports);
        page.h2("Tread life");
        crate::html::wear_figure(&mut page, &reports);
    }
    page
}
