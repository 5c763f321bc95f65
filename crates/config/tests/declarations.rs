//! Each node's declaration list against its shipped file and its
//! validation: every shipped leaf is declared with a compatible type, every
//! declaration names shipped leaves, shipped values pass their declared
//! ranges, and the declared ranges and `> 0` / `>= 0` constraints are what
//! `validate` enforces (a value just outside is refused, naming the
//! parameter).

use snn_nav_config::decl::{self, Declaration, ParamType, ParamValue};
use snn_nav_config::load::{self, NodeParams};
use snn_nav_config::{BrainParams, LauncherParams, RewardParams, ScanParams, SimulatorParams};

/// Runs `f` for every node and fails with every problem it reports.
fn for_every_node(f: fn(&str, &[Declaration], &dyn Loader) -> Vec<String>) {
    let mut problems = Vec::new();
    problems.extend(f(
        "brain",
        BrainParams::declarations(),
        &Node::<BrainParams>::new(),
    ));
    problems.extend(f(
        "simulator",
        SimulatorParams::declarations(),
        &Node::<SimulatorParams>::new(),
    ));
    problems.extend(f(
        "reward",
        RewardParams::declarations(),
        &Node::<RewardParams>::new(),
    ));
    problems.extend(f(
        "scan_to_range",
        ScanParams::declarations(),
        &Node::<ScanParams>::new(),
    ));
    problems.extend(f(
        "launcher",
        LauncherParams::declarations(),
        &Node::<LauncherParams>::new(),
    ));
    assert!(
        problems.is_empty(),
        "{} problem(s):\n{}",
        problems.len(),
        problems.join("\n")
    );
}

/// Loading one node's parameters, whatever its type.
trait Loader {
    /// The shipped leaves, typed by the declarations.
    fn shipped(&self) -> Vec<(String, ParamValue)>;
    /// Loads the node with `name:=value` overrides: `Ok(None)` when the
    /// node's types cannot hold a value (deserialisation refuses it),
    /// `Ok(Some(text))` with the validation error's text, `Err` when the
    /// overrides are accepted.
    fn refusal(&self, specs: &[String]) -> Result<Option<String>, String>;
}

struct Node<N>(std::marker::PhantomData<N>);

impl<N> Node<N> {
    fn new() -> Self {
        Self(std::marker::PhantomData)
    }
}

impl<N: NodeParams> Loader for Node<N> {
    fn shipped(&self) -> Vec<(String, ParamValue)> {
        let tree = load::shipped::<N>().expect("the shipped file parses");
        decl::values(&tree, N::declarations()).expect("every shipped leaf is declared")
    }

    fn refusal(&self, specs: &[String]) -> Result<Option<String>, String> {
        let tree = load::tree::<N>("/", N::NODE, &[], specs)
            .map_err(|e| format!("overrides {specs:?} not applied: {e}"))?;
        if N::from_params(&tree).is_err() {
            return Ok(None);
        }
        match load::typed::<N>(&tree) {
            Ok(_) => Err(format!("{specs:?} is accepted")),
            Err(e) => Ok(Some(e.to_string())),
        }
    }
}

/// How a validation error of `node` names its parameter `full`: the full
/// dotted name, in the node's error (`parameter `decoding.turn_gain`: ...`)
/// or in the message of the library that checks it; for the world, the
/// library's own field name below `world`.
fn error_name(node: &str, full: &str) -> String {
    let top = full.split('.').next().unwrap_or(full);
    match (node, top) {
        // WorldConfig names the field below `world`: `robot.wheel_radius`.
        ("simulator", "world") => format!("parameter `world`: {}", &full["world.".len()..]),
        // FaultConfig and RewardConfig name the full dotted parameter.
        ("simulator", "faults" | "reward") => format!("parameter `{top}`: {full}"),
        // BrainConfig reports NetworkConfig's errors under `network`, whose
        // message starts with the full dotted name.
        ("brain", "network") => format!("parameter `network`: {full}"),
        ("launcher", "protocol") => format!("parameter `protocol`: {full}"),
        // QLearningConfig reports through ExperimentError::Protocol, which
        // puts `protocol.` before its (full) field name.
        ("launcher", "baselines") => format!("parameter `baselines.qlearning`: protocol.{full}"),
        _ => format!("parameter `{full}"),
    }
}

/// Whether `text` names the parameter as `expected` (followed by the end
/// of the name: `` ` ``, `:`, a space or an element index).
fn names(text: &str, expected: &str) -> bool {
    text.match_indices(expected).any(|(i, _)| {
        text[i + expected.len()..]
            .chars()
            .next()
            .is_none_or(|c| matches!(c, '`' | ':' | ' ' | '['))
    })
}

/// The shipped leaves `d` declares.
fn leaves<'a>(
    d: &Declaration,
    shipped: &'a [(String, ParamValue)],
) -> Vec<&'a (String, ParamValue)> {
    shipped.iter().filter(|(n, _)| d.matches(n)).collect()
}

/// `value` with a number in place of `shipped` (its first element for an
/// array), as override text; `None` for a type without numbers.
fn with_number(shipped: &ParamValue, x: f64) -> Option<String> {
    let v = match shipped {
        ParamValue::Integer(_) => ParamValue::Integer(x as i64),
        ParamValue::Double(_) => ParamValue::Double(x),
        ParamValue::IntegerArray(a) => {
            let mut a = a.clone();
            a[0] = x as i64;
            ParamValue::IntegerArray(a)
        }
        ParamValue::DoubleArray(a) => {
            let mut a = a.clone();
            a[0] = x;
            ParamValue::DoubleArray(a)
        }
        _ => return None,
    };
    Some(v.to_text())
}

/// The overrides that keep the rest of `node` consistent with `name` set
/// to `x`, so that the refusal is about `name` alone.
fn companions(node: &str, name: &str, x: f64) -> Vec<String> {
    match (node, name) {
        // BrainParams::validate checks that control_period matches
        // encoding.period_ms (to the ms) before BrainConfig::validate
        // checks encoding.period_ms itself: keep control_period matching
        // (0 ms: any period below 0.5 ms).
        ("brain", "encoding.period_ms") => {
            vec![format!("control_period:={}", (x / 1000.0).max(0.0004))]
        }
        _ => Vec::new(),
    }
}

/// Loads `node` with `name` set to `x` and checks that validation refuses
/// it, naming the parameter: `Ok(true)` if so, `Err` with the problem if
/// not. A negative integer the type cannot hold is skipped (`Ok(false)`)
/// when it is -1 (the range starts at 0, the type's own bound).
fn expect_refused(
    node: &str,
    loader: &dyn Loader,
    name: &str,
    shipped: &ParamValue,
    x: f64,
    why: &str,
) -> Result<bool, String> {
    let integer = matches!(
        shipped,
        ParamValue::Integer(_) | ParamValue::IntegerArray(_)
    );
    let text = with_number(shipped, x)
        .ok_or_else(|| format!("{node}: {why}: `{name}` holds no number"))?;
    let spec = format!("{name}:={text}");
    let mut specs = vec![spec.clone()];
    specs.extend(companions(node, name, x));
    match loader.refusal(&specs) {
        Err(e) => Err(format!("{node}: {why}: {e}")),
        Ok(None) if integer && x == -1.0 => Ok(false),
        Ok(None) => Err(format!(
            "{node}: {why}: `{spec}` is not representable in the node's types"
        )),
        Ok(Some(e)) => {
            let expected = error_name(node, name);
            if names(&e, &expected) {
                Ok(true)
            } else {
                Err(format!(
                    "{node}: {why}: `{spec}` is refused, but not as {expected:?}: {e}"
                ))
            }
        }
    }
}

/// Runs the checks of one declaration (`(leaf, value, outside value,
/// why)`) and reports their problems, and a declaration none of whose
/// checks could run.
fn run_checks(
    node: &str,
    loader: &dyn Loader,
    decl: &str,
    checks: Vec<(&str, &ParamValue, f64, String)>,
) -> Vec<String> {
    let mut problems = Vec::new();
    let mut tested = 0;
    for (name, v, x, why) in checks {
        match expect_refused(node, loader, name, v, x, &why) {
            Ok(t) => tested += usize::from(t),
            Err(e) => problems.push(e),
        }
    }
    if tested == 0 && problems.is_empty() {
        problems.push(format!("{node}: `{decl}`: no check could run"));
    }
    problems
}

#[test]
fn every_shipped_leaf_is_declared_and_every_declaration_is_shipped() {
    for_every_node(|node, decls, loader| {
        let shipped = loader.shipped();
        let mut problems = Vec::new();
        for (i, d) in decls.iter().enumerate() {
            if decls[..i].iter().any(|e| e.name == d.name) {
                problems.push(format!("{node}: `{}` is declared twice", d.name));
            }
            let n = leaves(d, &shipped).len();
            let wildcard = d.name.split('.').any(|s| s == "*");
            if wildcard && n == 0 {
                problems.push(format!("{node}: `{}` matches no shipped leaf", d.name));
            }
            if !wildcard && n != 1 {
                problems.push(format!("{node}: `{}` is not a shipped leaf", d.name));
            }
        }
        for (name, _) in &shipped {
            let by: Vec<_> = decls.iter().filter(|d| d.matches(name)).collect();
            if by.len() != 1 {
                problems.push(format!("{node}: `{name}` is declared {} times", by.len()));
            }
        }
        problems
    });
}

#[test]
fn shipped_values_pass_their_declarations() {
    for_every_node(|node, decls, loader| {
        loader
            .shipped()
            .iter()
            .filter_map(|(name, v)| {
                let d = decl::find(decls, name).expect("declared");
                decl::check(d, name, v)
                    .err()
                    .map(|e| format!("{node}: shipped {e}"))
            })
            .collect()
    });
}

#[test]
fn declared_ranges_are_enforced_by_validation() {
    for_every_node(|node, decls, loader| {
        let shipped = loader.shipped();
        let mut problems = Vec::new();
        for d in decls {
            let Some((lo, hi)) = d.range else { continue };
            let integer = matches!(d.ty, ParamType::Integer | ParamType::IntegerArray);
            let (below, above) = if integer {
                (lo - 1.0, hi + 1.0)
            } else {
                (lo - 1e-6 * lo.abs().max(1.0), hi + 1e-6 * hi.abs().max(1.0))
            };
            let mut checks = Vec::new();
            for (name, v) in leaves(d, &shipped) {
                for (x, side) in [(below, "below"), (above, "above")] {
                    checks.push((name.as_str(), v, x, format!("`{name}` {side} [{lo}, {hi}]")));
                }
            }
            problems.extend(run_checks(node, loader, d.name, checks));
        }
        problems
    });
}

#[test]
fn sign_constraints_are_enforced_by_validation() {
    for_every_node(|node, decls, loader| {
        let shipped = loader.shipped();
        let mut problems = Vec::new();
        for d in decls {
            for clause in d.constraints.split("; ") {
                let x = match clause.trim_start_matches("each ") {
                    "> 0" => 0.0,
                    ">= 0" => -1.0,
                    _ => continue,
                };
                let checks = leaves(d, &shipped)
                    .into_iter()
                    .map(|(name, v)| (name.as_str(), v, x, format!("`{name}` against `{clause}`")))
                    .collect();
                problems.extend(run_checks(node, loader, d.name, checks));
            }
        }
        problems
    });
}

#[test]
fn dynamic_parameters_are_exactly_the_run_time_settable_ones() {
    let dynamic = |decls: &[Declaration]| -> Vec<&str> {
        decls.iter().filter(|d| d.dynamic).map(|d| d.name).collect()
    };
    assert_eq!(
        dynamic(BrainParams::declarations()),
        [
            "phase",
            "decoding.base_speed",
            "decoding.turn_gain",
            "decoding.max_angular",
            "decoding.smoothing",
            "decoding.slow_range",
            "decoding.stop_range",
            "exploration.motor_bias",
            "exploration.train.group_std",
            "exploration.train.hold_ms",
            "exploration.train.neuron_std",
            "exploration.test.group_std",
            "exploration.test.hold_ms",
            "exploration.test.neuron_std",
            "learning.reward_scale",
        ]
    );
    assert_eq!(
        dynamic(SimulatorParams::declarations()),
        ["realtime_factor"]
    );
    assert!(dynamic(RewardParams::declarations()).is_empty());
    assert!(dynamic(ScanParams::declarations()).is_empty());
    assert!(dynamic(LauncherParams::declarations()).is_empty());
}

#[test]
fn units_and_descriptions_are_filled_in() {
    const UNITS: [&str; 12] = [
        "", "1", "m", "s", "ms", "m/s", "rad", "rad/s", "mV", "mV/ms", "1/ms", "1/m",
    ];
    for_every_node(|node, decls, _| {
        let mut problems = Vec::new();
        for d in decls {
            let unit_ok = UNITS.contains(&d.unit) || d.unit == "1/rad";
            let numeric = matches!(
                d.ty,
                ParamType::Integer
                    | ParamType::Double
                    | ParamType::IntegerArray
                    | ParamType::DoubleArray
            );
            if !unit_ok || (!numeric && !d.unit.is_empty()) {
                problems.push(format!("{node}: `{}` has unit {:?}", d.name, d.unit));
            }
            if d.ty == ParamType::Double && d.unit.is_empty() {
                problems.push(format!("{node}: double `{}` has no unit", d.name));
            }
            let text = d.description;
            if text.is_empty()
                || !text.starts_with(|c: char| c.is_uppercase())
                || text.ends_with('.')
                || text.contains("README")
            {
                problems.push(format!("{node}: `{}` has description {text:?}", d.name));
            }
            if let Some((lo, hi)) = d.range
                && !(lo.is_finite() && hi.is_finite() && lo < hi && numeric)
            {
                problems.push(format!("{node}: `{}` has range [{lo}, {hi}]", d.name));
            }
        }
        problems
    });
}
