//! The JSON channels' schemas (`jsonschema`), made from the message they describe: one property
//! per field of the MAVLink message, typed by its serde form (numbers, integers, strings for enum
//! values, arrays for fixed-size fields). The field meanings are MAVLink's (common set) and our
//! dialect's (`protocol/mavlink/cybflight.xml`).

use serde_json::{Map, Value, json};

/// The JSON Schema type of a value.
fn type_of(v: &Value) -> Value {
    match v {
        Value::Null => json!({"type": "null"}),
        Value::Bool(_) => json!({"type": "boolean"}),
        Value::Number(n) if n.is_f64() => json!({"type": "number"}),
        Value::Number(_) => json!({"type": "integer"}),
        Value::String(_) => json!({"type": "string"}),
        Value::Array(a) => match a.first() {
            Some(first) => json!({"type": "array", "items": type_of(first)}),
            None => json!({"type": "array"}),
        },
        Value::Object(o) => {
            let properties: Map<String, Value> = o.iter().map(|(k, v)| (k.clone(), type_of(v))).collect();
            json!({"type": "object", "properties": properties})
        }
    }
}

/// The schema of the message `name` whose fields serialise as `fields` (an object).
pub fn schema(name: &str, fields: &Value) -> Value {
    let description =
        format!("The fields of the MAVLink message {name} (common set or the cybflight dialect).");
    described(name, &description, fields)
}

/// The schema titled `name`, saying `description`, of a message whose fields serialise as
/// `fields` (an object).
pub fn described(name: &str, description: &str, fields: &Value) -> Value {
    let mut s = type_of(fields);
    if let Value::Object(o) = &mut s {
        o.insert("$schema".into(), json!("https://json-schema.org/draft/2020-12/schema"));
        o.insert("title".into(), json!(name));
        o.insert("description".into(), json!(description));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_become_typed_properties() {
        let s = schema("X", &json!({"a": 1.5, "n": 3, "e": "MAV_STATE_ACTIVE", "v": [1.0, 2.0]}));
        assert_eq!(s["title"], "X");
        assert_eq!(s["properties"]["a"]["type"], "number");
        assert_eq!(s["properties"]["n"]["type"], "integer");
        assert_eq!(s["properties"]["e"]["type"], "string");
        assert_eq!(s["properties"]["v"]["items"]["type"], "number");
    }
}
