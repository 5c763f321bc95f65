//! A running node's parameters as the ROS 2 parameter services see them:
//! the merged tree the node was loaded from, every concrete leaf typed by
//! its declaration, and the rules for changing them while the node runs.
//!
//! A change is accepted only when every parameter it names exists (a `*`
//! declaration stands for the keys present in the tree, nothing else), is
//! dynamic, has a value of its declared type inside its declared range,
//! and the whole node's parameters with the change still pass the node's
//! `validate()`. Otherwise nothing changes and the error names the
//! culprit. Pure: the DDS side is `snn_nav_ros::params`.

use crate::decl::{self, Declaration, ParamValue};
use crate::error::ConfigError;
use crate::file::Params;
use crate::load::{NodeParams, typed};

/// A node's live parameters.
#[derive(Debug, Clone)]
pub struct LiveParams<N> {
    tree: Params,
    values: Vec<(String, ParamValue)>,
    typed: N,
}

impl<N: NodeParams + Clone> LiveParams<N> {
    /// The live parameters of a node loaded from `tree` (which must hold
    /// valid parameters: it is typed and validated again here).
    pub fn new(tree: Params) -> Result<Self, ConfigError> {
        let typed = typed::<N>(&tree)?;
        let mut values = decl::values(&tree, N::declarations())?;
        values.sort_by(|a, b| a.0.cmp(&b.0));
        Ok(Self {
            tree,
            values,
            typed,
        })
    }

    /// Every parameter's name and value, sorted by name.
    pub fn values(&self) -> &[(String, ParamValue)] {
        &self.values
    }

    /// The value of parameter `name`, if the node has it.
    pub fn get(&self, name: &str) -> Option<&ParamValue> {
        self.index(name).map(|i| &self.values[i].1)
    }

    /// The declaration of parameter `name`, if the node has it.
    pub fn declaration(&self, name: &str) -> Option<&'static Declaration> {
        self.index(name)?;
        decl::find(N::declarations(), name)
    }

    /// The node's typed parameters now.
    pub fn typed(&self) -> &N {
        &self.typed
    }

    fn index(&self, name: &str) -> Option<usize> {
        self.values
            .binary_search_by(|(n, _)| n.as_str().cmp(name))
            .ok()
    }

    /// Applies `changes` all together or not at all. On success returns
    /// the values as stored (an integer given for a double parameter is
    /// stored as a double); the new typed parameters are then
    /// [`Self::typed`].
    pub fn set(
        &mut self,
        changes: &[(String, ParamValue)],
    ) -> Result<Vec<(String, ParamValue)>, ConfigError> {
        let mut tree = self.tree.clone();
        let mut stored = Vec::with_capacity(changes.len());
        for (name, value) in changes {
            let d = self
                .declaration(name)
                .ok_or_else(|| ConfigError::invalid(name, "is not a parameter of this node"))?;
            if !d.dynamic {
                return Err(ConfigError::invalid(
                    name,
                    "is read-only: it is fixed once the node started (set it with -p or a parameter file)",
                ));
            }
            let v = decl::check(d, name, value)?;
            tree.set_existing(name, v.to_yaml())
                .map_err(|m| ConfigError::invalid(name, m))?;
            stored.push((name.clone(), v));
        }
        let typed = typed::<N>(&tree)?;
        for (name, v) in &stored {
            let i = self.index(name).expect("declared names are present");
            self.values[i].1 = v.clone();
        }
        self.tree = tree;
        self.typed = typed;
        Ok(stored)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BrainParams;
    use crate::load::tree;

    fn live() -> LiveParams<BrainParams> {
        LiveParams::new(tree::<BrainParams>("/", "brain", &[], &[]).unwrap()).unwrap()
    }

    fn set(l: &mut LiveParams<BrainParams>, name: &str, v: ParamValue) -> Result<(), String> {
        l.set(&[(name.into(), v)])
            .map(|_| ())
            .map_err(|e| e.to_string())
    }

    #[test]
    fn dynamic_parameters_change_the_typed_ones() {
        let mut l = live();
        set(&mut l, "decoding.turn_gain", ParamValue::Integer(30)).unwrap();
        assert_eq!(l.get("decoding.turn_gain"), Some(&ParamValue::Double(30.0)));
        assert_eq!(l.typed().brain.decoding.turn_gain, 30.0);
        set(&mut l, "phase", ParamValue::String("test".into())).unwrap();
        assert_eq!(l.typed().node.phase, snn_nav_brain::Phase::Test);
    }

    #[test]
    fn rejected_changes_name_the_culprit_and_change_nothing() {
        let mut l = live();
        let before = l.values().to_vec();
        for (name, v, why) in [
            ("no.such", ParamValue::Bool(true), "not a parameter"),
            ("seed", ParamValue::Integer(3), "read-only"),
            (
                "decoding.turn_gain",
                ParamValue::String("x".into()),
                "not a string",
            ),
            (
                "decoding.smoothing",
                ParamValue::Double(2.0),
                "outside [0, 1]",
            ),
            ("phase", ParamValue::String("nap".into()), "phase"),
            // Passes its own range, fails the cross-field rule of validate().
            (
                "decoding.stop_range",
                ParamValue::Double(50.0),
                "stop_range",
            ),
        ] {
            let e = set(&mut l, name, v).unwrap_err();
            assert!(
                e.contains(name.split('.').next().unwrap()) && e.contains(why),
                "{name}: {e}"
            );
        }
        // All or nothing: the good first change is undone by the bad second.
        let e = l
            .set(&[
                ("decoding.turn_gain".into(), ParamValue::Double(1.0)),
                ("seed".into(), ParamValue::Integer(2)),
            ])
            .unwrap_err();
        assert!(e.to_string().contains("seed"), "{e}");
        assert_eq!(l.values(), &before[..]);
    }

    #[test]
    fn wildcards_stand_for_present_keys_only() {
        let l = live();
        assert!(l.get("network.populations.motor.size").is_some());
        assert!(l.get("network.populations.nope.size").is_none());
        assert_eq!(l.get("use_sim_time"), Some(&ParamValue::Bool(false)));
    }
}
