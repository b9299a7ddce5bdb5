//! For ARM targets only (host builds of the workspace get the stub `main`, no linker script and no
//! generated source):
//!
//! - links the firmware with cortex-m-rt's `link.x` and this crate's `memory.x`;
//! - embeds the MPC problem instances of [`INSTANCES`] (the format is in `docs/mpc.md`): the JSON is
//!   parsed here and written to `$OUT_DIR/mpc_instances.rs` as `static` arrays of `f32`, which
//!   `src/mpc_instances.rs` includes, so the target holds them in flash and needs no heap or parser.
//!
//! Every number is parsed as serde_json parses it for the host reader (`tools/src/mpc_instances.rs`,
//! as `f64` then cast to `f32`) and written as the `f32`'s bits, so the firmware poses bit for bit the
//! problems the host benchmark poses.

use serde_json::Value;
use std::env;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The instance file embedded, relative to this crate.
const INSTANCES: &str = "../../tools/mpc-instances/figure8_timeopt.json";

/// State dimension of the MPC (`cyb_core::control::mpc::NX`).
const NX: usize = 10;

/// The solver's compile-time maximum horizon (`cyb_core::control::mpc::MAX_HORIZON`).
const MAX_HORIZON: usize = 20;

fn main() {
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed={INSTANCES}");
    if env::var("CARGO_CFG_TARGET_ARCH").as_deref() == Ok("arm") {
        // `link.x` includes `memory.x`, which the linker finds in this crate's directory.
        let dir = env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
        println!("cargo:rustc-link-search={dir}");
        println!("cargo:rustc-link-arg-bins=-Tlink.x");

        let path = Path::new(&dir).join(INSTANCES);
        let source = match generate(&path) {
            Ok(source) => source,
            Err(e) => panic!("{}: {e}", path.display()),
        };
        let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("mpc_instances.rs");
        std::fs::write(&out, source).unwrap_or_else(|e| panic!("writing {}: {e}", out.display()));
    }
}

/// The field `key` of `v`, or an error naming it.
fn field<'a>(v: &'a Value, key: &str) -> Result<&'a Value, String> {
    v.get(key).ok_or_else(|| format!("missing field `{key}`"))
}

/// An `f32` literal that is exactly `x` (as its bits).
fn lit(x: f32) -> Result<String, String> {
    if !x.is_finite() {
        return Err(format!("non-finite number {x}"));
    }
    Ok(format!("f32::from_bits({:#010x})", x.to_bits()))
}

/// `v` as an `f32` (serde_json's `f64`, cast as serde casts it).
fn number(v: &Value, what: &str) -> Result<f32, String> {
    v.as_f64().map(|x| x as f32).ok_or_else(|| format!("{what}: not a number"))
}

/// `v` as an array of exactly `len` numbers, written as a Rust array literal.
fn numbers(v: &Value, len: usize, what: &str) -> Result<String, String> {
    let items = v.as_array().ok_or_else(|| format!("{what}: not an array"))?;
    if items.len() != len {
        return Err(format!("{what}: {} entries, expected {len}", items.len()));
    }
    let mut s = String::from("[");
    for (i, x) in items.iter().enumerate() {
        s += &lit(number(x, &format!("{what}[{i}]"))?)?;
        s += ", ";
    }
    s += "]";
    Ok(s)
}

/// `v` as `rows` arrays of `len` numbers each.
fn rows(v: &Value, rows: usize, len: usize, what: &str) -> Result<String, String> {
    let items = v.as_array().ok_or_else(|| format!("{what}: not an array"))?;
    if items.len() != rows {
        return Err(format!("{what}: {} entries, expected {rows}", items.len()));
    }
    let mut s = String::from("[\n");
    for (i, row) in items.iter().enumerate() {
        s += "        ";
        s += &numbers(row, len, &format!("{what}[{i}]"))?;
        s += ",\n";
    }
    s += "    ]";
    Ok(s)
}

/// A `BoundSpec` literal.
fn bounds(v: &Value, what: &str) -> Result<String, String> {
    Ok(format!(
        "BoundSpec {{ thrust_min_n: {}, thrust_max_n: {}, rate_max_radps: {} }}",
        lit(number(field(v, "thrust_min_n")?, what)?)?,
        lit(number(field(v, "thrust_max_n")?, what)?)?,
        numbers(field(v, "rate_max_radps")?, 3, &format!("{what}.rate_max_radps"))?,
    ))
}

/// The generated source for the instance file at `path`.
fn generate(path: &Path) -> Result<String, String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let file: Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;

    let model = field(&file, "model")?;
    let horizon = field(model, "horizon")?.as_u64().ok_or("model.horizon: not an integer")? as usize;
    if horizon != MAX_HORIZON {
        return Err(format!("model.horizon {horizon}: the firmware counts horizons up to {MAX_HORIZON}"));
    }
    let drag = match model.get("drag") {
        None | Some(Value::Null) => "None".to_string(),
        Some(d) => format!(
            "Some(DragSpec {{ rotor_drag_coeff: {}, body_drag_coeff: {}, thrust_coeff: {}, rotor_count: {} }})",
            numbers(field(d, "rotor_drag_coeff")?, 2, "model.drag.rotor_drag_coeff")?,
            numbers(field(d, "body_drag_coeff")?, 3, "model.drag.body_drag_coeff")?,
            lit(number(field(d, "thrust_coeff")?, "model.drag.thrust_coeff")?)?,
            lit(number(field(d, "rotor_count")?, "model.drag.rotor_count")?)?,
        ),
    };
    let position_cost = match file.get("position_cost") {
        None => "contour",
        Some(v) => v.as_str().ok_or("position_cost: not a string")?,
    };
    let w = field(&file, "weights")?;
    let weight = |key: &str| -> Result<String, String> { lit(number(field(w, key)?, key)?) };
    let clamp = match file.get("clamp_bounds") {
        None | Some(Value::Null) => "None".to_string(),
        Some(b) => format!("Some({})", bounds(b, "clamp_bounds")?),
    };
    let source = field(&file, "source")?.as_str().ok_or("source: not a string")?;

    let mut s = String::new();
    let _ = writeln!(s, "// Generated by build.rs from {INSTANCES}; do not edit.\n");
    let _ = writeln!(s, "/// Stages of each instance (its references have `HORIZON + 1`).");
    let _ = writeln!(s, "pub const HORIZON: usize = {horizon};\n");
    let _ = writeln!(s, "/// The file's header: model, weights and bounds.");
    let _ = writeln!(s, "pub static FILE: InstanceFile = InstanceFile {{");
    let _ = writeln!(s, "    source: {source:?},");
    let _ = writeln!(s, "    quadratic: {},", position_cost == "quadratic");
    let _ = writeln!(
        s,
        "    model: ModelSpec {{ mass_kg: {}, dt_s: {}, drag: {drag} }},",
        lit(number(field(model, "mass_kg")?, "model.mass_kg")?)?,
        lit(number(field(model, "dt_s")?, "model.dt_s")?)?,
    );
    let _ = writeln!(
        s,
        "    weights: WeightSpec {{ contour: {}, lag: {}, velocity: {}, tilt: {}, yaw: {}, thrust: {}, \
         rate: {}, terminal_scale: {}, bound_penalty: {} }},",
        weight("contour")?,
        weight("lag")?,
        weight("velocity")?,
        weight("tilt")?,
        weight("yaw")?,
        weight("thrust")?,
        numbers(field(w, "rate")?, 3, "weights.rate")?,
        weight("terminal_scale")?,
        weight("bound_penalty")?,
    );
    let _ = writeln!(s, "    bounds: {},", bounds(field(&file, "bounds")?, "bounds")?);
    let _ = writeln!(s, "    clamp_bounds: {clamp},");
    let _ = writeln!(s, "}};\n");

    let instances = field(&file, "instances")?.as_array().ok_or("instances: not an array")?;
    if instances.is_empty() {
        return Err("instances: empty".into());
    }
    let _ = writeln!(s, "/// The problems.");
    let _ = writeln!(s, "pub static INSTANCES: [Instance; {}] = [", instances.len());
    for (i, inst) in instances.iter().enumerate() {
        let f = |key: &str| field(inst, key).map_err(|e| format!("instances[{i}]: {e}"));
        let at = |key: &str| format!("instances[{i}].{key}");
        let _ = writeln!(s, "  Instance {{");
        let _ = writeln!(s, "    x0: {},", numbers(f("x0")?, NX, &at("x0"))?);
        let _ = writeln!(s, "    p_ref: {},", rows(f("p_ref")?, horizon + 1, 3, &at("p_ref"))?);
        let _ = writeln!(s, "    v_ref: {},", rows(f("v_ref")?, horizon + 1, 3, &at("v_ref"))?);
        let _ = writeln!(s, "    q_ref: {},", rows(f("q_ref")?, horizon + 1, 4, &at("q_ref"))?);
        let _ = writeln!(s, "    u_ref: {},", rows(f("u_ref")?, horizon, 4, &at("u_ref"))?);
        let _ = writeln!(s, "    u_warm: {},", rows(f("u_warm")?, horizon, 4, &at("u_warm"))?);
        let _ = writeln!(s, "  }},");
    }
    let _ = writeln!(s, "];");
    Ok(s)
}
