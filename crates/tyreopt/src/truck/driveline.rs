//! The engine and gearbox as the drive loop sees them: the operating point in a gear, the
//! thesis shift schedule and the fuel-optimal choice, and that choice tabulated once per truck.
//! Everything here depends only on the truck, never on the tyres.

use super::gearbox::{ShiftSpeeds, schedule_gear};
use super::{Engine, Powertrain};
use crate::units::radps_to_rpm;

/// The engine side of one cell: what the gear choice decided.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnginePoint {
    /// Gear (0-based).
    pub gear: usize,
    /// Engine speed \[rpm\].
    pub n_rpm: f64,
    /// Engine torque incl. auxiliaries \[Nm\].
    pub torque_nm: f64,
    /// Engine power incl. auxiliaries (signed) \[W\].
    pub power_w: f64,
    /// Fuel rate [g/s].
    pub fuel_g_per_s: f64,
    /// Torque / full-load torque [-].
    pub load_fraction: f64,
}

/// Gearbox + engine operating-point logic, independent of the tyre: everything is a function of
/// the wheel's angular speed [rad/s] and torque \[Nm\].
#[derive(Debug, Clone)]
pub struct Driveline {
    /// Engine.
    pub engine: Engine,
    /// Gear ratio × final drive per gear.
    pub total_ratio: Vec<f64>,
    /// Driveline efficiency per gear.
    pub efficiency: Vec<f64>,
    /// Auxiliary power \[W\].
    pub aux_w: f64,
    /// Torque-reserve factor (1 − reserve) [-].
    pub reserve: f64,
}

impl Driveline {
    /// Build from the engine and powertrain.
    pub fn new(engine: Engine, p: &Powertrain, aux_w: f64) -> Self {
        Driveline {
            total_ratio: p
                .gear_ratios
                .iter()
                .map(|r| r * p.final_drive_ratio)
                .collect(),
            efficiency: (0..p.gear_ratios.len()).map(|g| p.efficiency(g)).collect(),
            engine,
            aux_w,
            reserve: 1.0 - p.shift.torque_reserve_pct / 100.0,
        }
    }

    /// Engine speed \[rpm\], angular speed [rad/s] and torque incl. aux \[Nm\] in gear `g`.
    /// Below idle the clutch slips (drive-off): the engine runs at idle.
    #[inline]
    pub fn op(&self, g: usize, w_wheel: f64, t_wheel: f64) -> (f64, f64, f64) {
        let i = self.total_ratio[g];
        let n = radps_to_rpm(w_wheel * i).max(self.engine.idle_speed_rpm);
        let w = crate::units::rpm_to_radps(n);
        let t_out = if t_wheel >= 0.0 {
            t_wheel / (i * self.efficiency[g])
        } else {
            t_wheel * self.efficiency[g] / i
        };
        (n, w, t_out + self.aux_w / w)
    }

    /// Gears whose engine speed stays within idle..max at this wheel speed (first gear always
    /// allowed below idle: clutch slip). Returns an inclusive range.
    #[inline]
    pub fn gear_range(&self, w_wheel: f64) -> (usize, usize) {
        let n_max = self.engine.max_speed_rpm;
        let idle = self.engine.idle_speed_rpm;
        let ng = self.total_ratio.len();
        let mut lo = 0;
        while lo + 1 < ng && radps_to_rpm(w_wheel * self.total_ratio[lo]) > n_max {
            lo += 1;
        }
        let mut hi = lo;
        while hi + 1 < ng && radps_to_rpm(w_wheel * self.total_ratio[hi + 1]) >= idle {
            hi += 1;
        }
        (lo, hi)
    }

    /// The full operating point in gear `g`.
    #[inline]
    pub fn point(&self, g: usize, w_wheel: f64, t_wheel: f64) -> EnginePoint {
        let eng = &self.engine;
        let (n, w, tq) = self.op(g, w_wheel, t_wheel);
        let fl = eng.full_load_nm(n);
        let fuel = if tq > 0.0 || tq > eng.drag_nm(n) {
            eng.fuel_g_per_s(n, tq)
        } else {
            0.0 // fuel cut: the engine is motored
        };
        EnginePoint {
            gear: g,
            n_rpm: n,
            torque_nm: tq,
            power_w: tq * w,
            fuel_g_per_s: if tq > 0.0 || tq > eng.drag_nm(n) {
                fuel
            } else {
                0.0
            },
            load_fraction: tq / fl,
        }
    }

    /// Fuel-optimal gear: lowest fuel rate among the gears in range that keep the torque
    /// reserve; if none keeps it, the lowest load fraction.
    pub fn fuel_optimal(&self, w_wheel: f64, t_wheel: f64) -> EnginePoint {
        let (lo, hi) = self.gear_range(w_wheel);
        let mut best: Option<EnginePoint> = None;
        let mut least: Option<EnginePoint> = None;
        for g in lo..=hi {
            let p = self.point(g, w_wheel, t_wheel);
            if least.is_none_or(|l| p.load_fraction < l.load_fraction) {
                least = Some(p);
            }
            if p.load_fraction <= self.reserve
                && best.is_none_or(|b| p.fuel_g_per_s < b.fuel_g_per_s)
            {
                best = Some(p);
            }
        }
        best.or(least)
            .unwrap_or_else(|| self.point(lo, w_wheel, t_wheel))
    }

    /// Thesis schedule (eqs 20–23) from the previous gear, then the speed range and the torque
    /// reserve: if the scheduled gear eats into the reserve, the nearest gear (lower first) that
    /// keeps it; if none does, the lowest load fraction.
    pub fn thesis(
        &self,
        sp: &ShiftSpeeds,
        prev: usize,
        v: f64,
        w_wheel: f64,
        t_wheel: f64,
    ) -> EnginePoint {
        let (lo, hi) = self.gear_range(w_wheel);
        let g = schedule_gear(sp, prev, v).clamp(lo, hi);
        let p = self.point(g, w_wheel, t_wheel);
        if p.load_fraction <= self.reserve {
            return p;
        }
        let mut least = p;
        for d in 1..self.total_ratio.len() {
            for c in [g.checked_sub(d), Some(g + d)].into_iter().flatten() {
                if c < lo || c > hi {
                    continue;
                }
                let q = self.point(c, w_wheel, t_wheel);
                if q.load_fraction <= self.reserve {
                    return q;
                }
                if q.load_fraction < least.load_fraction {
                    least = q;
                }
            }
        }
        least
    }
}

/// The fuel-optimal decision tabulated over wheel speed [rad/s] × wheel power \[W\], built once
/// per truck. Fuel rate and engine power are continuous in both (the minimum over gears of
/// continuous functions), and nearly linear in wheel power at a given speed (Willans line), so
/// bilinear interpolation reproduces the direct per-step choice closely; the test
/// `tabulated_engine_matches_direct_choice` bounds the effect on L/100 km and on the brake and
/// driveline energies. Outside the table ([`OptimalTable::covers`]: drive-off with clutch slip,
/// braking beyond ±1.05 × rated power) the loop uses the direct choice.
#[derive(Debug, Clone)]
pub struct OptimalTable {
    w_min: f64,
    dw_inv: f64,
    nw: usize,
    p0: f64,
    dp_inv: f64,
    np: usize,
    /// (fuel g/s, engine power W, load fraction, gear) per node, row-major over (w, p); f32
    /// halves the table (820 kB) so it stays in cache — 7 significant digits are far finer than
    /// the interpolation error.
    nodes: Vec<[f32; 4]>,
    /// The gear lane of `nodes` as integers (the fast lookup reads the nearest node's gear
    /// without a float conversion).
    gears: Vec<u16>,
}

/// Grid size of [`OptimalTable`] along wheel speed.
pub const TABLE_NW: usize = 160;
/// Grid size of [`OptimalTable`] along wheel power.
pub const TABLE_NP: usize = 320;

impl OptimalTable {
    /// Tabulate `dl.fuel_optimal` over the wheel speeds and powers the truck can reach.
    pub fn new(dl: &Driveline) -> Self {
        let eng = &dl.engine;
        let top = *dl.total_ratio.last().unwrap_or(&1.0);
        let first = dl.total_ratio[0];
        let w_min = crate::units::rpm_to_radps(eng.idle_speed_rpm) / first * 1.05;
        let w_max = crate::units::rpm_to_radps(eng.max_speed_rpm) / top;
        let p_max = eng.rated_power_w * 1.05;
        let p_min = -p_max;
        let nw = TABLE_NW;
        let np = TABLE_NP;
        let dw = (w_max - w_min) / (nw - 1) as f64;
        let dp = (p_max - p_min) / (np - 1) as f64;
        let mut nodes = Vec::with_capacity(nw * np);
        for iw in 0..nw {
            let w = w_min + iw as f64 * dw;
            for ip in 0..np {
                let p = p_min + ip as f64 * dp;
                let e = dl.fuel_optimal(w, p / w);
                nodes.push([
                    e.fuel_g_per_s as f32,
                    e.power_w as f32,
                    e.load_fraction as f32,
                    e.gear as f32,
                ]);
            }
        }
        let gears = nodes.iter().map(|q| q[3] as u16).collect();
        OptimalTable {
            w_min,
            dw_inv: 1.0 / dw,
            nw,
            p0: p_min,
            dp_inv: 1.0 / dp,
            np,
            nodes,
            gears,
        }
    }

    /// Whether (wheel speed [rad/s], wheel power \[W\]) lies inside the table (outside it — drive-off
    /// below idle, braking harder than ±1.05 × rated power — the loop uses the direct choice, so
    /// nothing is clamped).
    #[inline]
    pub fn covers(&self, w_wheel: f64, p_wheel: f64) -> bool {
        let fw = (w_wheel - self.w_min) * self.dw_inv;
        let fp = (p_wheel - self.p0) * self.dp_inv;
        fw >= 0.0 && fw <= (self.nw - 1) as f64 && fp >= 0.0 && fp <= (self.np - 1) as f64
    }

    /// [`OptimalTable::at`] where [`OptimalTable::covers`], else `None` (one index computation
    /// for both).
    #[inline]
    pub fn lookup(&self, w_wheel: f64, p_wheel: f64) -> Option<([f64; 3], usize)> {
        let fw = (w_wheel - self.w_min) * self.dw_inv;
        let fp = (p_wheel - self.p0) * self.dp_inv;
        if !(fw >= 0.0 && fw <= (self.nw - 1) as f64 && fp >= 0.0 && fp <= (self.np - 1) as f64) {
            return None;
        }
        Some(self.interpolate(fw, fp))
    }

    /// Bilinear interpolation at grid coordinates (fw, fp), both within the grid.
    #[inline(always)]
    fn interpolate(&self, fw: f64, fp: f64) -> ([f64; 3], usize) {
        // within the grid, so the (cheaper) conversion through i32 truncates alike
        let iw = (fw as i32 as usize).min(self.nw - 2);
        let ip = (fp as i32 as usize).min(self.np - 2);
        let tw = fw - iw as f64;
        let tp = fp - ip as f64;
        let r0 = iw * self.np + ip;
        let r1 = r0 + self.np;
        let wide = |q: &[f32; 4]| q.map(f64::from);
        let (a, b) = (wide(&self.nodes[r0]), wide(&self.nodes[r0 + 1]));
        let (c, d) = (wide(&self.nodes[r1]), wide(&self.nodes[r1 + 1]));
        // All four lanes at once (the gear lane's result is unused), so the compiler can keep
        // them in vector registers.
        let mut out = [0.0; 4];
        for k in 0..4 {
            let x = a[k] + tp * (b[k] - a[k]);
            let y = c[k] + tp * (d[k] - c[k]);
            out[k] = x + tw * (y - x);
        }
        // The nearest node by index arithmetic, not branches (which side of a cell's middle a
        // step falls on is a coin toss for the branch predictor).
        let corner = usize::from(tw >= 0.5) * self.np + usize::from(tp >= 0.5);
        (
            [out[0], out[1], out[2]],
            usize::from(self.gears[r0 + corner]),
        )
    }

    /// Interpolated (fuel g/s, engine power W, load fraction) and the nearest node's gear.
    #[inline]
    pub fn at(&self, w_wheel: f64, p_wheel: f64) -> ([f64; 3], usize) {
        let fw = ((w_wheel - self.w_min) * self.dw_inv)
            .max(0.0)
            .min((self.nw - 1) as f64);
        let fp = ((p_wheel - self.p0) * self.dp_inv)
            .max(0.0)
            .min((self.np - 1) as f64);
        self.interpolate(fw, fp)
    }
}
