//! `tyreopt vehicles`: the embedded vehicles with their axle groups, masses and static loads at
//! full payload.

use anyhow::Result;
use clap::Args;
use serde::Serialize;
use tyreopt::truck::{LoadType, TruckSpec};
use tyreopt::units::G;

#[derive(Args, Debug)]
pub struct VehiclesArgs {
    /// Output format: table or json.
    #[arg(long, value_enum, default_value = "table")]
    pub format: crate::args::Format,
}

/// One axle group of a listed vehicle.
#[derive(Serialize, Debug)]
struct GroupRow {
    /// `steer`, `drive`, `tag` or `trailer`.
    position: &'static str,
    /// `rigid`, `tractor` or `semitrailer`.
    unit: &'static str,
    axles: u32,
    tyres: u32,
    /// Static load at full payload, liquid load [kg].
    load_full_kg: f64,
    /// Technically permitted load of the group [kg].
    permitted_kg: f64,
    /// The truck's axles: position behind the front axle [m] (absent for the semitrailer's
    /// group).
    #[serde(skip_serializing_if = "Option::is_none")]
    x_m: Option<f64>,
}

/// One listed vehicle.
#[derive(Serialize, Debug)]
struct VehicleRow {
    /// The `--vehicle` name.
    vehicle: &'static str,
    description: String,
    /// Curb mass of every unit [kg].
    curb_mass_kg: f64,
    payload_capacity_kg: f64,
    /// Permitted gross (combination) mass [kg].
    gross_permitted_kg: f64,
    /// Curb mass + payload capacity [kg].
    gross_full_kg: f64,
    axle_groups: Vec<GroupRow>,
}

fn row(vehicle: &'static str, t: &TruckSpec) -> VehicleRow {
    let cap = t.payload_capacity();
    let l = t.axle_loads(cap, LoadType::Liquid);
    let unit = if t.is_tractor() { "tractor" } else { "rigid" };
    let mut groups = vec![GroupRow {
        position: "steer",
        unit,
        axles: 1,
        tyres: t.tyres_front,
        load_full_kg: l.front_n / G,
        permitted_kg: t.limits.front_axle_kg,
        x_m: Some(0.0),
    }];
    // the rear group axle by axle: the drive axle, then a tag or second drive axle
    for a in t.rear_group() {
        groups.push(GroupRow {
            position: a.position(),
            unit,
            axles: 1,
            tyres: a.tyres,
            load_full_kg: a.share * l.rear_n / G,
            permitted_kg: a.permitted_kg,
            x_m: Some(a.x_m),
        });
    }
    let mut curb = t.curb_mass_kg;
    if let Some(s) = &t.semitrailer {
        curb += s.curb_mass_kg;
        groups.push(GroupRow {
            position: "trailer",
            unit: s.unit(),
            axles: s.axles,
            tyres: s.tyres(),
            load_full_kg: l.trailer_n / G,
            permitted_kg: s.permitted_group_kg,
            x_m: None,
        });
    }
    VehicleRow {
        vehicle,
        description: t.name.clone(),
        curb_mass_kg: curb,
        payload_capacity_kg: cap,
        gross_permitted_kg: t.limits.gross_kg,
        gross_full_kg: l.mass_kg,
        axle_groups: groups,
    }
}

pub fn run(a: &VehiclesArgs) -> Result<()> {
    let rows = tyreopt::scenario::VEHICLES
        .iter()
        .map(|(name, _)| Ok(row(name, &tyreopt::scenario::embedded_vehicle(name)?)))
        .collect::<Result<Vec<_>>>()?;
    match a.format {
        crate::args::Format::Json => println!("{}", serde_json::to_string_pretty(&rows)?),
        _ => {
            let mut s = String::new();
            for r in &rows {
                s.push_str(&format!(
                    "{}  {}\n  curb {:.0} kg, payload up to {:.0} kg, gross {:.0} kg fully loaded (permitted {:.0} kg)\n",
                    r.vehicle,
                    r.description,
                    r.curb_mass_kg,
                    r.payload_capacity_kg,
                    r.gross_full_kg,
                    r.gross_permitted_kg
                ));
                for g in &r.axle_groups {
                    let at = g.x_m.map_or(String::new(), |x| format!(" at {x:.2} m"));
                    s.push_str(&format!(
                        "  {:<7} {:<11} {} axle(s), {:>2} tyres, {:>6.0} kg at full load (permitted {:.0} kg){at}\n",
                        g.position, g.unit, g.axles, g.tyres, g.load_full_kg, g.permitted_kg
                    ));
                }
                s.push('\n');
            }
            print!("{s}");
        }
    }
    Ok(())
}
