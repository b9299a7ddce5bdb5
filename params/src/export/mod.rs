//! Exports of the table for people and the ground station (`std` only): the JSON metadata and the
//! Markdown page `docs/params.md`. Both use the reference vehicle's defaults unless given another.

mod json;
mod markdown;

pub use json::{metadata_json, metadata_json_for};
pub use markdown::{DOC_PATH, markdown_doc};

use crate::meta::{ParamMeta, ParamType};

/// A value as the docs show it: `0.05`, `1 (on)`, `0 (geometric)`.
fn show_value(m: &ParamMeta, value: f32) -> String {
    match m.ty {
        ParamType::Bool | ParamType::Enum(_) => match m.ty.labels().get(value as usize) {
            Some(label) => format!("{value} ({label})"),
            None => format!("{value}"),
        },
        ParamType::Float | ParamType::Int => format!("{value}"),
    }
}
