//! `snn-nav-reward`: the reward node as a process.
//!
//! ```text
//! snn-nav-reward [--dds-interfaces loopback|all|IP,...] [--ros-args ...]
//! ```

fn main() -> std::process::ExitCode {
    snn_nav_ros::process::exit_code(
        "snn-nav-reward",
        snn_nav_reward_node::process::run_process(std::env::args().skip(1).collect()),
    )
}
