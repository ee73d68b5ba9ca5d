//! Gear choice: the thesis's shift-speed vectors (eqs 20–23) with hysteresis and a torque
//! reserve, or a fuel-optimal choice among the feasible gears.

use crate::error::{Result, check_positive, check_range};
use serde::{Deserialize, Serialize};

/// How the gear is chosen at each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ShiftStrategy {
    /// Thesis eqs 20–23: upshift into gear k+1 when the vehicle speed exceeds
    /// `shift_factor` × the speed at `upshift_reference_rpm` in gear k+1; downshift into gear k
    /// when it falls below `shift_factor` × the speed at `downshift_reference_rpm` in gear k.
    /// The gap between the two is the hysteresis. Then the torque reserve and the engine's speed
    /// range override the schedule. Because of the hysteresis the gear at a given speed depends
    /// on the history (and on the tyre radius), which can hide RRC differences between tyres.
    Thesis,
    /// Among the gears whose engine speed is within idle..max and whose full-load torque keeps
    /// the torque reserve, the one with the lowest fuel rate (the default: every tyre is driven
    /// at its best operating point, so fuel differences come from the tyre, not from history).
    #[default]
    FuelOptimal,
    /// VECTO 3.x's AMT strategy: declaration shift polygons from the engine's full-load curve,
    /// with a minimum time in gear, delays after up- and downshifts, skip gears and early
    /// upshifts (`truck::shift_polygon`; VECTO jobs use it by default).
    VectoAmt,
}

impl std::str::FromStr for ShiftStrategy {
    type Err = String;
    /// `thesis`, `fuel-optimal` or `vecto-amt`.
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "thesis" => Ok(ShiftStrategy::Thesis),
            "fuel-optimal" => Ok(ShiftStrategy::FuelOptimal),
            "vecto-amt" => Ok(ShiftStrategy::VectoAmt),
            _ => Err(format!(
                "shift strategy must be thesis, fuel-optimal or vecto-amt, got {s:?}"
            )),
        }
    }
}

/// Shift-schedule settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ShiftSettings {
    /// Gear-choice strategy.
    pub strategy: ShiftStrategy,
    /// Thesis eq 20 `w_map(end)` \[rpm\] (2100 in the thesis).
    pub upshift_reference_rpm: f64,
    /// Thesis eq 21 `w_map(end-1)` \[rpm\] (1900 in the thesis).
    pub downshift_reference_rpm: f64,
    /// Thesis eqs 20–21 factor [-] (0.8).
    pub shift_factor: f64,
    /// Torque reserve [%]: a gear is kept only if its full-load torque exceeds the demand by
    /// this margin (VECTO's AMT default is 20 %); relaxed to 0 % when no gear keeps it.
    pub torque_reserve_pct: f64,
    /// `vecto-amt` only: how long the clutch stays open at each gear change \[s\] (VECTO's
    /// `TracInt`; 1 s for an AMT, 2 s for a manual gearbox, 0 for none). Default 1 s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub traction_interruption_s: Option<f64>,
}

impl Default for ShiftSettings {
    fn default() -> Self {
        ShiftSettings {
            strategy: ShiftStrategy::FuelOptimal,
            upshift_reference_rpm: 2100.0,
            downshift_reference_rpm: 1900.0,
            shift_factor: 0.8,
            torque_reserve_pct: 20.0,
            traction_interruption_s: None,
        }
    }
}

impl ShiftSettings {
    /// Validate the settings.
    pub fn validate(&self) -> Result<()> {
        check_positive(
            "truck.powertrain.shift.upshift_reference_rpm",
            self.upshift_reference_rpm,
        )?;
        check_positive(
            "truck.powertrain.shift.downshift_reference_rpm",
            self.downshift_reference_rpm,
        )?;
        check_range(
            "truck.powertrain.shift.shift_factor",
            self.shift_factor,
            0.1,
            1.5,
        )?;
        check_range(
            "truck.powertrain.shift.torque_reserve_pct",
            self.torque_reserve_pct,
            0.0,
            90.0,
        )?;
        if let Some(t) = self.traction_interruption_s {
            check_range(
                "truck.powertrain.shift.traction_interruption_s",
                t,
                0.0,
                5.0,
            )?;
        }
        Ok(())
    }
}

/// Shift-speed vectors of eqs 20–21 in m/s (the thesis writes them in km/h).
///
/// `up[k]`: speed above which gear k+1 (0-based k → k+1) is taken; `down[k]`: speed below which
/// gear k is taken from gear k+1. `wheel_radius_m` is the driven tyres' rolling radius.
#[derive(Debug, Clone, PartialEq)]
pub struct ShiftSpeeds {
    /// Upshift speeds [m/s], one per gear pair.
    pub up: Vec<f64>,
    /// Downshift speeds [m/s], one per gear pair.
    pub down: Vec<f64>,
}

/// Eqs 20–21: `upshift = f·(w_up·π/30·R)/(i_{k+1}·i_final)`, `downshift = f·(w_down·π/30·R)/(i_k·i_final)`.
pub fn shift_speeds(
    s: &ShiftSettings,
    ratios: &[f64],
    final_drive: f64,
    wheel_radius_m: f64,
) -> ShiftSpeeds {
    let n = ratios.len();
    let w_up = crate::units::rpm_to_radps(s.upshift_reference_rpm);
    let w_dn = crate::units::rpm_to_radps(s.downshift_reference_rpm);
    let mut up = Vec::with_capacity(n.saturating_sub(1));
    let mut down = Vec::with_capacity(n.saturating_sub(1));
    for k in 0..n.saturating_sub(1) {
        up.push(s.shift_factor * w_up * wheel_radius_m / (ratios[k + 1] * final_drive));
        down.push(s.shift_factor * w_dn * wheel_radius_m / (ratios[k] * final_drive));
    }
    ShiftSpeeds { up, down }
}

/// Thesis schedule with hysteresis: from the previous gear, shift up while the speed is at or
/// above the upshift speed, down while below the downshift speed (0-based gears).
#[inline]
pub fn schedule_gear(sp: &ShiftSpeeds, prev: usize, v_mps: f64) -> usize {
    let mut g = prev;
    while g < sp.up.len() && v_mps >= sp.up[g] {
        g += 1;
    }
    while g > 0 && v_mps < sp.down[g - 1] {
        g -= 1;
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq20_arithmetic() {
        // Thesis eq 20 in km/h: 0.8·(2100·3.6·π·R/30)/(i2·i_f).
        let r = 0.5;
        let ratios = [14.93, 11.64, 9.02];
        let sp = shift_speeds(&ShiftSettings::default(), &ratios, 2.59, r);
        let up_kmh = 0.8 * (2100.0 * 3.6 * std::f64::consts::PI * r / 30.0) / (11.64 * 2.59);
        assert!((sp.up[0] * 3.6 - up_kmh).abs() < 1e-9);
        let dn_kmh = 0.8 * (1900.0 * 3.6 * std::f64::consts::PI * r / 30.0) / (14.93 * 2.59);
        assert!((sp.down[0] * 3.6 - dn_kmh).abs() < 1e-9);
        assert!(sp.up[0] > sp.down[0], "hysteresis");
    }

    #[test]
    fn hysteresis_holds_gear_between_thresholds() {
        let sp = ShiftSpeeds {
            up: vec![5.0, 10.0],
            down: vec![3.0, 7.0],
        };
        assert_eq!(schedule_gear(&sp, 0, 4.0), 0);
        assert_eq!(schedule_gear(&sp, 1, 4.0), 1); // stays in 2nd between down (3) and up
        assert_eq!(schedule_gear(&sp, 0, 11.0), 2);
        assert_eq!(schedule_gear(&sp, 2, 8.0), 2);
        assert_eq!(schedule_gear(&sp, 2, 6.0), 1);
        assert_eq!(schedule_gear(&sp, 2, 1.0), 0);
    }
}
