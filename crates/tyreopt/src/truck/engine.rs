//! The engine: fuel map on a regular grid, full-load and motoring (drag) curves.
//!
//! The fuel map arrives as scattered points organised in speed lines (VECTO `.vmap` files list,
//! for each engine speed, fuel at a set of torques; the thesis's mg/stroke map is converted to g/h
//! by eq 24 before it reaches this module). [`Engine::new`] interpolates each speed line linearly
//! in torque, then linearly between speed lines, and resamples that onto a regular
//! [`GRID_N_SPEED`] × [`GRID_N_TORQUE`] grid once, so that a lookup in the per-step loop is O(1)
//! bilinear. (VECTO itself interpolates linearly inside a Delaunay triangulation; for maps that
//! are laid out on speed lines the two agree at the map points and differ slightly between them.)

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Grid resolution of the resampled fuel map along engine speed.
pub const GRID_N_SPEED: usize = 64;
/// Grid resolution of the resampled fuel map along torque.
pub const GRID_N_TORQUE: usize = 96;

/// A piecewise-linear curve y(x) on strictly increasing x, clamped at the ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    /// Abscissae, strictly increasing.
    pub x: Vec<f64>,
    /// Ordinates, same length as `x`.
    pub y: Vec<f64>,
}

impl Curve {
    /// Build a curve; `x` must be strictly increasing and the lengths equal (>= 1 point).
    pub fn new(field: &str, x: Vec<f64>, y: Vec<f64>) -> Result<Self> {
        if x.is_empty() || x.len() != y.len() {
            return Err(Error::invalid(
                field,
                format!(
                    "needs at least one point and equal lengths (got {} x, {} y)",
                    x.len(),
                    y.len()
                ),
            ));
        }
        for i in 0..x.len() {
            if !x[i].is_finite() || !y[i].is_finite() {
                return Err(Error::invalid(
                    field,
                    format!("point {} is not finite", i + 1),
                ));
            }
            if i > 0 && x[i] <= x[i - 1] {
                return Err(Error::invalid(
                    field,
                    format!(
                        "x must be strictly increasing: point {} ({}) after {}",
                        i + 1,
                        x[i],
                        x[i - 1]
                    ),
                ));
            }
        }
        Ok(Curve { x, y })
    }

    /// Linear interpolation, clamped to the end values outside the range.
    #[inline]
    pub fn at(&self, x: f64) -> f64 {
        let n = self.x.len();
        if x <= self.x[0] {
            return self.y[0];
        }
        if x >= self.x[n - 1] {
            return self.y[n - 1];
        }
        // partition_point: first index with x[i] > x
        let j = self.x.partition_point(|&xi| xi <= x);
        let (x0, x1) = (self.x[j - 1], self.x[j]);
        let t = (x - x0) / (x1 - x0);
        self.y[j - 1] + t * (self.y[j] - self.y[j - 1])
    }

    /// Linear interpolation with linear extrapolation from the end segments.
    pub fn at_extrapolated(&self, x: f64) -> f64 {
        let n = self.x.len();
        if n == 1 {
            return self.y[0];
        }
        let j = self.x.partition_point(|&xi| xi <= x).clamp(1, n - 1);
        let (x0, x1) = (self.x[j - 1], self.x[j]);
        let t = (x - x0) / (x1 - x0);
        self.y[j - 1] + t * (self.y[j] - self.y[j - 1])
    }
}

/// A regular 2-D grid with bilinear lookup (clamped at the edges).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid2 {
    x0: f64,
    dx_inv: f64,
    nx: usize,
    y0: f64,
    dy_inv: f64,
    ny: usize,
    /// Row-major values, `v[ix * ny + iy]`.
    v: Vec<f64>,
}

impl Grid2 {
    /// Sample `f(x, y)` on `nx × ny` points spanning `[x_lo, x_hi] × [y_lo, y_hi]`.
    pub fn sample(
        x_lo: f64,
        x_hi: f64,
        nx: usize,
        y_lo: f64,
        y_hi: f64,
        ny: usize,
        f: impl Fn(f64, f64) -> f64,
    ) -> Self {
        let dx = (x_hi - x_lo) / (nx - 1) as f64;
        let dy = (y_hi - y_lo) / (ny - 1) as f64;
        let mut v = Vec::with_capacity(nx * ny);
        for ix in 0..nx {
            for iy in 0..ny {
                v.push(f(x_lo + ix as f64 * dx, y_lo + iy as f64 * dy));
            }
        }
        Grid2 {
            x0: x_lo,
            dx_inv: 1.0 / dx,
            nx,
            y0: y_lo,
            dy_inv: 1.0 / dy,
            ny,
            v,
        }
    }

    /// Bilinear interpolation; inputs outside the grid are clamped to its edge.
    #[inline]
    pub fn at(&self, x: f64, y: f64) -> f64 {
        let fx = ((x - self.x0) * self.dx_inv).clamp(0.0, (self.nx - 1) as f64);
        let fy = ((y - self.y0) * self.dy_inv).clamp(0.0, (self.ny - 1) as f64);
        let ix = (fx as usize).min(self.nx - 2);
        let iy = (fy as usize).min(self.ny - 2);
        let tx = fx - ix as f64;
        let ty = fy - iy as f64;
        let r0 = ix * self.ny + iy;
        let r1 = r0 + self.ny;
        let a = self.v[r0] + ty * (self.v[r0 + 1] - self.v[r0]);
        let b = self.v[r1] + ty * (self.v[r1 + 1] - self.v[r1]);
        a + tx * (b - a)
    }
}

/// Raw engine data as read from files (VECTO `.vmap`/`.vfld`, or our CSVs), before validation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EngineData {
    /// Fuel-map engine speeds \[rpm\] (scattered, organised in speed lines).
    pub map_speed_rpm: Vec<f64>,
    /// Fuel-map torques \[Nm\].
    pub map_torque_nm: Vec<f64>,
    /// Fuel-map fuel rates [g/h].
    pub map_fuel_g_per_h: Vec<f64>,
    /// Full-load curve speeds \[rpm\], strictly increasing.
    pub curve_speed_rpm: Vec<f64>,
    /// Full-load torque \[Nm\] at `curve_speed_rpm`.
    pub full_load_nm: Vec<f64>,
    /// Motoring (drag) torque \[Nm\], <= 0, at `curve_speed_rpm`.
    pub drag_nm: Vec<f64>,
    /// Idle speed \[rpm\].
    pub idle_speed_rpm: f64,
}

/// A validated engine: gridded fuel map, full-load and drag curves.
#[derive(Debug, Clone)]
pub struct Engine {
    /// Fuel rate [g/s] on a regular (rpm, Nm) grid.
    fuel_g_per_s: Grid2,
    /// Full-load torque \[Nm\] vs speed \[rpm\].
    pub full_load: Curve,
    /// Drag torque \[Nm\] (<= 0) vs speed \[rpm\].
    pub drag: Curve,
    /// Idle speed \[rpm\].
    pub idle_speed_rpm: f64,
    /// Lowest speed of the full-load curve \[rpm\].
    pub min_speed_rpm: f64,
    /// Highest speed of the full-load curve \[rpm\] (the engine is never run above it).
    pub max_speed_rpm: f64,
    /// Peak full-load torque \[Nm\].
    pub max_torque_nm: f64,
    /// Rated (peak) power \[W\].
    pub rated_power_w: f64,
}

impl Engine {
    /// Validate the raw data and grid the fuel map. `source` names the data in errors.
    ///
    /// Checks: at least two speed lines with at least two torques each; non-negative fuel; the
    /// map's speed range covers the full-load curve's; on every speed of the full-load curve the
    /// map reaches the full-load torque (within 2 %, beyond which extrapolation would be a guess:
    /// VECTO's "FC-Map too small" case) and goes down to zero torque.
    pub fn new(data: &EngineData, source: &str) -> Result<Self> {
        let n = data.map_speed_rpm.len();
        if n < 4 || data.map_torque_nm.len() != n || data.map_fuel_g_per_h.len() != n {
            return Err(Error::invalid(
                format!("{source}: fuel map"),
                "needs at least 4 points with speed, torque and fuel each",
            ));
        }
        let full_load = Curve::new(
            &format!("{source}: full-load curve"),
            data.curve_speed_rpm.clone(),
            data.full_load_nm.clone(),
        )?;
        let drag = Curve::new(
            &format!("{source}: drag curve"),
            data.curve_speed_rpm.clone(),
            data.drag_nm.clone(),
        )?;
        // VECTO curves end with a 0 Nm cut-off row (the governor): allowed at the last point only.
        let n_fl = full_load.y.len();
        if full_load.y[..n_fl - 1].iter().any(|&t| t <= 0.0) || full_load.y[n_fl - 1] < 0.0 {
            return Err(Error::invalid(
                format!("{source}: full-load curve"),
                "full-load torque must be > 0 Nm (0 Nm only at the last, cut-off speed)",
            ));
        }
        if drag.y.iter().any(|&t| t > 0.0) {
            return Err(Error::invalid(
                format!("{source}: drag curve"),
                "motoring (drag) torque must be <= 0 Nm",
            ));
        }
        crate::error::check_positive(&format!("{source}: idle_speed_rpm"), data.idle_speed_rpm)?;

        // Group into speed lines (exact speed values after rounding to 0.01 rpm: VECTO files
        // write 1599.999999 for 1600).
        let mut pts: Vec<(f64, f64, f64)> = (0..n)
            .map(|i| {
                (
                    (data.map_speed_rpm[i] * 100.0).round() / 100.0,
                    data.map_torque_nm[i],
                    data.map_fuel_g_per_h[i],
                )
            })
            .collect();
        for (i, p) in pts.iter().enumerate() {
            if !(p.0.is_finite() && p.1.is_finite() && p.2.is_finite()) || p.2 < 0.0 {
                return Err(Error::invalid(
                    format!("{source}: fuel map point {}", i + 1),
                    "speed, torque must be finite and fuel >= 0 g/h",
                ));
            }
        }
        pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let mut lines: Vec<(f64, Curve)> = Vec::new();
        let mut i = 0;
        while i < pts.len() {
            let s = pts[i].0;
            let mut j = i;
            while j < pts.len() && (pts[j].0 - s).abs() < 0.5 {
                j += 1;
            }
            let xs: Vec<f64> = pts[i..j].iter().map(|p| p.1).collect();
            let ys: Vec<f64> = pts[i..j].iter().map(|p| p.2).collect();
            if xs.len() >= 2 {
                let c = Curve::new(&format!("{source}: fuel map at {s} rpm"), xs, ys)?;
                lines.push((s, c));
            }
            i = j;
        }
        if lines.len() < 2 {
            return Err(Error::invalid(
                format!("{source}: fuel map"),
                "must be organised in at least two engine-speed lines with >= 2 torques each",
            ));
        }
        let map_lo = lines[0].0;
        let map_hi = lines[lines.len() - 1].0;
        let min_speed = full_load.x[0].max(data.idle_speed_rpm.min(full_load.x[0]));
        let max_speed = *full_load.x.last().unwrap_or(&map_hi);
        if map_lo > full_load.x[0] + 1.0 || map_hi < max_speed - 1.0 {
            return Err(Error::OutOfRange {
                what: format!("{source}: engine fuel map"),
                message: format!(
                    "covers {map_lo}–{map_hi} rpm but the full-load curve spans {}–{max_speed} rpm; the map must cover the whole operating range",
                    full_load.x[0]
                ),
            });
        }
        let line_value = |rpm: f64, tq: f64| -> f64 {
            let k = lines
                .partition_point(|l| l.0 <= rpm)
                .clamp(1, lines.len() - 1);
            let (s0, c0) = (&lines[k - 1].0, &lines[k - 1].1);
            let (s1, c1) = (&lines[k].0, &lines[k].1);
            let t = ((rpm - s0) / (s1 - s0)).clamp(0.0, 1.0);
            let f0 = c0.at_extrapolated(tq);
            let f1 = c1.at_extrapolated(tq);
            (f0 + t * (f1 - f0)).max(0.0)
        };
        // Coverage: each line must reach the full-load torque at its speed (2 % tolerance).
        for (s, c) in &lines {
            if *s < full_load.x[0] - 1.0 || *s > max_speed + 1.0 {
                continue;
            }
            let need = full_load.at(*s);
            let top = *c.x.last().unwrap_or(&0.0);
            if top < 0.98 * need {
                return Err(Error::OutOfRange {
                    what: format!("{source}: engine fuel map"),
                    message: format!(
                        "at {s} rpm the map reaches {top} Nm but full load is {need:.1} Nm; the map must cover the full-load curve"
                    ),
                });
            }
            if c.x[0] > 0.0 {
                return Err(Error::OutOfRange {
                    what: format!("{source}: engine fuel map"),
                    message: format!(
                        "at {s} rpm the map starts at {} Nm; it must reach down to 0 Nm (motoring)",
                        c.x[0]
                    ),
                });
            }
        }
        let t_lo = drag.y.iter().cloned().fold(0.0, f64::min);
        let t_hi = full_load.y.iter().cloned().fold(0.0, f64::max);
        let grid = Grid2::sample(
            map_lo,
            map_hi,
            GRID_N_SPEED,
            t_lo,
            t_hi * 1.02,
            GRID_N_TORQUE,
            |rpm, tq| line_value(rpm, tq) / 3600.0,
        );
        let mut rated = 0.0f64;
        for k in 0..400 {
            let rpm = full_load.x[0] + (max_speed - full_load.x[0]) * k as f64 / 399.0;
            rated = rated.max(full_load.at(rpm) * crate::units::rpm_to_radps(rpm));
        }
        Ok(Engine {
            fuel_g_per_s: grid,
            idle_speed_rpm: data.idle_speed_rpm,
            min_speed_rpm: min_speed,
            max_speed_rpm: max_speed,
            max_torque_nm: t_hi,
            rated_power_w: rated,
            full_load,
            drag,
        })
    }

    /// Fuel rate [g/s] at engine speed \[rpm\] and torque \[Nm\] (fuel map, bilinear on the grid).
    #[inline]
    pub fn fuel_g_per_s(&self, speed_rpm: f64, torque_nm: f64) -> f64 {
        self.fuel_g_per_s.at(speed_rpm, torque_nm)
    }

    /// Full-load torque \[Nm\] at engine speed \[rpm\] (clamped at the curve's ends).
    #[inline]
    pub fn full_load_nm(&self, speed_rpm: f64) -> f64 {
        self.full_load.at(speed_rpm)
    }

    /// Drag (motoring) torque [Nm, <= 0] at engine speed \[rpm\].
    #[inline]
    pub fn drag_nm(&self, speed_rpm: f64) -> f64 {
        self.drag.at(speed_rpm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toy() -> EngineData {
        // fuel = 0.2 g/s per kW of positive power + 0.3 g/s idle-ish constant, on 3 speed lines
        let mut d = EngineData {
            map_speed_rpm: vec![],
            map_torque_nm: vec![],
            map_fuel_g_per_h: vec![],
            curve_speed_rpm: vec![600.0, 1400.0, 2200.0],
            full_load_nm: vec![1000.0, 2000.0, 1200.0],
            drag_nm: vec![-100.0, -150.0, -250.0],
            idle_speed_rpm: 600.0,
        };
        for &s in &[600.0, 1400.0, 2200.0] {
            for &t in &[-300.0, 0.0, 1000.0, 2100.0] {
                d.map_speed_rpm.push(s);
                d.map_torque_nm.push(t);
                let p_kw = (t * s * std::f64::consts::PI / 30.0 / 1000.0).max(0.0);
                d.map_fuel_g_per_h.push(3600.0 * (0.3 + 0.2 * p_kw / 3.6));
            }
        }
        d
    }

    #[test]
    fn grid_reproduces_a_bilinear_map() {
        let e = Engine::new(&toy(), "toy").unwrap();
        // On a speed line, fuel is linear in torque between map points for positive torque.
        let s = 1400.0;
        let t = 700.0;
        let p_kw = t * s * std::f64::consts::PI / 30.0 / 1000.0;
        let expect = 0.3 + 0.2 * p_kw / 3.6;
        let got = e.fuel_g_per_s(s, t);
        assert!((got - expect).abs() / expect < 0.01, "{got} vs {expect}");
    }

    #[test]
    fn curve_interpolates_and_clamps() {
        let c = Curve::new("c", vec![0.0, 1.0, 3.0], vec![0.0, 10.0, 30.0]).unwrap();
        assert_eq!(c.at(-1.0), 0.0);
        assert_eq!(c.at(2.0), 20.0);
        assert_eq!(c.at(5.0), 30.0);
        assert_eq!(c.at_extrapolated(4.0), 40.0);
        assert!(Curve::new("c", vec![0.0, 0.0], vec![1.0, 2.0]).is_err());
    }

    #[test]
    fn map_not_covering_full_load_is_rejected() {
        let mut d = toy();
        for (i, t) in d.map_torque_nm.iter_mut().enumerate() {
            if *t > 2000.0 && d.map_speed_rpm[i] == 1400.0 {
                *t = 1500.0;
            }
        }
        let err = Engine::new(&d, "toy").unwrap_err();
        assert!(matches!(err, Error::OutOfRange { .. }), "{err}");
    }

    #[test]
    fn a_zero_cut_off_row_is_accepted_only_at_the_end() {
        let mut d = toy();
        d.full_load_nm[2] = 0.0; // VECTO's governor row
        let e = Engine::new(&d, "toy").unwrap();
        assert_eq!(e.full_load_nm(2200.0), 0.0);
        d.full_load_nm[1] = 0.0;
        assert!(Engine::new(&d, "toy").is_err());
    }

    #[test]
    fn positive_drag_is_rejected() {
        let mut d = toy();
        d.drag_nm[1] = 5.0;
        assert!(Engine::new(&d, "toy").is_err());
    }
}
