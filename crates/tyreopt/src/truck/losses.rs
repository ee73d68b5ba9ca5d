//! Driveline losses as VECTO computes them (docs/VECTO-PARITY.md §2): per-gear gearbox and axle
//! torque-loss maps (`.vtlm`) and a retarder's idling drag (`.vrlm`), evaluated at every step of
//! the drive loop in place of constant efficiencies.
//!
//! A transmission stage with ratio `i` balances torques as VECTO's `T_in = T_out/i + T_loss`
//! (VECTO user manual, "Transmission losses"): the loss is looked up at the input speed and at
//! the *output torque referred to the input side*, `T_out/i = T_in − T_loss`, which is the key
//! VECTO's `TransmissionLossMap` triangulates on, so the backward step (wheel → engine) needs
//! no iteration. Between map points the loss is linear in that key within a speed block and
//! linear in speed between blocks (VECTO triangulates the same points; on the gridded generic
//! maps the two interpolations agree at the grid points and differ by second-order terms
//! inside a cell). Outside the map the value is clamped to the nearest block edge.
//!
//! The loss is charged on every torque that flows through the stage, in traction and in
//! motoring (then `T_out = (T_in − T_loss)·i` is more negative than `T_in·i`: losses help
//! braking), but never on service-brake torque, which acts at the wheel hubs upstream of the
//! axle (VECTO's component order: wheels → brakes → axle gear → gearbox).

use crate::error::{Error, Result};

/// One stage's torque-loss map on its own points: per input-speed block, the loss against the
/// output torque referred to the input side.
#[derive(Debug, Clone, PartialEq)]
pub struct LossGrid {
    /// Input speeds of the blocks \[rpm\], strictly increasing.
    speeds_rpm: Vec<f64>,
    /// Per block: (key = T_in − T_loss [N·m], strictly increasing; loss [N·m]).
    blocks: Vec<Vec<(f64, f64)>>,
}

impl LossGrid {
    /// Build from a `.vtlm`'s points: input speed \[rpm\], input torque [N·m], torque loss
    /// [N·m] (`field` names the map in errors). Points sharing one speed form a block; each
    /// block needs >= 2 points, and T_in − T_loss must increase with T_in within a block (true
    /// of any physical map: a loss cannot grow faster than the torque through the stage).
    pub fn new(field: &str, speed_rpm: &[f64], torque_nm: &[f64], loss_nm: &[f64]) -> Result<Self> {
        if speed_rpm.len() != torque_nm.len() || speed_rpm.len() != loss_nm.len() {
            return Err(Error::invalid(
                field,
                "speed, torque and loss columns differ in length",
            ));
        }
        let mut speeds: Vec<f64> = speed_rpm.to_vec();
        speeds.sort_by(f64::total_cmp);
        speeds.dedup();
        if speeds.is_empty() {
            return Err(Error::invalid(field, "a loss map needs points"));
        }
        let mut blocks = Vec::with_capacity(speeds.len());
        for &n in &speeds {
            let mut pts: Vec<(f64, f64)> = (0..speed_rpm.len())
                .filter(|&k| speed_rpm[k] == n)
                .map(|k| (torque_nm[k], loss_nm[k]))
                .collect();
            if pts.len() < 2 {
                return Err(Error::invalid(
                    field,
                    format!("the speed block at {n} rpm needs at least 2 torque points"),
                ));
            }
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let keyed: Vec<(f64, f64)> = pts.iter().map(|&(t, l)| (t - l, l)).collect();
            if keyed.windows(2).any(|w| w[1].0 <= w[0].0) {
                return Err(Error::invalid(
                    field,
                    format!(
                        "at {n} rpm the input torque less the loss does not increase with the \
                         input torque (a loss growing faster than the torque)"
                    ),
                ));
            }
            blocks.push(keyed);
        }
        Ok(LossGrid {
            speeds_rpm: speeds,
            blocks,
        })
    }

    /// Torque loss [N·m] at input speed `n_rpm` \[rpm\] and output torque referred to the input
    /// side `key_nm` = T_out / i [N·m].
    #[inline]
    pub fn loss_nm(&self, n_rpm: f64, key_nm: f64) -> f64 {
        let s = &self.speeds_rpm;
        if s.len() == 1 {
            return block_at(&self.blocks[0], key_nm);
        }
        let n = n_rpm.clamp(s[0], s[s.len() - 1]);
        let j = s.partition_point(|&x| x <= n).clamp(1, s.len() - 1);
        let (n0, n1) = (s[j - 1], s[j]);
        let (l0, l1) = (
            block_at(&self.blocks[j - 1], key_nm),
            block_at(&self.blocks[j], key_nm),
        );
        l0 + (l1 - l0) * (n - n0) / (n1 - n0)
    }

    /// Input torque [N·m] for an output torque referred to the input side `key_nm` [N·m]
    /// at `n_rpm` \[rpm\] (backward step): `T_in = key + loss(n, key)`.
    #[inline]
    pub fn input_torque_nm(&self, n_rpm: f64, key_nm: f64) -> f64 {
        key_nm + self.loss_nm(n_rpm, key_nm)
    }

    /// Output torque referred to the input side [N·m] for an input torque `t_in_nm` [N·m] at
    /// `n_rpm` \[rpm\] (forward step, e.g. from the engine's drag torque): solves
    /// `key + loss(n, key) = t_in` by bisection on the monotonic left side (exact to 1e-9 N·m).
    pub fn output_key_nm(&self, n_rpm: f64, t_in_nm: f64) -> f64 {
        // key + loss(key) is strictly increasing in key (checked in `new`, kept by the linear
        // interpolation), so the root is bracketed by t_in − max loss and t_in.
        let f = |k: f64| k + self.loss_nm(n_rpm, k) - t_in_nm;
        let (mut lo, mut hi) = (t_in_nm - self.max_loss_nm() - 1.0, t_in_nm);
        if f(hi) <= 0.0 {
            return hi;
        }
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
            if hi - lo < 1e-9 {
                break;
            }
        }
        0.5 * (lo + hi)
    }

    fn max_loss_nm(&self) -> f64 {
        self.blocks
            .iter()
            .flatten()
            .map(|p| p.1)
            .fold(0.0, f64::max)
    }
}

/// Piecewise-linear value of a block at `key`, clamped to its ends.
#[inline]
fn block_at(b: &[(f64, f64)], key: f64) -> f64 {
    let k = key.clamp(b[0].0, b[b.len() - 1].0);
    let j = b.partition_point(|p| p.0 <= k).clamp(1, b.len() - 1);
    let (p0, p1) = (b[j - 1], b[j]);
    p0.1 + (p1.1 - p0.1) * (k - p0.0) / (p1.0 - p0.0)
}

/// A retarder's idling drag (VECTO `.vrlm`): torque loss [N·m] against retarder speed
/// \[rpm\]; a secondary retarder sits on the gearbox output (cardan) shaft, a primary one on the
/// gearbox input. The retarder's braking is not modelled (VECTO does not either: braking beyond
/// engine drag and losses is the service brake, `E_brake`).
#[derive(Debug, Clone, PartialEq)]
pub struct RetarderLoss {
    /// Drag torque [N·m] vs retarder speed \[rpm\].
    pub loss: crate::truck::Curve,
    /// Retarder speed / shaft speed [-].
    pub ratio: f64,
    /// Where it sits.
    pub position: RetarderPosition,
}

/// Where a retarder sits in the driveline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RetarderPosition {
    /// On the gearbox output (VECTO `secondary`, `TransmissionOutputRetarder`).
    Secondary,
    /// On the gearbox input (VECTO `primary`, `TransmissionInputRetarder`).
    Primary,
}

impl RetarderLoss {
    /// Drag torque on its shaft [N·m] at shaft speed `n_shaft_rpm` \[rpm\]: the map at the
    /// retarder's speed, times the ratio (the same power, P = T_ret·ω_ret = T_shaft·ω_shaft).
    #[inline]
    pub fn shaft_torque_nm(&self, n_shaft_rpm: f64) -> f64 {
        self.loss.at(n_shaft_rpm * self.ratio) * self.ratio
    }
}

/// Loss maps of a whole driveline.
#[derive(Debug, Clone, PartialEq)]
pub struct DrivelineLosses {
    /// Per gear (0-based), the gearbox map.
    pub gears: Vec<LossGrid>,
    /// The axle (final drive) map.
    pub axle: LossGrid,
    /// A retarder, if fitted.
    pub retarder: Option<RetarderLoss>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A map with loss = a + b·|T_in| + c·n reproduces a hand-computed loss at the points, and
    /// in between (linear in the key within a block, linear in speed).
    #[test]
    fn loss_at_points_and_between() {
        let (a, b, c) = (10.0, 0.02, 0.004);
        let mut n = vec![];
        let mut t = vec![];
        let mut l = vec![];
        for &nn in &[0.0, 1000.0, 2000.0] {
            for &tt in &[-2000.0, 0.0, 2000.0] {
                n.push(nn);
                t.push(tt);
                l.push(a + b * f64::abs(tt) + c * nn);
            }
        }
        let g = LossGrid::new("m", &n, &t, &l).unwrap();
        // At T_in = 2000, 1000 rpm: loss = 10 + 40 + 4 = 54, key = 1946.
        assert!((g.loss_nm(1000.0, 1946.0) - 54.0).abs() < 1e-12);
        assert!((g.input_torque_nm(1000.0, 1946.0) - 2000.0).abs() < 1e-12);
        // Midway in speed (1500 rpm) at the same key: mean of 54 and 58.
        assert!((g.loss_nm(1500.0, 1946.0) - 56.0).abs() < 1e-12);
        // Forward step inverts the backward one.
        for &tin in &[-1500.0, -10.0, 0.0, 700.0, 1999.0] {
            let k = g.output_key_nm(1234.0, tin);
            assert!((g.input_torque_nm(1234.0, k) - tin).abs() < 1e-8, "{tin}");
        }
    }

    #[test]
    fn a_loss_growing_faster_than_torque_is_refused() {
        let e = LossGrid::new("gear 1", &[0.0, 0.0], &[0.0, 100.0], &[0.0, 150.0]).unwrap_err();
        assert!(e.to_string().contains("gear 1"), "{e}");
    }

    #[test]
    fn retarder_power_is_kept_through_its_ratio() {
        let c = crate::truck::Curve::new("r", vec![0.0, 4000.0], vec![10.0, 50.0]).unwrap();
        let r = RetarderLoss {
            loss: c,
            ratio: 2.0,
            position: RetarderPosition::Secondary,
        };
        // shaft 1000 rpm → retarder 2000 rpm, 30 N·m there → 60 N·m on the shaft.
        assert!((r.shaft_torque_nm(1000.0) - 60.0).abs() < 1e-12);
    }
}
