//! `snn-nav params`: the committed `docs/parameters.md` is the command's
//! output, and `--yaml` writes parameter files that load back.

use snn_nav_commands::params::{self, NODES};
use snn_nav_config::decl::{self, ParamType};
use snn_nav_config::file::ParamFile;
use snn_nav_config::load::{self, NodeParams};
use snn_nav_config::{BrainParams, LauncherParams, RewardParams, ScanParams, SimulatorParams};

#[test]
fn docs_parameters_md_is_the_commands_output() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/parameters.md");
    let committed = std::fs::read_to_string(path).expect("docs/parameters.md");
    let generated = params::markdown(None).unwrap();
    if committed != generated {
        let line = committed
            .lines()
            .zip(generated.lines())
            .position(|(a, b)| a != b)
            .map_or_else(|| "past the shorter".into(), |i| format!("{}", i + 1));
        panic!(
            "docs/parameters.md differs from `snn-nav params --markdown` (first at line {line}); \
             regenerate it: cargo run --release -- params --markdown > docs/parameters.md"
        );
    }
}

#[test]
fn tables_have_a_row_per_declaration() {
    let decls = [
        ("simulator", SimulatorParams::declarations()),
        ("brain", BrainParams::declarations()),
        ("reward", RewardParams::declarations()),
        ("launcher", LauncherParams::declarations()),
    ];
    for (node, decls) in decls {
        let md = params::markdown(Some(node)).unwrap();
        let text = params::table(Some(node)).unwrap();
        // Heading, blank, header, rule, then the rows.
        assert_eq!(md.lines().count(), 4 + decls.len(), "{node}");
        // Title, header, then the rows.
        assert_eq!(text.lines().count(), 2 + decls.len(), "{node}");
        for d in decls {
            assert!(
                md.contains(&format!("| `{}` |", d.name)),
                "{node}: {}",
                d.name
            );
            assert!(
                text.lines().any(|l| l.starts_with(&format!("{} ", d.name))),
                "{node}: {}",
                d.name
            );
        }
    }
    let md = params::markdown(Some("brain")).unwrap();
    assert!(
        md.contains(
            "| `decoding.smoothing` | double | 1 | `0.3` | dynamic | [0, 1]; > 0 | Exponential smoothing"
        ),
        "{md}"
    );
    assert!(md.contains("| `network.populations.*.size` | integer |  | `motor: 200; sensory: 100` | read-only | [1, 1048576] |"), "{md}");
}

/// `--yaml` for node `N`: the output is a parameter file whose values,
/// typed by the declarations, are the merged ones, and whose doubles are
/// written as doubles.
fn yaml_loads_back<N: NodeParams>(overrides: &[String]) -> Vec<(String, decl::ParamValue)> {
    let text = params::yaml(N::NODE, &[], overrides).unwrap();
    let file = ParamFile::parse(&text, "yaml").unwrap();
    let tree = file.node_params("/", N::NODE).unwrap();
    load::typed::<N>(&tree).unwrap();
    let values = decl::values(&tree, N::declarations()).unwrap();
    // A double leaf is a YAML float, so that ROS 2 types it as double.
    let mut raw = Vec::new();
    collect(tree.tree(), "", &mut raw);
    for (name, v) in &raw {
        let d = decl::find(N::declarations(), name).unwrap();
        if d.ty == ParamType::Double {
            assert!(v.is_f64(), "{}: `{name}` is written as {v:?}", N::NODE);
        }
    }
    values
}

fn collect(
    m: &serde_yaml_ng::Mapping,
    prefix: &str,
    out: &mut Vec<(String, serde_yaml_ng::Value)>,
) {
    for (k, v) in m {
        let name = match prefix {
            "" => k.as_str().unwrap().to_owned(),
            p => format!("{p}.{}", k.as_str().unwrap()),
        };
        match v {
            serde_yaml_ng::Value::Mapping(inner) => collect(inner, &name, out),
            v => out.push((name, v.clone())),
        }
    }
}

#[test]
fn yaml_is_the_merged_parameter_file() {
    let shipped = |tree| decl::values(&tree, BrainParams::declarations()).unwrap();
    assert_eq!(
        yaml_loads_back::<BrainParams>(&[]),
        shipped(load::shipped::<BrainParams>().unwrap())
    );
    yaml_loads_back::<SimulatorParams>(&[]);
    yaml_loads_back::<RewardParams>(&[]);
    yaml_loads_back::<LauncherParams>(&[]);

    // Overrides as `snn-nav experiment` takes them; an integer given for a
    // double comes out as a double.
    let v = yaml_loads_back::<BrainParams>(&["brain:decoding.turn_gain:=4".into()]);
    assert!(v.contains(&("decoding.turn_gain".into(), decl::ParamValue::Double(4.0))));
    // The launcher's obstacle count is the simulator's in an experiment.
    let v = yaml_loads_back::<SimulatorParams>(&["launcher:obstacles:=5".into()]);
    assert!(v.contains(&("world.obstacles.count".into(), decl::ParamValue::Integer(5))));
    let v = yaml_loads_back::<RewardParams>(&["reward:rule.collision:=-2.0".into()]);
    assert!(v.contains(&("rule.collision".into(), decl::ParamValue::Double(-2.0))));

    // Strings are quoted where a flow array needs it.
    let names = r#"brain:network.populations.motor.group_names:=["M,L", "[MR]"]"#;
    let v = yaml_loads_back::<BrainParams>(&[names.into()]);
    let names = decl::ParamValue::StringArray(vec!["M,L".into(), "[MR]".into()]);
    assert!(v.contains(&("network.populations.motor.group_names".into(), names)));

    // What the experiment refuses is refused.
    let e = params::yaml("brain", &[], &["brain:decoding.smoothing:=2.0".into()]).unwrap_err();
    assert!(format!("{e:#}").contains("decoding.smoothing"), "{e:#}");
    let e = params::yaml("brain", &[], &["decoding.smoothing:=2.0".into()]).unwrap_err();
    assert!(format!("{e:#}").contains("NODE:NAME:=VALUE"), "{e:#}");
    assert!(params::yaml("reward", &[], &["brain:seed:=2".into()]).is_err());
    assert!(params::yaml("scan_to_range", &[], &["reward:frame_id:=x".into()]).is_err());
    let v = yaml_loads_back::<ScanParams>(&["scan_to_range:left.angle:=0.5".into()]);
    assert!(v.contains(&("left.angle".into(), decl::ParamValue::Double(0.5))));
    assert_eq!(NODES.len(), 5);
}
