//! Computed figures as messages show them: five significant digits in plain form where the
//! number is ordinary (`2.6424 s`, `-6`, `0.0012346`), exponent form only for the extremes,
//! so that a message never reads `2.6424086245733363e0 s` or `-6e0`. A value the user typed
//! is echoed with [`crate::number_text`] instead, as written.

/// `x` to five significant digits, trailing zeros dropped: plain for 1e-4 ≤ |x| < 1e6,
/// exponent form (`1.2346e-7`) otherwise; `0`, `inf` and `NaN` as Rust writes them.
pub fn figure_text(x: f64) -> String {
    const DIGITS: i32 = 5;
    let a = x.abs();
    if a == 0.0 || !a.is_finite() {
        return format!("{x}");
    }
    if !(1e-4..1e6).contains(&a) {
        let s = format!("{:.*e}", (DIGITS - 1) as usize, x);
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        return format!("{}e{exponent}", trim_zeros(mantissa));
    }
    let magnitude = a.log10().floor() as i32;
    let decimals = (DIGITS - 1 - magnitude).max(0) as usize;
    let s = format!("{x:.decimals$}");
    // rounding can carry into a new digit (99999.5 → 100000): still five significant digits
    trim_zeros(&s).to_string()
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::figure_text;

    #[test]
    fn ordinary_figures_in_plain_form_with_five_digits() {
        assert_eq!(figure_text(2.6424086245733363), "2.6424");
        assert_eq!(figure_text(-6.0), "-6");
        assert_eq!(figure_text(3.155861731776284), "3.1559");
        assert_eq!(figure_text(2828.42712474619), "2828.4");
        assert_eq!(figure_text(0.00123456), "0.0012346");
        assert_eq!(figure_text(99999.96), "100000");
        assert_eq!(figure_text(1.5e-7), "1.5e-7");
        assert_eq!(figure_text(-1.23456789e12), "-1.2346e12");
        assert_eq!(figure_text(0.0), "0");
        assert_eq!(figure_text(f64::INFINITY), "inf");
    }
}
