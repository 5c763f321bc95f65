//! A parser for ROS 2 `.msg` files, and the wire layout they define.
//!
//! It follows the rules of ROS 2's `rosidl_adapter`:
//!
//! * a line is `TYPE NAME [DEFAULT]` (a field) or `TYPE NAME=VALUE` (a
//!   constant); everything from the first `#` on is a comment;
//! * types are the primitives (`bool byte char float32 float64 int8 uint8
//!   int16 uint16 int32 uint32 int64 uint64`), `string` / `wstring`
//!   (optionally bounded, `string<=10`), or another message, `pkg/Name`
//!   (or `Name` for one in the same package); any of them may be an array:
//!   `T[]` (unbounded sequence), `T[<=N]` (bounded sequence), `T[N]` (fixed);
//! * comment lines before an element belong to it, an indented comment line
//!   after an element belongs to that element too, and the comment block at
//!   the top of the file (up to the first empty line) describes the message;
//! * field names are `lower_snake_case`, constant names `UPPER_SNAKE_CASE`.
//!
//! [`MessageSet`] holds parsed messages of several packages and resolves a
//! message into its [`WireType`] (what goes on the wire, with nested
//! messages expanded) and its default [`Value`], which the drift test
//! compares with the Rust types.

use std::{
    collections::BTreeMap,
    fmt,
    path::{Path, PathBuf},
};

use crate::reflect::{StructType, Value, WireType};

/// A primitive `.msg` type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PrimitiveType {
    /// `bool`.
    Bool,
    /// `byte` (IDL `octet`).
    Byte,
    /// `char` (an unsigned 8-bit integer in ROS 2).
    Char,
    /// `float32`.
    Float32,
    /// `float64`.
    Float64,
    /// `int8`.
    Int8,
    /// `uint8`.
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
}

impl PrimitiveType {
    /// All primitives with their `.msg` names.
    pub const ALL: [(&'static str, PrimitiveType); 13] = [
        ("bool", PrimitiveType::Bool),
        ("byte", PrimitiveType::Byte),
        ("char", PrimitiveType::Char),
        ("float32", PrimitiveType::Float32),
        ("float64", PrimitiveType::Float64),
        ("int8", PrimitiveType::Int8),
        ("uint8", PrimitiveType::UInt8),
        ("int16", PrimitiveType::Int16),
        ("uint16", PrimitiveType::UInt16),
        ("int32", PrimitiveType::Int32),
        ("uint32", PrimitiveType::UInt32),
        ("int64", PrimitiveType::Int64),
        ("uint64", PrimitiveType::UInt64),
    ];

    /// Parses a `.msg` primitive name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
    }

    /// The `.msg` name.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(_, t)| *t == self)
            .map(|(n, _)| *n)
            .unwrap_or("?")
    }

    /// Integer range of the type, if it is an integer.
    fn int_range(self) -> Option<(i128, i128)> {
        use PrimitiveType::*;
        Some(match self {
            Byte | Char | UInt8 => (0, u8::MAX.into()),
            Int8 => (i8::MIN.into(), i8::MAX.into()),
            Int16 => (i16::MIN.into(), i16::MAX.into()),
            UInt16 => (0, u16::MAX.into()),
            Int32 => (i32::MIN.into(), i32::MAX.into()),
            UInt32 => (0, u32::MAX.into()),
            Int64 => (i64::MIN.into(), i64::MAX.into()),
            UInt64 => (0, u64::MAX.into()),
            Bool | Float32 | Float64 => return None,
        })
    }

    /// The wire type: `byte` and `char` are both one unsigned octet.
    pub fn wire_type(self) -> WireType {
        use PrimitiveType::*;
        match self {
            Bool => WireType::Bool,
            Byte | Char | UInt8 => WireType::UInt8,
            Int8 => WireType::Int8,
            Int16 => WireType::Int16,
            UInt16 => WireType::UInt16,
            Int32 => WireType::Int32,
            UInt32 => WireType::UInt32,
            Int64 => WireType::Int64,
            UInt64 => WireType::UInt64,
            Float32 => WireType::Float32,
            Float64 => WireType::Float64,
        }
    }
}

/// The element type of a field, without its array part.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum BaseType {
    /// A primitive.
    Primitive(PrimitiveType),
    /// `string` or `string<=N`.
    String {
        /// The bound N, if any.
        max_len: Option<usize>,
    },
    /// `wstring` or `wstring<=N`.
    WString {
        /// The bound N, if any.
        max_len: Option<usize>,
    },
    /// Another message, `package/Name`.
    Message {
        /// Its package (the containing package when the file omits it).
        package: String,
        /// Its name.
        name: String,
    },
}

/// Whether and how a field is an array.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ArrayKind {
    /// Not an array.
    Single,
    /// `T[N]`: exactly N elements, no length on the wire.
    Fixed(usize),
    /// `T[]`: a sequence of any length.
    Unbounded,
    /// `T[<=N]`: a sequence of at most N elements (same wire format as
    /// unbounded).
    Bounded(usize),
}

/// A field or constant type.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct FieldType {
    /// Element type.
    pub base: BaseType,
    /// Array part.
    pub array: ArrayKind,
}

impl fmt::Display for FieldType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.base {
            BaseType::Primitive(p) => write!(f, "{}", p.name())?,
            BaseType::String { max_len: None } => write!(f, "string")?,
            BaseType::String { max_len: Some(n) } => write!(f, "string<={n}")?,
            BaseType::WString { max_len: None } => write!(f, "wstring")?,
            BaseType::WString { max_len: Some(n) } => write!(f, "wstring<={n}")?,
            BaseType::Message { package, name } => write!(f, "{package}/{name}")?,
        }
        match self.array {
            ArrayKind::Single => Ok(()),
            ArrayKind::Fixed(n) => write!(f, "[{n}]"),
            ArrayKind::Unbounded => write!(f, "[]"),
            ArrayKind::Bounded(n) => write!(f, "[<={n}]"),
        }
    }
}

/// A literal value: a field default or a constant value.
#[derive(Clone, Debug, PartialEq)]
pub enum Literal {
    /// A `bool`.
    Bool(bool),
    /// An integer.
    Int(i128),
    /// A float.
    Float(f64),
    /// A string.
    Str(String),
    /// An array default, `[1, 2, 3]`.
    Array(Vec<Literal>),
}

/// A field of a message.
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    /// Name.
    pub name: String,
    /// Type.
    pub ty: FieldType,
    /// Default value, if the file gives one.
    pub default: Option<Literal>,
    /// Its comment lines (without `#`).
    pub comments: Vec<String>,
    /// 1-based line number in the file.
    pub line: usize,
}

/// A constant of a message.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstantDef {
    /// Name.
    pub name: String,
    /// Type (a primitive or a string, not an array).
    pub ty: FieldType,
    /// Value.
    pub value: Literal,
    /// Its comment lines (without `#`).
    pub comments: Vec<String>,
    /// 1-based line number in the file.
    pub line: usize,
}

/// One parsed `.msg` file.
#[derive(Clone, Debug, PartialEq)]
pub struct MessageSpec {
    /// Package.
    pub package: String,
    /// Message name (the file name without `.msg`).
    pub name: String,
    /// The file-level comment.
    pub comments: Vec<String>,
    /// Fields, in order.
    pub fields: Vec<Field>,
    /// Constants, in order.
    pub constants: Vec<ConstantDef>,
}

/// A `.msg` file that does not parse or cannot be read, or a message that
/// does not resolve.
#[derive(Debug, thiserror::Error)]
#[error(
    "{location}: {message}{}",
    source.as_ref().map(|e| format!(": {e}")).unwrap_or_default()
)]
pub struct IdlError {
    /// `pkg/msg/Name.msg:LINE`, or the file path.
    pub location: String,
    /// What is wrong.
    pub message: String,
    /// The I/O error, when a file or directory could not be read.
    #[source]
    pub source: Option<std::io::Error>,
}

impl IdlError {
    fn new(location: impl Into<String>, message: impl Into<String>) -> Self {
        IdlError {
            location: location.into(),
            message: message.into(),
            source: None,
        }
    }

    fn io(location: &Path, message: &str, source: std::io::Error) -> Self {
        IdlError {
            location: location.display().to_string(),
            message: message.to_owned(),
            source: Some(source),
        }
    }
}

mod parse;
mod set;
mod spec;

pub use parse::parse_type;
pub use set::MessageSet;

#[cfg(test)]
mod tests;
