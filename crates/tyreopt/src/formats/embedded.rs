//! The data files compiled into the binary (`data/`): name → bytes.

use crate::error::{Error, Result};

/// Embedded data files: name → bytes (`None` for an unknown name).
pub fn embedded(name: &str) -> Option<&'static [u8]> {
    Some(match name {
        "longhaul" => include_bytes!("../../../../data/vecto/mission-cycles/LongHaul.vdri"),
        "regional" => include_bytes!("../../../../data/vecto/mission-cycles/RegionalDelivery.vdri"),
        "urban" => include_bytes!("../../../../data/vecto/mission-cycles/UrbanDelivery.vdri"),
        "vecto-12.7l.vmap" => include_bytes!(
            "../../../../data/vecto/generic-40t-longhaul-truck_vecto3.0.1/40t_Long_Haul_Truck.vmap"
        ),
        "vecto-12.7l.vfld" => include_bytes!(
            "../../../../data/vecto/generic-40t-longhaul-truck_vecto3.0.1/40t_Long_Haul_Truck.vfld"
        ),
        "vecto-7.7l.vmap" => include_bytes!(
            "../../../../data/vecto/generic-12t-delivery-truck_vecto3.0.1/12t Delivery Truck.vmap"
        ),
        "vecto-7.7l.vfld" => include_bytes!(
            "../../../../data/vecto/generic-12t-delivery-truck_vecto3.0.1/12t Delivery Truck.vfld"
        ),
        "vehicles/rigid-12t.toml" => include_bytes!("../../../../data/vehicles/rigid-12t.toml"),
        "vecto-truck.vacc" => {
            include_bytes!("../../../../data/vecto/declaration-tables_vecto3.0.1/VACC/Truck.vacc")
        }
        "truck.toml" => include_bytes!("../../../../data/truck.toml"),
        "vehicles/tractor-semitrailer-40t.toml" => {
            include_bytes!("../../../../data/vehicles/tractor-semitrailer-40t.toml")
        }
        "vehicles/rigid-drawbar-36t.toml" => {
            include_bytes!("../../../../data/vehicles/rigid-drawbar-36t.toml")
        }
        "vehicles/tractor-6x2-tag-semitrailer.toml" => {
            include_bytes!("../../../../data/vehicles/tractor-6x2-tag-semitrailer.toml")
        }
        "tyres.toml" => include_bytes!("../../../../data/tyres.toml"),
        "longhaul.toml" => include_bytes!("../../../../data/missions/longhaul.toml"),
        "regional.toml" => include_bytes!("../../../../data/missions/regional.toml"),
        _ => return None,
    })
}

/// An embedded text file.
pub fn embedded_str(name: &str) -> Result<&'static str> {
    let b = embedded(name).ok_or_else(|| Error::Io {
        path: format!("embedded:{name}"),
        message: "no such embedded file".into(),
    })?;
    std::str::from_utf8(b).map_err(|_| Error::parse(format!("embedded:{name}"), 0, "not UTF-8"))
}

/// The report name of an embedded road.
pub fn road_display_name(name: &str) -> &str {
    match name {
        "longhaul" => "LongHaul",
        "regional" => "RegionalDelivery",
        "urban" => "UrbanDelivery",
        n => n,
    }
}
