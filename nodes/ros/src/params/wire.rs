//! Between the project's parameter declarations and values
//! (`snn_nav_config::decl`) and the `rcl_interfaces` messages of the
//! parameter services, and `ListParameters`' prefix and depth rules.

use ros2_client::parameters::raw;
use snn_nav_config::decl::{Declaration, ParamType, ParamValue};

/// The `rcl_interfaces/msg/ParameterType` code of a type.
pub fn type_code(t: ParamType) -> u8 {
    match t {
        ParamType::Bool => raw::ParameterType::BOOL,
        ParamType::Integer => raw::ParameterType::INTEGER,
        ParamType::Double => raw::ParameterType::DOUBLE,
        ParamType::String => raw::ParameterType::STRING,
        ParamType::BoolArray => raw::ParameterType::BOOL_ARRAY,
        ParamType::IntegerArray => raw::ParameterType::INTEGER_ARRAY,
        ParamType::DoubleArray => raw::ParameterType::DOUBLE_ARRAY,
        ParamType::StringArray => raw::ParameterType::STRING_ARRAY,
    }
}

/// A value as `rcl_interfaces/msg/ParameterValue`; `None`: `NOT_SET`.
pub fn to_raw(v: Option<&ParamValue>) -> raw::ParameterValue {
    let mut out = raw::ParameterValue {
        ptype: raw::ParameterType::NOT_SET,
        boolean_value: false,
        int_value: 0,
        double_value: 0.0,
        string_value: String::new(),
        byte_array: Vec::new(),
        bool_array: Vec::new(),
        int_array: Vec::new(),
        double_array: Vec::new(),
        string_array: Vec::new(),
    };
    let Some(v) = v else { return out };
    out.ptype = type_code(v.param_type());
    match v {
        ParamValue::Bool(b) => out.boolean_value = *b,
        ParamValue::Integer(i) => out.int_value = *i,
        ParamValue::Double(d) => out.double_value = *d,
        ParamValue::String(s) => out.string_value = s.clone(),
        ParamValue::BoolArray(a) => out.bool_array = a.clone(),
        ParamValue::IntegerArray(a) => out.int_array = a.clone(),
        ParamValue::DoubleArray(a) => out.double_array = a.clone(),
        ParamValue::StringArray(a) => out.string_array = a.clone(),
    }
    out
}

/// A received `ParameterValue` as a value, or why it cannot be one (not
/// set: ROS 2's way of deleting a parameter; byte arrays: no parameter of
/// the project has that type; an unknown type code).
pub fn from_raw(v: &raw::ParameterValue) -> Result<ParamValue, String> {
    Ok(match v.ptype {
        raw::ParameterType::BOOL => ParamValue::Bool(v.boolean_value),
        raw::ParameterType::INTEGER => ParamValue::Integer(v.int_value),
        raw::ParameterType::DOUBLE => ParamValue::Double(v.double_value),
        raw::ParameterType::STRING => ParamValue::String(v.string_value.clone()),
        raw::ParameterType::BOOL_ARRAY => ParamValue::BoolArray(v.bool_array.clone()),
        raw::ParameterType::INTEGER_ARRAY => ParamValue::IntegerArray(v.int_array.clone()),
        raw::ParameterType::DOUBLE_ARRAY => ParamValue::DoubleArray(v.double_array.clone()),
        raw::ParameterType::STRING_ARRAY => ParamValue::StringArray(v.string_array.clone()),
        raw::ParameterType::NOT_SET => {
            return Err(
                "a value of type NOT_SET would undeclare it, which this node does not allow".into(),
            );
        }
        raw::ParameterType::BYTE_ARRAY => return Err("byte arrays are not accepted".into()),
        t => return Err(format!("unknown parameter type code {t}")),
    })
}

/// The descriptor of parameter `name` (declared by `d`): description with
/// its unit, range, constraints, read-only unless dynamic. `None`: an
/// unknown name (type `NOT_SET`, read-only).
pub fn descriptor(name: &str, d: Option<&Declaration>) -> raw::ParameterDescriptor {
    let Some(d) = d else {
        return raw::ParameterDescriptor {
            name: name.to_owned(),
            r#type: raw::ParameterType::NOT_SET,
            description: "not a parameter of this node".into(),
            additional_constraints: String::new(),
            read_only: true,
            dynamic_typing: false,
            floating_point_range: Vec::new(),
            integer_range: Vec::new(),
        };
    };
    let description = if d.unit.is_empty() {
        d.description.to_owned()
    } else {
        format!("{} (unit: {})", d.description, d.unit)
    };
    let array = matches!(
        d.ty,
        ParamType::IntegerArray
            | ParamType::DoubleArray
            | ParamType::BoolArray
            | ParamType::StringArray
    );
    let mut constraints = d.constraints.to_owned();
    if array && d.range.is_some() {
        constraints = if constraints.is_empty() {
            "the range applies to each element".into()
        } else {
            format!("the range applies to each element; {constraints}")
        };
    }
    // A step of 0: any value in the range (rcl_interfaces' convention).
    let (floating_point_range, integer_range) = match (d.range, d.ty) {
        (Some((from, to)), ParamType::Integer | ParamType::IntegerArray) => (
            Vec::new(),
            vec![raw::IntegerRange {
                from_value: from as i64,
                to_value: to as i64,
                step: 0,
            }],
        ),
        (Some((from, to)), _) => (
            vec![raw::FloatingPointRange {
                from_value: from,
                to_value: to,
                step: 0.0,
            }],
            Vec::new(),
        ),
        (None, _) => (Vec::new(), Vec::new()),
    };
    raw::ParameterDescriptor {
        name: name.to_owned(),
        r#type: type_code(d.ty),
        description,
        additional_constraints: constraints,
        read_only: !d.dynamic,
        dynamic_typing: false,
        floating_point_range,
        integer_range,
    }
}

/// What `list_parameters` answers for `prefixes` and `depth`, as rclcpp
/// does: with no prefix, every name of fewer than `depth` dots (`depth` 0:
/// any); with prefixes, every name equal to one or below `prefix.` by at
/// most `depth` further levels. Also the distinct namespaces (the part
/// before the last dot) of the names listed, in order of appearance.
pub fn list<'a>(
    names: impl IntoIterator<Item = &'a str>,
    prefixes: &[String],
    depth: u64,
) -> (Vec<String>, Vec<String>) {
    let shallow = |levels: usize| depth == 0 || (levels as u64) < depth;
    let mut out = Vec::new();
    let mut namespaces: Vec<String> = Vec::new();
    for name in names {
        let listed = if prefixes.is_empty() {
            shallow(name.matches('.').count())
        } else {
            prefixes.iter().any(|p| {
                name == p
                    || name
                        .strip_prefix(p.as_str())
                        .and_then(|rest| rest.strip_prefix('.'))
                        // The dot after the prefix counts as a level.
                        .is_some_and(|rest| shallow(rest.matches('.').count() + 1))
            })
        };
        if listed {
            out.push(name.to_owned());
            if let Some((ns, _)) = name.rsplit_once('.')
                && !namespaces.iter().any(|n| n == ns)
            {
                namespaces.push(ns.to_owned());
            }
        }
    }
    (out, namespaces)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_round_trip() {
        for v in [
            ParamValue::Bool(true),
            ParamValue::Integer(-3),
            ParamValue::Double(0.25),
            ParamValue::String("test".into()),
            ParamValue::DoubleArray(vec![0.9, 0.1]),
            ParamValue::StringArray(vec!["a".into()]),
        ] {
            assert_eq!(from_raw(&to_raw(Some(&v))).unwrap(), v);
        }
        assert!(from_raw(&to_raw(None)).unwrap_err().contains("NOT_SET"));
    }

    #[test]
    fn descriptors_carry_unit_range_and_access() {
        let d = Declaration::new("x", ParamType::Double, "m", "Range")
            .range(0.0, 2.0)
            .dynamic();
        let r = descriptor("x", Some(&d));
        assert_eq!(r.description, "Range (unit: m)");
        assert_eq!(r.floating_point_range[0].to_value, 2.0);
        assert!(r.integer_range.is_empty() && !r.read_only);
        let d = Declaration::new("n", ParamType::Integer, "", "Count").range(1.0, 10.0);
        let r = descriptor("n", Some(&d));
        assert_eq!(r.integer_range[0].from_value, 1);
        assert!(r.read_only && r.description == "Count");
        assert_eq!(descriptor("y", None).r#type, raw::ParameterType::NOT_SET);
    }

    #[test]
    fn listing_follows_rclcpp() {
        let names = ["a", "a.b", "a.b.c", "ab", "x.y"];
        let l = |p: &[&str], depth| {
            let p: Vec<String> = p.iter().map(|s| s.to_string()).collect();
            list(names, &p, depth)
        };
        assert_eq!(l(&[], 0).0, names);
        assert_eq!(l(&[], 0).1, ["a", "a.b", "x"]);
        assert_eq!(l(&[], 1).0, ["a", "ab"]);
        assert_eq!(l(&["a"], 0).0, ["a", "a.b", "a.b.c"]);
        assert_eq!(l(&["a"], 1).0, ["a"]);
        assert_eq!(l(&["a"], 2).0, ["a", "a.b"]);
    }
}
