//! The brain node's state files: the network, sealed (atomic, checksummed,
//! versioned), loaded at start and saved on shutdown; and where a node
//! starts from (state file, newest good checkpoint, or fresh).

use std::path::{Path, PathBuf};

use snn_nav_brain::Brain;
use snn_nav_brain::trained::{self, RobotRecord};
use snn_nav_config::BrainParams;
use snn_nav_persist::CheckpointStore;
use snn_nav_spiking::{Network, NetworkConfig};
use tracing::{info, warn};

use crate::node::BrainNodeError;

/// Envelope kind of the brain's state files and checkpoints.
pub const STATE_KIND: &str = trained::KIND;
/// Envelope version of the brain's state files: the network and the robot
/// it was trained on ([`snn_nav_brain::trained`]).
pub const STATE_VERSION: u32 = trained::VERSION;
/// Envelope version of the brain's checkpoints: the network alone (they
/// resume the same node, whose robot is its own).
pub const CHECKPOINT_VERSION: u32 = trained::VERSION_NETWORK_ONLY;

/// The record of the robot the node's parameters describe.
pub fn robot_record(params: &BrainParams) -> RobotRecord {
    RobotRecord::of(&params.node.robot, &params.brain)
}

/// Loads the brain's network from a sealed state file; a network of
/// another shape than `params` is refused. A network trained on another
/// robot than `params`' loads, with a warning naming what differs (the
/// network may still serve, but its turns were learnt for other numbers).
pub fn load_state(path: &Path, params: &BrainParams) -> Result<Network, BrainNodeError> {
    let bytes = snn_nav_persist::read_file(path).map_err(|e| BrainNodeError::state(path, e))?;
    let t = trained::decode(&bytes).map_err(|e| BrainNodeError::state(path, e))?;
    let here = robot_record(params);
    match &t.robot {
        None => warn!(
            path = %path.display(),
            "the state file records no robot profile (an older file); assuming robot {:?}",
            here.profile
        ),
        Some(r) => {
            let diff = r.differences(&here);
            if !diff.is_empty() {
                warn!(
                    path = %path.display(),
                    "network trained on robot {:?}, loaded for robot {:?}: {}",
                    r.profile,
                    here.profile,
                    diff.join("; ")
                );
            }
        }
    }
    decode_network(path, &t.network, &params.brain.network)
}

fn decode_network(
    path: &Path,
    payload: &[u8],
    cfg: &NetworkConfig,
) -> Result<Network, BrainNodeError> {
    let net = Network::decode_matching(payload, cfg).map_err(|e| BrainNodeError::state(path, e))?;
    // The state keeps the rule it learnt with; say so when the parameters
    // ask for another (fine-tuning a state with `normalization:=zero_sum`
    // does not switch it on).
    let (had, asked) = (
        net.config().plasticity.normalization,
        cfg.plasticity.normalization,
    );
    if had != asked {
        warn!(
            path = %path.display(),
            "the state's network learns with network.plasticity.normalization {}, the parameters say {}: the state's rule is kept",
            had.name(),
            asked.name()
        );
    }
    Ok(net)
}

/// Saves the brain's network to a sealed state file, atomically, with the
/// robot of `params` it was trained on.
pub fn save_state(path: &Path, params: &BrainParams, net: &Network) -> Result<(), BrainNodeError> {
    snn_nav_persist::write_atomic(path, &trained::encode(&robot_record(params), net))
        .map_err(|e| BrainNodeError::state(path, e))
}

/// The checkpoint store of the node's parameters, if it has one.
pub fn checkpoint_store(params: &BrainParams) -> Option<CheckpointStore> {
    let c = &params.node.checkpoint;
    (!c.dir.is_empty())
        .then(|| CheckpointStore::new(&c.dir, "brain", STATE_KIND, CHECKPOINT_VERSION, c.keep))
}

/// Writes a checkpoint of `net` into `store`.
pub fn save_checkpoint(store: &CheckpointStore, net: &Network) -> Result<(), BrainNodeError> {
    store
        .save(&net.encode())
        .map(|_| ())
        .map_err(|e| BrainNodeError::state(store.dir(), e))
}

/// The brain a node starts with: the state file's network if it exists,
/// else the newest good checkpoint's, else a fresh one from the seed.
pub fn initial_brain(
    params: &BrainParams,
    store: Option<&CheckpointStore>,
) -> Result<Brain, BrainNodeError> {
    let cfg = params.brain.clone();
    let seed = params.node.seed;
    let state = Path::new(&params.node.state_file);
    if !params.node.state_file.is_empty() && state.exists() {
        let net = load_state(state, params)?;
        info!(path = %state.display(), "loaded network state");
        return Ok(Brain::with_network(cfg, net, seed)?);
    }
    let latest = store
        .map(CheckpointStore::load_latest)
        .transpose()
        .map_err(|e| BrainNodeError::state(PathBuf::from(&params.node.checkpoint.dir), e))?
        .flatten();
    if let Some(loaded) = latest {
        for (p, e) in &loaded.skipped {
            warn!(path = %p.display(), "skipped a bad checkpoint: {e}");
        }
        let net = decode_network(&loaded.path, &loaded.payload, &cfg.network)?;
        info!(path = %loaded.path.display(), "resumed from checkpoint");
        return Ok(Brain::with_network(cfg, net, seed)?);
    }
    Ok(Brain::new(cfg, seed)?)
}
