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
