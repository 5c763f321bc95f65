//! Why a node's parameters are unusable.

use crate::file::ParamError;

/// Why parameters could not be loaded: the file layer's error (malformed
/// YAML, an unknown or mistyped parameter, a bad override), or a value out
/// of range, always naming the parameter.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// Reading, merging or typing the parameters failed.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A value is out of range, or parameters contradict each other.
    #[error("parameter `{name}`: {message}")]
    Invalid {
        /// The dotted parameter name.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// A library refused its part of the parameters (its error names the
    /// field inside that part).
    #[error("parameter `{name}`: {source}")]
    Library {
        /// The top-level parameter holding the library's config (`world`).
        name: &'static str,
        /// The library's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

impl ConfigError {
    /// A value of `name` is out of range.
    pub fn invalid(name: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Invalid {
            name: name.into(),
            message: message.into(),
        }
    }

    /// The library config under `name` refused its values.
    pub fn library(
        name: &'static str,
        source: impl std::error::Error + Send + Sync + 'static,
    ) -> Self {
        Self::Library {
            name,
            source: Box::new(source),
        }
    }
}

/// `Ok` when `v` is finite and > 0, else an error naming `name`.
pub fn positive(name: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            name,
            format!("must be finite and > 0, got {v}"),
        ))
    }
}

/// `Ok` when `v` is finite and >= 0, else an error naming `name`.
pub fn non_negative(name: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            name,
            format!("must be finite and >= 0, got {v}"),
        ))
    }
}
