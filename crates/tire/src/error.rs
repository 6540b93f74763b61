//! Typed parameter-validation error.

use std::fmt;

/// The rule a parameter has to satisfy.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Requirement {
    /// Neither NaN nor infinite.
    Finite,
    /// Finite and strictly greater than zero.
    Positive,
    /// Finite and greater than or equal to zero.
    NonNegative,
    /// Finite and strictly less than zero.
    Negative,
}

impl Requirement {
    /// Whether `value` satisfies the rule (every rule implies finiteness).
    pub fn is_met_by(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Requirement::Finite => true,
                Requirement::Positive => value > 0.0,
                Requirement::NonNegative => value >= 0.0,
                Requirement::Negative => value < 0.0,
            }
    }
}

impl fmt::Display for Requirement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Requirement::Finite => "finite",
            Requirement::Positive => "> 0",
            Requirement::NonNegative => ">= 0",
            Requirement::Negative => "< 0",
        })
    }
}

/// A tire parameter that breaks its rule.
///
/// Displays as, for example,
/// ``tire parameter `vertical_stiffness_n_per_m` = -5 must be > 0``.
/// Parameters inside [`MagicFormulaParams`](crate::MagicFormulaParams) are named by their
/// path from [`TireParams`](crate::TireParams), e.g. `magic_formula.lateral.pky1`.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("tire parameter `{name}` = {value} must be {requirement}")]
pub struct TireParamError {
    /// Field path of the offending parameter.
    pub name: &'static str,
    /// The rejected value.
    pub value: f64,
    /// The rule it breaks; [`Requirement::Finite`] when the value is NaN or infinite.
    pub requirement: Requirement,
}

/// Checks one parameter against its rule.
pub(crate) fn check(
    name: &'static str,
    value: f64,
    requirement: Requirement,
) -> Result<(), TireParamError> {
    if requirement.is_met_by(value) {
        Ok(())
    } else {
        let requirement = if value.is_finite() {
            requirement
        } else {
            Requirement::Finite
        };
        Err(TireParamError {
            name,
            value,
            requirement,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn message_names_parameter_value_and_rule() {
        let err = check("vertical_stiffness_n_per_m", -5.0, Requirement::Positive).unwrap_err();
        assert_eq!(
            err.to_string(),
            "tire parameter `vertical_stiffness_n_per_m` = -5 must be > 0"
        );
    }

    #[test]
    fn non_finite_values_report_the_finiteness_rule() {
        let err = check("x", f64::NAN, Requirement::NonNegative).unwrap_err();
        assert_eq!(err.requirement, Requirement::Finite);
        assert!(check("x", f64::INFINITY, Requirement::Positive).is_err());
        assert!(check("x", 0.0, Requirement::NonNegative).is_ok());
        assert!(check("x", 0.0, Requirement::Positive).is_err());
        assert!(check("x", -1.0, Requirement::Negative).is_ok());
    }
}
