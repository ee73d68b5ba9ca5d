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
    /// Engine torque incl. auxiliaries (and the engine's inertia torque) \[Nm\]; never below
    /// the drag curve (the service brake takes what the engine cannot absorb).
    pub torque_nm: f64,
    /// Engine power incl. auxiliaries (signed) \[W\].
    pub power_w: f64,
    /// Fuel rate [g/s].
    pub fuel_g_per_s: f64,
    /// Torque / full-load torque [-].
    pub load_fraction: f64,
    /// Service-brake power at the wheels \[W\], >= 0: the braking demand beyond what engine drag,
    /// driveline losses and retarder drag absorb (or all of it with the clutch open).
    pub brake_w: f64,
}

/// Gearbox + engine operating-point logic, independent of the tyre: everything is a function of
/// the wheel's angular speed [rad/s] and torque \[Nm\].
///
/// Torque flows wheel → axle → (secondary retarder) → gearbox → (primary retarder) → engine.
/// Each stage either has a constant efficiency (the thesis; losses proportional to the torque
/// through it, in traction and in motoring) or a VECTO loss map ([`super::losses`]). Service
/// braking acts at the wheel hubs, upstream of every stage, so no stage is charged a loss on
/// service-brake torque: when the wheels ask for more braking than the engine's drag can give,
/// the engine sits on its drag curve and the losses are those of the drag-level torque.
#[derive(Debug, Clone)]
pub struct Driveline {
    /// Engine.
    pub engine: Engine,
    /// Gear ratio × final drive per gear.
    pub total_ratio: Vec<f64>,
    /// Driveline efficiency per gear (constant-efficiency mode) [-].
    pub efficiency: Vec<f64>,
    /// Auxiliary power \[W\].
    pub aux_w: f64,
    /// Torque-reserve factor (1 − reserve) [-].
    pub reserve: f64,
    /// Gearbox ratio per gear [-].
    gear_ratio: Vec<f64>,
    /// Final-drive ratio [-].
    axle_ratio: f64,
    /// Loss maps, if the truck has them (else the constant efficiencies).
    losses: Option<std::sync::Arc<super::losses::DrivelineLosses>>,
    /// Engine + clutch inertia reflected through the engaged gear [kg·m²] (0: the truck's
    /// rotating-mass fraction covers it).
    engine_inertia_kg_m2: f64,
}

impl Driveline {
    /// Build from the engine and powertrain (constant efficiencies, no engine inertia).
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
            gear_ratio: p.gear_ratios.clone(),
            axle_ratio: p.final_drive_ratio,
            losses: None,
            engine_inertia_kg_m2: 0.0,
        }
    }

    /// With loss maps (and retarder drag) in place of the constant efficiencies.
    pub fn with_losses(mut self, losses: std::sync::Arc<super::losses::DrivelineLosses>) -> Self {
        self.losses = Some(losses);
        self
    }

    /// With the engine's inertia [kg·m²] reflected through the engaged gear.
    pub fn with_engine_inertia(mut self, inertia_kg_m2: f64) -> Self {
        self.engine_inertia_kg_m2 = inertia_kg_m2;
        self
    }

    /// Engine + clutch inertia [kg·m²] the loop reflects per gear (0 when not modelled).
    pub fn engine_inertia_kg_m2(&self) -> f64 {
        self.engine_inertia_kg_m2
    }

    /// Whether the truck has loss maps.
    pub fn has_loss_maps(&self) -> bool {
        self.losses.is_some()
    }

    /// Whether a retarder is fitted (its drag is then charged at every step).
    pub fn has_retarder(&self) -> bool {
        self.losses.as_deref().is_some_and(|l| l.retarder.is_some())
    }

    /// Retarder drag power \[W\] in gear `g` at wheel speed `w_wheel` [rad/s] (0 without one).
    #[inline]
    pub fn retarder_w(&self, g: usize, w_wheel: f64) -> f64 {
        match self.losses.as_deref().and_then(|l| l.retarder.as_ref()) {
            None => 0.0,
            Some(r) => {
                let w = match r.position {
                    super::losses::RetarderPosition::Secondary => w_wheel * self.axle_ratio,
                    super::losses::RetarderPosition::Primary => w_wheel * self.total_ratio[g],
                };
                r.shaft_torque_nm(radps_to_rpm(w)) * w
            }
        }
    }

    /// Gearbox-input torque \[Nm\] for wheel torque `t_wheel` \[Nm\] at wheel speed `w_wheel`
    /// [rad/s] in gear `g` (the backward step through axle, retarder and gearbox).
    #[inline]
    fn gearbox_input_nm(&self, g: usize, w_wheel: f64, t_wheel: f64) -> f64 {
        match self.losses.as_deref() {
            None => {
                let i = self.total_ratio[g];
                if t_wheel >= 0.0 {
                    t_wheel / (i * self.efficiency[g])
                } else {
                    t_wheel * self.efficiency[g] / i
                }
            }
            Some(l) => {
                let (ia, ig) = (self.axle_ratio, self.gear_ratio[g]);
                let w_card = w_wheel * ia;
                let n_card = radps_to_rpm(w_card);
                let key_a = t_wheel / ia;
                let mut t_card = key_a + l.axle.loss_nm(n_card, key_a);
                let mut prim = 0.0;
                if let Some(r) = &l.retarder {
                    match r.position {
                        super::losses::RetarderPosition::Secondary => {
                            t_card += r.shaft_torque_nm(n_card)
                        }
                        super::losses::RetarderPosition::Primary => {
                            prim = r.shaft_torque_nm(n_card * ig)
                        }
                    }
                }
                let key_g = t_card / ig;
                key_g + l.gears[g].loss_nm(n_card * ig, key_g) + prim
            }
        }
    }

    /// Wheel torque \[Nm\] that a gearbox-input torque `t_in` \[Nm\] gives at wheel speed
    /// `w_wheel` [rad/s] in gear `g` (the forward step; used for the engine's drag).
    fn wheel_torque_nm(&self, g: usize, w_wheel: f64, t_in: f64) -> f64 {
        match self.losses.as_deref() {
            None => {
                let i = self.total_ratio[g];
                if t_in >= 0.0 {
                    t_in * i * self.efficiency[g]
                } else {
                    t_in * i / self.efficiency[g]
                }
            }
            Some(l) => {
                let (ia, ig) = (self.axle_ratio, self.gear_ratio[g]);
                let n_card = radps_to_rpm(w_wheel * ia);
                let mut t_gbx = t_in;
                let mut sec = 0.0;
                if let Some(r) = &l.retarder {
                    match r.position {
                        super::losses::RetarderPosition::Secondary => {
                            sec = r.shaft_torque_nm(n_card)
                        }
                        super::losses::RetarderPosition::Primary => {
                            t_gbx -= r.shaft_torque_nm(n_card * ig)
                        }
                    }
                }
                let t_card = l.gears[g].output_key_nm(n_card * ig, t_gbx) * ig - sec;
                l.axle.output_key_nm(n_card, t_card) * ia
            }
        }
    }

    /// Engine speed \[rpm\], angular speed [rad/s] and torque incl. aux \[Nm\] in gear `g`,
    /// before the drag limit. Below idle the clutch slips (drive-off): the engine runs at idle.
    #[inline]
    pub fn op(&self, g: usize, w_wheel: f64, t_wheel: f64) -> (f64, f64, f64) {
        let i = self.total_ratio[g];
        let n = radps_to_rpm(w_wheel * i).max(self.engine.idle_speed_rpm);
        let w = crate::units::rpm_to_radps(n);
        (
            n,
            w,
            self.gearbox_input_nm(g, w_wheel, t_wheel) + self.aux_w / w,
        )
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

    /// The full operating point in gear `g` at steady wheel speed.
    #[inline]
    pub fn point(&self, g: usize, w_wheel: f64, t_wheel: f64) -> EnginePoint {
        self.point_accel(g, w_wheel, t_wheel, 0.0)
    }

    /// The full operating point in gear `g` with the wheels accelerating at `alpha_wheel`
    /// [rad/s²]: the engine's inertia torque I·α_wheel·i (clutch closed only) is added to its
    /// torque, and the braking split is made (engine on its drag curve, service brake for the
    /// rest; clutch open when braking below idle speed, as VECTO disengages when halting).
    #[inline]
    pub fn point_accel(
        &self,
        g: usize,
        w_wheel: f64,
        t_wheel: f64,
        alpha_wheel: f64,
    ) -> EnginePoint {
        let eng = &self.engine;
        let i = self.total_ratio[g];
        let n_true = radps_to_rpm(w_wheel * i);
        let closed = n_true >= eng.idle_speed_rpm;
        let (n, w, mut tq) = self.op(g, w_wheel, t_wheel);
        let t_inertia = if closed {
            self.engine_inertia_kg_m2 * alpha_wheel * i
        } else {
            0.0
        };
        tq += t_inertia;
        let fl = eng.full_load_nm(n);
        let drag = eng.drag_nm(n);
        let mut brake_w = 0.0;
        if t_wheel < 0.0 {
            if !closed {
                // clutch open: the engine idles with its auxiliaries, the brakes take it all
                tq = self.aux_w / w;
                brake_w = -t_wheel * w_wheel;
            } else if tq < drag {
                let t_abs = self.wheel_torque_nm(g, w_wheel, drag - self.aux_w / w - t_inertia);
                brake_w = ((t_abs - t_wheel) * w_wheel).max(0.0);
                tq = drag;
            }
        }
        let fuel = if tq > 0.0 || tq > drag {
            eng.fuel_g_per_s(n, tq)
        } else {
            0.0 // fuel cut: the engine is motored
        };
        EnginePoint {
            gear: g,
            n_rpm: n,
            torque_nm: tq,
            power_w: tq * w,
            fuel_g_per_s: fuel,
            load_fraction: tq / fl,
            brake_w,
        }
    }

    /// Fuel-optimal gear: lowest fuel rate among the gears in range that keep the torque
    /// reserve; if none keeps it, the lowest load fraction (steady wheel speed).
    pub fn fuel_optimal(&self, w_wheel: f64, t_wheel: f64) -> EnginePoint {
        self.fuel_optimal_accel(w_wheel, t_wheel, 0.0)
    }

    /// [`Driveline::fuel_optimal`] with the wheels accelerating at `alpha_wheel` [rad/s²]
    /// (see [`Driveline::point_accel`]).
    pub fn fuel_optimal_accel(&self, w_wheel: f64, t_wheel: f64, alpha_wheel: f64) -> EnginePoint {
        let (lo, hi) = self.gear_range(w_wheel);
        let mut best: Option<EnginePoint> = None;
        let mut least: Option<EnginePoint> = None;
        for g in lo..=hi {
            let p = self.point_accel(g, w_wheel, t_wheel, alpha_wheel);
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
            .unwrap_or_else(|| self.point_accel(lo, w_wheel, t_wheel, alpha_wheel))
    }

    /// Thesis schedule (eqs 20–23) from the previous gear, then the speed range and the torque
    /// reserve: if the scheduled gear eats into the reserve, the nearest gear (lower first) that
    /// keeps it; if none does, the lowest load fraction. `alpha_wheel` [rad/s²]: see
    /// [`Driveline::point_accel`].
    pub fn thesis(
        &self,
        sp: &ShiftSpeeds,
        prev: usize,
        v: f64,
        w_wheel: f64,
        t_wheel: f64,
        alpha_wheel: f64,
    ) -> EnginePoint {
        let (lo, hi) = self.gear_range(w_wheel);
        let g = schedule_gear(sp, prev, v).clamp(lo, hi);
        let p = self.point_accel(g, w_wheel, t_wheel, alpha_wheel);
        if p.load_fraction <= self.reserve {
            return p;
        }
        let mut least = p;
        for d in 1..self.total_ratio.len() {
            for c in [g.checked_sub(d), Some(g + d)].into_iter().flatten() {
                if c < lo || c > hi {
                    continue;
                }
                let q = self.point_accel(c, w_wheel, t_wheel, alpha_wheel);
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
    /// `nw − 1` and `np − 1` as floats: the last grid coordinates (the bounds test needs no
    /// integer conversion).
    fw_max: f64,
    fp_max: f64,
    /// (fuel g/s, engine power W, load fraction, service-brake power W) per node, row-major over (w, p); f32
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
        let mut gear_of = Vec::with_capacity(nw * np);
        for iw in 0..nw {
            let w = w_min + iw as f64 * dw;
            for ip in 0..np {
                let p = p_min + ip as f64 * dp;
                let e = dl.fuel_optimal(w, p / w);
                gear_of.push(e.gear);
                nodes.push([
                    e.fuel_g_per_s as f32,
                    e.power_w as f32,
                    e.load_fraction as f32,
                    e.brake_w as f32,
                ]);
            }
        }
        let gears = gear_of.into_iter().map(|g| g as u16).collect();
        OptimalTable {
            w_min,
            dw_inv: 1.0 / dw,
            nw,
            p0: p_min,
            dp_inv: 1.0 / dp,
            np,
            fw_max: (nw - 1) as f64,
            fp_max: (np - 1) as f64,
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
        fw >= 0.0 && fw <= self.fw_max && fp >= 0.0 && fp <= self.fp_max
    }

    /// [`OptimalTable::at`] where [`OptimalTable::covers`], else `None` (one index computation
    /// for both).
    #[inline(always)]
    pub fn lookup(&self, w_wheel: f64, p_wheel: f64) -> Option<([f64; 4], usize)> {
        let fw = (w_wheel - self.w_min) * self.dw_inv;
        let fp = (p_wheel - self.p0) * self.dp_inv;
        if !(fw >= 0.0 && fw <= self.fw_max && fp >= 0.0 && fp <= self.fp_max) {
            return None;
        }
        Some(self.interpolate(fw, fp))
    }

    /// Bilinear interpolation at grid coordinates (fw, fp), both within the grid.
    #[inline(always)]
    fn interpolate(&self, fw: f64, fp: f64) -> ([f64; 4], usize) {
        // within the grid, so the (cheaper) conversion through i32 truncates alike
        let iw = (fw as i32 as usize).min(self.nw - 2);
        let ip = (fp as i32 as usize).min(self.np - 2);
        let tw = fw - iw as f64;
        let tp = fp - ip as f64;
        let np = self.np;
        let r0 = iw * np + ip;
        // the four corners in one slice (one bounds check)
        let quad = &self.nodes[r0..r0 + np + 2];
        let wide = |q: &[f32; 4]| q.map(f64::from);
        let (a, b) = (wide(&quad[0]), wide(&quad[1]));
        let (c, d) = (wide(&quad[np]), wide(&quad[np + 1]));
        // All four lanes at once, so the compiler can keep them in vector registers.
        let mut out = [0.0; 4];
        for k in 0..4 {
            let x = a[k] + tp * (b[k] - a[k]);
            let y = c[k] + tp * (d[k] - c[k]);
            out[k] = x + tw * (y - x);
        }
        // The nearest node by index arithmetic, not branches (which side of a cell's middle a
        // step falls on is a coin toss for the branch predictor).
        let corner = usize::from(tw >= 0.5) * self.np + usize::from(tp >= 0.5);
        (out, usize::from(self.gears[r0 + corner]))
    }

    /// Interpolated (fuel g/s, engine power W, load fraction, service-brake power W) and the
    /// nearest node's gear.
    #[inline]
    pub fn at(&self, w_wheel: f64, p_wheel: f64) -> ([f64; 4], usize) {
        let fw = ((w_wheel - self.w_min) * self.dw_inv)
            .max(0.0)
            .min(self.fw_max);
        let fp = ((p_wheel - self.p0) * self.dp_inv)
            .max(0.0)
            .min(self.fp_max);
        self.interpolate(fw, fp)
    }
}
