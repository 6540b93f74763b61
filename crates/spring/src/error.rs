use thiserror::Error;

/// A parameter of the spring, damper or end stops broke a rule.
///
/// Names the parameter as it is called in [`crate::AirSpringParams`] (and in the vehicle file),
/// its value and the rule it broke, so a caller can point the user at the field to fix.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("suspension parameter `{parameter}` = {value} {rule}")]
pub struct ParamError {
    /// The field name, e.g. `main_volume_m3` or `valve.port_diameter_m`.
    pub parameter: &'static str,
    /// The offending value.
    pub value: f64,
    /// The rule, phrased to follow the value: "must be > 0".
    pub rule: String,
}

impl ParamError {
    pub(crate) fn new(parameter: &'static str, value: f64, rule: impl Into<String>) -> Self {
        Self {
            parameter,
            value,
            rule: rule.into(),
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(parameter: &'static str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(
            parameter,
            value,
            "must be a finite number > 0",
        ))
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(parameter: &'static str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(
            parameter,
            value,
            "must be a finite number >= 0",
        ))
    }
}
