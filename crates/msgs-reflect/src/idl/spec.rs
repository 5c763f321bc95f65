//! One `.msg` file parsed into a [`MessageSpec`].

use super::parse::*;
use super::*;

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

pub(super) fn comment_text(s: &str) -> String {
    let s = s.trim_start().trim_start_matches('#');
    s.strip_prefix(' ').unwrap_or(s).trim_end().to_owned()
}
