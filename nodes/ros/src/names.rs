//! ROS 2 topic names: validation, resolution and remapping, following
//! <https://design.ros2.org/articles/topic_and_service_names.html>.
//!
//! - `/a/b` is absolute;
//! - `a/b` is relative to the node's namespace (`/robot1` → `/robot1/a/b`);
//! - `~/a` is private to the node (`/robot1/brain/a`).
//!
//! Remap rules (`-r from:=to`, or `node:from:=to` for one node) are resolved
//! against the node's namespace and matched against fully resolved names.

/// Why a name is not valid.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum NameError {
    /// The name breaks ROS 2's naming rules.
    #[error("invalid ROS name {name:?}: {why}")]
    Invalid {
        /// The offending name.
        name: String,
        /// Which rule it breaks.
        why: &'static str,
    },
}

/// The fully qualified name of node `name` in namespace `ns`: `/brain`,
/// `/robot1/brain` (never `//brain`).
pub fn fully_qualified(ns: &str, name: &str) -> String {
    let ns = ns.trim_end_matches('/');
    if ns.is_empty() {
        format!("/{name}")
    } else if ns.starts_with('/') {
        format!("{ns}/{name}")
    } else {
        format!("/{ns}/{name}")
    }
}

fn invalid(name: &str, why: &'static str) -> NameError {
    NameError::Invalid {
        name: name.to_owned(),
        why,
    }
}

/// Checks a namespace (`/` or `/a/b`).
pub fn validate_namespace(ns: &str) -> Result<(), NameError> {
    if ns == "/" {
        return Ok(());
    }
    if !ns.starts_with('/') {
        return Err(invalid(ns, "a namespace must start with '/'"));
    }
    validate_tokens(ns, &ns[1..])
}

/// Checks a node's base name (`simulator`).
pub fn validate_node_name(name: &str) -> Result<(), NameError> {
    if name.is_empty() {
        return Err(invalid(name, "empty"));
    }
    if name.contains('/') {
        return Err(invalid(name, "a node name may not contain '/'"));
    }
    validate_tokens(name, name)
}

fn validate_tokens(whole: &str, path: &str) -> Result<(), NameError> {
    if path.is_empty() {
        return Err(invalid(whole, "empty"));
    }
    for token in path.split('/') {
        if token.is_empty() {
            return Err(invalid(whole, "empty token (repeated or trailing '/')"));
        }
        if token.starts_with(|c: char| c.is_ascii_digit()) {
            return Err(invalid(whole, "a token may not start with a digit"));
        }
        if !token.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(invalid(
                whole,
                "only letters, digits, '_' and '/' are allowed",
            ));
        }
        if token.contains("__") {
            return Err(invalid(whole, "'__' is reserved"));
        }
    }
    Ok(())
}

/// Resolves `name` for the node `node` in namespace `ns`.
pub fn resolve(name: &str, ns: &str, node: &str) -> Result<String, NameError> {
    validate_namespace(ns)?;
    validate_node_name(node)?;
    let base = if ns == "/" {
        String::new()
    } else {
        ns.to_owned()
    };
    let resolved = if name == "~" {
        format!("{base}/{node}")
    } else if let Some(rest) = name.strip_prefix("~/") {
        format!("{base}/{node}/{rest}")
    } else if name.starts_with('/') {
        name.to_owned()
    } else {
        format!("{base}/{name}")
    };
    validate_tokens(name, &resolved[1..])?;
    Ok(resolved)
}

/// One remap rule, as given (`[node:]from:=to`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RemapRule {
    /// Only for this node base name, if set.
    pub node: Option<String>,
    /// The name to replace.
    pub from: String,
    /// Its replacement.
    pub to: String,
}

impl RemapRule {
    /// Parses `from:=to` or `node:from:=to`.
    pub fn parse(spec: &str) -> Result<Self, NameError> {
        let (lhs, to) = spec
            .split_once(":=")
            .ok_or_else(|| invalid(spec, "a remap rule is FROM:=TO"))?;
        let (node, from) = match lhs.split_once(':') {
            Some((n, f)) => (Some(n.to_owned()), f),
            None => (None, lhs),
        };
        if from.is_empty() || to.is_empty() {
            return Err(invalid(spec, "a remap rule is FROM:=TO"));
        }
        Ok(Self {
            node,
            from: from.to_owned(),
            to: to.to_owned(),
        })
    }

    fn applies_to(&self, node: &str) -> bool {
        self.node.as_deref().is_none_or(|n| n == node)
    }
}

/// Resolves `name` and applies the first matching remap rule.
pub fn resolve_remapped(
    name: &str,
    ns: &str,
    node: &str,
    rules: &[RemapRule],
) -> Result<String, NameError> {
    let resolved = resolve(name, ns, node)?;
    for rule in rules.iter().filter(|r| r.applies_to(node)) {
        if rule.from.starts_with("__") {
            continue; // __ns, __node: handled by the caller
        }
        if resolve(&rule.from, ns, node)? == resolved {
            return resolve(&rule.to, ns, node);
        }
    }
    Ok(resolved)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolution() {
        assert_eq!(resolve("cmd_vel", "/", "brain").unwrap(), "/cmd_vel");
        assert_eq!(
            resolve("cmd_vel", "/robot1", "brain").unwrap(),
            "/robot1/cmd_vel"
        );
        assert_eq!(resolve("/clock", "/robot1", "brain").unwrap(), "/clock");
        assert_eq!(
            resolve("~/dopamine", "/r", "brain").unwrap(),
            "/r/brain/dopamine"
        );
        assert_eq!(
            resolve("~/dopamine", "/", "brain").unwrap(),
            "/brain/dopamine"
        );
        assert_eq!(
            resolve("ultrasonic/left", "/a/b", "sim").unwrap(),
            "/a/b/ultrasonic/left"
        );
    }

    #[test]
    fn fully_qualified_names() {
        assert_eq!(fully_qualified("/", "brain"), "/brain");
        assert_eq!(fully_qualified("/robot1", "brain"), "/robot1/brain");
        assert_eq!(fully_qualified("/robot1/", "brain"), "/robot1/brain");
    }

    #[test]
    fn invalid_names_are_refused() {
        for bad in ["", "a//b", "a/", "1abc", "a-b", "a/__x", "a b"] {
            assert!(resolve(bad, "/", "n").is_err(), "{bad:?}");
        }
        assert!(validate_namespace("robot1").is_err());
        assert!(validate_node_name("a/b").is_err());
    }

    #[test]
    fn remapping() {
        let rules = vec![
            RemapRule::parse("cmd_vel:=/robot/cmd_vel").unwrap(),
            RemapRule::parse("brain:reward:=reward_from_sensors").unwrap(),
        ];
        assert_eq!(
            resolve_remapped("cmd_vel", "/", "brain", &rules).unwrap(),
            "/robot/cmd_vel"
        );
        assert_eq!(
            resolve_remapped("reward", "/r1", "brain", &rules).unwrap(),
            "/r1/reward_from_sensors"
        );
        assert_eq!(
            resolve_remapped("reward", "/r1", "simulator", &rules).unwrap(),
            "/r1/reward"
        );
        assert!(RemapRule::parse("nothing").is_err());
    }
}
