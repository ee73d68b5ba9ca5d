//! The truck's ride data ([`TruckRide`], its defaults sourced in `data/README.md`) as the
//! ride-comfort constraint's own parameter structs.

use crate::constraints::ride::DEFAULT_TYRE_C_NS_PER_M;
use crate::constraints::{AxleRideParams, CabSeatParams};
use crate::truck::{CabSeat, TruckRide};

/// The seat and cab.
pub fn cab_seat(c: &CabSeat) -> CabSeatParams {
    CabSeatParams {
        seat_mass_kg: c.seat_mass_kg,
        seat_k_n_per_m: c.seat_k_n_per_m,
        seat_c_ns_per_m: c.seat_c_ns_per_m,
        cab_mass_kg: c.cab_mass_kg,
        cab_mount_k_n_per_m: c.cab_mount_k_n_per_m,
        cab_mount_c_ns_per_m: c.cab_mount_c_ns_per_m,
    }
}

/// The steer axle with `tyre_count` tyres of vertical stiffness `tyre_k_n_per_m` [N/m] each.
pub fn front_axle(r: &TruckRide, tyre_k_n_per_m: f64, tyre_count: u32) -> AxleRideParams {
    AxleRideParams {
        axle_mass_kg: r.front_axle_mass_kg,
        suspension_k_n_per_m: r.front_suspension_k_n_per_m,
        suspension_c_ns_per_m: r.front_suspension_c_ns_per_m,
        tyre_k_n_per_m,
        tyre_c_ns_per_m: DEFAULT_TYRE_C_NS_PER_M,
        tyre_count,
    }
}

/// The drive axle with `tyre_count` tyres of vertical stiffness `tyre_k_n_per_m` [N/m] each.
pub fn rear_axle(r: &TruckRide, tyre_k_n_per_m: f64, tyre_count: u32) -> AxleRideParams {
    AxleRideParams {
        axle_mass_kg: r.rear_axle_mass_kg,
        suspension_k_n_per_m: r.rear_suspension_k_n_per_m,
        suspension_c_ns_per_m: r.rear_suspension_c_ns_per_m,
        tyre_k_n_per_m,
        tyre_c_ns_per_m: DEFAULT_TYRE_C_NS_PER_M,
        tyre_count,
    }
}
