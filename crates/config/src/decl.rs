//! Parameter declarations: for every parameter of a node, its name, type,
//! unit, description, range and whether it may change while the node runs.
//! The nodes serve exactly these through the ROS 2 parameter services, and
//! `snn-nav params` prints them (the parameter tables of the docs).
//!
//! Names are the dotted names of the parameter files (`decoding.turn_gain`);
//! a `*` segment stands for any key of a table whose keys the user chooses
//! (`network.populations.*.size`).
//!
//! Each node's list lives in a file of its own (`decl/brain.rs`,
//! `decl/simulator.rs`, `decl/reward.rs`, `decl/launcher.rs`) and is served
//! by [`crate::NodeParams::declarations`]. A range and the constraints of
//! an array apply to each of its elements; `constraints` clauses are
//! separated by `; `.

pub(crate) mod brain;
pub(crate) mod launcher;
pub(crate) mod reward;
pub(crate) mod scan;
pub(crate) mod simulator;

use serde_yaml_ng::Value;

use crate::error::ConfigError;
use crate::file::Params;

/// `sensor_qos.reliability` of the nodes that subscribe to the sensors
/// (brain, reward node); the simulator, which publishes them, declares its
/// own.
pub(crate) const SENSOR_QOS_RELIABILITY: Declaration = Declaration::new(
    "sensor_qos.reliability",
    ParamType::String,
    "",
    "Reliability of the sensor topics: best_effort matches every writer, reliable matches only reliable writers",
)
.constraints("one of: best_effort, reliable");

/// `robot` of every node: the robot profile under the user's parameters.
pub(crate) const ROBOT: Declaration = Declaration::new(
    "robot",
    ParamType::String,
    "",
    "Robot profile laid over the shipped defaults and under --params-file and -p (config/robots/NAME.yaml: the robot's physical numbers)",
)
.constraints("one of: turtlebot3_burger, epuck2, rosbot2");

/// `sensor_qos.depth` of the nodes that subscribe to the sensors.
pub(crate) const SENSOR_QOS_DEPTH: Declaration = Declaration::new(
    "sensor_qos.depth",
    ParamType::Integer,
    "",
    "History depth (keep last) of the sensor topics",
)
.range(1.0, 10000.0);

/// A parameter's type, as ROS 2 types parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamType {
    /// `bool`.
    Bool,
    /// `int64`.
    Integer,
    /// `float64`.
    Double,
    /// `string`.
    String,
    /// `bool[]`.
    BoolArray,
    /// `int64[]`.
    IntegerArray,
    /// `float64[]`.
    DoubleArray,
    /// `string[]`.
    StringArray,
}

impl ParamType {
    /// The type's name as `ros2 param describe` prints it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Bool => "boolean",
            Self::Integer => "integer",
            Self::Double => "double",
            Self::String => "string",
            Self::BoolArray => "boolean array",
            Self::IntegerArray => "integer array",
            Self::DoubleArray => "double array",
            Self::StringArray => "string array",
        }
    }
}

/// A parameter's value, typed as ROS 2 types parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// `bool`.
    Bool(bool),
    /// `int64`.
    Integer(i64),
    /// `float64`.
    Double(f64),
    /// `string`.
    String(String),
    /// `bool[]`.
    BoolArray(Vec<bool>),
    /// `int64[]`.
    IntegerArray(Vec<i64>),
    /// `float64[]`.
    DoubleArray(Vec<f64>),
    /// `string[]`.
    StringArray(Vec<String>),
}

impl ParamValue {
    /// The value's type.
    pub fn param_type(&self) -> ParamType {
        match self {
            Self::Bool(_) => ParamType::Bool,
            Self::Integer(_) => ParamType::Integer,
            Self::Double(_) => ParamType::Double,
            Self::String(_) => ParamType::String,
            Self::BoolArray(_) => ParamType::BoolArray,
            Self::IntegerArray(_) => ParamType::IntegerArray,
            Self::DoubleArray(_) => ParamType::DoubleArray,
            Self::StringArray(_) => ParamType::StringArray,
        }
    }

    /// The value as YAML, for laying it into a parameter tree.
    pub fn to_yaml(&self) -> Value {
        fn seq<T: Clone>(v: &[T], f: impl Fn(T) -> Value) -> Value {
            Value::Sequence(v.iter().cloned().map(f).collect())
        }
        match self {
            Self::Bool(b) => Value::Bool(*b),
            Self::Integer(i) => Value::Number((*i).into()),
            Self::Double(d) => Value::Number((*d).into()),
            Self::String(s) => Value::String(s.clone()),
            Self::BoolArray(v) => seq(v, Value::Bool),
            Self::IntegerArray(v) => seq(v, |i| Value::Number(i.into())),
            Self::DoubleArray(v) => seq(v, |d| Value::Number(d.into())),
            Self::StringArray(v) => seq(v, Value::String),
        }
    }

    /// The value in a parameter file's notation (`0.5`, `[1, 2]`, `lockstep`).
    pub fn to_text(&self) -> String {
        fn list<T>(v: &[T], f: impl Fn(&T) -> String) -> String {
            format!("[{}]", v.iter().map(f).collect::<Vec<_>>().join(", "))
        }
        fn double(d: f64) -> String {
            if d.is_finite() && d == d.trunc() && d.abs() < 1e15 {
                format!("{d:.1}")
            } else {
                format!("{d}")
            }
        }
        match self {
            Self::Bool(b) => b.to_string(),
            Self::Integer(i) => i.to_string(),
            Self::Double(d) => double(*d),
            Self::String(s) if s.is_empty() => "\"\"".into(),
            Self::String(s) => s.clone(),
            Self::BoolArray(v) => list(v, |b| b.to_string()),
            Self::IntegerArray(v) => list(v, |i| i.to_string()),
            Self::DoubleArray(v) => list(v, |d| double(*d)),
            Self::StringArray(v) => list(v, Clone::clone),
        }
    }
}

/// One parameter's declaration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Declaration {
    /// Dotted name; a `*` segment matches any key.
    pub name: &'static str,
    /// Type.
    pub ty: ParamType,
    /// SI unit (`m`, `s`, `rad/s`), `1` for a dimensionless number, empty
    /// where no unit applies (names, switches, counts, seeds).
    pub unit: &'static str,
    /// What it does.
    pub description: &'static str,
    /// Inclusive numeric range `[from, to]` a value must lie in.
    pub range: Option<(f64, f64)>,
    /// Constraints the range cannot express, in plain words (exclusive
    /// bounds, choices, relations to other parameters).
    pub constraints: &'static str,
    /// Whether the node takes a new value while it runs (through
    /// `set_parameters`); all others are read-only once the node started.
    pub dynamic: bool,
}

impl Declaration {
    /// A read-only parameter without range or constraints.
    pub const fn new(
        name: &'static str,
        ty: ParamType,
        unit: &'static str,
        description: &'static str,
    ) -> Self {
        Self {
            name,
            ty,
            unit,
            description,
            range: None,
            constraints: "",
            dynamic: false,
        }
    }

    /// With an inclusive range.
    pub const fn range(mut self, from: f64, to: f64) -> Self {
        self.range = Some((from, to));
        self
    }

    /// With constraints in words.
    pub const fn constraints(mut self, c: &'static str) -> Self {
        self.constraints = c;
        self
    }

    /// Settable while the node runs.
    pub const fn dynamic(mut self) -> Self {
        self.dynamic = true;
        self
    }

    /// Whether `name` (concrete, dotted) is this declaration's.
    pub fn matches(&self, name: &str) -> bool {
        let mut a = self.name.split('.');
        let mut b = name.split('.');
        loop {
            match (a.next(), b.next()) {
                (None, None) => return true,
                (Some(x), Some(y)) if x == "*" || x == y => {}
                _ => return false,
            }
        }
    }
}

/// The declaration of `name` in `decls`.
pub fn find<'a>(decls: &'a [Declaration], name: &str) -> Option<&'a Declaration> {
    decls.iter().find(|d| d.matches(name))
}

/// Every leaf of a parameter tree, by dotted name, typed by its declaration
/// (an integer of a double parameter is a double). A leaf without a
/// declaration, or of a value its declaration's type cannot hold, is an
/// error naming it.
pub fn values(
    tree: &Params,
    decls: &[Declaration],
) -> Result<Vec<(String, ParamValue)>, ConfigError> {
    let mut out = Vec::new();
    walk(tree.tree(), "", &mut |name, v| {
        let d =
            find(decls, name).ok_or_else(|| ConfigError::invalid(name, "has no declaration"))?;
        let value = typed(v, d.ty).ok_or_else(|| {
            ConfigError::invalid(name, format!("is not of its declared type {}", d.ty.name()))
        })?;
        out.push((name.to_owned(), value));
        Ok(())
    })?;
    Ok(out)
}

fn walk(
    m: &serde_yaml_ng::Mapping,
    prefix: &str,
    f: &mut dyn FnMut(&str, &Value) -> Result<(), ConfigError>,
) -> Result<(), ConfigError> {
    for (k, v) in m {
        let key = k.as_str().unwrap_or("?");
        let name = if prefix.is_empty() {
            key.to_owned()
        } else {
            format!("{prefix}.{key}")
        };
        match v {
            Value::Mapping(inner) => walk(inner, &name, f)?,
            _ => f(&name, v)?,
        }
    }
    Ok(())
}

/// A YAML value as a value of type `ty`, if it is one.
pub fn typed(v: &Value, ty: ParamType) -> Option<ParamValue> {
    let double = |v: &Value| v.as_f64();
    let seq = v.as_sequence();
    Some(match ty {
        ParamType::Bool => ParamValue::Bool(v.as_bool()?),
        ParamType::Integer => ParamValue::Integer(v.as_i64()?),
        ParamType::Double => ParamValue::Double(double(v)?),
        ParamType::String => ParamValue::String(v.as_str()?.to_owned()),
        ParamType::BoolArray => {
            ParamValue::BoolArray(seq?.iter().map(Value::as_bool).collect::<Option<_>>()?)
        }
        ParamType::IntegerArray => {
            ParamValue::IntegerArray(seq?.iter().map(Value::as_i64).collect::<Option<_>>()?)
        }
        ParamType::DoubleArray => {
            ParamValue::DoubleArray(seq?.iter().map(double).collect::<Option<_>>()?)
        }
        ParamType::StringArray => ParamValue::StringArray(
            seq?.iter()
                .map(|s| s.as_str().map(str::to_owned))
                .collect::<Option<_>>()?,
        ),
    })
}

/// Checks a value against its declaration's type and range (a value of the
/// wrong type, or an integer for a double, says so).
pub fn check(d: &Declaration, name: &str, v: &ParamValue) -> Result<ParamValue, ConfigError> {
    let v = match (d.ty, v) {
        // `ros2 param set` types `25` as an integer: take it for a double.
        (ParamType::Double, ParamValue::Integer(i)) => ParamValue::Double(*i as f64),
        (ParamType::DoubleArray, ParamValue::IntegerArray(a)) => {
            ParamValue::DoubleArray(a.iter().map(|&i| i as f64).collect())
        }
        (t, v) if v.param_type() == t => v.clone(),
        (t, v) => {
            return Err(ConfigError::invalid(
                name,
                format!("is a {}, not a {}", t.name(), v.param_type().name()),
            ));
        }
    };
    if let Some((lo, hi)) = d.range {
        let nums: Vec<f64> = match &v {
            ParamValue::Integer(i) => vec![*i as f64],
            ParamValue::Double(x) => vec![*x],
            ParamValue::IntegerArray(a) => a.iter().map(|&i| i as f64).collect(),
            ParamValue::DoubleArray(a) => a.clone(),
            _ => vec![],
        };
        if let Some(x) = nums.iter().find(|x| !(lo..=hi).contains(*x)) {
            return Err(ConfigError::invalid(
                name,
                format!("{x} is outside [{lo}, {hi}]"),
            ));
        }
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wildcards_match_one_segment() {
        let d = Declaration::new("network.populations.*.size", ParamType::Integer, "", "");
        assert!(d.matches("network.populations.motor.size"));
        assert!(!d.matches("network.populations.motor.izhikevich.a"));
        assert!(!d.matches("network.populations.size"));
    }

    #[test]
    fn check_types_and_ranges() {
        let d = Declaration::new("p", ParamType::Double, "1", "").range(0.0, 1.0);
        assert_eq!(
            check(&d, "p", &ParamValue::Integer(1)).unwrap(),
            ParamValue::Double(1.0)
        );
        let e = check(&d, "p", &ParamValue::Double(1.5))
            .unwrap_err()
            .to_string();
        assert!(e.contains("`p`") && e.contains("outside [0, 1]"), "{e}");
        let e = check(&d, "p", &ParamValue::String("x".into()))
            .unwrap_err()
            .to_string();
        assert!(e.contains("is a double, not a string"), "{e}");
    }

    #[test]
    fn text_notation() {
        assert_eq!(ParamValue::Double(3.0).to_text(), "3.0");
        assert_eq!(ParamValue::Double(0.25).to_text(), "0.25");
        assert_eq!(ParamValue::String(String::new()).to_text(), "\"\"");
        assert_eq!(ParamValue::IntegerArray(vec![1, 2]).to_text(), "[1, 2]");
    }
}
