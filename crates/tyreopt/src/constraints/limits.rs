//! The hard limits a fitment must respect before any cost matters: each tyre's static load
//! against its load capacity at the set pressure (load index + ETRTO load/inflation relation),
//! each axle load against the truck's technically permitted load, the gross mass against the GVW,
//! the set pressure against the tyre's rated maximum, the mission's top speed against the speed
//! symbol, and the tyre against the axle position's envelope (diameter, width, rim, twin spacing).
//!
//! Like the other constraints it takes plain parameter structs the caller fills; every check
//! reports its value, its limit and the margin `limit − value` in the key's unit.

use serde::{Deserialize, Serialize};

/// One limit check: `value ≤ limit`, with `margin = limit − value` (negative when violated).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// Whether the limit holds.
    pub ok: bool,
    /// The quantity checked (unit in the parent key).
    pub value: f64,
    /// Its limit (same unit).
    pub limit: f64,
    /// `limit − value` (same unit).
    pub margin: f64,
}

impl Check {
    /// `value ≤ limit`.
    pub fn at_most(value: f64, limit: f64) -> Self {
        Check {
            ok: value <= limit,
            value,
            limit,
            margin: limit - value,
        }
    }
}

/// What one axle position's limits need.
#[derive(Debug, Clone, PartialEq)]
pub struct AxleLimitParams<'a> {
    /// Static axle load \[kg\].
    pub axle_load_kg: f64,
    /// Tyres on the axle.
    pub n_tyres: u32,
    /// Twin (dual) fitment.
    pub twin: bool,
    /// Load capacity of one tyre at the set pressure for this fitment \[kg\]; `None`: the tyre is
    /// not rated for twin fitment.
    pub tyre_capacity_kg: Option<f64>,
    /// Technically permitted axle load \[kg\].
    pub permitted_axle_kg: f64,
    /// Set pressure \[kPa\].
    pub pressure_kpa: f64,
    /// Rated maximum pressure \[kPa\].
    pub max_pressure_kpa: f64,
    /// Outer diameter \[mm\].
    pub diameter_mm: f64,
    /// Section width \[mm\].
    pub width_mm: f64,
    /// Rim diameter \[inch\].
    pub rim_in: f64,
    /// Largest outer diameter the position allows \[mm\].
    pub max_diameter_mm: f64,
    /// Largest section width the position allows \[mm\] (already reduced for twin spacing).
    pub max_width_mm: f64,
    /// Rim diameters the position takes \[inch\].
    pub rims_in: &'a [f64],
    /// The tyre's speed-symbol speed \[km/h\], if known.
    pub speed_rating_kmh: Option<f64>,
}

/// One axle position's checks.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct AxleLimits {
    /// Static load per tyre against its capacity at the set pressure \[kg\] (limit 0 when the
    /// tyre is not rated for twin fitment).
    pub tyre_load_kg: Check,
    /// Axle load against the technically permitted load \[kg\].
    pub axle_load_kg: Check,
    /// Set pressure against the rated maximum \[kPa\].
    pub pressure_kpa: Check,
    /// Outer diameter against the envelope \[mm\].
    pub diameter_mm: Check,
    /// Section width against the envelope (twin spacing included) \[mm\].
    pub width_mm: Check,
    /// The rim diameter is one the position takes.
    pub rim_ok: bool,
    /// The mission's top speed against the speed symbol \[km/h\] (`null`: no speed symbol known).
    pub speed_kmh: Option<Check>,
    /// All of the above hold.
    pub ok: bool,
}

/// All limits of a fitment.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct LimitsResult {
    /// Steer axle.
    pub front: AxleLimits,
    /// Drive axle.
    pub rear: AxleLimits,
    /// A semitrailer's axle group (absent without one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trailer: Option<AxleLimits>,
    /// The rear group's further axles (tag, second drive axle), in `truck.rear_axles` order
    /// (empty for a 4x2).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rear_axles: Vec<AxleLimits>,
    /// Gross mass against the GVW \[kg\].
    pub gross_mass_kg: Check,
    /// Every limit holds.
    pub ok: bool,
}

/// Check one axle position against its limits at the mission's top speed \[km/h\].
pub fn axle_limits(p: &AxleLimitParams<'_>, top_speed_kmh: f64) -> AxleLimits {
    let per_tyre = p.axle_load_kg / f64::from(p.n_tyres.max(1));
    let tyre_load_kg = Check::at_most(per_tyre, p.tyre_capacity_kg.unwrap_or(0.0));
    let axle_load_kg = Check::at_most(p.axle_load_kg, p.permitted_axle_kg);
    let pressure_kpa = Check::at_most(p.pressure_kpa, p.max_pressure_kpa);
    let diameter_mm = Check::at_most(p.diameter_mm, p.max_diameter_mm);
    let width_mm = Check::at_most(p.width_mm, p.max_width_mm);
    let rim_ok = p.rims_in.iter().any(|r| (r - p.rim_in).abs() < 1e-6);
    let speed_kmh = p.speed_rating_kmh.map(|v| Check::at_most(top_speed_kmh, v));
    let ok = tyre_load_kg.ok
        && axle_load_kg.ok
        && pressure_kpa.ok
        && diameter_mm.ok
        && width_mm.ok
        && rim_ok
        && speed_kmh.is_none_or(|c| c.ok);
    AxleLimits {
        tyre_load_kg,
        axle_load_kg,
        pressure_kpa,
        diameter_mm,
        width_mm,
        rim_ok,
        speed_kmh,
        ok,
    }
}

/// Check both axle positions and the gross mass \[kg\] against the GVW \[kg\].
pub fn limits(
    front: &AxleLimitParams<'_>,
    rear: &AxleLimitParams<'_>,
    gross_mass_kg: f64,
    gvw_kg: f64,
    top_speed_kmh: f64,
) -> LimitsResult {
    let front = axle_limits(front, top_speed_kmh);
    let rear = axle_limits(rear, top_speed_kmh);
    let gross = Check::at_most(gross_mass_kg, gvw_kg);
    LimitsResult {
        ok: front.ok && rear.ok && gross.ok,
        front,
        rear,
        trailer: None,
        rear_axles: Vec::new(),
        gross_mass_kg: gross,
    }
}

/// [`limits`] with a semitrailer's axle group checked as well.
pub fn limits_with_trailer(
    front: &AxleLimitParams<'_>,
    rear: &AxleLimitParams<'_>,
    trailer: &AxleLimitParams<'_>,
    gross_mass_kg: f64,
    gvw_kg: f64,
    top_speed_kmh: f64,
) -> LimitsResult {
    let mut r = limits(front, rear, gross_mass_kg, gvw_kg, top_speed_kmh);
    let t = axle_limits(trailer, top_speed_kmh);
    r.ok = r.ok && t.ok;
    r.trailer = Some(t);
    r
}

impl LimitsResult {
    /// Add the rear group's further axles, checked at the mission's top speed \[km/h\].
    pub fn with_rear_axles(mut self, axles: &[AxleLimitParams<'_>], top_speed_kmh: f64) -> Self {
        self.rear_axles = axles
            .iter()
            .map(|a| axle_limits(a, top_speed_kmh))
            .collect();
        self.ok = self.ok && self.rear_axles.iter().all(|a| a.ok);
        self
    }
}

impl AxleLimits {
    /// The violated limits as short phrases for `axle` (`front`/`rear`), e.g.
    /// `rear tyre load 3412 kg > capacity 3047 kg`. Empty when all hold.
    pub fn violations(&self, axle: &str, out: &mut Vec<String>) {
        let c = &self.tyre_load_kg;
        if !c.ok {
            if c.limit == 0.0 {
                out.push(format!("{axle} tyre not rated for twin fitment"));
            } else {
                out.push(format!(
                    "{axle} tyre load {:.0} kg > capacity {:.0} kg at the set pressure",
                    c.value, c.limit
                ));
            }
        }
        let c = &self.axle_load_kg;
        if !c.ok {
            out.push(format!(
                "{axle} axle load {:.0} kg > permitted {:.0} kg",
                c.value, c.limit
            ));
        }
        let c = &self.pressure_kpa;
        if !c.ok {
            out.push(format!(
                "{axle} pressure {:.0} kPa > rated maximum {:.0} kPa",
                c.value, c.limit
            ));
        }
        let c = &self.diameter_mm;
        if !c.ok {
            out.push(format!(
                "{axle} tyre diameter {:.0} mm > envelope {:.0} mm",
                c.value, c.limit
            ));
        }
        let c = &self.width_mm;
        if !c.ok {
            out.push(format!(
                "{axle} tyre width {:.0} mm > envelope {:.0} mm",
                c.value, c.limit
            ));
        }
        if !self.rim_ok {
            out.push(format!("{axle} rim diameter not one the axle takes"));
        }
        if let Some(c) = self.speed_kmh.filter(|c| !c.ok) {
            out.push(format!(
                "{axle} top speed {:.0} km/h > speed symbol's {:.0} km/h",
                c.value, c.limit
            ));
        }
    }
}

impl LimitsResult {
    /// The violated limits as short phrases (empty when all hold).
    pub fn violations(&self) -> Vec<String> {
        let mut v = Vec::new();
        self.front.violations("front", &mut v);
        self.rear.violations("rear", &mut v);
        for (i, a) in self.rear_axles.iter().enumerate() {
            a.violations(&format!("rear axle {}", i + 2), &mut v);
        }
        if let Some(t) = &self.trailer {
            t.violations("trailer", &mut v);
        }
        let c = &self.gross_mass_kg;
        if !c.ok {
            v.push(format!(
                "gross mass {:.0} kg > GVW {:.0} kg",
                c.value, c.limit
            ));
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axle(load: f64, cap: Option<f64>) -> AxleLimitParams<'static> {
        AxleLimitParams {
            axle_load_kg: load,
            n_tyres: 4,
            twin: true,
            tyre_capacity_kg: cap,
            permitted_axle_kg: 11_500.0,
            pressure_kpa: 800.0,
            max_pressure_kpa: 900.0,
            diameter_mm: 1012.5,
            width_mm: 315.0,
            rim_in: 22.5,
            max_diameter_mm: 1100.0,
            max_width_mm: 315.07,
            rims_in: &[22.5],
            speed_rating_kmh: Some(120.0),
        }
    }

    #[test]
    fn overload_and_margins() {
        // 13.6 t on a twin axle of 315/70 R22.5 154/150 at 800 kPa: 3400 kg per tyre against
        // 3350·(800/900)^0.8 = 3047 kg, and 13.6 t > 11.5 t.
        let cap = crate::tyre::rating::capacity_at_pressure_kg(3350.0, 800.0, 900.0);
        let a = axle_limits(&axle(13_600.0, Some(cap)), 88.0);
        assert!(!a.ok && !a.tyre_load_kg.ok && !a.axle_load_kg.ok);
        assert!((a.tyre_load_kg.value - 3400.0).abs() < 1e-9);
        assert!((a.tyre_load_kg.margin - (cap - 3400.0)).abs() < 1e-9);
        let mut v = Vec::new();
        a.violations("rear", &mut v);
        assert_eq!(v.len(), 2, "{v:?}");
        assert!(v[0].contains("rear tyre load 3400 kg"), "{v:?}");
        let ok = axle_limits(&axle(11_000.0, Some(cap)), 88.0);
        assert!(ok.ok, "{ok:?}");
        // Not rated for twin fitment.
        let w = axle_limits(&axle(11_000.0, None), 88.0);
        assert!(!w.ok && w.tyre_load_kg.limit == 0.0);
        // Top speed above the speed symbol.
        let s = axle_limits(&axle(11_000.0, Some(cap)), 125.0);
        assert!(!s.ok && !s.speed_kmh.unwrap().ok);
    }

    #[test]
    fn gross_mass() {
        let cap = Some(4000.0);
        let r = limits(
            &axle(7000.0, cap),
            &axle(11_000.0, cap),
            21_000.0,
            18_000.0,
            80.0,
        );
        assert!(!r.ok && !r.gross_mass_kg.ok);
        assert_eq!(
            r.violations(),
            vec!["gross mass 21000 kg > GVW 18000 kg".to_string()]
        );
    }
}
