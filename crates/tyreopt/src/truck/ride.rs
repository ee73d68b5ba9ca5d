//! The truck's vertical-dynamics parameters for the ride-comfort constraint (thesis 3.4.3):
//! masses, suspensions and the cab and seat. Defaults are plausibility values \[U\] of
//! `data/README.md` (no open source tabulates truck cab or seat data).

use crate::error::{Result, check_non_negative, check_positive, check_range};
use serde::{Deserialize, Serialize};

/// Default front (steer) axle unsprung mass \[kg\].
pub const DEFAULT_FRONT_AXLE_MASS_KG: f64 = 700.0;
/// Default front suspension stiffness, both sides [N/m].
pub const DEFAULT_FRONT_SUSPENSION_K_N_PER_M: f64 = 400_000.0;
/// Default front suspension damping, both sides [N·s/m].
pub const DEFAULT_FRONT_SUSPENSION_C_NS_PER_M: f64 = 25_000.0;
/// Default rear (drive) axle unsprung mass \[kg\] [U: drive axle with twin wheels, 900–1 300].
pub const DEFAULT_REAR_AXLE_MASS_KG: f64 = 1_100.0;
/// Default rear air suspension stiffness, both sides [N/m] \[U\].
pub const DEFAULT_REAR_SUSPENSION_K_N_PER_M: f64 = 500_000.0;
/// Default rear suspension damping, both sides [N·s/m] \[U\].
pub const DEFAULT_REAR_SUSPENSION_C_NS_PER_M: f64 = 30_000.0;

/// Seat and cab of the truck.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CabSeat {
    /// Seat frame + effective driver mass \[kg\] (default 100; range 80–120 \[U\]).
    pub seat_mass_kg: f64,
    /// Air-seat suspension stiffness [N/m] (default 7 000; 4–10 kN/m \[U\]).
    pub seat_k_n_per_m: f64,
    /// Air-seat damping [N·s/m] (default 800; 0.3–1.5 kN·s/m \[U\]).
    pub seat_c_ns_per_m: f64,
    /// Cab mass \[kg\] (default 1 100; day to sleeper cab 800–1 500 \[U\]).
    pub cab_mass_kg: f64,
    /// Cab suspension, 4-point total vertical stiffness [N/m] (default 120 000; 60–200 kN/m \[U\]).
    pub cab_mount_k_n_per_m: f64,
    /// Cab suspension total damping [N·s/m] (default 6 000; 3–10 kN·s/m \[U\]).
    pub cab_mount_c_ns_per_m: f64,
}

impl Default for CabSeat {
    fn default() -> Self {
        Self {
            seat_mass_kg: 100.0,
            seat_k_n_per_m: 7_000.0,
            seat_c_ns_per_m: 800.0,
            cab_mass_kg: 1_100.0,
            cab_mount_k_n_per_m: 120_000.0,
            cab_mount_c_ns_per_m: 6_000.0,
        }
    }
}

/// Which ride model the comfort constraint uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum RideModelKind {
    /// The thesis's 4-DOF chain seat – cab – frame share – front axle.
    #[default]
    Quarter,
    /// Half truck: body bounce and pitch on both axles, rear input delayed by wheelbase/speed.
    Half,
}

/// The truck's vertical-dynamics parameters (defaults and sources in `constraints::ride`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TruckRide {
    /// Quarter (thesis) or half truck.
    pub model: RideModelKind,
    /// Seat, driver and cab.
    pub cab_seat: CabSeat,
    /// Front axle unsprung mass with wheels \[kg\].
    pub front_axle_mass_kg: f64,
    /// Front suspension stiffness, both sides [N/m].
    pub front_suspension_k_n_per_m: f64,
    /// Front suspension damping, both sides [N·s/m].
    pub front_suspension_c_ns_per_m: f64,
    /// Rear axle unsprung mass with wheels \[kg\].
    pub rear_axle_mass_kg: f64,
    /// Rear suspension stiffness, both sides [N/m].
    pub rear_suspension_k_n_per_m: f64,
    /// Rear suspension damping, both sides [N·s/m].
    pub rear_suspension_c_ns_per_m: f64,
    /// Cab centre of gravity behind the front axle \[m\] (negative: ahead; cab-over ≈ −0.3).
    pub cab_x_from_front_m: f64,
    /// Body pitch radius of gyration as a fraction of the wheelbase [-] (half truck).
    pub body_pitch_radius_fraction: f64,
}

impl Default for TruckRide {
    fn default() -> Self {
        TruckRide {
            model: RideModelKind::Quarter,
            cab_seat: Default::default(),
            front_axle_mass_kg: DEFAULT_FRONT_AXLE_MASS_KG,
            front_suspension_k_n_per_m: DEFAULT_FRONT_SUSPENSION_K_N_PER_M,
            front_suspension_c_ns_per_m: DEFAULT_FRONT_SUSPENSION_C_NS_PER_M,
            rear_axle_mass_kg: DEFAULT_REAR_AXLE_MASS_KG,
            rear_suspension_k_n_per_m: DEFAULT_REAR_SUSPENSION_K_N_PER_M,
            rear_suspension_c_ns_per_m: DEFAULT_REAR_SUSPENSION_C_NS_PER_M,
            cab_x_from_front_m: -0.3,
            body_pitch_radius_fraction: 0.35,
        }
    }
}

impl TruckRide {
    /// Check the ride parameters once; errors name `truck.ride.<field>`.
    pub fn validate(&self) -> Result<()> {
        let c = &self.cab_seat;
        check_positive("truck.ride.cab_seat.seat_mass_kg", c.seat_mass_kg)?;
        check_positive("truck.ride.cab_seat.seat_k_n_per_m", c.seat_k_n_per_m)?;
        check_non_negative("truck.ride.cab_seat.seat_c_ns_per_m", c.seat_c_ns_per_m)?;
        check_positive("truck.ride.cab_seat.cab_mass_kg", c.cab_mass_kg)?;
        check_positive(
            "truck.ride.cab_seat.cab_mount_k_n_per_m",
            c.cab_mount_k_n_per_m,
        )?;
        check_non_negative(
            "truck.ride.cab_seat.cab_mount_c_ns_per_m",
            c.cab_mount_c_ns_per_m,
        )?;
        check_positive("truck.ride.front_axle_mass_kg", self.front_axle_mass_kg)?;
        check_positive(
            "truck.ride.front_suspension_k_n_per_m",
            self.front_suspension_k_n_per_m,
        )?;
        check_non_negative(
            "truck.ride.front_suspension_c_ns_per_m",
            self.front_suspension_c_ns_per_m,
        )?;
        check_positive("truck.ride.rear_axle_mass_kg", self.rear_axle_mass_kg)?;
        check_positive(
            "truck.ride.rear_suspension_k_n_per_m",
            self.rear_suspension_k_n_per_m,
        )?;
        check_non_negative(
            "truck.ride.rear_suspension_c_ns_per_m",
            self.rear_suspension_c_ns_per_m,
        )?;
        check_range(
            "truck.ride.cab_x_from_front_m",
            self.cab_x_from_front_m,
            -3.0,
            15.0,
        )?;
        check_range(
            "truck.ride.body_pitch_radius_fraction",
            self.body_pitch_radius_fraction,
            0.05,
            1.0,
        )?;
        Ok(())
    }
}
