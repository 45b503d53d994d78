use core::fmt;

/// A parameter that cannot describe a physical vehicle or controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamError {
    /// The parameter's name as written in the vehicle or scenario file.
    pub name: &'static str,
    /// The offending value.
    pub value: f64,
    /// What it must be.
    pub requirement: &'static str,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} = {} must be {}",
            self.name, self.value, self.requirement
        )
    }
}

impl core::error::Error for ParamError {}

impl ParamError {
    /// Require a finite value.
    pub fn finite(name: &'static str, value: f64) -> Result<f64, Self> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(Self {
                name,
                value,
                requirement: "finite",
            })
        }
    }

    /// Require a finite, strictly positive value.
    pub fn positive(name: &'static str, value: f64) -> Result<f64, Self> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(Self {
                name,
                value,
                requirement: "finite and > 0",
            })
        }
    }

    /// Require a relation between values (`ok`), naming the value that breaks it.
    pub fn require(
        ok: bool,
        name: &'static str,
        value: f64,
        requirement: &'static str,
    ) -> Result<(), Self> {
        if ok {
            Ok(())
        } else {
            Err(Self {
                name,
                value,
                requirement,
            })
        }
    }

    /// Require a finite, non-negative value.
    pub fn non_negative(name: &'static str, value: f64) -> Result<f64, Self> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(Self {
                name,
                value,
                requirement: "finite and >= 0",
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ParamError;

    #[test]
    fn a_param_error_is_an_error_whose_source_is_none() {
        let e = ParamError::positive("k1", -1.0).unwrap_err();
        let as_error: &dyn core::error::Error = &e;
        assert!(as_error.source().is_none());
        assert_eq!(e.name, "k1");
    }
}
