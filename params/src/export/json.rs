//! The metadata as JSON, for the ground station: one array entry per parameter, every field of the
//! table plus the default.

use crate::meta::ParamMeta;
use crate::param_table::ParamTable;
use cyb_core::vehicle::VehicleParams;
use serde::Serialize;

/// One parameter in the JSON export.
#[derive(Serialize)]
struct EntryJson {
    index: usize,
    name: &'static str,
    /// The Rust identifier, `ParamId::IndiRateKx`.
    id: String,
    group: &'static str,
    #[serde(rename = "type")]
    ty: &'static str,
    mavlink_type: &'static str,
    default: f32,
    min: f32,
    max: f32,
    unit: &'static str,
    reboot_required: bool,
    description: &'static str,
    /// For bool and enum parameters: each value and its label.
    values: Vec<ValueJson>,
}

/// One value of a bool or enum parameter.
#[derive(Serialize)]
struct ValueJson {
    value: u32,
    label: &'static str,
}

/// The metadata of every parameter as a JSON array, with the reference vehicle's defaults.
pub fn metadata_json() -> String {
    metadata_json_for(&VehicleParams::reference())
}

/// The metadata of every parameter as a JSON array, with `vehicle`'s defaults.
pub fn metadata_json_for(vehicle: &VehicleParams) -> String {
    let table = ParamTable::new(vehicle);
    let entries: Vec<EntryJson> = ParamMeta::all()
        .iter()
        .map(|m| EntryJson {
            index: m.id.index(),
            name: m.name,
            id: format!("{:?}", m.id),
            group: m.group.label(),
            ty: m.ty.name(),
            mavlink_type: m.ty.mavlink_type_name(),
            default: table.default_value(m.id),
            min: m.min,
            max: m.max,
            unit: m.unit,
            reboot_required: m.reboot_required,
            description: m.description,
            values: (0u32..).zip(m.ty.labels()).map(|(value, &label)| ValueJson { value, label }).collect(),
        })
        .collect();
    // Cannot fail: plain structs of strings, numbers and bools (a non-finite float would become null).
    serde_json::to_string_pretty(&entries).expect("the metadata serialises")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::COUNT;

    #[test]
    fn json_lists_every_parameter_with_every_field() {
        let v: serde_json::Value = serde_json::from_str(&metadata_json()).unwrap();
        let entries = v.as_array().unwrap();
        assert_eq!(entries.len(), COUNT);
        let k = &entries[ParamMeta::all().iter().position(|m| m.name == "INDI_RATE_K_X").unwrap()];
        assert_eq!(k["type"], "float");
        assert_eq!(k["mavlink_type"], "REAL32");
        assert_eq!(k["default"], 120.0);
        assert_eq!((k["min"].as_f64(), k["max"].as_f64()), (Some(1.0), Some(200.0)));
        assert_eq!(k["unit"], "1/s");
        assert_eq!(k["group"], "INDI inner loop");
        assert_eq!(k["reboot_required"], false);
        assert_eq!(k["id"], "IndiRateKx");
        let outer = entries.iter().find(|e| e["name"] == "CTL_OUTER").unwrap();
        assert_eq!(outer["mavlink_type"], "INT32");
        assert_eq!(outer["values"][1]["label"], "mpctc");
        assert!(entries.iter().all(|e| !e["description"].as_str().unwrap().is_empty()));
    }
}
