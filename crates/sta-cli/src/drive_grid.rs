//! The drive's sample grid (`--sample-rate HZ` of `design`, `min-time` and `export`): a move
//! for a drive that steps at a fixed rate lasts a whole number of its samples, so tf is
//! rounded up to the next multiple of the sample period and the design is made for that tf
//! (the rest-to-rest conditions of `docs/theory.md` (T2.3) then fall on a sample, and no last
//! interval is shorter than the others).

use clap::Args;
use sta_core::sampling::MAX_SAMPLES;

use crate::error::CliError;

/// The `--sample-rate` option.
#[derive(Debug, Clone, Default, PartialEq, Args)]
pub struct SampleRateArgs {
    /// The drive's sample rate, Hz: tf is rounded up to a whole number of samples (at most
    /// 10^7) and the design is made for the rounded tf, which the report gives.
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub sample_rate: Option<f64>,
}

impl SampleRateArgs {
    /// `tf` rounded up to a whole number of samples, s (`tf` itself without `--sample-rate`,
    /// or when tf is not a valid duration, which the design then refuses by name). A tf
    /// within rounding of a sample (1e-9 of a sample period) is on it.
    pub fn round_tf(&self, tf: f64) -> Result<f64, CliError> {
        let Some(rate) = self.sample_rate else {
            return Ok(tf);
        };
        if !(rate.is_finite() && rate > 0.0) {
            return Err(CliError::Usage(format!(
                "invalid sample-rate = {}: must be a positive number of samples per second",
                sta_core::number_text(rate)
            )));
        }
        if !(tf.is_finite() && tf > 0.0) {
            return Ok(tf);
        }
        let samples = tf * rate;
        if !samples.is_finite() || samples >= MAX_SAMPLES as f64 {
            return Err(CliError::Usage(format!(
                "invalid sample-rate = {}: tf = {} s would last more than 10^7 samples",
                sta_core::number_text(rate),
                sta_core::number_text(tf)
            )));
        }
        // the tolerance of `TimeGrid`: a tf that the grid ends on is not moved
        let whole = samples.round();
        let tolerance = 1e-9f64.max(8.0 * f64::EPSILON * samples);
        let n = if (samples - whole).abs() <= tolerance {
            whole
        } else {
            samples.ceil()
        };
        Ok(n.max(1.0) / rate)
    }

    /// A note for stderr when `round_tf` moved `tf` to `rounded`.
    pub fn note(&self, tf: f64, rounded: f64) -> Option<String> {
        let rate = self.sample_rate?;
        (rounded != tf).then(|| {
            format!(
                "note: tf rounded up from {} s to {} s ({} samples at {} Hz)",
                sta_core::number_text(tf),
                sta_core::number_text(rounded),
                (rounded * rate).round(),
                sta_core::number_text(rate)
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(rate: f64) -> SampleRateArgs {
        SampleRateArgs {
            sample_rate: Some(rate),
        }
    }

    #[test]
    fn the_least_time_of_a_crane_rounds_up_to_the_next_sample() {
        let tf = at(100.0).round_tf(17.962778727213546).unwrap();
        assert_eq!(tf, 17.97);
        // a tf on the grid stays
        assert_eq!(at(100.0).round_tf(17.97).unwrap(), 17.97);
        assert_eq!(at(1000.0).round_tf(6.0).unwrap(), 6.0);
        assert_eq!(SampleRateArgs::default().round_tf(1.234).unwrap(), 1.234);
        assert!(at(0.0).round_tf(1.0).is_err());
        assert!(at(f64::NAN).round_tf(1.0).is_err());
        assert!(at(1e9).round_tf(100.0).is_err());
    }

    proptest::proptest! {
        #[test]
        fn a_rounded_tf_is_a_whole_number_of_samples_and_never_shorter(
            tf in 1e-3f64..100.0, rate in 1.0f64..1e5,
        ) {
            let r = at(rate).round_tf(tf).unwrap();
            let n = r * rate;
            proptest::prop_assert!((n - n.round()).abs() <= 1e-6 * n.max(1.0));
            // never shorter than asked, beyond the rounding that counts as on the grid
            proptest::prop_assert!(r >= tf - 1e-9 / rate - 1e-15 * tf);
            proptest::prop_assert!(r < tf + 1.0 / rate + 1e-12 * tf);
        }
    }
}
