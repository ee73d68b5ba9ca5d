//! Cost of operation: thesis eq 32 and its extensions (docs/MODEL.md §6).
//!
//! ```text
//! Total = Price_fuel · fc + (wear / tread_depth) · Price_tyre · (n_f + n_r)      (eq 32)
//! ```
//!
//! in currency per 100 km, with fc [L/100 km], wear [mm/100 km] and tread depth \[mm\].
//!
//! Two modes ([`CostMode`]):
//! - **`thesis`**: exactly eq 32 — the *front* axle's wear, the front tyre's price and its *new*
//!   tread depth are applied to all n_f + n_r tyres (the thesis used one tyre everywhere and
//!   reported only front wear, thesis 3.3.2 and 4.2). The rear axle's own inputs are ignored;
//!   the front/rear split of the tyre cost is n_f : n_r.
//! - **`peraxle`** (default): each axle's own wear, tyre price and tyre count, over its usable
//!   depth = new − minimum depth (a tyre is replaced or retreaded at the minimum, not at 0 mm).
//!
//! Beyond eq 32: cost per tonne-km (transport productivity) = total / (payload \[t\] · 100 km),
//! `None` for an empty truck (no transport work, so no finite cost per tonne-km); and CO2 from the
//! fuel volume.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_non_negative, check_positive};

pub use crate::mission::economics::{CostMode, DIESEL_CO2_KG_PER_L, Economics};

/// One axle's tyre inputs to the cost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxleTyreCost {
    /// Wear of this axle's tyres [mm/100 km], ≥ 0.
    pub wear_mm_per_100km: f64,
    /// Price of one tyre \[currency\], ≥ 0.
    pub tyre_price: f64,
    /// Number of tyres on the axle (thesis: 2 front, 4 rear).
    pub tyre_count: u32,
    /// New tread depth \[mm\], > 0 (the thesis's "tyre tread depth").
    pub new_tread_depth_mm: f64,
    /// Minimum (legal or retread) depth \[mm\], 0 ≤ min < new. Ignored in thesis mode.
    pub min_tread_depth_mm: f64,
}

impl AxleTyreCost {
    fn validate(&self, prefix: &str, mode: CostMode) -> Result<()> {
        let f = |name: &str| format!("{prefix}.{name}");
        at(
            prefix,
            check_non_negative("wear_mm_per_100km", self.wear_mm_per_100km),
        )?;
        at(prefix, check_non_negative("tyre_price", self.tyre_price))?;
        at(
            prefix,
            check_positive("new_tread_depth_mm", self.new_tread_depth_mm),
        )?;
        if mode == CostMode::PerAxle {
            at(
                prefix,
                check_non_negative("min_tread_depth_mm", self.min_tread_depth_mm),
            )?;
            if self.min_tread_depth_mm >= self.new_tread_depth_mm {
                return Err(Error::invalid(
                    f("min_tread_depth_mm"),
                    format!(
                        "must be below the new tread depth {} mm, got {} mm",
                        self.new_tread_depth_mm, self.min_tread_depth_mm
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The cost of operation per 100 km, by part.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CostBreakdown {
    /// Fuel cost [currency/100 km] = fuel price · fc.
    pub fuel_per_100km: f64,
    /// Tyre wear cost, all tyres [currency/100 km] = front + rear + trailer.
    pub tyre_per_100km: f64,
    /// Tyre wear cost of the front axle's tyres [currency/100 km].
    pub tyre_front_per_100km: f64,
    /// Tyre wear cost of the rear axle's tyres [currency/100 km].
    pub tyre_rear_per_100km: f64,
    /// Tyre wear cost of the semitrailer's tyres [currency/100 km] (0 without one).
    #[serde(default)]
    pub tyre_trailer_per_100km: f64,
    /// Total [currency/100 km] = fuel + tyre (eq 32).
    pub total_per_100km: f64,
    /// Total per tonne-km of payload [currency/(t·km)] = total / (payload_t · 100); `None` when
    /// the payload is 0.
    pub per_tonne_km: Option<f64>,
}

/// Tank-to-wheel CO2 [kg/100 km] = fc [L/100 km] · the economics' CO2 factor [kg/L].
#[inline]
pub fn co2_kg_per_100km(economics: &Economics, fuel_l_per_100km: f64) -> f64 {
    fuel_l_per_100km * economics.co2_kg_per_l
}

/// Fuel part of eq 32 [currency/100 km]: `fuel_price_per_l` [currency/L] · `fuel_l_per_100km`.
#[inline]
pub fn fuel_cost_per_100km(fuel_price_per_l: f64, fuel_l_per_100km: f64) -> f64 {
    fuel_price_per_l * fuel_l_per_100km
}

/// Tyre part of eq 32 [currency/100 km]: (`wear_mm_per_100km` / `depth_mm`) · `tyre_price` ·
/// `tyre_count` — the fraction of a tyre's depth worn per 100 km times the price of the tyres.
#[inline]
pub fn tyre_cost_per_100km(
    wear_mm_per_100km: f64,
    depth_mm: f64,
    tyre_price: f64,
    tyre_count: u32,
) -> f64 {
    wear_mm_per_100km / depth_mm * tyre_price * f64::from(tyre_count)
}

/// The cost breakdown of one evaluation.
///
/// Inputs: `fuel_l_per_100km` [L/100 km] ≥ 0; `front` and `rear` axle tyre inputs; `payload_t`
/// payload \[t\] ≥ 0. The mode and prices come from `economics`. Errors name the field
/// (`economics.*`, `front.*`, `rear.*`, `fuel_l_per_100km`, `payload_t`).
pub fn cost_breakdown(
    economics: &Economics,
    fuel_l_per_100km: f64,
    front: &AxleTyreCost,
    rear: &AxleTyreCost,
    payload_t: f64,
) -> Result<CostBreakdown> {
    economics.validate()?;
    check_non_negative("fuel_l_per_100km", fuel_l_per_100km)?;
    check_non_negative("payload_t", payload_t)?;
    front.validate("front", economics.mode)?;
    if economics.mode == CostMode::PerAxle {
        rear.validate("rear", economics.mode)?;
    }
    Ok(breakdown(
        economics,
        fuel_l_per_100km,
        front,
        rear,
        payload_t,
    ))
}

/// [`cost_breakdown`] on inputs that are valid by construction (a validated mission's economics,
/// validated tyres, non-negative wear): no checks.
pub(crate) fn breakdown(
    economics: &Economics,
    fuel_l_per_100km: f64,
    front: &AxleTyreCost,
    rear: &AxleTyreCost,
    payload_t: f64,
) -> CostBreakdown {
    let (tyre_front, tyre_rear) = match economics.mode {
        CostMode::Thesis => {
            let per_tyre = tyre_cost_per_100km(
                front.wear_mm_per_100km,
                front.new_tread_depth_mm,
                front.tyre_price,
                1,
            );
            (
                per_tyre * f64::from(front.tyre_count),
                per_tyre * f64::from(rear.tyre_count),
            )
        }
        CostMode::PerAxle => {
            let usable = |a: &AxleTyreCost| a.new_tread_depth_mm - a.min_tread_depth_mm;
            (
                tyre_cost_per_100km(
                    front.wear_mm_per_100km,
                    usable(front),
                    front.tyre_price,
                    front.tyre_count,
                ),
                tyre_cost_per_100km(
                    rear.wear_mm_per_100km,
                    usable(rear),
                    rear.tyre_price,
                    rear.tyre_count,
                ),
            )
        }
    };
    let fuel = fuel_cost_per_100km(economics.fuel_price_per_l, fuel_l_per_100km);
    let tyre = tyre_front + tyre_rear;
    let total = fuel + tyre;
    CostBreakdown {
        fuel_per_100km: fuel,
        tyre_per_100km: tyre,
        tyre_front_per_100km: tyre_front,
        tyre_rear_per_100km: tyre_rear,
        tyre_trailer_per_100km: 0.0,
        total_per_100km: total,
        per_tonne_km: (payload_t > 0.0).then(|| total / (payload_t * 100.0)),
    }
}

/// The tyre cost of a further axle group [currency/100 km] (eq 32 over every tyre of the
/// vehicle): in the thesis's mode at the front tyre's per-tyre cost (eq 32 has one tyre model),
/// per axle at the group's own wear, price and usable depth.
fn extra_group_cost(economics: &Economics, front: &AxleTyreCost, group: &AxleTyreCost) -> f64 {
    match economics.mode {
        CostMode::Thesis => {
            tyre_cost_per_100km(
                front.wear_mm_per_100km,
                front.new_tread_depth_mm,
                front.tyre_price,
                1,
            ) * f64::from(group.tyre_count)
        }
        CostMode::PerAxle => tyre_cost_per_100km(
            group.wear_mm_per_100km,
            group.new_tread_depth_mm - group.min_tread_depth_mm,
            group.tyre_price,
            group.tyre_count,
        ),
    }
}

/// Add `t` [currency/100 km] of tyre cost to the totals of `cb`.
fn add_to_totals(cb: &mut CostBreakdown, t: f64, payload_t: f64) {
    cb.tyre_per_100km += t;
    cb.total_per_100km = cb.fuel_per_100km + cb.tyre_per_100km;
    cb.per_tonne_km = (payload_t > 0.0).then(|| cb.total_per_100km / (payload_t * 100.0));
}

/// Add a trailer's tyres to a breakdown ([`extra_group_cost`]).
pub(crate) fn add_trailer(
    cb: &mut CostBreakdown,
    economics: &Economics,
    front: &AxleTyreCost,
    trailer: &AxleTyreCost,
    payload_t: f64,
) {
    let t = extra_group_cost(economics, front, trailer);
    cb.tyre_trailer_per_100km = t;
    add_to_totals(cb, t, payload_t);
}

/// Add one further rear-group axle's tyres (a tag or second drive axle) to the rear position's
/// cost, as [`add_trailer`] does for the semitrailer; returns the axle's tyre cost
/// \[currency/100 km\].
pub(crate) fn add_rear_axle(
    cb: &mut CostBreakdown,
    economics: &Economics,
    front: &AxleTyreCost,
    axle: &AxleTyreCost,
    payload_t: f64,
) -> f64 {
    let t = extra_group_cost(economics, front, axle);
    cb.tyre_rear_per_100km += t;
    add_to_totals(cb, t, payload_t);
    t
}

use crate::error::at;

#[cfg(test)]
mod tests {
    use super::*;

    fn axle(wear: f64, price: f64, count: u32, new: f64, min: f64) -> AxleTyreCost {
        AxleTyreCost {
            wear_mm_per_100km: wear,
            tyre_price: price,
            tyre_count: count,
            new_tread_depth_mm: new,
            min_tread_depth_mm: min,
        }
    }

    #[test]
    fn per_axle_mode_by_hand() {
        // Front 2 × 3000 over 14 mm usable at 0.007 mm/100 km: 0.007/14·3000·2 = 3.0;
        // rear 4 × 2500 over 20 mm at 0.004: 0.004/20·2500·4 = 2.0; fuel 1.5 · 30 = 45.
        let e = Economics {
            fuel_price_per_l: 1.5,
            currency: "EUR".into(),
            ..Economics::default()
        };
        let c = cost_breakdown(
            &e,
            30.0,
            &axle(0.007, 3000.0, 2, 16.0, 2.0),
            &axle(0.004, 2500.0, 4, 23.0, 3.0),
            20.0,
        )
        .unwrap();
        assert!((c.fuel_per_100km - 45.0).abs() < 1e-12);
        assert!((c.tyre_front_per_100km - 3.0).abs() < 1e-12);
        assert!((c.tyre_rear_per_100km - 2.0).abs() < 1e-12);
        assert!((c.total_per_100km - 50.0).abs() < 1e-12);
        assert!((c.per_tonne_km.unwrap() - 0.025).abs() < 1e-15);
        assert!((co2_kg_per_100km(&e, 30.0) - 30.0 * 2.630_25).abs() < 1e-12);
        let empty = cost_breakdown(
            &e,
            30.0,
            &axle(0.007, 3000.0, 2, 16.0, 2.0),
            &axle(0.004, 2500.0, 4, 23.0, 3.0),
            0.0,
        )
        .unwrap();
        assert_eq!(empty.per_tonne_km, None);
    }

    #[test]
    fn thesis_mode_uses_front_for_all_tyres() {
        let e = Economics {
            mode: CostMode::Thesis,
            ..Economics::default()
        };
        // The rear's own wear/price/depth (even nonsense minimum depth) are ignored.
        let c = cost_breakdown(
            &e,
            39.77,
            &axle(0.02427, 2876.0, 2, 15.8, 0.0),
            &axle(9.0, 1.0, 4, 1.0, 5.0),
            11.0,
        )
        .unwrap();
        assert!((c.tyre_rear_per_100km / c.tyre_front_per_100km - 2.0).abs() < 1e-12);
        assert!((c.total_per_100km - (13.6 * 39.77 + 0.02427 / 15.8 * 2876.0 * 6.0)).abs() < 1e-9);
    }

    #[test]
    fn serde_forms() {
        let e: Economics = toml::from_str("mode = \"thesis\"\ncurrency = \"EUR\"").unwrap();
        assert_eq!(e.mode, CostMode::Thesis);
        assert_eq!(e.fuel_price_per_l, 13.60);
        for s in ["peraxle", "per_axle", "per-axle"] {
            let e: Economics = toml::from_str(&format!("mode = \"{s}\"")).unwrap();
            assert_eq!(e.mode, CostMode::PerAxle);
        }
        assert_eq!(
            serde_json::to_string(&CostMode::PerAxle).unwrap(),
            "\"per-axle\""
        );
        assert!(toml::from_str::<Economics>("fuel_price = 1.0").is_err());
    }

    #[test]
    fn bad_inputs_are_invalid() {
        let e = Economics::default();
        let ok = axle(0.01, 3000.0, 2, 16.0, 2.0);
        let field = |r: Result<CostBreakdown>| match r {
            Err(Error::Invalid { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            field(cost_breakdown(&e, f64::NAN, &ok, &ok, 1.0)),
            "fuel_l_per_100km"
        );
        assert_eq!(field(cost_breakdown(&e, 30.0, &ok, &ok, -1.0)), "payload_t");
        assert_eq!(
            field(cost_breakdown(
                &e,
                30.0,
                &axle(-0.01, 3000.0, 2, 16.0, 2.0),
                &ok,
                1.0
            )),
            "front.wear_mm_per_100km"
        );
        assert_eq!(
            field(cost_breakdown(
                &e,
                30.0,
                &ok,
                &axle(0.01, 3000.0, 4, 16.0, 16.0),
                1.0
            )),
            "rear.min_tread_depth_mm"
        );
        let bad = Economics {
            fuel_price_per_l: -1.0,
            ..Economics::default()
        };
        assert_eq!(
            field(cost_breakdown(&bad, 30.0, &ok, &ok, 1.0)),
            "economics.fuel_price_per_l"
        );
        let bad = Economics {
            currency: " ".into(),
            ..Economics::default()
        };
        assert_eq!(
            field(cost_breakdown(&bad, 30.0, &ok, &ok, 1.0)),
            "economics.currency"
        );
    }
}
