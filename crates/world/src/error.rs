//! Error types. Every error names its culprit (a config field, a scenario
//! element, a command argument) and the value that was refused.

use std::sync::Arc;

use thiserror::Error;

/// A [`WorldConfig`](crate::WorldConfig) value out of its valid range.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// `field` (dotted path below `world`, e.g. `robot.wheel_radius`) is invalid.
    #[error("{field} {problem}")]
    Invalid {
        /// Dotted path of the offending parameter, e.g. `robot.wheel_radius`.
        field: String,
        /// What is wrong, including the refused value, e.g. `must be > 0, got -0.1`.
        problem: String,
    },
}

impl ConfigError {
    pub(crate) fn invalid(field: impl Into<String>, problem: impl Into<String>) -> Self {
        ConfigError::Invalid {
            field: field.into(),
            problem: problem.into(),
        }
    }

    /// The dotted path of the offending parameter.
    pub fn field(&self) -> &str {
        match self {
            ConfigError::Invalid { field, .. } => field,
        }
    }
}

/// A scenario that could not be generated, parsed or accepted.
///
/// Equality compares [`Json`](ScenarioError::Json) errors by their message
/// (which includes line and column): `serde_json::Error` has no `==`.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The configuration the scenario was generated or checked against is invalid.
    #[error("invalid world config: {0}")]
    Config(#[from] ConfigError),
    /// Random placement gave up: `what` could not be placed in `attempts` tries.
    #[error(
        "cannot place {what} after {attempts} attempts (arena too crowded for the configured sizes and clearances)"
    )]
    CannotPlace {
        /// What could not be placed, e.g. `obstacle 4 of 50`, `target`, `start pose`.
        what: String,
        /// How many random placements were tried (`episode.placement_attempts`).
        attempts: u32,
    },
    /// A scenario element violates the world's physical constraints.
    #[error("{element} {problem}")]
    Invalid {
        /// Path of the offending element, e.g. `scenario.obstacles[2].half_extents[0]`.
        element: String,
        /// What is wrong, including the refused value.
        problem: String,
    },
    /// The JSON text is malformed or does not describe a scenario (serde's
    /// message, with line and column).
    #[error("invalid scenario JSON: {source}")]
    Json {
        /// serde_json's error, with line and column. Shared, so that the
        /// error stays `Clone`: [`source`](std::error::Error::source) is
        /// this `Arc<serde_json::Error>`.
        #[source]
        source: Arc<serde_json::Error>,
    },
}

impl PartialEq for ScenarioError {
    fn eq(&self, other: &Self) -> bool {
        use ScenarioError::*;
        match (self, other) {
            (Config(a), Config(b)) => a == b,
            (
                CannotPlace {
                    what: a,
                    attempts: n,
                },
                CannotPlace {
                    what: b,
                    attempts: m,
                },
            ) => a == b && n == m,
            (
                Invalid {
                    element: a,
                    problem: p,
                },
                Invalid {
                    element: b,
                    problem: q,
                },
            ) => a == b && p == q,
            (Json { source: a }, Json { source: b }) => a.to_string() == b.to_string(),
            _ => false,
        }
    }
}

impl ScenarioError {
    pub(crate) fn invalid(element: impl Into<String>, problem: impl Into<String>) -> Self {
        ScenarioError::Invalid {
            element: element.into(),
            problem: problem.into(),
        }
    }
}

/// A [`World`](crate::World) could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum WorldError {
    /// The configuration is invalid.
    #[error("invalid world config: {0}")]
    Config(#[from] ConfigError),
    /// The scenario is invalid for this configuration.
    #[error("invalid scenario: {0}")]
    Scenario(#[from] ScenarioError),
}

/// A motion command that was refused. The robot is stopped when this is returned.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum CommandError {
    /// A command component is NaN or infinite.
    #[error("{field} must be finite, got {value}; robot stopped")]
    NonFinite {
        /// Which component: `left`, `right` (rad/s) or `linear` (m/s), `angular` (rad/s).
        field: &'static str,
        /// The refused value.
        value: f64,
    },
}
