//! `snn-nav params`: every node's parameters, from its declaration list
//! ([`snn_nav_config::NodeParams::declarations`]) and its shipped file.
//!
//! - `snn-nav params NODE`: a table of the node's parameters (name, type,
//!   unit, shipped value, dynamic or read-only, range and constraints,
//!   description); every node's without NODE.
//! - `--markdown`: the same as Markdown tables, one per node; without NODE
//!   the whole of `docs/parameters.md`.
//! - `--yaml NODE`: the node's merged parameters (shipped file, then
//!   `--params-file` and `-p NODE:NAME:=VALUE` as `snn-nav experiment`
//!   takes them) as a ROS 2 parameter file.

use std::io::Write;

use anyhow::{Context, bail};
use clap::Args;
use serde_yaml_ng::{Mapping, Value};
use snn_nav_config::decl::{self, Declaration, ParamValue};
use snn_nav_config::file::{ParamFile, Params, ROS_PARAMETERS};
use snn_nav_config::load::{self, NodeParams};
use snn_nav_config::{
    BrainParams, ConfigError, Configs, LauncherParams, RewardParams, ScanParams, SimulatorParams,
};

/// The nodes, in the order of the docs.
pub const NODES: [&str; 5] = ["simulator", "brain", "reward", "scan_to_range", "launcher"];

/// Options of `snn-nav params`.
#[derive(Debug, Args)]
pub struct ParamsArgs {
    /// The node (every node when omitted; required with --yaml).
    #[arg(value_parser = NODES)]
    pub node: Option<String>,
    /// Print Markdown tables (without NODE: all of docs/parameters.md).
    #[arg(long, conflicts_with = "yaml")]
    pub markdown: bool,
    /// Print the node's merged parameters as a ROS 2 parameter file.
    #[arg(long, requires = "node")]
    pub yaml: bool,
    /// With --yaml: extra parameter files, as `snn-nav experiment` takes
    /// them (the reward node's: files with a `reward` section).
    #[arg(long = "params-file", requires = "yaml")]
    pub params_files: Vec<String>,
    /// With --yaml: overrides `NODE:NAME:=VALUE`, e.g.
    /// `brain:decoding.turn_gain:=4.0`.
    #[arg(short = 'p', long = "param", requires = "yaml")]
    pub params: Vec<String>,
}

/// Runs the command.
pub fn run(args: &ParamsArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let node = args.node.as_deref();
    let text = if args.yaml {
        let node = node.context("--yaml needs a NODE")?;
        yaml(node, &args.params_files, &args.params)?
    } else if args.markdown {
        markdown(node)?
    } else {
        table(node)?
    };
    out.write_all(text.as_bytes())?;
    Ok(())
}

/// What the command needs of one node's parameter type.
struct Node {
    name: &'static str,
    path: &'static str,
    declarations: &'static [Declaration],
    shipped: fn() -> Result<Params, ConfigError>,
    tree: fn(&[ParamFile], &[String]) -> Result<Params, ConfigError>,
    validate: fn(&Params) -> Result<(), ConfigError>,
}

fn node_of<N: NodeParams>() -> Node {
    Node {
        name: N::NODE,
        path: N::SHIPPED_PATH,
        declarations: N::declarations(),
        shipped: load::shipped::<N>,
        tree: |files, overrides| load::tree::<N>("/", N::NODE, files, overrides),
        validate: |tree| load::typed::<N>(tree).map(|_| ()),
    }
}

fn node(name: &str) -> anyhow::Result<Node> {
    Ok(match name {
        "simulator" => node_of::<SimulatorParams>(),
        "brain" => node_of::<BrainParams>(),
        "reward" => node_of::<RewardParams>(),
        "scan_to_range" => node_of::<ScanParams>(),
        "launcher" => node_of::<LauncherParams>(),
        other => bail!("unknown node {other:?} (one of {})", NODES.join(", ")),
    })
}

/// `name` (or every node) as it is asked for.
fn selected(name: Option<&str>) -> anyhow::Result<Vec<Node>> {
    match name {
        Some(n) => Ok(vec![node(n)?]),
        None => NODES.iter().map(|n| node(n)).collect(),
    }
}

/// One row of a node's table.
struct Row {
    name: &'static str,
    ty: &'static str,
    unit: &'static str,
    value: String,
    access: &'static str,
    limits: String,
    description: &'static str,
}

/// The rows of `node`, one per declaration, with the shipped values.
fn rows(node: &Node) -> anyhow::Result<Vec<Row>> {
    let shipped = decl::values(&(node.shipped)()?, node.declarations)?;
    Ok(node
        .declarations
        .iter()
        .map(|d| Row {
            name: d.name,
            ty: d.ty.name(),
            unit: d.unit,
            value: shipped_value(d, &shipped),
            access: if d.dynamic { "dynamic" } else { "read-only" },
            limits: limits(d),
            description: d.description,
        })
        .collect())
}

/// The shipped value of `d`; for a name with `*`, each key's
/// (`motor: 200; sensory: 100`).
fn shipped_value(d: &Declaration, shipped: &[(String, ParamValue)]) -> String {
    let stars: Vec<usize> = d
        .name
        .split('.')
        .enumerate()
        .filter(|(_, s)| *s == "*")
        .map(|(i, _)| i)
        .collect();
    let matching = shipped.iter().filter(|(n, _)| d.matches(n));
    if stars.is_empty() {
        return matching.map(|(_, v)| v.to_text()).collect();
    }
    matching
        .map(|(n, v)| {
            let parts: Vec<&str> = n.split('.').collect();
            let key: Vec<&str> = stars.iter().map(|&i| parts[i]).collect();
            format!("{}: {}", key.join("."), v.to_text())
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// A range bound as the tables write it (`pi`, `1e-6`, `1000`).
fn bound(x: f64) -> String {
    if x == std::f64::consts::PI {
        "pi".into()
    } else if x == -std::f64::consts::PI {
        "-pi".into()
    } else if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The range and constraints of `d` (`[0, 1]; > 0`).
fn limits(d: &Declaration) -> String {
    let range = d
        .range
        .map(|(lo, hi)| format!("[{}, {}]", bound(lo), bound(hi)));
    range
        .into_iter()
        .chain((!d.constraints.is_empty()).then(|| d.constraints.to_owned()))
        .collect::<Vec<_>>()
        .join("; ")
}

const HEADER: [&str; 7] = [
    "name",
    "type",
    "unit",
    "shipped value",
    "access",
    "range, constraints",
    "description",
];

fn cells(r: &Row) -> [&str; 7] {
    [
        r.name,
        r.ty,
        r.unit,
        &r.value,
        r.access,
        &r.limits,
        r.description,
    ]
}

/// The plain-text tables of `name` (or of every node).
pub fn table(name: Option<&str>) -> anyhow::Result<String> {
    let mut out = String::new();
    for (i, node) in selected(name)?.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        out.push_str(&format!("{} ({})\n", node.name, node.path));
        let rows = rows(node)?;
        let mut width = HEADER.map(|h| h.chars().count());
        for r in &rows {
            for (w, c) in width.iter_mut().zip(cells(r)) {
                *w = (*w).max(c.chars().count());
            }
        }
        let header = HEADER.map(str::to_uppercase);
        let lines = std::iter::once(header.each_ref().map(String::as_str))
            .chain(rows.iter().map(cells))
            .map(|c| {
                let mut line = String::new();
                for (k, (text, w)) in c.iter().zip(width).enumerate() {
                    if k + 1 == c.len() {
                        line.push_str(text);
                    } else {
                        line.push_str(text);
                        let pad = w - text.chars().count() + 2;
                        line.extend(std::iter::repeat_n(' ', pad));
                    }
                }
                line.trim_end().to_owned()
            });
        for line in lines {
            out.push_str(&line);
            out.push('\n');
        }
    }
    Ok(out)
}

/// The paragraph that heads `docs/parameters.md`.
const DOC_HEADER: &str = "\
# Parameters

This file is generated: `cargo run --release -- params --markdown > docs/parameters.md` \
writes it from each node's declaration list (`crates/config/src/decl/`) and the shipped \
files (`config/*.yaml`), and a test (`crates/commands/tests/params.rs`) fails when it \
differs from that output, so edit the declarations, not this file. Types are the ROS 2 \
parameter types; units are SI (`1`: dimensionless; none for names, switches, seeds and \
counts), and model currents (the Izhikevich input I) are in mV/ms; ranges are inclusive, \
and the range and constraints of an array apply to each element; a dynamic parameter can \
be set while its node runs, a read-only one is fixed once the node started. \
`snn-nav params NODE` prints the same as plain tables, and \
`snn-nav params --yaml NODE` a node's merged parameters as a parameter file.
";

fn md(text: &str) -> String {
    text.replace('|', "\\|")
}

fn code(text: &str) -> String {
    if text.is_empty() {
        String::new()
    } else {
        format!("`{}`", md(text))
    }
}

/// The Markdown tables of `name`; without a name, the whole of
/// `docs/parameters.md` (a header, then one table per node).
pub fn markdown(name: Option<&str>) -> anyhow::Result<String> {
    let mut out = String::new();
    if name.is_none() {
        out.push_str(DOC_HEADER);
    }
    for (i, node) in selected(name)?.iter().enumerate() {
        if i > 0 || name.is_none() {
            out.push('\n');
        }
        out.push_str(&format!(
            "## {} (`{}`)\n\n| {} |\n|{}\n",
            node.name,
            node.path,
            HEADER.join(" | "),
            "---|".repeat(HEADER.len())
        ));
        for r in rows(node)? {
            let row = [
                code(r.name),
                r.ty.to_owned(),
                md(r.unit),
                code(&r.value),
                r.access.to_owned(),
                md(&r.limits),
                md(r.description),
            ];
            out.push_str(&format!("| {} |\n", row.join(" | ")));
        }
    }
    Ok(out)
}

/// Splits `NODE:NAME:=VALUE` overrides into the node's `NAME:=VALUE`s,
/// checking the others' form.
fn overrides_of(node: &str, overrides: &[String]) -> anyhow::Result<Vec<String>> {
    let mut mine = Vec::new();
    for o in overrides {
        let Some((n, rest)) = o.split_once(':').filter(|(_, r)| r.contains(":=")) else {
            bail!(
                "bad override {o:?}: expected NODE:NAME:=VALUE with NODE one of {}",
                NODES.join(", ")
            );
        };
        if !NODES.contains(&n) {
            bail!(
                "bad override {o:?}: unknown node {n:?} (one of {})",
                NODES.join(", ")
            );
        }
        if n == node {
            mine.push(rest.to_owned());
        }
    }
    Ok(mine)
}

/// The merged parameter tree of node `name`: for the simulator, the brain
/// and the launcher, what `snn-nav experiment` loads (and refuses) with
/// these files and overrides, the launcher's `obstacles` in the
/// simulator's `world.obstacles.count` included; for the reward and
/// scan_to_range nodes, their shipped file, the files with their section
/// and their `NODE:` overrides.
fn merged(node: &Node, files: &[String], overrides: &[String]) -> anyhow::Result<Params> {
    let parsed = load::read_files(files)?;
    let with: Vec<ParamFile> = parsed
        .into_iter()
        .filter(|f| f.has_node("/", node.name))
        .collect();
    let mine = overrides_of(node.name, overrides)?;
    // The nodes outside the experiment: their own file and overrides only.
    if node.name == "reward" || node.name == "scan_to_range" {
        let name = node.name;
        let prefix = format!("{name}:");
        if let Some(o) = overrides.iter().find(|o| !o.starts_with(&prefix)) {
            bail!("bad override {o:?}: the {name} node takes {name}:NAME:=VALUE only");
        }
        if with.len() != files.len() {
            bail!("every --params-file must hold a section for the {name} node");
        }
        let tree = (node.tree)(&with, &mine)?;
        (node.validate)(&tree)?;
        return Ok(tree);
    }
    let configs = Configs::load(files, overrides)?;
    let mut tree = (node.tree)(&with, &mine)?;
    if node.name == "simulator" {
        tree.apply_override(&format!(
            "world.obstacles.count:={}",
            configs.launcher.obstacles
        ))?;
    }
    (node.validate)(&tree)?;
    Ok(tree)
}

/// Node `name`'s merged parameters (see [`ParamsArgs`]) as a ROS 2
/// parameter file, each value typed by its declaration (doubles with a
/// decimal point).
pub fn yaml(name: &str, files: &[String], overrides: &[String]) -> anyhow::Result<String> {
    let node = node(name)?;
    let tree = merged(&node, files, overrides)?;
    let mut params = Mapping::new();
    for (leaf, value) in decl::values(&tree, node.declarations)? {
        insert(&mut params, &leaf, value.to_yaml());
    }
    let mut sources = vec![node.path.to_owned()];
    sources.extend(files.iter().cloned());
    sources.extend(overrides.iter().map(|o| format!("-p {o}")));
    let mut out = format!(
        "# Merged parameters of node {name}: {} (snn-nav params --yaml).\n{}:\n  {ROS_PARAMETERS}:\n",
        sources.join(", "),
        scalar(&Value::from(name), false)?
    );
    write_mapping(&mut out, &params, 4)?;
    Ok(out)
}

/// Writes a tree of tables in block style, arrays in flow style
/// (`[0.9, 0.1, 0.1]`, as the shipped files write them).
fn write_mapping(out: &mut String, m: &Mapping, indent: usize) -> anyhow::Result<()> {
    let pad = " ".repeat(indent);
    for (k, v) in m {
        let key = scalar(k, false)?;
        match v {
            Value::Mapping(inner) => {
                out.push_str(&format!("{pad}{key}:\n"));
                write_mapping(out, inner, indent + 2)?;
            }
            Value::Sequence(items) => {
                let items = items
                    .iter()
                    .map(|i| scalar(i, true))
                    .collect::<anyhow::Result<Vec<_>>>()?;
                out.push_str(&format!("{pad}{key}: [{}]\n", items.join(", ")));
            }
            v => out.push_str(&format!("{pad}{key}: {}\n", scalar(v, false)?)),
        }
    }
    Ok(())
}

/// A scalar as YAML text, quoted where YAML needs it (in a flow sequence
/// also where it holds `,`, `[`, `]`, `{` or `}`).
fn scalar(v: &Value, flow: bool) -> anyhow::Result<String> {
    let text = serde_yaml_ng::to_string(v)?
        .trim_end_matches('\n')
        .to_owned();
    Ok(match v {
        Value::String(s)
            if flow && s.contains([',', '[', ']', '{', '}']) && !text.starts_with(['\'', '"']) =>
        {
            serde_json::to_string(s)?
        }
        _ => text,
    })
}

/// Puts `value` at the dotted `name` of `tree`.
fn insert(tree: &mut Mapping, name: &str, value: Value) {
    match name.split_once('.') {
        None => {
            tree.insert(name.into(), value);
        }
        Some((head, rest)) => {
            let slot = tree
                .entry(head.into())
                .or_insert_with(|| Value::Mapping(Mapping::new()));
            if let Value::Mapping(inner) = slot {
                insert(inner, rest, value);
            }
        }
    }
}
