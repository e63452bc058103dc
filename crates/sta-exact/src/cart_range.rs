//! The cart's range against its own move, for every exact design (`docs/theory.md` (T4.6)):
//! the cart starts at `x0(0) = 0` and ends at `x0(tf) = d`, so a limit that excludes either is a
//! contradiction whatever the plant does (bad input), not a search that found nothing.

/// The first of `x_min`, `x_max` (m) that excludes the start or the end of a move of `d`
/// metres, as `(name, value, reason)` for an invalid-input error; `None` when both admit them.
pub(crate) fn contradiction(
    d: f64,
    x_min: Option<f64>,
    x_max: Option<f64>,
) -> Option<(&'static str, f64, &'static str)> {
    let (lo, hi) = (d.min(0.0), d.max(0.0));
    if let Some(x) = x_min.filter(|&x| x > lo) {
        return Some((
            "x_min",
            x,
            "lies above the start x0(0) = 0 or the end x0(tf) = d, which the cart must reach",
        ));
    }
    x_max.filter(|&x| x < hi).map(|x| {
        (
            "x_max",
            x,
            "lies below the start x0(0) = 0 or the end x0(tf) = d, which the cart must reach",
        )
    })
}

#[cfg(test)]
mod tests {
    use super::contradiction;

    #[test]
    fn a_range_must_hold_both_ends_of_the_move() {
        assert_eq!(contradiction(2.0, Some(0.0), Some(2.0)), None);
        assert_eq!(
            contradiction(2.0, Some(1.0), None).map(|c| c.0),
            Some("x_min")
        );
        assert_eq!(
            contradiction(2.0, None, Some(1.5)).map(|c| c.0),
            Some("x_max")
        );
        // a move backwards: the range is [d, 0]
        assert_eq!(contradiction(-2.0, Some(-2.0), Some(0.0)), None);
        assert_eq!(
            contradiction(-2.0, None, Some(-0.5)).map(|c| c.0),
            Some("x_max")
        );
    }
}
