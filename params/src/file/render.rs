//! [`render`]: values as a parameter file, each under a comment from the table's metadata.

use super::value_text::value_to_string;
use crate::meta::{Group, ParamMeta, ParamType};
use crate::refusal::write_allowed;
use crate::table::{COUNT, ParamId};
use std::fmt::Write;

/// Width, in characters, that comment lines are wrapped to (a single longer word stays whole).
const COMMENT_COLUMNS: usize = 100;

/// A parameter file holding `values`, with `header` as its leading comment.
///
/// Each line of `header` becomes a `# ` comment line at the top (an empty `header` writes none).
/// Then, for every group of the table that has a value, in table order: a `# --- group ---` line
/// and the group's description, and for each of its parameters in table order a comment (type,
/// range and unit or the labels with their values, the reboot flag, the description wrapped at
/// 100 columns) and the line `NAME = value`, the value written by [`value_to_string`].
///
/// `values` may hold any subset of the parameters, in any order; for a parameter given twice the
/// last value counts. Parsing the result gives back exactly the values given, bit for bit, when
/// each is valid for its parameter (see the round-trip test).
pub fn render(values: impl IntoIterator<Item = (ParamId, f32)>, header: &str) -> String {
    let mut by_index: [Option<f32>; COUNT] = [None; COUNT];
    for (id, value) in values {
        by_index[id.index()] = Some(value);
    }
    let mut out = String::new();
    for line in header.lines() {
        push_comment_line(&mut out, line);
    }
    for group in Group::ALL {
        let mut entries = ParamMeta::all()
            .iter()
            .filter(|m| m.group == group)
            .filter_map(|m| Some((m, by_index[m.id.index()]?)));
        let Some(first) = entries.next() else { continue };
        if !out.is_empty() {
            out.push('\n');
        }
        push_comment_line(&mut out, &format!("--- {} ---", group.label()));
        push_wrapped_comment(&mut out, group.description());
        for (m, value) in core::iter::once(first).chain(entries) {
            out.push('\n');
            push_wrapped_comment(&mut out, &summary(m));
            push_wrapped_comment(&mut out, m.description);
            // Writing to a `String` cannot fail.
            writeln!(out, "{} = {}", m.name, value_to_string(m.id, value)).expect("writing to a String");
        }
    }
    out
}

/// The first comment line of an entry: `float, 1 … 200 1/s`, `enum: 0 = geometric, 1 = mpctc`,
/// `bool: 0 = off, 1 = on`, followed by `; reboot required` when it is set.
fn summary(m: &ParamMeta) -> String {
    let mut text = String::from(m.ty.name());
    // Writing to a `String` cannot fail.
    match m.ty {
        ParamType::Float | ParamType::Int => {
            text.push_str(", ");
            write_allowed(&mut text, m).expect("writing to a String");
        }
        ParamType::Bool | ParamType::Enum(_) => {
            text.push_str(": ");
            for (i, label) in m.ty.labels().iter().enumerate() {
                let sep = if i == 0 { "" } else { ", " };
                write!(text, "{sep}{i} = {label}").expect("writing to a String");
            }
        }
    }
    if m.reboot_required {
        text.push_str("; reboot required");
    }
    text
}

/// `text` as `# ` comment lines of at most [`COMMENT_COLUMNS`] characters, broken between words.
fn push_wrapped_comment(out: &mut String, text: &str) {
    let mut line = String::new();
    let mut line_chars = 0;
    for word in text.split_whitespace() {
        let word_chars = word.chars().count();
        // "# " + the line so far + " " + the word.
        if line_chars > 0 && 2 + line_chars + 1 + word_chars > COMMENT_COLUMNS {
            push_comment_line(out, &line);
            line.clear();
            line_chars = 0;
        }
        if line_chars > 0 {
            line.push(' ');
            line_chars += 1;
        }
        line.push_str(word);
        line_chars += word_chars;
    }
    if line_chars > 0 {
        push_comment_line(out, &line);
    }
}

/// One comment line: `# text`, or a bare `#` for an empty one.
fn push_comment_line(out: &mut String, text: &str) {
    out.push('#');
    if !text.is_empty() {
        out.push(' ');
        out.push_str(text);
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ParamId as P;

    #[test]
    fn an_entry_carries_its_metadata() {
        let text = render([(P::IndiRateKx, 100.0), (P::CtlOuter, 0.0), (P::CtlEstimator, 1.0)], "");
        assert!(text.starts_with("# --- Controller selection ---\n"), "{text}");
        assert!(text.contains("\n# float, 1 … 200 1/s\n# Rate-error gain about body x"), "{text}");
        assert!(text.contains("\nINDI_RATE_K_X = 100.0\n"), "{text}");
        assert!(text.contains("\n# enum: 0 = geometric, 1 = mpctc, 2 = nmpc, 3 = nn\n"), "{text}");
        assert!(text.contains("\n# enum: 0 = truth, 1 = eskf; reboot required\n"), "{text}");
        assert!(text.contains("\nCTL_OUTER = 0\n") && text.contains("\nCTL_ESTIMATOR = 1\n"), "{text}");
        assert!(!text.contains("--- Loop rates ---"), "a group without values is left out");
        let selection = text.find("Controller selection").unwrap();
        assert!(selection < text.find("--- INDI inner loop ---").unwrap(), "groups in table order");
    }

    #[test]
    fn the_header_leads_and_comments_stay_within_the_width() {
        let text = render(ParamId::ALL.map(|id| (id, id.meta().min)), "Vehicle 7\n\nfrom the bench");
        assert!(text.starts_with("# Vehicle 7\n#\n# from the bench\n\n# --- Controller selection ---\n"));
        for line in text.lines().filter(|l| l.starts_with('#')) {
            let long_word = line.split(' ').any(|w| w.chars().count() > COMMENT_COLUMNS / 2);
            assert!(line.chars().count() <= COMMENT_COLUMNS || long_word, "{line}");
        }
        assert_eq!(text.lines().filter(|l| l.contains(" = ") && !l.starts_with('#')).count(), COUNT);
    }

    #[test]
    fn the_last_value_given_counts() {
        let text = render([(P::MpcIter, 2.0), (P::MpcIter, 3.0)], "");
        assert!(text.contains("\nMPC_ITER = 3\n") && !text.contains("MPC_ITER = 2"), "{text}");
    }
}
