//! Robot profiles (`config/robots/NAME.yaml`): one parameter file per robot
//! holding its physical numbers for the simulator, the brain, the reward
//! node and the launcher. The `robot` parameter of every node names one;
//! [`crate::load::tree`] lays its section over the shipped defaults and
//! under the user's files and overrides, so `-p robot:=epuck2` (or
//! `--params-file config/robots/epuck2.yaml`) retargets any node.

use crate::error::ConfigError;
use crate::file::{ParamFile, Params};
use crate::overlay::Overlays;
use crate::shipped::ROBOTS;

/// The profile a node gets when nothing selects another.
pub const DEFAULT: &str = "turtlebot3_burger";

/// The parameter that selects the profile.
pub const PARAM: &str = "robot";

const PROFILES: Overlays = Overlays {
    what: "robot profile",
    param: PARAM,
    dir: "config/robots",
    files: &ROBOTS,
};

/// The names of every known profile, the default first.
pub fn names() -> impl Iterator<Item = &'static str> {
    PROFILES.names()
}

/// `Ok` for a known profile name, else an error listing the known ones.
pub fn check(name: &str) -> Result<(), ConfigError> {
    PROFILES.check(name)
}

/// Where profile `name` lives in the repository, for messages.
pub fn path(name: &str) -> String {
    PROFILES.path(name)
}

/// The parsed profile `name` (embedded in the binary).
pub fn profile(name: &str) -> Result<ParamFile, ConfigError> {
    PROFILES.file(name)
}

/// Profile `name`'s parameters for the node whose shipped section is
/// `node` (`brain`), or `None` when the profile does not concern it.
/// Matched by the shipped section's name, not the running node's, so that
/// a renamed or namespaced node gets its profile as it gets its defaults.
pub fn section(name: &str, node: &str) -> Result<Option<Params>, ConfigError> {
    PROFILES.section(name, node)
}

/// The profile a merged tree selects (its `robot` parameter), checked.
pub fn selected(tree: &Params) -> Result<String, ConfigError> {
    let v = tree
        .tree()
        .get(PARAM)
        .ok_or_else(|| ConfigError::invalid(PARAM, "missing (the robot profile's name)"))?;
    let name = v.as_str().ok_or_else(|| {
        ConfigError::invalid(
            PARAM,
            format!("must be a profile name (a string), got {v:?}"),
        )
    })?;
    check(name)?;
    Ok(name.to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::launcher::Configs;
    use crate::load::{self, NodeParams};
    use crate::{BrainParams, LauncherParams, RewardParams, SimulatorParams};

    fn trees(files: &[ParamFile], overrides: &[&str]) -> Vec<Params> {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        vec![
            load::tree::<SimulatorParams>("/", "simulator", files, &o).unwrap(),
            load::tree::<BrainParams>("/", "brain", files, &o).unwrap(),
            load::tree::<RewardParams>("/", "reward", files, &o).unwrap(),
            load::tree::<LauncherParams>("/", "launcher", files, &o).unwrap(),
        ]
    }

    fn same(a: &[Params], b: &[Params]) -> bool {
        a.iter().zip(b).all(|(x, y)| x.tree() == y.tree())
    }

    #[test]
    fn the_default_profile_restates_the_shipped_files() {
        // Laid over the shipped defaults, the Burger's profile changes no
        // value: it is today's robot, and the shipped results stay.
        fn over<N: NodeParams>() {
            let shipped = load::shipped::<N>().unwrap();
            let mut with = shipped.clone();
            with.merge(section(DEFAULT, N::NODE).unwrap().expect("a section"));
            assert_eq!(shipped.tree(), with.tree(), "{}", N::NODE);
        }
        over::<SimulatorParams>();
        over::<BrainParams>();
        over::<RewardParams>();
        over::<LauncherParams>();
        assert_eq!(names().next(), Some(DEFAULT));
    }

    #[test]
    fn selecting_the_default_explicitly_changes_nothing() {
        let plain = trees(&[], &[]);
        assert!(same(&plain, &trees(&[], &["robot:=turtlebot3_burger"])));
        let file = profile(DEFAULT).unwrap();
        assert!(same(&plain, &trees(&[file], &[])));
    }

    #[test]
    fn a_profile_file_and_the_parameter_select_the_same() {
        for name in names() {
            let by_param = trees(&[], &[&format!("robot:={name}")]);
            let by_file = trees(&[profile(name).unwrap()], &[]);
            assert!(same(&by_param, &by_file), "{name}");
            for t in &by_param {
                assert_eq!(selected(t).unwrap(), name);
            }
        }
    }

    #[test]
    fn profiles_name_themselves_and_never_hold_the_network() {
        for name in names() {
            let f = profile(name).unwrap();
            for node in ["simulator", "brain", "reward", "launcher"] {
                let p = f.node_params("/", node).unwrap();
                assert_eq!(selected(&p).unwrap(), name, "{name}: {node}");
            }
            let brain = f.node_params("/", "brain").unwrap();
            for key in ["network", "groups", "exploration", "learning"] {
                assert!(
                    !brain.tree().contains_key(key),
                    "{name}: a profile holds no `{key}`: one network serves every robot"
                );
            }
        }
    }

    #[test]
    fn every_profile_validates_for_every_node() {
        for name in names() {
            let o = format!("robot:={name}");
            let c = Configs::load(&[], std::slice::from_ref(&o))
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(c.robot(), name);
            // What the brain commands is what the simulated wheels do.
            let l = &c.brain.brain.decoding.limits;
            let r = &c.sim.world.robot;
            assert!(
                l.max_linear <= r.wheel_radius * r.max_wheel_speed + 1e-9,
                "{name}"
            );
            let reward: RewardParams =
                load::load("/", "reward", &[], &[o]).unwrap_or_else(|e| panic!("{name}: {e}"));
            // The reward node looks for the target the simulator paints.
            let t = &c.sim.world.target.colour;
            let rc = &reward.rule.target_colour;
            assert_eq!((rc.r, rc.g, rc.b), (t.r, t.g, t.b), "{name}");
            let bc = c.brain.brain.encoding.target.colour;
            assert_eq!(
                [bc[0] as f64, bc[1] as f64, bc[2] as f64],
                [t.r as f64, t.g as f64, t.b as f64],
                "{name}"
            );
        }
    }

    #[test]
    fn every_profile_runs_a_short_experiment() {
        for name in names() {
            let o: Vec<String> = [
                format!("robot:={name}"),
                "launcher:protocol.train.sim_seconds:=3.0".into(),
                "launcher:protocol.test.episodes:=1".into(),
                "launcher:protocol.test.timeout:=2.0".into(),
                "launcher:protocol.record.raster_seconds:=0.0".into(),
            ]
            .into();
            let c = Configs::load(&[], &o).unwrap();
            let mut brain =
                snn_nav_experiment::BrainController::new(c.brain.brain.clone(), 1, 0.0).unwrap();
            let r = snn_nav_experiment::run_experiment(&c.setup(), &mut brain, true)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(r.train.sim_seconds >= 3.0 - 1e-9, "{name}");
            assert_eq!(r.test.episodes.len(), 1, "{name}");
        }
    }

    #[test]
    fn an_unknown_profile_is_an_error_listing_the_known_ones() {
        for e in [
            Configs::load(&[], &["robot:=roomba".into()]).unwrap_err(),
            load::load::<BrainParams>("/", "brain", &[], &["robot:=roomba".into()]).unwrap_err(),
        ] {
            let e = e.to_string();
            assert!(e.contains("`robot`") && e.contains("\"roomba\""), "{e}");
            for n in names() {
                assert!(e.contains(n), "{e}");
            }
        }
    }

    #[test]
    fn nodes_of_one_experiment_must_share_the_robot() {
        let e = Configs::load(&[], &["brain:robot:=epuck2".into()])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("brain:robot") && e.contains("launcher:robot"),
            "{e}"
        );
    }

    #[test]
    fn the_declarations_list_every_profile() {
        let want = format!("one of: {}", names().collect::<Vec<_>>().join(", "));
        for decls in [
            SimulatorParams::declarations(),
            BrainParams::declarations(),
            RewardParams::declarations(),
            LauncherParams::declarations(),
        ] {
            let d = crate::decl::find(decls, PARAM).expect("declared");
            assert_eq!(d.constraints, want);
        }
    }
}
