//! `snn-nav-reward`: the reward node as a process.
//!
//! ```text
//! snn-nav-reward [--dds-interfaces loopback|all|IP,...] [--ros-args ...]
//! ```

fn main() -> anyhow::Result<()> {
    snn_nav_reward_node::process::run_process(std::env::args().skip(1).collect())
}
