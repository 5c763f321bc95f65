//! [`MessageSet`]: messages of several packages, resolved into wire
//! layouts and default values.

use super::*;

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
pub(super) fn literal_value(base: &BaseType, lit: Option<&Literal>) -> Result<Value, String> {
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
