//! [`parse`]: a parameter file's text to a [`ParamFile`], or every problem in it.

use super::convert::param_value;
use super::error::{ParamFileError, ParamFileErrors, Problem};
use super::suggest::closest_name;
use super::{ParamEntry, ParamFile};
use crate::table::ParamId;
use std::collections::BTreeSet;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// Reads the parameter file `text`; `file` is its name, used in every message.
///
/// Returns every entry, in file order with its 1-based line, when the whole file is valid;
/// otherwise every problem found ([`Problem`]), each at its line, in line order. A problem is
/// malformed TOML (a duplicate key included), a key that names no parameter, a table, or a value
/// the parameter cannot take (the [module docs](super) list the rules). The values are checked
/// one by one, as the vehicle checks a `PARAM_SET`; their combination is checked against the
/// vehicle's other values by [`check_combination`](super::check_combination).
///
/// After malformed TOML the parser recovers and the keys on other lines are still checked, so one
/// pass reports every problem; a line with a TOML error gets that one message (the parser's first
/// about it), and a key on it or whose value holds an error is not checked further.
pub fn parse(text: &str, file: &str) -> Result<ParamFile, ParamFileErrors> {
    let lines = LineStarts::new(text);
    let (document, mut toml_errors) = DeTable::parse_recoverable(text);
    toml_errors.sort_by_key(|error| error.span().map_or(text.len(), |span| span.start));
    let malformed = !toml_errors.is_empty();
    let mut errors = Vec::new();
    let mut malformed_lines = BTreeSet::new();
    let mut malformed_offsets = Vec::new();
    for error in toml_errors {
        let offset = error.span().map_or(text.len(), |span| span.start);
        malformed_offsets.push(offset);
        let (line, column) = lines.line_and_column(text, offset);
        // The parser's first complaint about a line is the one that matters; the rest follow from it.
        if !malformed_lines.insert(line) {
            continue;
        }
        let problem = Problem::Toml { column, message: error.message().to_string() };
        errors.push(ParamFileError { file: file.to_string(), line, problem });
    }
    let mut keys: Vec<_> = document.get_ref().iter().collect();
    // The map is sorted by name; the spans give the file order back.
    keys.sort_by_key(|(key, _)| key.span().start);
    let mut entries = Vec::new();
    for (key, value) in keys {
        let line = lines.line(key.span().start);
        // Inclusive: an unclosed value's error sits just past its end.
        let key_to_value = key.span().start..=value.span().end.max(key.span().end);
        if malformed_lines.contains(&line) || malformed_offsets.iter().any(|o| key_to_value.contains(o)) {
            continue;
        }
        match entry(key.get_ref(), value, text) {
            Ok((id, value)) => entries.push(ParamEntry { id, value, line }),
            Err(problem) => errors.push(ParamFileError { file: file.to_string(), line, problem }),
        }
    }
    if errors.is_empty() {
        return Ok(ParamFile { file: file.to_string(), entries });
    }
    // Stable: problems on one line keep the order they were found in.
    errors.sort_by_key(|e| e.line);
    let accepted = if malformed { Vec::new() } else { entries };
    Err(ParamFileErrors { errors, accepted: ParamFile { file: file.to_string(), entries: accepted } })
}

/// The parameter and value of the top-level key `name` holding `value`.
fn entry(name: &str, value: &Spanned<DeValue<'_>>, text: &str) -> Result<(ParamId, f32), Problem> {
    let Some(id) = ParamId::from_name(name) else {
        return Err(match value.get_ref() {
            DeValue::Table(table) => {
                let mut inner: Vec<_> = table.keys().collect();
                inner.sort_by_key(|key| key.span().start);
                let keys = inner.iter().map(|k| k.get_ref().to_string()).collect();
                Problem::Table { name: name.to_string(), keys }
            }
            _ => Problem::UnknownName { name: name.to_string(), suggestion: closest_name(name) },
        });
    };
    let written = text.get(value.span()).and_then(|w| w.lines().next()).unwrap_or("").trim();
    Ok((id, param_value(id, value.get_ref(), written)?))
}

/// The byte offset at which each line starts, to turn the parser's offsets into lines.
struct LineStarts(Vec<usize>);

impl LineStarts {
    fn new(text: &str) -> Self {
        let after_newlines = text.match_indices('\n').map(|(i, _)| i + 1);
        Self(core::iter::once(0).chain(after_newlines).collect())
    }

    /// The 1-based line holding byte `offset` (an offset at the end is on the last line).
    fn line(&self, offset: usize) -> usize {
        // The number of line starts at or before `offset`; the first is 0, so it is at least 1.
        self.0.partition_point(|&start| start <= offset)
    }

    /// The 1-based line and column (in characters) of byte `offset` of `text`.
    fn line_and_column(&self, text: &str, offset: usize) -> (usize, usize) {
        let line = self.line(offset);
        let start = self.0[line - 1];
        let column = text.get(start..offset.min(text.len())).map_or(0, |s| s.chars().count());
        (line, column + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_become_lines_and_columns() {
        let text = "a = 1\nµ = 2\n\nb";
        let lines = LineStarts::new(text);
        assert_eq!(lines.line(0), 1);
        assert_eq!(lines.line(5), 1, "the newline belongs to its line");
        assert_eq!(lines.line(6), 2);
        assert_eq!(lines.line_and_column(text, 10), (2, 4), "columns count characters");
        assert_eq!(lines.line(13), 3);
        assert_eq!(lines.line_and_column(text, text.len()), (4, 2));
    }
}
