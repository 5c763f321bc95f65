//! Named parameter files compiled into the binaries, one of which a
//! parameter selects and [`crate::load::tree`] lays over the shipped
//! defaults: the robot profiles ([`crate::robot`]) and the sensor noise
//! presets ([`crate::noise`]).

use crate::error::ConfigError;
use crate::file::{ParamFile, Params};

/// One family of overlay files.
pub(crate) struct Overlays {
    /// What one of them is called in messages (`robot profile`).
    pub what: &'static str,
    /// The parameter that selects one.
    pub param: &'static str,
    /// Their folder in the repository (`config/robots`).
    pub dir: &'static str,
    /// `(name, file text)`, the default first.
    pub files: &'static [(&'static str, &'static str)],
}

impl Overlays {
    /// Every known name, the default first.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + use<> {
        self.files.iter().map(|(n, _)| *n)
    }

    /// `Ok` for a known name, else an error listing the known ones.
    pub fn check(&self, name: &str) -> Result<(), ConfigError> {
        if self.names().any(|n| n == name) {
            return Ok(());
        }
        Err(ConfigError::invalid(
            self.param,
            format!(
                "unknown {} {name:?} (known: {}; their files are {}/NAME.yaml)",
                self.what,
                self.names().collect::<Vec<_>>().join(", "),
                self.dir
            ),
        ))
    }

    /// Where file `name` lives in the repository, for messages.
    pub fn path(&self, name: &str) -> String {
        format!("{}/{name}.yaml", self.dir)
    }

    /// The parsed file `name`.
    pub fn file(&self, name: &str) -> Result<ParamFile, ConfigError> {
        self.check(name)?;
        let (_, text) = self
            .files
            .iter()
            .find(|(n, _)| *n == name)
            .expect("checked above");
        Ok(ParamFile::parse(text, &self.path(name))?)
    }

    /// File `name`'s parameters for the node whose shipped section is
    /// `node`, or `None` when the file has no section for it. Matched by
    /// the shipped section's name, not the running node's, so that a
    /// renamed or namespaced node gets it as it gets its defaults.
    pub fn section(&self, name: &str, node: &str) -> Result<Option<Params>, ConfigError> {
        let f = self.file(name)?;
        if !f.has_node("/", node) {
            return Ok(None);
        }
        Ok(Some(f.node_params("/", node)?))
    }
}
