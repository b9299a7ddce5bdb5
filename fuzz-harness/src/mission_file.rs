//! The mission readers and the polynomial file reader (crate docs).
//!
//! The first input byte picks the reader, the rest is the file's text (invalid UTF-8 replaced, as
//! a file read lossily would be). Invariants checked on an `Ok`:
//! - a TOML or YAML mission passes [`Mission::validate`] and survives a trip through
//!   [`to_toml_string`] and [`parse_toml_str`] unchanged;
//! - a polynomial file has only finite coefficients and positive durations, and survives a trip
//!   through [`to_poly_toml`] and [`parse_poly_file`] unchanged, bit for bit.
//!
//! On an `Err`, the message must name the file.

use cyb_missions::format::to_toml_string;
use cyb_missions::upload::poly_file::{parse_poly_file, to_poly_toml};
use cyb_missions::{Mission, parse_toml_str, parse_yaml_str};

/// The display name every reader gets.
const FILE: &str = "fuzz-input";

/// Checks a mission a reader accepted.
fn check_mission(m: &Mission) {
    if let Err(e) = m.validate(FILE) {
        panic!("an accepted mission fails its own validation: {e}\n{m:?}");
    }
    let text = to_toml_string(m, "header\nline two");
    match parse_toml_str(&text, FILE) {
        Ok(back) => assert_eq!(&back, m, "the TOML written does not read back the same:\n{text}"),
        Err(e) => panic!("the TOML written for an accepted mission is refused: {e}\n{text}"),
    }
}

/// The reader chosen by `data[0]` on the rest of `data` (module docs).
pub fn run(data: &[u8]) {
    let Some((&which, text)) = data.split_first() else { return };
    let text = String::from_utf8_lossy(text);
    match which % 3 {
        0 => match parse_toml_str(&text, FILE) {
            Ok(m) => check_mission(&m),
            Err(e) => assert!(e.to_string().contains(FILE), "an error that does not name the file: {e}"),
        },
        1 => match parse_yaml_str(&text, FILE) {
            Ok(m) => check_mission(&m),
            Err(e) => assert!(e.to_string().contains(FILE), "an error that does not name the file: {e}"),
        },
        _ => match parse_poly_file(&text, FILE) {
            Ok(file) => {
                for (i, s) in file.segments.iter().enumerate() {
                    assert!(s.duration_s > 0.0 && s.duration_s.is_finite(), "segment {i}: {s:?}");
                    assert!(s.coeffs.iter().flatten().all(|c| c.is_finite()), "segment {i}: {s:?}");
                }
                let written = to_poly_toml(&file.segments, file.name.as_deref());
                match parse_poly_file(&written, FILE) {
                    Ok(back) => {
                        assert_eq!(back, file, "the file written does not read back the same:\n{written}");
                        let bits = |f: &cyb_missions::upload::poly_file::PolyFile| -> Vec<u32> {
                            f.segments
                                .iter()
                                .flat_map(|s| {
                                    core::iter::once(s.duration_s.to_bits())
                                        .chain(s.coeffs.iter().flatten().map(|c| c.to_bits()))
                                })
                                .collect()
                        };
                        // `-0.0 == 0.0`: compare the bits as well.
                        assert_eq!(bits(&back), bits(&file), "not bit for bit:\n{written}");
                    }
                    Err(e) => panic!("the file written for an accepted one is refused: {e}\n{written}"),
                }
            }
            Err(e) => assert!(e.to_string().contains(FILE), "an error that does not name the file: {e}"),
        },
    }
}
