//! Sensor noise presets (`config/noise/NAME.yaml`): parameter files that
//! set only the simulator's sensor noise (`world.ultrasonic.noise_std`,
//! `noise_fraction`, `miss_probability`, `world.colour.intensity_noise_std`,
//! `miss_probability`). The simulator's `noise_preset` parameter names one;
//! [`crate::load::tree`] lays it over the shipped defaults and the robot
//! profile and under the user's files and overrides. So `-p
//! noise_preset:=hcsr04` selects it for the simulator node,
//! `-p simulator:noise_preset:=hcsr04` for an experiment, and
//! `--grid 'simulator:noise_preset=none,hcsr04,harsh'` sweeps them; a user's
//! own value of any noise parameter still wins over the preset's.

use crate::error::ConfigError;
use crate::file::{ParamFile, Params};
use crate::overlay::Overlays;
use crate::shipped::NOISE_PRESETS;

/// The preset the shipped simulator file selects: exact sensors.
pub const DEFAULT: &str = "none";

/// The parameter that selects the preset (the simulator's only).
pub const PARAM: &str = "noise_preset";

const PRESETS: Overlays = Overlays {
    what: "noise preset",
    param: PARAM,
    dir: "config/noise",
    files: &NOISE_PRESETS,
};

/// The names of every known preset, the default first.
pub fn names() -> impl Iterator<Item = &'static str> {
    PRESETS.names()
}

/// `Ok` for a known preset name, else an error listing the known ones.
pub fn check(name: &str) -> Result<(), ConfigError> {
    PRESETS.check(name)
}

/// Where preset `name` lives in the repository, for messages.
pub fn path(name: &str) -> String {
    PRESETS.path(name)
}

/// The parsed preset `name` (embedded in the binary).
pub fn preset(name: &str) -> Result<ParamFile, ConfigError> {
    PRESETS.file(name)
}

/// Preset `name`'s parameters for the node whose shipped section is `node`,
/// or `None` when the preset does not concern it (presets hold only a
/// `simulator` section).
pub fn section(name: &str, node: &str) -> Result<Option<Params>, ConfigError> {
    PRESETS.section(name, node)
}

/// The preset a merged tree selects (its `noise_preset` parameter),
/// checked; `None` for a node without the parameter.
pub fn selected(tree: &Params) -> Result<Option<String>, ConfigError> {
    let Some(v) = tree.tree().get(PARAM) else {
        return Ok(None);
    };
    let name = v.as_str().ok_or_else(|| {
        ConfigError::invalid(
            PARAM,
            format!("must be a noise preset's name (a string), got {v:?}"),
        )
    })?;
    check(name)?;
    Ok(Some(name.to_owned()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::launcher::Configs;
    use crate::load::{self, NodeParams};
    use crate::{BrainParams, SimulatorParams};

    fn sim(files: &[ParamFile], overrides: &[&str]) -> Params {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        load::tree::<SimulatorParams>("/", "simulator", files, &o).unwrap()
    }

    #[test]
    fn the_default_preset_restates_the_shipped_file() {
        let shipped = load::shipped::<SimulatorParams>().unwrap();
        let mut with = shipped.clone();
        with.merge(section(DEFAULT, "simulator").unwrap().expect("a section"));
        assert_eq!(shipped.tree(), with.tree());
        assert_eq!(names().next(), Some(DEFAULT));
        assert_eq!(
            selected(&shipped).unwrap().as_deref(),
            Some(DEFAULT),
            "the shipped file selects the default"
        );
    }

    #[test]
    fn a_preset_file_and_the_parameter_select_the_same() {
        for name in names() {
            let by_param = sim(&[], &[&format!("noise_preset:={name}")]);
            let by_file = sim(&[preset(name).unwrap()], &[]);
            assert_eq!(by_param.tree(), by_file.tree(), "{name}");
            assert_eq!(selected(&by_param).unwrap().as_deref(), Some(name));
        }
    }

    #[test]
    fn presets_hold_only_sensor_noise() {
        for name in names() {
            let f = preset(name).unwrap();
            for node in ["brain", "reward", "launcher", "scan_to_range"] {
                assert!(!f.has_node("/", node), "{name} holds a {node} section");
            }
            let p = f.node_params("/", "simulator").unwrap();
            let mut keys: Vec<String> = Vec::new();
            fn walk(prefix: &str, v: &serde_yaml_ng::Value, out: &mut Vec<String>) {
                match v {
                    serde_yaml_ng::Value::Mapping(m) => {
                        for (k, v) in m {
                            let k = k.as_str().unwrap_or_default();
                            let p = if prefix.is_empty() {
                                k.to_owned()
                            } else {
                                format!("{prefix}.{k}")
                            };
                            walk(&p, v, out);
                        }
                    }
                    _ => out.push(prefix.to_owned()),
                }
            }
            for (k, v) in p.tree() {
                walk(k.as_str().unwrap_or_default(), v, &mut keys);
            }
            keys.sort();
            assert_eq!(
                keys,
                [
                    "noise_preset",
                    "world.colour.intensity_noise_std",
                    "world.colour.miss_probability",
                    "world.ultrasonic.miss_probability",
                    "world.ultrasonic.noise_fraction",
                    "world.ultrasonic.noise_std",
                ],
                "{name}"
            );
            assert_eq!(selected(&p).unwrap().as_deref(), Some(name));
        }
    }

    #[test]
    fn every_preset_validates_with_every_robot() {
        for name in names() {
            for robot in crate::robot::names() {
                let c = Configs::load(
                    &[],
                    &[
                        format!("robot:={robot}"),
                        format!("simulator:noise_preset:={name}"),
                    ],
                )
                .unwrap_or_else(|e| panic!("{name} on {robot}: {e}"));
                assert_eq!(c.sim.noise_preset, name);
            }
        }
        let c = Configs::load(&[], &["simulator:noise_preset:=hcsr04".into()]).unwrap();
        let u = &c.sim.world.ultrasonic;
        assert_eq!((u.noise_std, u.noise_fraction), (0.01, 0.005));
    }

    #[test]
    fn the_users_values_win_over_the_preset() {
        let p = sim(
            &[],
            &[
                "noise_preset:=harsh",
                "world.ultrasonic.miss_probability:=0.5",
            ],
        );
        let s: SimulatorParams = load::typed(&p).unwrap();
        assert_eq!(s.world.ultrasonic.miss_probability, 0.5);
        assert_eq!(s.world.ultrasonic.noise_std, 0.02);
    }

    #[test]
    fn an_unknown_preset_is_an_error_listing_the_known_ones() {
        let e =
            load::load::<SimulatorParams>("/", "simulator", &[], &["noise_preset:=loud".into()])
                .unwrap_err()
                .to_string();
        assert!(
            e.contains("`noise_preset`") && e.contains("\"loud\""),
            "{e}"
        );
        for n in names() {
            assert!(e.contains(n), "{e}");
        }
        // Other nodes have no such parameter.
        assert!(
            load::load::<BrainParams>("/", "brain", &[], &["noise_preset:=none".into()]).is_err()
        );
    }

    #[test]
    fn the_declaration_lists_every_preset() {
        let want = format!("one of: {}", names().collect::<Vec<_>>().join(", "));
        let d = crate::decl::find(SimulatorParams::declarations(), PARAM).expect("declared");
        assert_eq!(d.constraints, want);
    }
}
