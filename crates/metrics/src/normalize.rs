//! Indexes normalised by a reference car: the paper reports every index divided by the
//! full-hard passive car's value on the same maneuver (Fig. "Performance indexes").
//!
//! `ratio = value / reference`; `relative change = ratio − 1` (the paper's "12 % improvement"
//! in steady-state angle is a change of −0.12, the basic logic's J_z "worsens of 35 %" one of
//! +0.35). A zero or non-finite reference, or any ratio that would not be finite, gives
//! `None`: never NaN or infinity.

use crate::error::MetricsError;

/// `value / reference`, or `None` when `reference` is zero or either is not finite (or the
/// quotient overflows).
#[must_use]
pub fn normalized(value: f64, reference: f64) -> Option<f64> {
    if reference == 0.0 || !reference.is_finite() || !value.is_finite() {
        return None;
    }
    let ratio = value / reference;
    ratio.is_finite().then_some(ratio)
}

/// `value / reference − 1`, with the same `None` cases as [`normalized`].
#[must_use]
pub fn relative_change(value: f64, reference: f64) -> Option<f64> {
    normalized(value, reference).map(|r| r - 1.0)
}

/// [`normalized`] entry by entry: `values[k] / references[k]`.
///
/// # Errors
/// [`MetricsError::LengthMismatch`] when the two lists differ in length.
pub fn normalized_each(
    values: &[f64],
    references: &[f64],
) -> Result<Vec<Option<f64>>, MetricsError> {
    if values.len() != references.len() {
        return Err(MetricsError::LengthMismatch {
            field: "values".to_owned(),
            len: values.len(),
            other_field: "references".to_owned(),
            other_len: references.len(),
        });
    }
    Ok(values
        .iter()
        .zip(references)
        .map(|(&v, &r)| normalized(v, r))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratios_and_changes() {
        assert_eq!(normalized(0.88, 1.0), Some(0.88));
        assert_eq!(normalized(2.7, 2.0), Some(1.35));
        assert!((relative_change(0.044, 0.05).unwrap() + 0.12).abs() < 1e-12);
        assert_eq!(normalized(0.0, 3.0), Some(0.0));
    }

    #[test]
    fn zero_or_bad_references_give_none_never_nan() {
        assert_eq!(normalized(1.0, 0.0), None);
        assert_eq!(normalized(0.0, 0.0), None);
        assert_eq!(normalized(1.0, -0.0), None);
        assert_eq!(normalized(1.0, f64::NAN), None);
        assert_eq!(normalized(f64::NAN, 1.0), None);
        assert_eq!(normalized(1.0, f64::INFINITY), None);
        assert_eq!(normalized(1e300, 1e-300), None);
        assert_eq!(relative_change(1.0, 0.0), None);
    }

    #[test]
    fn each_entry_and_length_check() {
        let got = normalized_each(&[1.0, 2.0, 3.0], &[2.0, 0.0, 3.0]).unwrap();
        assert_eq!(got, [Some(0.5), None, Some(1.0)]);
        let e = normalized_each(&[1.0], &[]).unwrap_err();
        assert_eq!(e.field(), "values");
    }
}
