//! The parameter file reader (crate docs).
//!
//! Invariants checked on an `Ok`: every value passes the check the vehicle applies to a
//! `PARAM_SET` (finite, within the metadata's `[min, max]`, whole for an integer type), no
//! parameter is given twice, and [`render`] then [`parse`] gives back the same values bit for bit.
//! The combination check and the diff against the default table must not panic either. On an
//! `Err`, every problem names the file and a line of it, and the valid entries it keeps satisfy
//! the same checks.

use cyb_core::vehicle::VehicleParams;
use cyb_params::file::{ParamFile, check_combination, diff, parse, render};
use cyb_params::{ParamTable, ParamType};

/// The display name the reader gets.
const FILE: &str = "fuzz-params.toml";

fn check_entries(f: &ParamFile) {
    let mut seen = std::collections::BTreeSet::new();
    for e in f.entries() {
        let m = e.id.meta();
        assert!(seen.insert(e.id), "{} given twice", m.name);
        assert!(e.value.is_finite(), "{} = {}: not finite", m.name, e.value);
        assert!(
            m.min <= e.value && e.value <= m.max,
            "{} = {}: outside {} … {}",
            m.name,
            e.value,
            m.min,
            m.max
        );
        if m.ty != ParamType::Float {
            assert_eq!(e.value.fract(), 0.0, "{} = {}: not whole for {:?}", m.name, e.value, m.ty);
        }
    }
}

/// The reader on `data` as text (module docs).
pub fn run(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let lines = text.lines().count().max(1);
    match parse(&text, FILE) {
        Ok(f) => {
            check_entries(&f);
            let written = render(f.values(), "fuzz");
            let back = match parse(&written, FILE) {
                Ok(back) => back,
                Err(e) => panic!("the file rendered from an accepted one is refused: {e}\n{written}"),
            };
            let mut a: Vec<(usize, u32)> = f.values().map(|(id, v)| (id.index(), v.to_bits())).collect();
            let mut b: Vec<(usize, u32)> = back.values().map(|(id, v)| (id.index(), v.to_bits())).collect();
            a.sort_unstable();
            b.sort_unstable();
            assert_eq!(a, b, "render then parse changed the values:\n{written}");
            let vehicle = VehicleParams::reference();
            let table = ParamTable::new(&vehicle);
            let _ = check_combination(&f, &table);
            let _ = diff(&f, |id| Some(table.get(id)));
        }
        Err(errors) => {
            assert!(!errors.errors().is_empty(), "an Err without a problem");
            for e in errors.errors() {
                let message = e.to_string();
                assert!(message.starts_with(FILE), "a problem that does not name the file: {message}");
                // Line numbers are 1-based and inside the file (one past the end for an unclosed value).
                assert!((1..=lines + 1).contains(&e.line), "line {} of {lines}: {message}", e.line);
            }
            check_entries(errors.accepted());
        }
    }
}
