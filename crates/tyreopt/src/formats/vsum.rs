//! VECTO's summary results (`.vsum`, VECTO-CSV): one row per job × cycle × loading, the energy
//! terms as VECTO 3.x reports them (docs/VECTO-PARITY.md §1 restates what each column means).

use super::Table;
use crate::error::Result;
use serde::Serialize;

/// One `.vsum` row: the columns tyreopt compares with, in VECTO's units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VsumRow {
    /// `Job [-]` (e.g. `3-1`).
    pub job: String,
    /// `Input File [-]`: the job's file stem (e.g. `Class5_Tractor_DECL`; empty when absent).
    pub input_file: String,
    /// `Cycle [-]` (e.g. `LongHaul.vdri`).
    pub cycle: String,
    /// `Mass [kg]`: vehicle mass without payload.
    pub mass_kg: f64,
    /// `Loading [kg]`: payload.
    pub loading_kg: f64,
    /// `time [s]`.
    pub time_s: f64,
    /// `distance [km]`.
    pub distance_km: f64,
    /// `FC-Map [g/km]`: fuel from the map, before corrections.
    pub fc_map_g_per_km: f64,
    /// `FC-Final [g/km]`: after the WHTC and other corrections.
    pub fc_final_g_per_km: f64,
    /// `FC-Final [l/100km]`.
    pub fc_final_l_per_100km: f64,
    /// `E_air [kWh]`.
    pub e_air_kwh: f64,
    /// `E_roll [kWh]`.
    pub e_roll_kwh: f64,
    /// `E_grad [kWh]`.
    pub e_grad_kwh: f64,
    /// `E_inertia [kWh]`: the powertrain's (engine) inertia only.
    pub e_inertia_kwh: f64,
    /// `E_brake [kWh]`: the service brake.
    pub e_brake_kwh: f64,
    /// `E_gbx_axl_loss [kWh]`: gearbox + axle losses.
    pub e_gbx_axl_loss_kwh: f64,
    /// `E_ret_loss [kWh]`: retarder drag.
    pub e_ret_loss_kwh: f64,
    /// `E_clutch_neg [kWh]` (<= 0): the engine's motoring work at the clutch.
    pub e_clutch_neg_kwh: f64,
    /// `E_clutch_pos [kWh]`.
    pub e_clutch_pos_kwh: f64,
    /// `E_aux_sum [kWh]`.
    pub e_aux_kwh: f64,
    /// `E_fcmap_pos [kWh]`: positive engine work at the fuel map.
    pub e_fcmap_pos_kwh: f64,
    /// `DecelerationTimeShare [%]`.
    pub deceleration_time_share_pct: f64,
    /// `a_neg [m/s^2]`: mean deceleration.
    pub a_neg_mps2: f64,
}

/// Parse a `.vsum`: every row whose `Status` is `Success`. Columns by name; a missing column
/// is an error at the header naming it.
pub fn parse_vsum(bytes: &[u8], source_name: &str) -> Result<Vec<VsumRow>> {
    let mut t = Table::open(bytes, source_name)?;
    let c = |t: &Table, name: &str| t.require(&[name], name);
    let job = c(&t, "job")?;
    let cycle = c(&t, "cycle")?;
    let input = t.find(&["input file"]);
    let status = t.find(&["status"]);
    let cols = [
        "mass",
        "loading",
        "time",
        "distance",
        "fc-map",
        "fc-final",
        "e_air",
        "e_roll",
        "e_grad",
        "e_inertia",
        "e_brake",
        "e_gbx_axl_loss",
        "e_ret_loss",
        "e_clutch_neg",
        "e_clutch_pos",
        "e_aux_sum",
        "e_fcmap_pos",
        "decelerationtimeshare",
        "a_neg",
    ];
    // `fc-map` and `fc-final` appear as [g/h], [g/km] and [l/100km]: pick by the raw header.
    let raw = |unit: &str, stem: &str| -> Result<usize> {
        t.header()
            .iter()
            .position(|h| {
                let h = h.to_lowercase();
                h.starts_with(stem) && h.contains(unit)
            })
            .ok_or_else(|| t.header_error(format!("missing column `{stem} [{unit}]`")))
    };
    let fc_map = raw("g/km", "fc-map")?;
    let fc_final = raw("g/km", "fc-final")?;
    let fc_final_l = raw("l/100km", "fc-final")?;
    let mut idx = Vec::with_capacity(cols.len());
    for name in cols {
        idx.push(match name {
            "fc-map" => fc_map,
            "fc-final" => fc_final,
            _ => c(&t, name)?,
        });
    }
    let mut rows = Vec::new();
    while t.next_row() {
        if status.is_some_and(|s| !t.text(s).eq_ignore_ascii_case("success")) {
            continue;
        }
        let v: Vec<f64> = idx
            .iter()
            .zip(cols)
            .map(|(&i, name)| t.num(i, name))
            .collect::<Result<_>>()?;
        rows.push(VsumRow {
            job: t.text(job),
            input_file: input.map(|i| t.text(i)).unwrap_or_default(),
            cycle: t.text(cycle),
            mass_kg: v[0],
            loading_kg: v[1],
            time_s: v[2],
            distance_km: v[3],
            fc_map_g_per_km: v[4],
            fc_final_g_per_km: v[5],
            fc_final_l_per_100km: t.num(fc_final_l, "FC-Final [l/100km]")?,
            e_air_kwh: v[6],
            e_roll_kwh: v[7],
            e_grad_kwh: v[8],
            e_inertia_kwh: v[9],
            e_brake_kwh: v[10],
            e_gbx_axl_loss_kwh: v[11],
            e_ret_loss_kwh: v[12],
            e_clutch_neg_kwh: v[13],
            e_clutch_pos_kwh: v[14],
            e_aux_kwh: v[15],
            e_fcmap_pos_kwh: v[16],
            deceleration_time_share_pct: v[17],
            a_neg_mps2: v[18],
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_class5_vsum_and_its_energy_balance_closes() {
        let b = include_bytes!(
            "../../../../data/vecto/class5-tractor-4x2_vecto3.x/Class5_Tractor_DECL.vsum"
        );
        let rows = parse_vsum(b, "Class5_Tractor_DECL.vsum").unwrap();
        let lh: Vec<_> = rows.iter().filter(|r| r.cycle == "LongHaul.vdri").collect();
        assert_eq!(lh.len(), 3);
        assert_eq!(lh[1].loading_kg, 19_300.0);
        // VECTO's own balance (docs/VECTO-PARITY.md §1): clutch work = road loads + losses +
        // brake, to 0.05 kWh.
        for r in &lh {
            let lhs = r.e_clutch_pos_kwh + r.e_clutch_neg_kwh;
            let rhs = r.e_air_kwh
                + r.e_roll_kwh
                + r.e_grad_kwh
                + r.e_brake_kwh
                + r.e_gbx_axl_loss_kwh
                + r.e_ret_loss_kwh;
            assert!((lhs - rhs).abs() < 0.05, "{} {lhs} {rhs}", r.job);
        }
    }

    #[test]
    fn a_missing_column_is_named() {
        let e = parse_vsum(b"Job [-],Cycle [-]\n1,x\n", "x.vsum").unwrap_err();
        assert!(e.to_string().contains("x.vsum"), "{e}");
        assert!(e.to_string().contains("fc-map"), "{e}");
    }
}
