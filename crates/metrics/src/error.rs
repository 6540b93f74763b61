//! The one error type of the crate: an argument that breaks a rule.

use thiserror::Error;

/// Why an index could not be computed from the arguments it was given.
///
/// Every variant names the offending argument (`dt`, `signal[17]`, `phases[2].end_s`,
/// `events_s[0]`, …) and the rule it breaks, so the message can be shown as it is.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MetricsError {
    /// A scalar argument is out of its range (or not finite).
    #[error("metrics argument `{field}` = {value} must be {rule}")]
    InvalidArgument {
        /// Name of the argument.
        field: String,
        /// The rejected value.
        value: f64,
        /// The rule, e.g. `finite and > 0`.
        rule: String,
    },
    /// A series that needs at least one sample is empty.
    #[error("metrics argument `{field}` is empty: it needs at least one sample")]
    EmptySignal {
        /// Name of the series.
        field: String,
    },
    /// A sample of a series is NaN or infinite.
    #[error("metrics argument `{field}[{index}]` = {value} must be finite")]
    NonFiniteSample {
        /// Name of the series.
        field: String,
        /// Index of the first non-finite sample.
        index: usize,
        /// The sample.
        value: f64,
    },
    /// An instant lies outside the record, which spans `[0, record_end_s]`.
    #[error("metrics argument `{field}` = {value} s lies outside the record [0, {record_end_s}] s")]
    OutsideRecord {
        /// Name of the instant.
        field: String,
        /// The instant \[s\], on the record's time base (0 at the first sample).
        value: f64,
        /// Time of the last sample \[s\].
        record_end_s: f64,
    },
    /// A time window contains no sample (it is shorter than the sampling step and falls
    /// between two samples).
    #[error(
        "metrics window `{field}` = [{start_s}, {end_s}] s contains no sample: \
         it must span at least one sample instant i·dt"
    )]
    EmptyWindow {
        /// Name of the window.
        field: String,
        /// Window start \[s\].
        start_s: f64,
        /// Window end \[s\].
        end_s: f64,
    },
    /// A span (a phase, a record) is shorter than the rule needs.
    #[error("metrics argument `{field}` lasts {duration_s} s but must last at least {min_s} s")]
    TooShort {
        /// Name of the span.
        field: String,
        /// Its duration \[s\].
        duration_s: f64,
        /// The duration needed \[s\].
        min_s: f64,
    },
    /// A list that needs at least `min` entries has fewer.
    #[error("metrics argument `{field}` has {count} entries but needs at least {min}")]
    TooFew {
        /// Name of the list (and, where it matters, why).
        field: String,
        /// Entries given (or left).
        count: usize,
        /// Entries needed.
        min: usize,
    },
    /// Two lists that pair up entry by entry have different lengths.
    #[error(
        "metrics argument `{field}` has {len} entries but `{other_field}` has {other_len}: \
         they must have the same length"
    )]
    LengthMismatch {
        /// Name of the list that was checked.
        field: String,
        /// Its length.
        len: usize,
        /// Name of the list it must match.
        other_field: String,
        /// That list's length.
        other_len: usize,
    },
}

impl MetricsError {
    /// The name of the offending argument, as in the message.
    #[must_use]
    pub fn field(&self) -> &str {
        match self {
            Self::InvalidArgument { field, .. }
            | Self::EmptySignal { field }
            | Self::NonFiniteSample { field, .. }
            | Self::OutsideRecord { field, .. }
            | Self::EmptyWindow { field, .. }
            | Self::TooShort { field, .. }
            | Self::TooFew { field, .. }
            | Self::LengthMismatch { field, .. } => field,
        }
    }
}

/// Checks `ok`; on failure builds the [`MetricsError::InvalidArgument`] for `field` and `rule`.
pub(crate) fn require(ok: bool, field: &str, value: f64, rule: &str) -> Result<(), MetricsError> {
    if ok {
        Ok(())
    } else {
        Err(MetricsError::InvalidArgument {
            field: field.to_owned(),
            value,
            rule: rule.to_owned(),
        })
    }
}

/// `value` finite and strictly positive.
pub(crate) fn require_positive(field: &str, value: f64) -> Result<(), MetricsError> {
    require(
        value.is_finite() && value > 0.0,
        field,
        value,
        "finite and > 0",
    )
}

/// `value` finite and not negative.
pub(crate) fn require_non_negative(field: &str, value: f64) -> Result<(), MetricsError> {
    require(
        value.is_finite() && value >= 0.0,
        field,
        value,
        "finite and >= 0",
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_argument_value_and_rule() {
        let e = require_positive("dt", -0.001).unwrap_err();
        assert_eq!(e.field(), "dt");
        assert_eq!(
            e.to_string(),
            "metrics argument `dt` = -0.001 must be finite and > 0"
        );
        let e = MetricsError::OutsideRecord {
            field: "phases[1].end_s".into(),
            value: 12.5,
            record_end_s: 10.0,
        };
        assert_eq!(e.field(), "phases[1].end_s");
        assert_eq!(
            e.to_string(),
            "metrics argument `phases[1].end_s` = 12.5 s lies outside the record [0, 10] s"
        );
    }

    #[test]
    fn non_negative_accepts_zero_and_rejects_nan() {
        assert!(require_non_negative("tolerance", 0.0).is_ok());
        let e = require_non_negative("tolerance", f64::NAN).unwrap_err();
        assert!(e.to_string().contains("finite and >= 0"));
    }
}
