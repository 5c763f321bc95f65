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

/// A saved network state could not be loaded.
#[derive(Debug, PartialEq, thiserror::Error)]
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
    /// The embedded configuration is invalid.
    #[error("network state carries an invalid configuration: {0}")]
    Config(ConfigError),
    /// The state's network does not have the shape the caller expects.
    #[error("network state does not match the configuration: {0}")]
    ShapeMismatch(String),
}
