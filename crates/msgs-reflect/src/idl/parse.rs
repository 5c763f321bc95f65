//! Names, types, sizes and literals of a `.msg` line.

use super::*;

pub(super) fn is_field_name(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some('a'..='z'))
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        && !s.contains("__")
        && !s.ends_with('_')
}

pub(super) fn is_constant_name(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some('A'..='Z'))
        && chars.all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
        && !s.contains("__")
        && !s.ends_with('_')
}

pub(super) fn is_message_name(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some('A'..='Z')) && chars.all(|c| c.is_ascii_alphanumeric())
}

pub(super) fn is_package_name(s: &str) -> bool {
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

pub(super) fn parse_size(n: &str, whole: &str) -> Result<usize, String> {
    match n.parse::<usize>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!(
            "bad size '{n}' in type '{whole}' (want a positive integer)"
        )),
    }
}

/// Parses one scalar literal for `base` (a primitive or a string).
pub(super) fn parse_scalar(
    text: &str,
    base: &BaseType,
    quoted_strings: bool,
) -> Result<Literal, String> {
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
pub(super) fn unquote(text: &str, required: bool) -> Result<String, String> {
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
pub(super) fn split_array(inner: &str) -> Result<Vec<&str>, String> {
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
pub(super) fn parse_default(text: &str, ty: &FieldType) -> Result<Literal, String> {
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
