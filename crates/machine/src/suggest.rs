//! "Did you mean ...?" for unknown keys.

/// The known key that `unknown` most obviously meant, if there is one.
///
/// A candidate is accepted when it differs only in case, is within a small edit distance
/// (typos such as `perod_us`), or one name is an abbreviation (subsequence) of the other
/// (`max_acel` for `max_acceleration_mm_s2`, `max_velocity` without the unit). When several
/// candidates fit equally well there is no obvious one and `None` is returned.
pub(crate) fn nearest<'k>(unknown: &str, known: &[&'k str]) -> Option<&'k str> {
    let lower = unknown.to_lowercase();
    let lowered: Vec<(String, &'k str)> = known.iter().map(|k| (k.to_lowercase(), *k)).collect();

    if let Some((_, k)) = lowered.iter().find(|(l, _)| *l == lower) {
        return Some(k);
    }

    let close: Vec<(usize, &'k str)> = lowered
        .iter()
        .map(|(l, k)| (levenshtein(&lower, l), *k))
        .filter(|(d, _)| *d <= 2 && *d * 2 < lower.chars().count())
        .collect();
    if let Some(k) = unique_best(close, |(d, _)| *d) {
        return Some(k);
    }

    if lower.chars().count() < 3 {
        return None;
    }
    let abbreviations: Vec<(usize, &'k str)> = lowered
        .iter()
        .filter(|(l, _)| is_subsequence(&lower, l) || is_subsequence(l, &lower))
        .map(|(l, k)| (common_prefix(&lower, l), *k))
        .collect();
    unique_best(abbreviations, |(prefix, _)| usize::MAX - prefix)
}

/// The candidate with the smallest `score`, if exactly one has it.
fn unique_best<'k>(
    candidates: Vec<(usize, &'k str)>,
    score: impl Fn(&(usize, &'k str)) -> usize,
) -> Option<&'k str> {
    let best = candidates.iter().map(&score).min()?;
    let mut winners = candidates.iter().filter(|c| score(c) == best);
    let first = winners.next()?;
    winners.next().is_none().then_some(first.1)
}

fn is_subsequence(short: &str, long: &str) -> bool {
    let mut rest = long.chars();
    short.chars().all(|c| rest.any(|l| l == c))
}

fn common_prefix(a: &str, b: &str) -> usize {
    a.chars().zip(b.chars()).take_while(|(x, y)| x == y).count()
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitute = diagonal + usize::from(ca != *cb);
            diagonal = row[j + 1];
            row[j + 1] = substitute.min(row[j] + 1).min(diagonal + 1);
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    const AXIS: &[&str] = &[
        "max_velocity_mm_s",
        "max_acceleration_mm_s2",
        "max_jerk_mm_s3",
        "max_rapid_mm_s",
    ];
    const MODES: &[&str] = &["DYNNORM", "DYNPOS", "DYNROUGH", "DYNSEMIFIN", "DYNFINISH"];

    #[test]
    fn abbreviation_and_missing_unit() {
        assert_eq!(nearest("max_acel", AXIS), Some("max_acceleration_mm_s2"));
        assert_eq!(nearest("max_velocity", AXIS), Some("max_velocity_mm_s"));
        assert_eq!(nearest("max_jerk_mm_s", AXIS), Some("max_jerk_mm_s3"));
    }

    #[test]
    fn typos_and_case() {
        assert_eq!(nearest("max_jerk_mm_s4", AXIS), Some("max_jerk_mm_s3"));
        assert_eq!(nearest("dynnorm", MODES), Some("DYNNORM"));
        assert_eq!(nearest("DYNFIN", MODES), Some("DYNFINISH"));
        assert_eq!(
            nearest("perod_us", &["period_us", "lookahead_blocks"]),
            Some("period_us")
        );
    }

    #[test]
    fn no_obvious_candidate() {
        assert_eq!(nearest("max", AXIS), None);
        assert_eq!(nearest("spindle", AXIS), None);
        assert_eq!(nearest("w", &["x", "y", "z", "a", "b", "c"]), None);
    }

    #[test]
    fn edit_distance() {
        assert_eq!(levenshtein("kitten", "sitting"), 3);
        assert_eq!(levenshtein("", "abc"), 3);
    }
}
