//! The one layered loader of every node and command: the node's section of
//! its shipped file (`config/*.yaml`), then each parameter file given at run
//! time, then each `name:=value` override, deserialised and validated.

use std::path::Path;

use crate::decl::Declaration;
use crate::error::ConfigError;
use crate::file::{ParamFile, Params};

/// A node's parameter set: its typed parameters, where their defaults come
/// from, and how they are checked.
pub trait NodeParams: Sized {
    /// The node's default name, also the key of its section in the shipped
    /// file (`brain:` in `config/brain.yaml`).
    const NODE: &'static str;
    /// The text of the shipped parameter file (see [`crate::shipped`]).
    const SHIPPED: &'static str;
    /// Where the shipped file lives in the repository, for messages.
    const SHIPPED_PATH: &'static str;

    /// The typed parameters of a merged tree (unknown and mistyped
    /// parameters are errors naming them).
    fn from_params(p: &Params) -> Result<Self, ConfigError>;

    /// Checks what the types cannot express: ranges, cross-field rules.
    fn validate(&self) -> Result<(), ConfigError>;

    /// The declaration of every parameter of the node (see [`crate::decl`]):
    /// every leaf of the shipped file has one, and their ranges and
    /// constraints say what [`Self::validate`] enforces.
    fn declarations() -> &'static [Declaration];
}

/// The shipped defaults of `N`'s node, as a tree.
pub fn shipped<N: NodeParams>() -> Result<Params, ConfigError> {
    Ok(ParamFile::parse(N::SHIPPED, N::SHIPPED_PATH)?.node_params("/", N::NODE)?)
}

/// Reads each of `paths` as a parameter file.
pub fn read_files(paths: &[String]) -> Result<Vec<ParamFile>, ConfigError> {
    paths
        .iter()
        .map(|p| ParamFile::read(Path::new(p)).map_err(ConfigError::from))
        .collect()
}

/// The merged tree of node `namespace`/`name`: shipped defaults, then the
/// robot profile the result selects (its `robot` parameter, see
/// [`crate::robot`]), then the sensor noise preset it selects (the
/// simulator's `noise_preset`, see [`crate::noise`]), then `files` in
/// order, then `overrides` in order. Every file must hold a section for
/// the node.
pub fn tree<N: NodeParams>(
    namespace: &str,
    name: &str,
    files: &[ParamFile],
    overrides: &[String],
) -> Result<Params, ConfigError> {
    let layer = |profile: Option<Params>, preset: Option<Params>| -> Result<Params, ConfigError> {
        let mut params = shipped::<N>()?;
        if let Some(p) = profile {
            params.merge(p);
        }
        if let Some(p) = preset {
            params.merge(p);
        }
        for f in files {
            params.merge(f.node_params(namespace, name)?);
        }
        for o in overrides {
            params.apply_override(o)?;
        }
        Ok(params)
    };
    // The user's layers decide which profile applies, and the profile goes
    // under them: so merge once without it to learn the name, then again
    // with it. The second merge selects the same name (the user's layers
    // come last and a profile names itself), which the test below pins.
    // The noise preset is chosen the same way.
    let user = layer(None, None)?;
    let robot = crate::robot::selected(&user)?;
    let preset = match crate::noise::selected(&user)? {
        Some(name) => crate::noise::section(&name, N::NODE)?,
        None => None,
    };
    let params = layer(crate::robot::section(&robot, N::NODE)?, preset)?;
    debug_assert_eq!(crate::robot::selected(&params).ok(), Some(robot));
    debug_assert_eq!(
        crate::noise::selected(&params).ok(),
        crate::noise::selected(&user).ok()
    );
    Ok(params)
}

/// Typed and validated parameters of a merged tree.
pub fn typed<N: NodeParams>(tree: &Params) -> Result<N, ConfigError> {
    let p = N::from_params(tree)?;
    p.validate()?;
    Ok(p)
}

/// [`tree`] then [`typed`], with files given by path: what a node process
/// does with `--params-file` and `-p`.
pub fn load<N: NodeParams>(
    namespace: &str,
    name: &str,
    files: &[String],
    overrides: &[String],
) -> Result<N, ConfigError> {
    typed(&tree::<N>(namespace, name, &read_files(files)?, overrides)?)
}
