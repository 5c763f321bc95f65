//! Reflection of a message type's wire layout through serde.
//!
//! [`schema_of`] drives the type's `Deserialize` impl with a tracing
//! deserializer, which records every field name (serde passes them to
//! `deserialize_struct`) and every primitive, string, sequence and fixed
//! array that the impl asks for, in order: that is the CDR layout, since the
//! CDR deserializer is driven the same way. It then serialises the value it
//! built (with one element in every sequence) through a recording
//! serializer and checks that `Serialize` walks the same layout, so a
//! hand-written impl (like [`snn_nav_msgs::big_array`]) cannot disagree with its
//! other half unnoticed.
//!
//! [`record`] turns any serialisable value into a [`Value`] tree; the drift
//! test uses it to compare `Default::default()` with the `.msg` defaults.

use std::fmt;

use serde::{Deserialize, Serialize, de, ser};

mod recorder;
mod tracer;

use recorder::Recorder;
use tracer::Tracer;

/// The wire layout of a field: what CDR puts on the wire, in order.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum WireType {
    /// `bool`: one octet.
    Bool,
    /// `int8`.
    Int8,
    /// `uint8`, `byte`, `char`.
    UInt8,
    /// `int16`.
    Int16,
    /// `uint16`.
    UInt16,
    /// `int32`.
    Int32,
    /// `uint32`.
    UInt32,
    /// `int64`.
    Int64,
    /// `uint64`.
    UInt64,
    /// `float32`.
    Float32,
    /// `float64`.
    Float64,
    /// `string` (bounded or not): length incl. NUL, bytes, NUL.
    String,
    /// `wstring` (no Rust type here uses it).
    WString,
    /// `T[N]`: N elements, no length.
    Array(Box<WireType>, usize),
    /// `T[]` or `T[<=N]`: a length, then the elements.
    Sequence(Box<WireType>),
    /// A nested message: its fields in order.
    Struct(StructType),
}

/// A message's layout: its name and fields.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct StructType {
    /// Message name (without package).
    pub name: String,
    /// Fields in wire order.
    pub fields: Vec<(String, WireType)>,
}

impl WireType {
    /// The `.msg`-style name of the type (nested messages by name only).
    pub fn short_name(&self) -> String {
        match self {
            WireType::Bool => "bool".into(),
            WireType::Int8 => "int8".into(),
            WireType::UInt8 => "uint8".into(),
            WireType::Int16 => "int16".into(),
            WireType::UInt16 => "uint16".into(),
            WireType::Int32 => "int32".into(),
            WireType::UInt32 => "uint32".into(),
            WireType::Int64 => "int64".into(),
            WireType::UInt64 => "uint64".into(),
            WireType::Float32 => "float32".into(),
            WireType::Float64 => "float64".into(),
            WireType::String => "string".into(),
            WireType::WString => "wstring".into(),
            WireType::Array(t, n) => format!("{}[{n}]", t.short_name()),
            WireType::Sequence(t) => format!("{}[]", t.short_name()),
            WireType::Struct(s) => s.name.clone(),
        }
    }

    /// Lists every difference between `self` (expected) and `actual`, one
    /// line each, naming the field path (`pose.covariance`). Empty when
    /// equal.
    pub fn diff(&self, actual: &WireType) -> Vec<String> {
        let mut out = Vec::new();
        diff_into(self, actual, "", &mut out);
        out
    }
}

fn diff_into(expected: &WireType, actual: &WireType, path: &str, out: &mut Vec<String>) {
    let at = if path.is_empty() {
        "the message".to_owned()
    } else {
        format!("field '{path}'")
    };
    match (expected, actual) {
        (WireType::Struct(e), WireType::Struct(a)) => {
            if e.name != a.name {
                out.push(format!(
                    "{at}: .msg says type {}, Rust has {}",
                    e.name, a.name
                ));
                return;
            }
            let join = |name: &str| {
                if path.is_empty() {
                    name.to_owned()
                } else {
                    format!("{path}.{name}")
                }
            };
            let n = e.fields.len().max(a.fields.len());
            for i in 0..n {
                match (e.fields.get(i), a.fields.get(i)) {
                    (Some((en, et)), Some((an, at_))) => {
                        if en != an {
                            out.push(format!(
                                "{}: field {} is '{en}: {}' in the .msg but '{an}: {}' in Rust (renamed or reordered?)",
                                e.name,
                                i + 1,
                                et.short_name(),
                                at_.short_name()
                            ));
                        } else {
                            diff_into(et, at_, &join(en), out);
                        }
                    }
                    (Some((en, et)), None) => out.push(format!(
                        "{}: field {} '{en}: {}' of the .msg is missing in Rust",
                        e.name,
                        i + 1,
                        et.short_name()
                    )),
                    (None, Some((an, at_))) => out.push(format!(
                        "{}: Rust has extra field {} '{an}: {}' that the .msg lacks",
                        e.name,
                        i + 1,
                        at_.short_name()
                    )),
                    (None, None) => {}
                }
            }
        }
        (WireType::Array(e, en), WireType::Array(a, an)) if en == an => {
            diff_into(e, a, &format!("{path}[]"), out)
        }
        (WireType::Sequence(e), WireType::Sequence(a)) => {
            diff_into(e, a, &format!("{path}[]"), out)
        }
        (e, a) if e == a => {}
        (e, a) => out.push(format!(
            "{at}: .msg says {}, Rust has {}",
            e.short_name(),
            a.short_name()
        )),
    }
}

impl fmt::Display for WireType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WireType::Struct(s) => {
                write!(f, "{} {{ ", s.name)?;
                for (i, (name, ty)) in s.fields.iter().enumerate() {
                    if i > 0 {
                        write!(f, ", ")?;
                    }
                    write!(f, "{name}: {ty}")?;
                }
                write!(f, " }}")
            }
            WireType::Array(t, n) => write!(f, "{t}[{n}]"),
            WireType::Sequence(t) => write!(f, "{t}[]"),
            other => write!(f, "{}", other.short_name()),
        }
    }
}

/// A value as the recording serializer sees it.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// `bool`.
    Bool(bool),
    /// `int8`.
    Int8(i8),
    /// `uint8`.
    UInt8(u8),
    /// `int16`.
    Int16(i16),
    /// `uint16`.
    UInt16(u16),
    /// `int32`.
    Int32(i32),
    /// `uint32`.
    UInt32(u32),
    /// `int64`.
    Int64(i64),
    /// `uint64`.
    UInt64(u64),
    /// `float32`.
    Float32(f32),
    /// `float64`.
    Float64(f64),
    /// `string`.
    String(String),
    /// A fixed array.
    Array(Vec<Value>),
    /// A sequence.
    Sequence(Vec<Value>),
    /// A message.
    Struct {
        /// Message name.
        name: String,
        /// Fields in order.
        fields: Vec<(String, Value)>,
    },
}

impl Value {
    /// The layout of this value; an error if a sequence is empty (its
    /// element type is then unknown) or an array mixes element types.
    pub fn wire_type(&self) -> Result<WireType, ReflectError> {
        Ok(match self {
            Value::Bool(_) => WireType::Bool,
            Value::Int8(_) => WireType::Int8,
            Value::UInt8(_) => WireType::UInt8,
            Value::Int16(_) => WireType::Int16,
            Value::UInt16(_) => WireType::UInt16,
            Value::Int32(_) => WireType::Int32,
            Value::UInt32(_) => WireType::UInt32,
            Value::Int64(_) => WireType::Int64,
            Value::UInt64(_) => WireType::UInt64,
            Value::Float32(_) => WireType::Float32,
            Value::Float64(_) => WireType::Float64,
            Value::String(_) => WireType::String,
            Value::Array(items) => WireType::Array(Box::new(common_type(items)?), items.len()),
            Value::Sequence(items) => WireType::Sequence(Box::new(common_type(items)?)),
            Value::Struct { name, fields } => WireType::Struct(StructType {
                name: name.clone(),
                fields: fields
                    .iter()
                    .map(|(n, v)| Ok((n.clone(), v.wire_type()?)))
                    .collect::<Result<_, ReflectError>>()?,
            }),
        })
    }
}

fn common_type(items: &[Value]) -> Result<WireType, ReflectError> {
    let first = items
        .first()
        .ok_or_else(|| ReflectError::new("an empty sequence or array has no element type"))?
        .wire_type()?;
    for item in &items[1..] {
        if item.wire_type()? != first {
            return Err(ReflectError::new("array elements of different types"));
        }
    }
    Ok(first)
}

/// The type does not map onto a ROS message, or its two serde halves
/// disagree.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ReflectError(pub String);

impl ReflectError {
    fn new(message: impl Into<String>) -> Self {
        ReflectError(message.into())
    }

    fn unsupported(what: &str) -> Self {
        ReflectError(format!("{what} has no ROS message equivalent"))
    }
}

impl de::Error for ReflectError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        ReflectError(msg.to_string())
    }
}

impl ser::Error for ReflectError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        ReflectError(msg.to_string())
    }
}

/// The wire layout of `T`, as its `Deserialize` impl reads it, after
/// checking that its `Serialize` impl writes the same layout.
pub fn schema_of<T>() -> Result<WireType, ReflectError>
where
    T: Serialize + for<'de> Deserialize<'de>,
{
    let mut traced = None;
    let sample = T::deserialize(Tracer { out: &mut traced })?;
    let traced = traced.ok_or_else(|| ReflectError::new("Deserialize read nothing"))?;
    let written = record(&sample)?.wire_type()?;
    let diff = traced.diff(&written);
    if !diff.is_empty() {
        return Err(ReflectError(format!(
            "Serialize and Deserialize disagree (first is what Deserialize reads): {}",
            diff.join("; ")
        )));
    }
    Ok(traced)
}

/// Records `value` as a [`Value`] tree.
pub fn record<T: Serialize + ?Sized>(value: &T) -> Result<Value, ReflectError> {
    value.serialize(Recorder)
}

#[cfg(test)]
mod tests {
    use serde::{Deserialize, Deserializer, Serialize};

    use super::*;

    #[derive(Serialize, Deserialize)]
    struct Inner {
        a: u8,
        names: Vec<String>,
    }

    #[derive(Serialize, Deserialize)]
    struct Outer {
        inner: Inner,
        fixed: [f32; 3],
        #[serde(with = "snn_nav_msgs::big_array")]
        big: [f64; 40],
        list: Vec<Inner>,
    }

    #[test]
    fn reflects_nested_layout() {
        let wire = schema_of::<Outer>().unwrap();
        assert_eq!(
            wire.to_string(),
            "Outer { inner: Inner { a: uint8, names: string[] }, fixed: float32[3], big: float64[40], \
             list: Inner { a: uint8, names: string[] }[] }"
        );
    }

    #[derive(Serialize)]
    struct Lopsided {
        a: u32,
        b: u32,
    }

    impl<'de> Deserialize<'de> for Lopsided {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            #[derive(Deserialize)]
            #[serde(rename = "Lopsided")]
            struct Shadow {
                a: u32,
                b: u16,
            }
            let s = Shadow::deserialize(d)?;
            Ok(Lopsided {
                a: s.a,
                b: s.b.into(),
            })
        }
    }

    #[test]
    fn catches_serialize_deserialize_disagreement() {
        let err = schema_of::<Lopsided>().unwrap_err();
        assert!(
            err.0
                .contains("field 'b': .msg says uint16, Rust has uint32"),
            "{err}"
        );
    }

    #[derive(Serialize, Deserialize)]
    struct WithOption {
        a: Option<u8>,
    }

    #[test]
    fn refuses_non_ros_types() {
        assert!(schema_of::<WithOption>().unwrap_err().0.contains("Option"));
    }

    #[test]
    fn diff_names_the_drift() {
        let mk = |fields: &[(&str, WireType)]| {
            WireType::Struct(StructType {
                name: "M".into(),
                fields: fields
                    .iter()
                    .map(|(n, t)| ((*n).to_owned(), t.clone()))
                    .collect(),
            })
        };
        let msg = mk(&[("x", WireType::Float64), ("y", WireType::Float32)]);
        assert!(msg.diff(&msg).is_empty());
        let swapped = mk(&[("y", WireType::Float32), ("x", WireType::Float64)]);
        assert_eq!(msg.diff(&swapped).len(), 2);
        let retyped = mk(&[("x", WireType::Float64), ("y", WireType::Float64)]);
        assert_eq!(
            msg.diff(&retyped),
            ["field 'y': .msg says float32, Rust has float64"]
        );
        let shorter = mk(&[("x", WireType::Float64)]);
        assert!(msg.diff(&shorter)[0].contains("missing in Rust"));
        assert!(shorter.diff(&msg)[0].contains("extra field"));
    }
}
