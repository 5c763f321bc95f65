//! ROS 2 parameter files (YAML) and `--ros-args -p name:=value` overrides,
//! deserialised into typed configs with errors that name the culprit.
//!
//! A ROS 2 parameter file maps node names to a `ros__parameters` table:
//!
//! ```yaml
//! simulator:              # or /simulator, /robot1/simulator, /**, /**/simulator
//!   ros__parameters:
//!     time_mode: lockstep
//!     world:
//!       robot:
//!         wheel_radius: 0.033   # m
//! ```
//!
//! Nested tables and dotted keys (`world.robot.wheel_radius: 0.033`) are the
//! same parameter, as in ROS 2. For a node, the tables of every matching key
//! are merged, least specific first: `/**`, then `/**/name`, then a bare
//! `name` (which this crate matches in any namespace, so one shipped file
//! serves every robot's namespace), then the fully qualified `/ns/name`.
//!
//! The merged tree is deserialised into the node's config struct, whose
//! `#[serde(deny_unknown_fields)]` turns a misspelt parameter into an error
//! naming it and its path; a value of the wrong type names the parameter too.

use serde::de::DeserializeOwned;
use serde_yaml_ng::{Mapping, Value};

/// The key under a node's name that holds its parameters.
pub const ROS_PARAMETERS: &str = "ros__parameters";

/// Why parameters could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ParamError {
    /// The YAML itself is malformed.
    #[error("{source_name}: not valid YAML: {message}")]
    Yaml {
        /// Where the text came from (a path, or "built-in").
        source_name: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// The file is valid YAML but not a ROS 2 parameter file.
    #[error("{source_name}: {message}")]
    Layout {
        /// Where the text came from.
        source_name: String,
        /// What is wrong.
        message: String,
    },
    /// No key of the file applies to the node.
    #[error(
        "{source_name}: no parameters for node {node} (keys present: {keys}); \
         expected a key such as `{base}:` or `/**:` holding `ros__parameters:`"
    )]
    NoSuchNode {
        /// Where the text came from.
        source_name: String,
        /// The node's fully qualified name.
        node: String,
        /// The node's base name.
        base: String,
        /// The top-level keys that are present.
        keys: String,
    },
    /// A `name:=value` override is malformed.
    #[error("bad parameter override {spec:?}: {message}")]
    Override {
        /// The override as given.
        spec: String,
        /// What is wrong.
        message: String,
    },
    /// A parameter is unknown, missing, or of the wrong type or value.
    #[error("{source_name}: parameter `{path}`: {message}")]
    Invalid {
        /// Where the parameters came from.
        source_name: String,
        /// The dotted parameter path (`world.robot.wheel_radius`).
        path: String,
        /// What is wrong.
        message: String,
    },
}

/// A parsed ROS 2 parameter file.
#[derive(Debug, Clone)]
pub struct ParamFile {
    source_name: String,
    root: Mapping,
}

impl ParamFile {
    /// Parses the text of a parameter file. `source_name` (a path, or
    /// "built-in") is used in error messages.
    pub fn parse(text: &str, source_name: &str) -> Result<Self, ParamError> {
        let value: Value = serde_yaml_ng::from_str(text).map_err(|e| ParamError::Yaml {
            source_name: source_name.to_owned(),
            message: e.to_string(),
        })?;
        let root = match value {
            Value::Mapping(m) => m,
            Value::Null => Mapping::new(),
            other => {
                return Err(ParamError::Layout {
                    source_name: source_name.to_owned(),
                    message: format!(
                        "top level must map node names to tables, found {}",
                        kind_of(&other)
                    ),
                });
            }
        };
        Ok(Self {
            source_name: source_name.to_owned(),
            root,
        })
    }

    /// Reads and parses a parameter file from disk.
    pub fn read(path: &std::path::Path) -> Result<Self, ParamError> {
        let text = std::fs::read_to_string(path).map_err(|e| ParamError::Layout {
            source_name: path.display().to_string(),
            message: format!("cannot read the file: {e}"),
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Whether a key of this file applies to the node `namespace`/`base`.
    pub fn has_node(&self, namespace: &str, base: &str) -> bool {
        let fqn = fully_qualified(namespace, base);
        self.root
            .keys()
            .filter_map(Value::as_str)
            .any(|k| k == "/**" || k == format!("/**/{base}") || k == base || k == fqn)
    }

    /// Where this file came from.
    pub fn source_name(&self) -> &str {
        &self.source_name
    }

    /// The merged parameter tree of the node `namespace`/`base` (namespace
    /// `/` for the root), as described in the crate docs.
    pub fn node_params(&self, namespace: &str, base: &str) -> Result<Params, ParamError> {
        let fqn = fully_qualified(namespace, base);
        let mut matches: Vec<(u8, &Value, &Value)> = Vec::new();
        for (k, v) in &self.root {
            let Some(key) = k.as_str() else {
                return Err(self.layout(format!("top-level key {k:?} is not a node name")));
            };
            let rank = if key == "/**" {
                Some(0)
            } else if key == format!("/**/{base}") {
                Some(1)
            } else if key == base {
                Some(2)
            } else if key == fqn {
                Some(3)
            } else {
                None
            };
            if let Some(rank) = rank {
                matches.push((rank, k, v));
            }
        }
        if matches.is_empty() {
            let keys: Vec<String> = self
                .root
                .keys()
                .map(|k| k.as_str().unwrap_or("?").to_owned())
                .collect();
            return Err(ParamError::NoSuchNode {
                source_name: self.source_name.clone(),
                node: fqn,
                base: base.to_owned(),
                keys: if keys.is_empty() {
                    "none".into()
                } else {
                    keys.join(", ")
                },
            });
        }
        matches.sort_by_key(|(rank, _, _)| *rank);
        let mut merged = Params::empty(&self.source_name);
        for (_, key, table) in matches {
            let key = key.as_str().unwrap_or_default();
            let Value::Mapping(table) = table else {
                return Err(self.layout(format!("`{key}` must hold a table")));
            };
            if let Some(extra) = table.keys().find(|k| k.as_str() != Some(ROS_PARAMETERS)) {
                return Err(self.layout(format!(
                    "`{key}` may only hold `{ROS_PARAMETERS}`, found {extra:?}"
                )));
            }
            match table.get(ROS_PARAMETERS) {
                Some(Value::Mapping(p)) => {
                    let expanded = expand_dotted(p, &self.source_name)?;
                    merge_into(&mut merged.tree, expanded);
                }
                Some(Value::Null) | None => {}
                Some(other) => {
                    return Err(self.layout(format!(
                        "`{key}.{ROS_PARAMETERS}` must be a table, found {}",
                        kind_of(other)
                    )));
                }
            }
        }
        Ok(merged)
    }

    fn layout(&self, message: String) -> ParamError {
        ParamError::Layout {
            source_name: self.source_name.clone(),
            message,
        }
    }
}

fn fully_qualified(namespace: &str, base: &str) -> String {
    let ns = namespace.trim_end_matches('/');
    if ns.is_empty() {
        format!("/{base}")
    } else if ns.starts_with('/') {
        format!("{ns}/{base}")
    } else {
        format!("/{ns}/{base}")
    }
}

/// One node's parameters: a tree of tables, ready to be overridden and
/// deserialised.
#[derive(Debug, Clone)]
pub struct Params {
    source_name: String,
    tree: Mapping,
}

impl Params {
    /// No parameters at all (every field of the config must then have a
    /// serde default, or deserialising names the first missing one).
    pub fn empty(source_name: &str) -> Self {
        Self {
            source_name: source_name.to_owned(),
            tree: Mapping::new(),
        }
    }

    /// Lays `other` over these parameters: its values win, tables merge.
    /// Error messages then name both sources.
    pub fn merge(&mut self, other: Params) {
        merge_into(&mut self.tree, other.tree);
        if other.source_name != self.source_name {
            self.source_name = format!("{} + {}", self.source_name, other.source_name);
        }
    }

    /// The tree as YAML.
    pub fn tree(&self) -> &Mapping {
        &self.tree
    }

    /// Applies `name:=value` (as given to `--ros-args -p`). The value is read
    /// as a YAML scalar or flow collection (`0.5`, `true`, `lockstep`,
    /// `[1, 2]`). The parameter must already exist, so that a typo is an
    /// error rather than a silently ignored setting.
    pub fn apply_override(&mut self, spec: &str) -> Result<(), ParamError> {
        let err = |message: String| ParamError::Override {
            spec: spec.to_owned(),
            message,
        };
        let (name, raw) = spec
            .split_once(":=")
            .ok_or_else(|| err("expected NAME:=VALUE".into()))?;
        let name = name.trim();
        if name.is_empty() || name.split('.').any(str::is_empty) {
            return Err(err("empty parameter name".into()));
        }
        let value: Value = serde_yaml_ng::from_str(raw)
            .map_err(|e| err(format!("value is not valid YAML: {e}")))?;
        self.set_existing(name, value).map_err(err)
    }

    /// Sets the existing parameter `name` (dotted) to `value`; a name that
    /// is not in the tree, or names a table, is an error saying so.
    pub fn set_existing(&mut self, name: &str, value: Value) -> Result<(), String> {
        let mut table = &mut self.tree;
        let parts: Vec<&str> = name.split('.').collect();
        for (i, part) in parts.iter().enumerate() {
            let key = Value::String((*part).to_owned());
            let last = i + 1 == parts.len();
            if !table.contains_key(&key) {
                let known: Vec<&str> = table.keys().filter_map(Value::as_str).collect();
                return Err(format!(
                    "unknown parameter `{}` (known here: {})",
                    parts[..=i].join("."),
                    known.join(", ")
                ));
            }
            let slot = table.get_mut(&key).expect("checked above");
            if last {
                if matches!(slot, Value::Mapping(_)) && !matches!(value, Value::Mapping(_)) {
                    return Err(format!("`{name}` is a table, not a single value"));
                }
                *slot = value;
                return Ok(());
            }
            match slot {
                Value::Mapping(m) => table = m,
                _ => {
                    return Err(format!(
                        "`{}` is a value, not a table",
                        parts[..=i].join(".")
                    ));
                }
            }
        }
        unreachable!("the loop returns on the last part")
    }

    /// Deserialises the whole tree into `T`, naming the offending parameter
    /// on any error.
    pub fn deserialize<T: DeserializeOwned>(&self) -> Result<T, ParamError> {
        self.deserialize_at::<T>(&[])
    }

    /// Deserialises the table of the top-level parameters `keys` alone into
    /// `T`: a library's part of a node's parameters, the node's own
    /// settings left out. A key the tree lacks is left out too, so that
    /// `T` names it as missing.
    pub fn deserialize_keys<T: DeserializeOwned>(&self, keys: &[&str]) -> Result<T, ParamError> {
        let tree = keys
            .iter()
            .filter_map(|k| {
                let k = Value::String((*k).to_owned());
                self.tree.get(&k).map(|v| (k, v.clone()))
            })
            .collect();
        Params {
            source_name: self.source_name.clone(),
            tree,
        }
        .deserialize()
    }

    /// Deserialises every top-level parameter except `keys` into `T`: a
    /// node's own settings, with the part that a library config takes
    /// (see [`Self::deserialize_keys`]) left out. A key of neither part is
    /// thereby unknown to `T`, and `deny_unknown_fields` names it.
    pub fn deserialize_except<T: DeserializeOwned>(&self, keys: &[&str]) -> Result<T, ParamError> {
        let tree = self
            .tree
            .iter()
            .filter(|(k, _)| !k.as_str().is_some_and(|k| keys.contains(&k)))
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        Params {
            source_name: self.source_name.clone(),
            tree,
        }
        .deserialize()
    }

    /// Deserialises the sub-table at `path` (e.g. `["world"]`) into `T`.
    pub fn deserialize_at<T: DeserializeOwned>(&self, path: &[&str]) -> Result<T, ParamError> {
        let mut value = Value::Mapping(self.tree.clone());
        for part in path {
            value = match value {
                Value::Mapping(mut m) => m.remove(*part).ok_or_else(|| ParamError::Invalid {
                    source_name: self.source_name.clone(),
                    path: path.join("."),
                    message: "missing".into(),
                })?,
                _ => {
                    return Err(ParamError::Invalid {
                        source_name: self.source_name.clone(),
                        path: path.join("."),
                        message: "is not a table".into(),
                    });
                }
            };
        }
        serde_path_to_error::deserialize(value).map_err(|e| {
            let inner = e.path().to_string();
            let full = match (path.is_empty(), inner.as_str()) {
                (true, _) => inner.clone(),
                (false, ".") => path.join("."),
                (false, _) => format!("{}.{inner}", path.join(".")),
            };
            ParamError::Invalid {
                source_name: self.source_name.clone(),
                path: if full == "." { "(root)".into() } else { full },
                message: e.into_inner().to_string(),
            }
        })
    }
}

/// Turns `a.b: 1` keys into nested tables, so both spellings mean the same.
fn expand_dotted(table: &Mapping, source_name: &str) -> Result<Mapping, ParamError> {
    let mut out = Mapping::new();
    for (k, v) in table {
        let Some(key) = k.as_str() else {
            return Err(ParamError::Layout {
                source_name: source_name.to_owned(),
                message: format!("parameter name {k:?} is not a string"),
            });
        };
        let v = match v {
            Value::Mapping(m) => Value::Mapping(expand_dotted(m, source_name)?),
            other => other.clone(),
        };
        let mut parts = key.rsplit('.');
        let last = parts.next().unwrap_or(key);
        let mut nested = Mapping::new();
        nested.insert(Value::String(last.to_owned()), v);
        for p in parts {
            let mut outer = Mapping::new();
            outer.insert(Value::String(p.to_owned()), Value::Mapping(nested));
            nested = outer;
        }
        merge_into(&mut out, nested);
    }
    Ok(out)
}

/// Merges `src` into `dst`; tables merge recursively, other values replace.
fn merge_into(dst: &mut Mapping, src: Mapping) {
    for (k, v) in src {
        match (dst.get_mut(&k), v) {
            (Some(Value::Mapping(d)), Value::Mapping(s)) => merge_into(d, s),
            (_, v) => {
                dst.insert(k, v);
            }
        }
    }
}

fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "nothing",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Sequence(_) => "a list",
        Value::Mapping(_) => "a table",
        Value::Tagged(_) => "a tagged value",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Robot {
        wheel_radius: f64,
        axle_length: f64,
    }

    #[derive(Debug, Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Sim {
        time_mode: String,
        robot: Robot,
    }

    const FILE: &str = r#"
/**:
  ros__parameters:
    time_mode: realtime
simulator:
  ros__parameters:
    robot:
      wheel_radius: 0.033
    robot.axle_length: 0.16
/robot2/simulator:
  ros__parameters:
    time_mode: lockstep
"#;

    #[test]
    fn merges_wildcard_bare_and_qualified_keys() {
        let f = ParamFile::parse(FILE, "test.yaml").unwrap();
        let sim: Sim = f
            .node_params("/", "simulator")
            .unwrap()
            .deserialize()
            .unwrap();
        assert_eq!(sim.time_mode, "realtime");
        assert_eq!(
            sim.robot,
            Robot {
                wheel_radius: 0.033,
                axle_length: 0.16
            }
        );
        let sim2: Sim = f
            .node_params("/robot2", "simulator")
            .unwrap()
            .deserialize()
            .unwrap();
        assert_eq!(sim2.time_mode, "lockstep");
    }

    #[test]
    fn deserialize_keys_takes_only_the_named_parameters() {
        let f = ParamFile::parse(FILE, "test.yaml").unwrap();
        let p = f.node_params("/", "simulator").unwrap();
        #[derive(Debug, Deserialize, PartialEq)]
        #[serde(deny_unknown_fields)]
        struct RobotOnly {
            robot: Robot,
        }
        // `time_mode` is in the tree but not asked for, so
        // deny_unknown_fields does not see it.
        let r: RobotOnly = p.deserialize_keys(&["robot"]).unwrap();
        assert_eq!(r.robot.axle_length, 0.16);
        // Asked for, it is an unknown field again.
        let e = p
            .deserialize_keys::<RobotOnly>(&["robot", "time_mode"])
            .map(|_| ())
            .unwrap_err();
        assert!(e.to_string().contains("time_mode"), "{e}");
        // Not asked for, a field `T` needs is missing, by name.
        let e = p.deserialize_keys::<Sim>(&["robot"]).unwrap_err();
        assert!(e.to_string().contains("missing field `time_mode`"), "{e}");
    }

    #[test]
    fn unknown_parameter_is_named_with_its_path() {
        let text = "simulator:\n  ros__parameters:\n    time_mode: x\n    robot: {wheel_radius: 1.0, axle_length: 1.0, wheel_radus: 2}\n";
        let f = ParamFile::parse(text, "bad.yaml").unwrap();
        let err = f
            .node_params("/", "simulator")
            .unwrap()
            .deserialize::<Sim>()
            .unwrap_err()
            .to_string();
        assert!(err.contains("bad.yaml"), "{err}");
        assert!(err.contains("robot"), "{err}");
        assert!(err.contains("wheel_radus"), "{err}");
    }

    #[test]
    fn wrong_type_is_named() {
        let text = "simulator:\n  ros__parameters:\n    time_mode: x\n    robot: {wheel_radius: fast, axle_length: 1.0}\n";
        let f = ParamFile::parse(text, "bad.yaml").unwrap();
        let err = f
            .node_params("/", "simulator")
            .unwrap()
            .deserialize::<Sim>()
            .unwrap_err()
            .to_string();
        assert!(err.contains("robot.wheel_radius"), "{err}");
    }

    #[test]
    fn overrides_replace_existing_values_and_refuse_typos() {
        let f = ParamFile::parse(FILE, "test.yaml").unwrap();
        let mut p = f.node_params("/", "simulator").unwrap();
        p.apply_override("robot.wheel_radius:=0.05").unwrap();
        p.apply_override("time_mode:=lockstep").unwrap();
        let sim: Sim = p.deserialize().unwrap();
        assert_eq!(sim.robot.wheel_radius, 0.05);
        assert_eq!(sim.time_mode, "lockstep");
        let e = p
            .apply_override("robot.wheel_radus:=1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown parameter `robot.wheel_radus`"), "{e}");
        assert!(p.apply_override("robot:=3").is_err());
        assert!(p.apply_override("no_equals").is_err());
    }

    #[test]
    fn malformed_yaml_and_missing_node_are_clear() {
        let e = ParamFile::parse("a: [1, 2", "x.yaml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("x.yaml: not valid YAML"), "{e}");
        let f = ParamFile::parse("brain:\n  ros__parameters: {}\n", "x.yaml").unwrap();
        let e = f.node_params("/", "simulator").unwrap_err().to_string();
        assert!(e.contains("no parameters for node /simulator"), "{e}");
        assert!(e.contains("brain"), "{e}");
        let f = ParamFile::parse("simulator:\n  params: {}\n", "x.yaml").unwrap();
        assert!(f.node_params("/", "simulator").is_err());
    }
}
