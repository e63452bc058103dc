//! Axis ticks and their labels, for the line charts, heatmaps and animations: where a
//! logarithmic axis is labelled and how a tick value is written.

/// The ticks of a logarithmic axis over `[lo, hi]` (0 < lo < hi): `(labelled, light)`.
/// Labels at 1, 2, 3, 5 × 10^k when the axis spans up to two decades, 1, 2, 5 × 10^k up to
/// three, the powers of ten up to eight, every few powers beyond; light lines at the
/// other integers × 10^k up to six decades. plotters' own log axis labels only the powers of
/// ten (and their multiples) from the first one above `lo`, which leaves a curve's minimum
/// three degrees below the first label of an axis from 3° to 110° unlabelled.
pub(crate) fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return (Vec::new(), Vec::new());
    }
    let decades = (hi / lo).log10();
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let multiples = |mantissas: &[f64], step: i32| -> Vec<f64> {
        let mut out = Vec::new();
        for k in k0..=k1 {
            if k.rem_euclid(step) != 0 {
                continue;
            }
            for m in mantissas {
                let v = m * 10f64.powi(k);
                // within the axis, to rounding of the powers
                if v >= lo * (1.0 - 1e-12) && v <= hi * (1.0 + 1e-12) {
                    out.push(v);
                }
            }
        }
        out
    };
    let all: Vec<f64> = (1..10).map(f64::from).collect();
    let mut labelled = if decades <= 2.0 {
        multiples(&[1.0, 2.0, 3.0, 5.0], 1)
    } else if decades <= 3.0 {
        multiples(&[1.0, 2.0, 5.0], 1)
    } else if decades <= 8.0 {
        multiples(&[1.0], 1)
    } else {
        multiples(&[1.0], (decades / 8.0).ceil() as i32)
    };
    if labelled.len() < 2 {
        labelled = multiples(&all, 1);
    }
    if labelled.len() < 2 {
        labelled = vec![lo, hi];
    }
    let light = if decades <= 6.0 {
        multiples(&all, 1)
    } else {
        Vec::new()
    };
    (labelled, light)
}

/// The minus sign of figures (U+2212, which the embedded DejaVu Sans draws as wide as a digit
/// and on the digits' middle line; the hyphen-minus `-` is a short raised dash that makes
/// "−80" read "˙80" at tick size).
pub const MINUS: char = '\u{2212}';

/// A tick label: up to 4 significant digits, no trailing zeros (`1e−4`, `2.5e−6` in
/// scientific form), never `−0`, negative numbers and exponents with the true minus
/// [`MINUS`].
pub fn tick(v: f64) -> String {
    tick_ascii(v).replace('-', &MINUS.to_string())
}

/// [`tick`] with the ASCII hyphen-minus.
fn tick_ascii(v: f64) -> String {
    if v.abs() < 1e-12 {
        return "0".into();
    }
    let a = v.abs();
    let s = if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.2e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    } else {
        let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_axes_are_labelled_across_their_whole_range() {
        // the inverted double pendulum's Θ against tf: 3° to 110°
        let (labelled, light) = log_ticks(3.0, 110.0);
        assert_eq!(labelled, vec![3.0, 5.0, 10.0, 20.0, 30.0, 50.0, 100.0]);
        assert!(light.contains(&4.0) && light.contains(&90.0) && !light.contains(&2.0));
        // a crane's: 5e-5° to 70°, powers of ten
        let (labelled, _) = log_ticks(5e-5, 70.0);
        assert_eq!(labelled.len(), 6);
        assert!(labelled
            .iter()
            .all(|v| (v.log10() - v.log10().round()).abs() < 1e-12));
        // many decades: every few powers; a narrow axis: still two labels
        assert!(log_ticks(1e-12, 1e3).0.len() <= 8);
        assert!(log_ticks(3.1, 3.2).0.len() >= 2);
        assert_eq!(log_ticks(0.0, 1.0), (vec![], vec![]));
    }

    #[test]
    fn scientific_ticks_drop_trailing_zeros() {
        assert_eq!(tick(1e-4), "1e\u{2212}4");
        assert_eq!(tick(2.5e-6), "2.5e\u{2212}6");
        assert_eq!(tick(1.25e7), "1.25e7");
    }

    #[test]
    fn ticks_never_show_negative_zero() {
        assert_eq!(tick(-0.0), "0");
        assert_eq!(tick(-1e-17), "0");
        assert_eq!(tick(2.5), "2.5");
        assert_eq!(tick(10.0), "10");
        assert_eq!(tick(0.125), "0.125");
        assert_eq!(tick(-3.0), "\u{2212}3");
        assert!(!tick(-80.0).contains('-'));
    }
}
