//! The known parameter name closest to a misspelt one, by edit distance.

use crate::meta::ParamMeta;
use crate::table::ParamId;

/// The parameter whose name is closest to `name`, when it is close enough to be a likely typo.
///
/// Closeness is the Levenshtein distance (insertions, deletions, substitutions, one each) between
/// the upper-cased names, so `indi_rate_k_x` finds `INDI_RATE_K_X` at distance 0. A candidate counts
/// when its distance is at most `1 + len / 4` for a `name` of `len` characters; among equally
/// close candidates the first in table order wins.
pub(crate) fn closest_name(name: &str) -> Option<ParamId> {
    let wanted: Vec<char> = name.chars().map(|c| c.to_ascii_uppercase()).collect();
    let limit = 1 + wanted.len() / 4;
    ParamMeta::all()
        .iter()
        .map(|m| (edit_distance(&wanted, m.name), m.id))
        .filter(|&(distance, _)| distance <= limit)
        // `min_by_key` keeps the first of equal keys: table order breaks ties.
        .min_by_key(|&(distance, _)| distance)
        .map(|(_, id)| id)
}

/// The Levenshtein distance between `a` and `b`, one row of the table at a time.
fn edit_distance(a: &[char], b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    // `row[j]` is the distance between the first `i` characters of `a` and the first `j` of `b`.
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, &ca) in a.iter().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let substitute = diagonal + usize::from(ca != cb);
            diagonal = row[j + 1];
            row[j + 1] = substitute.min(row[j] + 1).min(diagonal + 1);
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ParamId as P;

    fn distance(a: &str, b: &str) -> usize {
        edit_distance(&a.chars().collect::<Vec<_>>(), b)
    }

    #[test]
    fn distance_counts_single_edits() {
        assert_eq!(distance("", "ABC"), 3);
        assert_eq!(distance("ABC", ""), 3);
        assert_eq!(distance("ABC", "ABC"), 0);
        assert_eq!(distance("ABC", "AXC"), 1);
        assert_eq!(distance("AC", "ABC"), 1);
        assert_eq!(distance("KITTEN", "SITTING"), 3);
        assert_eq!(distance("µS", "US"), 1, "characters, not bytes");
    }

    #[test]
    fn a_typo_finds_the_name_and_nonsense_finds_nothing() {
        assert_eq!(closest_name("INDI_RATE_KX"), Some(P::IndiRateKx));
        assert_eq!(closest_name("indi_rate_k_x"), Some(P::IndiRateKx));
        assert_eq!(closest_name("LOOP_INER_HZ"), Some(P::LoopInnerHz));
        assert_eq!(closest_name("INDI_RATE_K"), Some(P::IndiRateKx), "ties go to table order");
        assert_eq!(closest_name("BATTERY_CAPACITY"), None);
        assert_eq!(closest_name("X"), None);
    }
}
