//! `--grid NODE:NAME=V1,V2,...`: one axis of a study's grid of settings.
//!
//! Only the syntax is read here; whether the parameter exists and each
//! value has its type is checked by the configuration loader, with the
//! same `NODE:NAME:=VALUE` override that `-p` gives (see
//! [`super::study::Study::new`]).

use std::str::FromStr;

use serde::{Deserialize, Serialize};
use snn_nav_config::launcher::NODES;

/// One axis of the grid: a parameter of one node and the values it takes.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct GridAxis {
    /// The node (`simulator`, `brain` or `launcher`).
    pub node: String,
    /// The dotted parameter name (`decoding.turn_gain`).
    pub name: String,
    /// The values, as written (YAML scalars or flow collections).
    pub values: Vec<String>,
}

impl GridAxis {
    /// `NODE:NAME`, as `-p` names the parameter.
    pub fn param(&self) -> String {
        format!("{}:{}", self.node, self.name)
    }

    /// The `-p` override that sets the parameter to its `i`-th value.
    pub fn override_for(&self, i: usize) -> String {
        format!("{}:={}", self.param(), self.values[i])
    }
}

impl FromStr for GridAxis {
    type Err = String;

    /// Reads `NODE:NAME=V1,V2,...` (`:=` is taken for `=` too). Values are
    /// split at commas outside brackets, braces and quotes, so
    /// `NAME=[1, 2],[3, 4]` has two values.
    fn from_str(spec: &str) -> Result<Self, String> {
        let usage = || {
            format!(
                "expected NODE:NAME=V1,V2,... with NODE one of {}, e.g. brain:decoding.turn_gain=10,20,30",
                NODES.join(", ")
            )
        };
        let (node, rest) = spec.split_once(':').ok_or_else(usage)?;
        let node = node.trim();
        if !NODES.contains(&node) {
            return Err(format!(
                "unknown node {node:?} (one of {})",
                NODES.join(", ")
            ));
        }
        let eq = rest.find('=').ok_or_else(usage)?;
        let (name, values) = (&rest[..eq], &rest[eq + 1..]);
        let name = name.strip_suffix(':').unwrap_or(name).trim();
        if name.is_empty()
            || name.split('.').any(str::is_empty)
            || name.contains(char::is_whitespace)
        {
            return Err(format!("bad parameter name {name:?}; {}", usage()));
        }
        let values = split_values(values)?;
        if values.is_empty() {
            return Err(format!("no values for {node}:{name}; {}", usage()));
        }
        for (i, v) in values.iter().enumerate() {
            if v.is_empty() {
                return Err(format!("value {} of {node}:{name} is empty", i + 1));
            }
            if values[..i].contains(v) {
                return Err(format!("value {v:?} of {node}:{name} is given twice"));
            }
        }
        Ok(Self {
            node: node.to_owned(),
            name: name.to_owned(),
            values,
        })
    }
}

/// Splits `text` at commas outside `[]`, `{}` and quotes; each part trimmed.
fn split_values(text: &str) -> Result<Vec<String>, String> {
    let mut parts = Vec::new();
    let mut depth: i32 = 0;
    let mut quote: Option<char> = None;
    let mut current = String::new();
    for c in text.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '[' | '{') => depth += 1,
            (None, ']' | '}') => {
                depth -= 1;
                if depth < 0 {
                    return Err(format!("unbalanced {c:?} in values {text:?}"));
                }
            }
            (None, ',') if depth == 0 => {
                parts.push(current.trim().to_owned());
                current.clear();
                continue;
            }
            (None, _) => {}
        }
        current.push(c);
    }
    if quote.is_some() || depth != 0 {
        return Err(format!("unclosed quote or bracket in values {text:?}"));
    }
    if !(parts.is_empty() && current.trim().is_empty()) {
        parts.push(current.trim().to_owned());
    }
    Ok(parts)
}

/// Every setting of the grid: one `-p` override per axis, the first axis
/// varying slowest. No axes: one setting with no overrides.
pub fn settings(axes: &[GridAxis]) -> Vec<Vec<String>> {
    let mut out = vec![Vec::new()];
    for axis in axes {
        out = out
            .into_iter()
            .flat_map(|prefix: Vec<String>| {
                (0..axis.values.len()).map(move |i| {
                    let mut s = prefix.clone();
                    s.push(axis.override_for(i));
                    s
                })
            })
            .collect();
    }
    out
}

/// A setting as the table titles it: `brain:decoding.turn_gain=10, launcher:obstacles=5`.
pub fn label(setting: &[String]) -> String {
    setting
        .iter()
        .map(|o| o.replacen(":=", "=", 1))
        .collect::<Vec<_>>()
        .join(", ")
}
