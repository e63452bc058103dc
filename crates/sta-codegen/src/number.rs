//! Numbers as literals both C99 and Structured Text read back to the same double: the
//! shortest round-trip decimal, always with a point and an exponent (`1.0e0`), since an IEC
//! 61131-3 real literal needs digits on both sides of the point.

/// `v` as a literal (finite `v` only).
pub(crate) fn literal(v: f64) -> String {
    let s = format!("{v:e}");
    let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
    if mantissa.contains('.') {
        format!("{mantissa}e{exponent}")
    } else {
        format!("{mantissa}.0e{exponent}")
    }
}

#[cfg(test)]
mod tests {
    use super::literal;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn reads_back_exactly(v in proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL) {
            let s = literal(v);
            prop_assert!(s.contains('.') && s.contains('e'));
            prop_assert_eq!(s.parse::<f64>().unwrap(), v);
        }
    }
}
