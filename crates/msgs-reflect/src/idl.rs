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

fn is_field_name(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some('a'..='z'))
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        && !s.contains("__")
        && !s.ends_with('_')
}

fn is_constant_name(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some('A'..='Z'))
        && chars.all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
        && !s.contains("__")
        && !s.ends_with('_')
}

fn is_message_name(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some('A'..='Z')) && chars.all(|c| c.is_ascii_alphanumeric())
}

fn is_package_name(s: &str) -> bool {
    is_field_name(s)
}

/// Parses a type string: `float64`, `string<=5`, `geometry_msgs/Point[<=3]`.
pub fn parse_type(text: &str, package: &str) -> Result<FieldType, String> {
    let (base_text, array) = match text.find('[') {
        None => (text, ArrayKind::Single),
        Some(open) => {
            let inner = text[open + 1..]
                .strip_suffix(']')
                .ok_or_else(|| format!("bad array type '{text}': missing ']'"))?;
            let array = if inner.is_empty() {
                ArrayKind::Unbounded
            } else if let Some(n) = inner.strip_prefix("<=") {
                ArrayKind::Bounded(parse_size(n, text)?)
            } else {
                ArrayKind::Fixed(parse_size(inner, text)?)
            };
            (&text[..open], array)
        }
    };
    let base = if let Some(p) = PrimitiveType::from_name(base_text) {
        BaseType::Primitive(p)
    } else if base_text == "string" {
        BaseType::String { max_len: None }
    } else if let Some(n) = base_text.strip_prefix("string<=") {
        BaseType::String {
            max_len: Some(parse_size(n, text)?),
        }
    } else if base_text == "wstring" {
        BaseType::WString { max_len: None }
    } else if let Some(n) = base_text.strip_prefix("wstring<=") {
        BaseType::WString {
            max_len: Some(parse_size(n, text)?),
        }
    } else {
        let (pkg, name) = match base_text.split_once('/') {
            Some((pkg, name)) => (pkg, name),
            None => (package, base_text),
        };
        if !is_package_name(pkg) || !is_message_name(name) {
            return Err(format!(
                "unknown type '{base_text}' (not a primitive, string, or pkg/MessageName)"
            ));
        }
        BaseType::Message {
            package: pkg.to_owned(),
            name: name.to_owned(),
        }
    };
    Ok(FieldType { base, array })
}

fn parse_size(n: &str, whole: &str) -> Result<usize, String> {
    match n.parse::<usize>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!(
            "bad size '{n}' in type '{whole}' (want a positive integer)"
        )),
    }
}

/// Parses one scalar literal for `base` (a primitive or a string).
fn parse_scalar(text: &str, base: &BaseType, quoted_strings: bool) -> Result<Literal, String> {
    let text = text.trim();
    match base {
        BaseType::Primitive(PrimitiveType::Bool) => match text.to_ascii_lowercase().as_str() {
            "true" | "1" => Ok(Literal::Bool(true)),
            "false" | "0" => Ok(Literal::Bool(false)),
            _ => Err(format!("'{text}' is not a bool (true, false, 1, 0)")),
        },
        BaseType::Primitive(p @ (PrimitiveType::Float32 | PrimitiveType::Float64)) => text
            .parse::<f64>()
            .map(Literal::Float)
            .map_err(|_| format!("'{text}' is not a {}", p.name())),
        BaseType::Primitive(p) => {
            let (lo, hi) = p.int_range().expect("integer primitive");
            match text.parse::<i128>() {
                Ok(v) if (lo..=hi).contains(&v) => Ok(Literal::Int(v)),
                Ok(v) => Err(format!(
                    "{v} is out of range for {} ({lo}..={hi})",
                    p.name()
                )),
                Err(_) => Err(format!("'{text}' is not an integer")),
            }
        }
        BaseType::String { max_len } | BaseType::WString { max_len } => {
            let s = unquote(text, quoted_strings)?;
            if let Some(max) = max_len
                && s.chars().count() > *max
            {
                return Err(format!("string '{s}' is longer than its bound {max}"));
            }
            Ok(Literal::Str(s))
        }
        BaseType::Message { .. } => Err("a message-typed field cannot have a default value".into()),
    }
}

/// Strips matching quotes and unescapes `\'`, `\"`, `\\`. Without
/// `required`, an unquoted text is taken as it is.
fn unquote(text: &str, required: bool) -> Result<String, String> {
    let quote = text.chars().next().filter(|c| *c == '"' || *c == '\'');
    let Some(q) = quote else {
        return if required {
            Err(format!("string '{text}' must be quoted inside an array"))
        } else {
            Ok(text.to_owned())
        };
    };
    if text.len() < 2 || !text.ends_with(q) {
        return Err(format!("unterminated string {text}"));
    }
    let inner = &text[1..text.len() - 1];
    let mut out = String::new();
    let mut chars = inner.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            match chars.next() {
                Some(e @ ('\\' | '\'' | '"')) => out.push(e),
                Some(e) => {
                    out.push('\\');
                    out.push(e);
                }
                None => return Err(format!("string {text} ends in a lone backslash")),
            }
        } else if c == q {
            return Err(format!("unescaped {q} inside string {text}"));
        } else {
            out.push(c);
        }
    }
    Ok(out)
}

/// Splits the inside of `[a, "b,c", d]` at top-level commas.
fn split_array(inner: &str) -> Result<Vec<&str>, String> {
    let mut items = Vec::new();
    let mut start = 0;
    let mut quote: Option<char> = None;
    let mut escaped = false;
    for (i, c) in inner.char_indices() {
        match quote {
            Some(q) => {
                if escaped {
                    escaped = false;
                } else if c == '\\' {
                    escaped = true;
                } else if c == q {
                    quote = None;
                }
            }
            None if c == '"' || c == '\'' => quote = Some(c),
            None if c == ',' => {
                items.push(inner[start..i].trim());
                start = i + 1;
            }
            None => {}
        }
    }
    if quote.is_some() {
        return Err(format!("unterminated string in array [{inner}]"));
    }
    let last = inner[start..].trim();
    if !last.is_empty() || !items.is_empty() {
        items.push(last);
    }
    if items.iter().any(|s| s.is_empty()) {
        return Err(format!("empty element in array [{inner}]"));
    }
    Ok(items)
}

/// Parses a default value for a field of type `ty`.
fn parse_default(text: &str, ty: &FieldType) -> Result<Literal, String> {
    if ty.array == ArrayKind::Single {
        return parse_scalar(text, &ty.base, false);
    }
    let inner = text
        .trim()
        .strip_prefix('[')
        .and_then(|t| t.strip_suffix(']'))
        .ok_or_else(|| format!("array default '{text}' must be written [a, b, ...]"))?;
    let items = split_array(inner)?
        .into_iter()
        .map(|item| parse_scalar(item, &ty.base, true))
        .collect::<Result<Vec<_>, _>>()?;
    match ty.array {
        ArrayKind::Fixed(n) if items.len() != n => Err(format!(
            "default has {} elements, type {ty} wants exactly {n}",
            items.len()
        )),
        ArrayKind::Bounded(n) if items.len() > n => Err(format!(
            "default has {} elements, type {ty} allows at most {n}",
            items.len()
        )),
        _ => Ok(Literal::Array(items)),
    }
}

impl MessageSpec {
    /// Parses the text of `package/msg/name.msg`.
    pub fn parse(package: &str, name: &str, text: &str) -> Result<MessageSpec, IdlError> {
        let location = |line: usize| format!("{package}/msg/{name}.msg:{line}");
        if !is_package_name(package) {
            return Err(IdlError::new(
                location(0),
                format!("bad package name '{package}'"),
            ));
        }
        if !is_message_name(name) {
            return Err(IdlError::new(
                location(0),
                format!("bad message name '{name}' (want CamelCase)"),
            ));
        }
        let mut spec = MessageSpec {
            package: package.to_owned(),
            name: name.to_owned(),
            comments: Vec::new(),
            fields: Vec::new(),
            constants: Vec::new(),
        };
        let lines: Vec<String> = text.lines().map(|l| l.replace('\t', " ")).collect();

        // The file-level comment: the leading comment lines up to the first
        // empty line (only if that block is followed by an empty line).
        let mut first = 0;
        let leading = lines
            .iter()
            .take_while(|l| l.trim_start().starts_with('#'))
            .count();
        if leading > 0 && lines.get(leading).is_none_or(|l| l.trim().is_empty()) {
            spec.comments = lines[..leading].iter().map(|l| comment_text(l)).collect();
            first = leading;
        }

        // Which element the last line belonged to, for indented comments.
        enum Last {
            None,
            Field(usize),
            Constant(usize),
        }
        let mut last = Last::None;
        let mut pending: Vec<String> = Vec::new();
        for (index, raw) in lines.iter().enumerate().skip(first) {
            let number = index + 1;
            let err = |message: String| IdlError::new(location(number), message);
            let raw = raw.trim_end();
            if raw.is_empty() {
                continue;
            }
            let (code, comment) = match raw.find('#') {
                Some(i) => (&raw[..i], Some(comment_text(&raw[i..]))),
                None => (raw, None),
            };
            if code.trim().is_empty() {
                let comment = comment.unwrap_or_default();
                if code.is_empty() {
                    // A comment line at the margin: for the next element.
                    pending.push(comment);
                } else {
                    // An indented comment line: continues the last element.
                    match last {
                        Last::Field(i) => spec.fields[i].comments.push(comment),
                        Last::Constant(i) => spec.constants[i].comments.push(comment),
                        Last::None => pending.push(comment),
                    }
                }
                continue;
            }
            if code.starts_with(' ') {
                return Err(err(format!(
                    "definition '{}' must start at the margin",
                    code.trim()
                )));
            }
            let code = code.trim_end();
            let (type_text, rest) = code
                .split_once(' ')
                .map(|(t, r)| (t, r.trim_start()))
                .ok_or_else(|| err(format!("'{code}' has a type but no name")))?;
            let ty = parse_type(type_text, package).map_err(err)?;
            let mut comments = std::mem::take(&mut pending);
            comments.extend(comment);
            if let Some((cname, value)) = rest.split_once('=') {
                let cname = cname.trim_end();
                if !is_constant_name(cname) {
                    return Err(err(format!(
                        "bad constant name '{cname}' (want UPPER_SNAKE_CASE)"
                    )));
                }
                if ty.array != ArrayKind::Single || matches!(ty.base, BaseType::Message { .. }) {
                    return Err(err(format!(
                        "constant {cname} has type {ty}: constants must be primitives or strings"
                    )));
                }
                let value = parse_scalar(value.trim(), &ty.base, false)
                    .map_err(|m| err(format!("constant {cname}: {m}")))?;
                if spec.constants.iter().any(|c| c.name == cname) {
                    return Err(err(format!("constant {cname} is defined twice")));
                }
                spec.constants.push(ConstantDef {
                    name: cname.to_owned(),
                    ty,
                    value,
                    comments,
                    line: number,
                });
                last = Last::Constant(spec.constants.len() - 1);
            } else {
                let (fname, default) = match rest.split_once(' ') {
                    Some((n, d)) => (n, Some(d.trim())),
                    None => (rest, None),
                };
                if !is_field_name(fname) {
                    return Err(err(format!(
                        "bad field name '{fname}' (want lower_snake_case)"
                    )));
                }
                let default = default
                    .map(|d| parse_default(d, &ty))
                    .transpose()
                    .map_err(|m| err(format!("field {fname}: {m}")))?;
                if spec.fields.iter().any(|f| f.name == fname) {
                    return Err(err(format!("field {fname} is defined twice")));
                }
                spec.fields.push(Field {
                    name: fname.to_owned(),
                    ty,
                    default,
                    comments,
                    line: number,
                });
                last = Last::Field(spec.fields.len() - 1);
            }
        }
        Ok(spec)
    }

    /// The field called `name`.
    pub fn field(&self, name: &str) -> Option<&Field> {
        self.fields.iter().find(|f| f.name == name)
    }

    /// The constant called `name`.
    pub fn constant(&self, name: &str) -> Option<&ConstantDef> {
        self.constants.iter().find(|c| c.name == name)
    }

    /// `package/msg/Name`.
    pub fn full_name(&self) -> String {
        format!("{}/msg/{}", self.package, self.name)
    }
}

fn comment_text(s: &str) -> String {
    let s = s.trim_start().trim_start_matches('#');
    s.strip_prefix(' ').unwrap_or(s).trim_end().to_owned()
}

/// Parsed messages of several packages, keyed by `(package, name)`.
#[derive(Clone, Debug, Default)]
pub struct MessageSet {
    messages: BTreeMap<(String, String), MessageSpec>,
    files: BTreeMap<(String, String), PathBuf>,
}

impl MessageSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a parsed message; an error if one of that name is there already.
    pub fn insert(&mut self, spec: MessageSpec) -> Result<(), IdlError> {
        let key = (spec.package.clone(), spec.name.clone());
        if self.messages.contains_key(&key) {
            return Err(IdlError::new(spec.full_name(), "defined twice"));
        }
        self.messages.insert(key, spec);
        Ok(())
    }

    /// Parses every `*.msg` file of `dir` as messages of `package`.
    pub fn load_dir(&mut self, package: &str, dir: &Path) -> Result<usize, IdlError> {
        let io_err = |e| IdlError::io(dir, "cannot list the directory", e);
        let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(io_err)?
            .map(|entry| entry.map(|e| e.path()))
            .collect::<Result<_, _>>()
            .map_err(io_err)?;
        paths.retain(|p| p.extension().is_some_and(|e| e == "msg"));
        paths.sort();
        for path in &paths {
            let name = path
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or_default();
            let text = std::fs::read_to_string(path)
                .map_err(|e| IdlError::io(path, "cannot read the file", e))?;
            let spec = MessageSpec::parse(package, name, &text)?;
            self.files
                .insert((package.to_owned(), name.to_owned()), path.clone());
            self.insert(spec)?;
        }
        Ok(paths.len())
    }

    /// Parses a tree laid out as `root/<package>/msg/*.msg`.
    pub fn load_tree(&mut self, root: &Path) -> Result<usize, IdlError> {
        let io_err = |e| IdlError::io(root, "cannot list the directory", e);
        let mut packages: Vec<PathBuf> = std::fs::read_dir(root)
            .map_err(io_err)?
            .map(|entry| entry.map(|e| e.path()))
            .collect::<Result<_, _>>()
            .map_err(io_err)?;
        packages.retain(|p| p.join("msg").is_dir());
        packages.sort();
        let mut count = 0;
        for dir in packages {
            let package = dir
                .file_name()
                .and_then(|s| s.to_str())
                .unwrap_or_default()
                .to_owned();
            count += self.load_dir(&package, &dir.join("msg"))?;
        }
        Ok(count)
    }

    /// The message `package/name`.
    pub fn get(&self, package: &str, name: &str) -> Option<&MessageSpec> {
        self.messages.get(&(package.to_owned(), name.to_owned()))
    }

    /// The file a message was loaded from, if it came from a file.
    pub fn path(&self, package: &str, name: &str) -> Option<&Path> {
        self.files
            .get(&(package.to_owned(), name.to_owned()))
            .map(PathBuf::as_path)
    }

    /// All messages, sorted by package and name.
    pub fn iter(&self) -> impl Iterator<Item = &MessageSpec> {
        self.messages.values()
    }

    /// Number of messages.
    pub fn len(&self) -> usize {
        self.messages.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.messages.is_empty()
    }

    fn lookup(&self, package: &str, name: &str, from: &str) -> Result<&MessageSpec, IdlError> {
        self.get(package, name).ok_or_else(|| {
            IdlError::new(
                from,
                format!("refers to {package}/msg/{name}, which is not in the set"),
            )
        })
    }

    /// The wire layout of `package/name`, nested messages expanded.
    pub fn wire_type(&self, package: &str, name: &str) -> Result<WireType, IdlError> {
        self.wire_type_inner(package, name, &mut Vec::new())
    }

    fn wire_type_inner(
        &self,
        package: &str,
        name: &str,
        stack: &mut Vec<String>,
    ) -> Result<WireType, IdlError> {
        let full = format!("{package}/msg/{name}");
        if stack.contains(&full) {
            return Err(IdlError::new(
                full,
                format!("recursive definition via {}", stack.join(" -> ")),
            ));
        }
        let spec = self.lookup(package, name, stack.last().map_or(&full, |s| s))?;
        stack.push(full);
        let mut fields = Vec::with_capacity(spec.fields.len());
        for field in &spec.fields {
            let element = match &field.ty.base {
                BaseType::Primitive(p) => p.wire_type(),
                BaseType::String { .. } => WireType::String,
                BaseType::WString { .. } => WireType::WString,
                BaseType::Message { package, name } => {
                    self.wire_type_inner(package, name, stack)?
                }
            };
            let ty = match field.ty.array {
                ArrayKind::Single => element,
                ArrayKind::Fixed(n) => WireType::Array(Box::new(element), n),
                ArrayKind::Unbounded | ArrayKind::Bounded(_) => {
                    WireType::Sequence(Box::new(element))
                }
            };
            fields.push((field.name.clone(), ty));
        }
        stack.pop();
        Ok(WireType::Struct(StructType {
            name: spec.name.clone(),
            fields,
        }))
    }

    /// The value that a default-constructed `package/name` has: the declared
    /// defaults, zero / empty elsewhere, nested messages with their own
    /// defaults.
    pub fn default_value(&self, package: &str, name: &str) -> Result<Value, IdlError> {
        self.default_inner(package, name, 0)
    }

    fn default_inner(&self, package: &str, name: &str, depth: usize) -> Result<Value, IdlError> {
        let full = format!("{package}/msg/{name}");
        if depth > 32 {
            return Err(IdlError::new(full, "nested too deeply (recursive?)"));
        }
        let spec = self.lookup(package, name, &full)?;
        let mut fields = Vec::with_capacity(spec.fields.len());
        for field in &spec.fields {
            let location = format!("{full}.msg:{}", field.line);
            let element = |lit: Option<&Literal>| -> Result<Value, IdlError> {
                match (&field.ty.base, lit) {
                    (BaseType::Message { package, name }, _) => {
                        self.default_inner(package, name, depth + 1)
                    }
                    (base, lit) => literal_value(base, lit)
                        .map_err(|message| IdlError::new(location.clone(), message)),
                }
            };
            let value = match (field.ty.array, &field.default) {
                (ArrayKind::Single, default) => element(default.as_ref())?,
                (ArrayKind::Fixed(n), None) => {
                    Value::Array((0..n).map(|_| element(None)).collect::<Result<_, _>>()?)
                }
                (ArrayKind::Fixed(_), Some(Literal::Array(items))) => Value::Array(
                    items
                        .iter()
                        .map(|l| element(Some(l)))
                        .collect::<Result<_, _>>()?,
                ),
                (ArrayKind::Unbounded | ArrayKind::Bounded(_), None) => Value::Sequence(Vec::new()),
                (ArrayKind::Unbounded | ArrayKind::Bounded(_), Some(Literal::Array(items))) => {
                    Value::Sequence(
                        items
                            .iter()
                            .map(|l| element(Some(l)))
                            .collect::<Result<_, _>>()?,
                    )
                }
                (_, Some(other)) => {
                    return Err(IdlError::new(
                        location,
                        format!("array field with scalar default {other:?}"),
                    ));
                }
            };
            fields.push((field.name.clone(), value));
        }
        Ok(Value::Struct {
            name: spec.name.clone(),
            fields,
        })
    }
}

/// The [`Value`] of a scalar literal (or of the zero value when `None`).
fn literal_value(base: &BaseType, lit: Option<&Literal>) -> Result<Value, String> {
    use PrimitiveType as P;
    let int = |lit: Option<&Literal>| match lit {
        None => Ok(0),
        Some(Literal::Int(v)) => Ok(*v),
        Some(other) => Err(format!("{other:?} is not an integer")),
    };
    let float = |lit: Option<&Literal>| match lit {
        None => Ok(0.0),
        Some(Literal::Float(v)) => Ok(*v),
        Some(other) => Err(format!("{other:?} is not a float")),
    };
    // The literals were range-checked when parsed, so the casts are exact.
    Ok(match base {
        BaseType::Primitive(P::Bool) => match lit {
            None => Value::Bool(false),
            Some(Literal::Bool(b)) => Value::Bool(*b),
            Some(other) => return Err(format!("{other:?} is not a bool")),
        },
        BaseType::Primitive(P::Byte | P::Char | P::UInt8) => Value::UInt8(int(lit)? as u8),
        BaseType::Primitive(P::Int8) => Value::Int8(int(lit)? as i8),
        BaseType::Primitive(P::Int16) => Value::Int16(int(lit)? as i16),
        BaseType::Primitive(P::UInt16) => Value::UInt16(int(lit)? as u16),
        BaseType::Primitive(P::Int32) => Value::Int32(int(lit)? as i32),
        BaseType::Primitive(P::UInt32) => Value::UInt32(int(lit)? as u32),
        BaseType::Primitive(P::Int64) => Value::Int64(int(lit)? as i64),
        BaseType::Primitive(P::UInt64) => Value::UInt64(int(lit)? as u64),
        BaseType::Primitive(P::Float32) => Value::Float32(float(lit)? as f32),
        BaseType::Primitive(P::Float64) => Value::Float64(float(lit)?),
        BaseType::String { .. } | BaseType::WString { .. } => match lit {
            None => Value::String(String::new()),
            Some(Literal::Str(s)) => Value::String(s.clone()),
            Some(other) => return Err(format!("{other:?} is not a string")),
        },
        BaseType::Message { .. } => return Err("message types have no literal".into()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "\
# A sample message.
# Second line of its doc.

# Doc of A.
int32 A=-5 # trailing
string GREETING=hello world
std_msgs/Header header
float64[36] covariance
uint8[<=4] bytes [1, 2, 3]
string<=8 label \"hi # not\"
Point p     # same package
    # continues p
bool flag true
string[] names [\"a, b\", 'c']
";

    #[test]
    fn parses_fields_constants_and_comments() {
        let spec = MessageSpec::parse("geometry_msgs", "Sample", SAMPLE);
        // '#' inside a quoted default still starts a comment, as in rosidl:
        // the default is then an unterminated string.
        let err = spec.unwrap_err();
        assert!(err.to_string().contains("Sample.msg:10"), "{err}");

        let text = SAMPLE.replace("\"hi # not\"", "\"hi\"");
        let spec = MessageSpec::parse("geometry_msgs", "Sample", &text).unwrap();
        assert_eq!(
            spec.comments,
            ["A sample message.", "Second line of its doc."]
        );
        assert_eq!(spec.constants.len(), 2);
        assert_eq!(spec.constants[0].value, Literal::Int(-5));
        assert_eq!(spec.constants[0].comments, ["Doc of A.", "trailing"]);
        assert_eq!(spec.constants[1].value, Literal::Str("hello world".into()));
        let names: Vec<_> = spec.fields.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "header",
                "covariance",
                "bytes",
                "label",
                "p",
                "flag",
                "names"
            ]
        );
        assert_eq!(spec.fields[0].ty.to_string(), "std_msgs/Header");
        assert_eq!(spec.fields[1].ty.array, ArrayKind::Fixed(36));
        assert_eq!(spec.fields[2].ty.to_string(), "uint8[<=4]");
        assert_eq!(
            spec.fields[2].default,
            Some(Literal::Array(vec![
                Literal::Int(1),
                Literal::Int(2),
                Literal::Int(3)
            ]))
        );
        assert_eq!(
            spec.fields[3].ty.base,
            BaseType::String { max_len: Some(8) }
        );
        assert_eq!(spec.fields[3].default, Some(Literal::Str("hi".into())));
        assert_eq!(spec.fields[4].ty.to_string(), "geometry_msgs/Point");
        assert_eq!(spec.fields[4].comments, ["same package", "continues p"]);
        assert_eq!(spec.fields[5].default, Some(Literal::Bool(true)));
        assert_eq!(
            spec.fields[6].default,
            Some(Literal::Array(vec![
                Literal::Str("a, b".into()),
                Literal::Str("c".into())
            ]))
        );
    }

    #[test]
    fn rejects_bad_definitions() {
        let bad = [
            ("uint8 X=256", "out of range"),
            ("int8 Bad=1", "bad constant name"),
            ("float64 CamelCase", "bad field name"),
            ("float64 x__y", "bad field name"),
            ("float64 x_", "bad field name"),
            ("flot64 x", "unknown type"),
            ("float64[0] x", "bad size"),
            ("float64[3] x [1, 2]", "exactly 3"),
            ("uint8[<=1] x [1, 2]", "at most 1"),
            ("string<=2 s abc", "longer than"),
            ("float64 x\nfloat64 x", "twice"),
            ("uint8[] X=1", "constants must be"),
            ("float64", "no name"),
            ("  float64 x", "margin"),
            ("bool b maybe", "not a bool"),
        ];
        for (text, want) in bad {
            let err = MessageSpec::parse("pkg", "M", text).expect_err(text);
            assert!(err.message.contains(want), "{text}: {err}");
        }
    }

    #[test]
    fn resolves_nested_types_and_defaults() {
        let mut set = MessageSet::new();
        set.insert(MessageSpec::parse("a", "Inner", "float64 w 1\nint8 i").unwrap())
            .unwrap();
        set.insert(
            MessageSpec::parse("a", "Outer", "Inner[2] pair\nInner[] many\nstring s 'x'").unwrap(),
        )
        .unwrap();
        let wire = set.wire_type("a", "Outer").unwrap();
        assert_eq!(
            wire.to_string(),
            "Outer { pair: Inner { w: float64, i: int8 }[2], many: Inner { w: float64, i: int8 }[], s: string }"
        );
        let inner = Value::Struct {
            name: "Inner".into(),
            fields: vec![
                ("w".into(), Value::Float64(1.0)),
                ("i".into(), Value::Int8(0)),
            ],
        };
        assert_eq!(
            set.default_value("a", "Outer").unwrap(),
            Value::Struct {
                name: "Outer".into(),
                fields: vec![
                    ("pair".into(), Value::Array(vec![inner.clone(), inner])),
                    ("many".into(), Value::Sequence(vec![])),
                    ("s".into(), Value::String("x".into())),
                ],
            }
        );
        let err = set.wire_type("a", "Missing").unwrap_err();
        assert!(err.message.contains("not in the set"), "{err}");
        set.insert(MessageSpec::parse("a", "Loop", "Loop[] children").unwrap())
            .unwrap();
        assert!(
            set.wire_type("a", "Loop")
                .unwrap_err()
                .message
                .contains("recursive")
        );
    }

    #[test]
    fn unreadable_directory_keeps_the_io_error() {
        let missing = std::env::temp_dir().join("snn-nav-msgs-reflect-no-such-dir");
        let err = MessageSet::new()
            .load_dir("a", &missing)
            .expect_err("the directory does not exist");
        let io = err.source.as_ref().expect("the I/O error is kept");
        assert_eq!(io.kind(), std::io::ErrorKind::NotFound);
        assert!(std::error::Error::source(&err).is_some());
        let text = err.to_string();
        assert!(text.starts_with(&missing.display().to_string()), "{text}");
        assert!(text.contains("cannot list the directory: "), "{text}");
    }
}
