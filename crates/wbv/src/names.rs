//! "Did you mean": the one rule by which a misspelt name is matched to a known one.

/// The candidate nearest to `given` by Levenshtein distance, if it is near enough to be a
/// misspelling: at most half the longer name's length, and at least 2 edits are always allowed.
pub fn nearest<'a>(given: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .into_iter()
        .map(|c| (strsim::levenshtein(given, c), c))
        .min()
        .filter(|(d, c)| *d <= (c.chars().count().max(given.chars().count()) / 2).max(2))
        .map(|(_, c)| c)
}

/// " (did you mean 'NAME'?)" for the nearest candidate, or nothing.
pub fn did_you_mean<'a>(given: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    nearest(given, candidates).map(|c| format!(" (did you mean '{c}'?)")).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn misspellings_match_and_strangers_do_not() {
        let known = ["saravanan-half-car", "quarter-car", "rigid-occupant"];
        assert_eq!(nearest("saravana-half-car", known), Some("saravanan-half-car"));
        assert_eq!(nearest("quater-car", known), Some("quarter-car"));
        assert_eq!(nearest("tractor", known), None);
        assert_eq!(did_you_mean("rigid-ocupant", known), " (did you mean 'rigid-occupant'?)");
    }
}
