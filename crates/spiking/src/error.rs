//! Error types. Every error names its culprit; nothing here panics.

use snn_nav_persist::EnvelopeError;

/// A configuration value is invalid; `field` is its dotted path
/// (`network.projections.sensory_to_motor.w_min`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct ConfigError {
    /// Dotted path of the offending field.
    pub field: String,
    /// What is wrong with it.
    pub message: String,
}

/// A run-time input was refused; the network is unchanged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// A current, reward or noise value is NaN or infinite.
    #[error("{what} must be finite, got {value}")]
    NotFinite {
        /// Which input.
        what: String,
        /// The value given.
        value: f64,
    },
    /// A value is finite but outside its accepted range.
    #[error("{what} must be in [{min}, {max}], got {value}")]
    OutOfRange {
        /// Which input.
        what: String,
        /// The value given.
        value: f64,
        /// Smallest accepted value.
        min: f64,
        /// Largest accepted value.
        max: f64,
    },
    /// A slice has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    Length {
        /// Which input.
        what: String,
        /// Length required.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// An id does not belong to this network.
    #[error("unknown {kind} id {id}")]
    UnknownId {
        /// `"population"`, `"group"`, `"projection"` or `"neuron"`.
        kind: &'static str,
        /// The id's index.
        id: usize,
    },
}

/// A saved network state could not be loaded. Where another error is the
/// cause, it is kept as the [`std::error::Error::source`] (and quoted in
/// the message).
#[derive(Debug, thiserror::Error)]
pub enum StateError {
    /// The envelope is bad: not a state file, another version, truncated or
    /// corrupt.
    #[error("network state: {0}")]
    Envelope(#[from] EnvelopeError),
    /// The payload ends before a field.
    #[error("network state truncated: {what} needs {needed} bytes at offset {at}, {left} left")]
    Truncated {
        /// The field being read.
        what: String,
        /// Its offset in the payload.
        at: usize,
        /// Bytes it needs.
        needed: usize,
        /// Bytes left.
        left: usize,
    },
    /// A field has an impossible value.
    #[error("network state malformed: {0}")]
    Malformed(String),
    /// A stored value is one the network refuses as a run-time input (the
    /// learning rate, or a neuron's drive or noise).
    #[error("network state malformed: {}{source}", population_prefix(.population))]
    Value {
        /// The population of the neuron, for a drive or noise value.
        population: Option<String>,
        /// Why the value is refused.
        #[source]
        source: InputError,
    },
    /// The embedded configuration is not the JSON of a configuration.
    #[error("network state malformed: configuration: {0}")]
    ConfigJson(#[source] serde_json::Error),
    /// The embedded configuration is invalid.
    #[error("network state carries an invalid configuration: {0}")]
    Config(#[source] ConfigError),
    /// The state's network does not have the shape the caller expects.
    #[error("network state does not match the configuration: {0}")]
    ShapeMismatch(String),
}

/// `"population NAME: "`, or nothing.
fn population_prefix(population: &Option<String>) -> String {
    population
        .as_ref()
        .map(|p| format!("population {p}: "))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error;

    #[test]
    fn state_errors_keep_their_cause() {
        let drive = StateError::Value {
            population: Some("motor".into()),
            source: InputError::NotFinite {
                what: "drive".into(),
                value: f64::NAN,
            },
        };
        assert_eq!(
            drive.to_string(),
            "network state malformed: population motor: drive must be finite, got NaN"
        );
        assert!(drive.source().is_some_and(|s| s.is::<InputError>()));
        let rate = StateError::Value {
            population: None,
            source: InputError::NotFinite {
                what: "learning rate".into(),
                value: f64::INFINITY,
            },
        };
        assert_eq!(
            rate.to_string(),
            "network state malformed: learning rate must be finite, got inf"
        );
        let json = serde_json::from_slice::<crate::NetworkConfig>(b"{").unwrap_err();
        let json = StateError::ConfigJson(json);
        assert!(
            json.to_string()
                .starts_with("network state malformed: configuration: ")
        );
        assert!(json.source().is_some_and(|s| s.is::<serde_json::Error>()));
        let config = StateError::Config(ConfigError {
            field: "network.x".into(),
            message: "bad".into(),
        });
        assert!(config.source().is_some_and(|s| s.is::<ConfigError>()));
    }
}
