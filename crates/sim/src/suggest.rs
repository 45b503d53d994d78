//! "Did you mean …?": the closest of the known names to a mistyped one.

/// The known name closest to `typed` by edit distance, if one is close (at most 3 edits, or a
/// third of its length).
pub fn closest<'a>(typed: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    known
        .into_iter()
        .map(|n| (strsim::levenshtein(typed, n), n))
        .min()
        .filter(|(d, n)| *d <= 3.max(n.len() / 3))
        .map(|(_, n)| n)
}

/// `"did you mean `NAME`? "` for the [`closest`] known name, `""` when none is close.
pub fn did_you_mean<'a>(typed: &str, known: impl IntoIterator<Item = &'a str>) -> String {
    closest(typed, known).map_or(String::new(), |n| format!("did you mean `{n}`? "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_near_miss_is_suggested_and_a_far_one_is_not() {
        let known = ["paper", "paper-6dof-level", "depth-pid-step"];
        assert_eq!(did_you_mean("papr", known), "did you mean `paper`? ");
        assert_eq!(
            did_you_mean("depth-pid-stp", known),
            "did you mean `depth-pid-step`? "
        );
        assert_eq!(did_you_mean("survey", known), "");
    }
}
