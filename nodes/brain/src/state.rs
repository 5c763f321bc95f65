//! The brain node's state files: the network, sealed (atomic, checksummed,
//! versioned), loaded at start and saved on shutdown; and where a node
//! starts from (state file, newest good checkpoint, or fresh).

use std::path::{Path, PathBuf};

use snn_nav_brain::Brain;
use snn_nav_config::BrainParams;
use snn_nav_persist::CheckpointStore;
use snn_nav_spiking::{Network, NetworkConfig};
use tracing::{info, warn};

use crate::node::BrainNodeError;

/// Envelope kind of the brain's state files.
pub const STATE_KIND: &str = "snn-nav/brain-network";
/// Envelope version of the brain's state files.
pub const STATE_VERSION: u32 = 1;

/// Loads the brain's network from a sealed state file; a network of
/// another shape than `cfg` is refused.
pub fn load_state(path: &Path, cfg: &NetworkConfig) -> Result<Network, BrainNodeError> {
    let payload = snn_nav_persist::load(path, STATE_KIND, STATE_VERSION)
        .map_err(|e| BrainNodeError::state(path, e))?;
    decode_network(path, &payload, cfg)
}

fn decode_network(
    path: &Path,
    payload: &[u8],
    cfg: &NetworkConfig,
) -> Result<Network, BrainNodeError> {
    Network::decode_matching(payload, cfg).map_err(|e| BrainNodeError::state(path, e))
}

/// Saves the brain's network to a sealed state file, atomically.
pub fn save_state(path: &Path, net: &Network) -> Result<(), BrainNodeError> {
    snn_nav_persist::save(path, STATE_KIND, STATE_VERSION, &net.encode())
        .map_err(|e| BrainNodeError::state(path, e))
}

/// The checkpoint store of the node's parameters, if it has one.
pub fn checkpoint_store(params: &BrainParams) -> Option<CheckpointStore> {
    let c = &params.node.checkpoint;
    (!c.dir.is_empty())
        .then(|| CheckpointStore::new(&c.dir, "brain", STATE_KIND, STATE_VERSION, c.keep))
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
        let net = load_state(state, &cfg.network)?;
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
