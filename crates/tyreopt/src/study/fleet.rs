//! Fleet studies (docs/MODEL.md §8): many missions × one catalogue. For every mission, the best
//! fitment (feasible first, then total cost, as [`super::select`]); and the single tyre that
//! is best for the whole fleet (lowest distance-weighted total cost among the tyres feasible on
//! every mission), with what per-mission choice saves against it.
//!
//! Missions are compiled once each, in parallel; each mission's catalogue is ranked in
//! parallel; results are in mission order and do not depend on the thread count.

use super::select::{self, Ranked};
use crate::error::{Error, Result};
use crate::mission::{Mission, MissionSpec};
use crate::model::compile;
use crate::truck::Truck;
use crate::tyre::{RrcSetup, TyreSpec};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// One mission's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MissionBest {
    /// Mission name.
    pub mission: String,
    /// Road name.
    pub road: String,
    /// Payload \[kg\].
    pub payload_kg: f64,
    /// Weight of the mission in the fleet (e.g. km per year) [-].
    pub weight: f64,
    /// Best fitment's name (`None` when no tyre could be evaluated).
    pub best: Option<String>,
    /// Its total cost [currency/100 km].
    pub best_total_per_100km: Option<f64>,
    /// Whether it meets all three constraints.
    pub best_feasible: bool,
    /// Total cost of the fleet tyre on this mission [currency/100 km].
    pub fleet_tyre_total_per_100km: Option<f64>,
    /// Feasible tyres on this mission / evaluable tyres.
    pub feasible_count: usize,
    /// Evaluable tyres.
    pub evaluable_count: usize,
}

/// The fleet's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FleetResult {
    /// Per mission, in input order.
    pub missions: Vec<MissionBest>,
    /// The one tyre with the lowest weighted total cost among those feasible on every mission.
    pub fleet_tyre: Option<String>,
    /// Its weighted mean total cost [currency/100 km].
    pub fleet_tyre_total_per_100km: Option<f64>,
    /// Weighted mean total cost when every mission runs its own best tyre [currency/100 km].
    pub per_mission_total_per_100km: Option<f64>,
    /// Currency of the costs.
    pub currency: String,
}

/// The checks both fleet studies share: at least one mission and one tyre, one positive weight
/// per mission (`None`: equal), one currency; returns the weights.
fn checked_weights(
    missions: &[Mission],
    weights: Option<&[f64]>,
    tyres: &[TyreSpec],
) -> Result<Vec<f64>> {
    if missions.is_empty() || tyres.is_empty() {
        return Err(Error::invalid(
            "fleet",
            "needs at least one mission and one tyre",
        ));
    }
    let w: Vec<f64> = match weights {
        Some(w) if w.len() == missions.len() => w.to_vec(),
        Some(w) => {
            return Err(Error::invalid(
                "fleet.weights",
                format!("{} weights for {} missions", w.len(), missions.len()),
            ));
        }
        None => vec![1.0; missions.len()],
    };
    for (i, x) in w.iter().enumerate() {
        crate::error::check_positive(&format!("fleet.weights[{i}]"), *x)?;
    }
    // Costs are averaged over missions: they must count in one currency.
    let cur = &missions[0].economics.currency;
    if let Some(m) = missions.iter().find(|m| &m.economics.currency != cur) {
        return Err(Error::invalid(
            "fleet missions' economics.currency",
            format!(
                "mission {:?} counts in {} but {:?} in {cur}: a fleet's costs must share one currency (convert the fuel price and give exchange rates for tyre prices)",
                m.name, m.economics.currency, missions[0].name
            ),
        ));
    }
    Ok(w)
}

/// Rank `tyres` on every mission and find the per-mission and whole-fleet best.
/// `weights[i]` weighs mission `i` (e.g. its share of the fleet's kilometres); `None`: equal.
/// Tyres are validated under `rrc`; every tyre drives the same trace per mission.
pub fn run(
    truck: &Truck,
    missions: &[Mission],
    weights: Option<&[f64]>,
    tyres: &[TyreSpec],
    rrc: &RrcSetup,
) -> Result<FleetResult> {
    run_pinned(truck, missions, weights, tyres, rrc, &select::NO_PINS)
}

/// [`run`] with some positions pinned ([`select::rank_pinned`]): the fleet tyre is chosen for
/// the free positions; `fleet_tyre` is then the fitment's name.
pub fn run_pinned(
    truck: &Truck,
    missions: &[Mission],
    weights: Option<&[f64]>,
    tyres: &[TyreSpec],
    rrc: &RrcSetup,
    pinned: &select::Pinned,
) -> Result<FleetResult> {
    let w = checked_weights(missions, weights, tyres)?;
    let ranked: Vec<Vec<Ranked>> = missions
        .par_iter()
        .map(|m| {
            let c = compile(truck, m)?;
            select::rank_pinned(&c, rrc, tyres, false, pinned)
        })
        .collect::<Result<Vec<_>>>()?;
    // the tyre that varies sits at the first free position
    let free = [
        select::Position::Steer,
        select::Position::Drive,
        select::Position::Trailer,
    ]
    .into_iter()
    .find(|&p| pinned[p as usize].is_none())
    .unwrap_or(select::Position::Steer);
    let row = |mi: usize, ti: usize| ranked[mi].iter().find(|r| select::index_at(r, free) == ti);
    // per tyre (catalogue index) and mission: total cost when feasible
    let cost = |mi: usize, ti: usize| -> Option<f64> {
        row(mi, ti)
            .filter(|r| r.feasible())
            .and_then(|r| r.total_per_100km())
    };
    let wsum: f64 = w.iter().sum();
    let mut fleet: Option<(usize, f64)> = None;
    for ti in (0..tyres.len()).filter(|i| !pinned.contains(&Some(*i))) {
        let mut acc = 0.0;
        let mut ok = true;
        for mi in 0..missions.len() {
            match cost(mi, ti) {
                Some(c) => acc += w[mi] * c,
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if ok && fleet.is_none_or(|(_, b)| acc / wsum < b) {
            fleet = Some((ti, acc / wsum));
        }
    }
    let mut per_mission = 0.0;
    let mut all_best = true;
    let mut out = Vec::with_capacity(missions.len());
    let mut currency = String::new();
    for (mi, m) in missions.iter().enumerate() {
        let best = ranked[mi].first().filter(|r| r.report.is_some());
        if let Some(r) = best.and_then(|b| b.report.as_ref()) {
            currency = r.cost.currency.clone();
        }
        match best.and_then(|b| b.total_per_100km()) {
            Some(t) if best.is_some_and(|b| b.feasible()) => per_mission += w[mi] * t,
            _ => all_best = false,
        }
        out.push(MissionBest {
            mission: m.name.clone(),
            road: best
                .and_then(|b| b.report.as_ref())
                .map(|r| r.subject.road.clone())
                .unwrap_or_else(|| m.road.clone()),
            payload_kg: m.payload_kg,
            weight: w[mi],
            best: best.map(|b| b.name.clone()),
            best_total_per_100km: best.and_then(|b| b.total_per_100km()),
            best_feasible: best.is_some_and(|b| b.feasible()),
            fleet_tyre_total_per_100km: fleet.and_then(|(ti, _)| cost(mi, ti)),
            feasible_count: ranked[mi].iter().filter(|r| r.feasible()).count(),
            evaluable_count: ranked[mi].iter().filter(|r| r.report.is_some()).count(),
        });
    }
    Ok(FleetResult {
        missions: out,
        fleet_tyre: fleet.map(|(ti, _)| {
            if *pinned == select::NO_PINS {
                tyres[ti].name.clone()
            } else {
                row(0, ti).map_or_else(|| tyres[ti].name.clone(), |r| r.name.clone())
            }
        }),
        fleet_tyre_total_per_100km: fleet.map(|(_, c)| c),
        per_mission_total_per_100km: all_best.then_some(per_mission / wsum),
        currency,
    })
}

/// The fleet with a tyre chosen per position: per mission the best fitment
/// ([`select::rank_fitment`]), and one fitment for the whole fleet — coordinate descent over
/// the positions, each position's tyre the one with the lowest weighted total cost among those
/// feasible with the others on every mission (at most 4 rounds), starting from the heaviest
/// mission's best fitment. `fleet_tyre` is then the fitment's name (steer + drive + trailer).
pub fn run_per_position(
    truck: &Truck,
    missions: &[Mission],
    weights: Option<&[f64]>,
    tyres: &[TyreSpec],
    rrc: &RrcSetup,
) -> Result<FleetResult> {
    run_per_position_pinned(truck, missions, weights, tyres, rrc, &select::NO_PINS)
}

/// [`run_per_position`] over the free positions only, the pinned positions keeping their
/// tyres ([`select::rank_fitment_pinned`]).
pub fn run_per_position_pinned(
    truck: &Truck,
    missions: &[Mission],
    weights: Option<&[f64]>,
    tyres: &[TyreSpec],
    rrc: &RrcSetup,
    pinned: &select::Pinned,
) -> Result<FleetResult> {
    let w = checked_weights(missions, weights, tyres)?;
    let compiled: Vec<crate::model::Compiled> = missions
        .par_iter()
        .map(|m| compile(truck, m))
        .collect::<Result<Vec<_>>>()?;
    let best: Vec<Vec<Ranked>> = compiled
        .par_iter()
        .map(|c| select::rank_fitment_pinned(c, rrc, tyres, 3, pinned))
        .collect::<Result<Vec<_>>>()?;
    let pos: Vec<select::Position> = select::positions(&compiled[0])
        .into_iter()
        .filter(|&p| pinned[p as usize].is_none())
        .collect();
    // start from the best fitment of the heaviest mission (the most constrained one)
    let heaviest = (0..missions.len())
        .max_by(|&a, &b| missions[a].payload_kg.total_cmp(&missions[b].payload_kg))
        .unwrap_or(0);
    let b0 = &best[heaviest][0];
    let mut base = [
        b0.front_index,
        b0.rear_index,
        b0.trailer_index.unwrap_or(b0.rear_index),
    ];
    let wsum: f64 = w.iter().sum();
    let mut fleet_ok = false;
    for _round in 0..4 {
        let mut changed = false;
        for &p in &pos {
            let per: Vec<Vec<Ranked>> = compiled
                .par_iter()
                .map(|c| select::rank_position(c, rrc, tyres, base, p))
                .collect::<Result<Vec<_>>>()?;
            let mut pick: Option<(usize, f64)> = None;
            for ti in (0..tyres.len()).filter(|i| !pinned.contains(&Some(*i))) {
                let mut acc = 0.0;
                let ok = per.iter().zip(&w).all(|(rs, wi)| {
                    match rs.iter().find(|r| select::index_at(r, p) == ti) {
                        Some(r) if r.feasible() => {
                            acc += wi * r.total_per_100km().unwrap_or(f64::INFINITY);
                            true
                        }
                        _ => false,
                    }
                });
                if ok && pick.is_none_or(|(_, b)| acc / wsum < b) {
                    pick = Some((ti, acc / wsum));
                }
            }
            if let Some((ti, _)) = pick {
                fleet_ok = true;
                let k = p as usize;
                if ti != base[k] {
                    base[k] = ti;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    let fleet_runs: Vec<Ranked> = compiled
        .par_iter()
        .map(|c| select::evaluate_index(c, rrc, tyres, base))
        .collect();
    let fleet_ok = fleet_ok && fleet_runs.iter().all(|r| r.feasible());
    let mut per_mission = 0.0;
    let mut fleet_cost = 0.0;
    let mut all_best = true;
    let mut currency = String::new();
    let mut out = Vec::with_capacity(missions.len());
    for (mi, m) in missions.iter().enumerate() {
        let b = best[mi].first().filter(|r| r.report.is_some());
        if let Some(r) = b.and_then(|b| b.report.as_ref()) {
            currency = r.cost.currency.clone();
        }
        match b.and_then(|b| b.total_per_100km()) {
            Some(t) if b.is_some_and(|b| b.feasible()) => per_mission += w[mi] * t,
            _ => all_best = false,
        }
        let fr = &fleet_runs[mi];
        fleet_cost += w[mi] * fr.total_per_100km().unwrap_or(0.0);
        out.push(MissionBest {
            mission: m.name.clone(),
            road: b
                .and_then(|b| b.report.as_ref())
                .map(|r| r.subject.road.clone())
                .unwrap_or_else(|| m.road.clone()),
            payload_kg: m.payload_kg,
            weight: w[mi],
            best: b.map(|b| b.name.clone()),
            best_total_per_100km: b.and_then(|b| b.total_per_100km()),
            best_feasible: b.is_some_and(|b| b.feasible()),
            fleet_tyre_total_per_100km: fleet_ok.then(|| fr.total_per_100km()).flatten(),
            feasible_count: best[mi].iter().filter(|r| r.feasible()).count(),
            evaluable_count: best[mi].iter().filter(|r| r.report.is_some()).count(),
        });
    }
    Ok(FleetResult {
        missions: out,
        fleet_tyre: fleet_ok.then(|| fleet_runs[0].name.clone()),
        fleet_tyre_total_per_100km: fleet_ok.then_some(fleet_cost / wsum),
        per_mission_total_per_100km: all_best.then_some(per_mission / wsum),
        currency,
    })
}

/// A demonstration fleet from the embedded roads: LongHaul, RegionalDelivery and UrbanDelivery,
/// each empty, half and fully loaded (liquid), on `base`'s economics and requirements.
pub fn demo_missions(base: &MissionSpec) -> Vec<MissionSpec> {
    let mut v = Vec::new();
    for (road, name) in [
        ("embedded:longhaul", "LongHaul"),
        ("embedded:regional", "RegionalDelivery"),
        ("embedded:urban", "UrbanDelivery"),
    ] {
        for frac in [0.0, 0.5, 1.0] {
            let mut m = base.clone();
            m.road = road.into();
            m.payload_kg = base.payload_kg * frac;
            m.name = format!("{name} {:.0} %", frac * 100.0);
            v.push(m);
        }
    }
    v
}
