//! `snn-nav-brain`: the brain node as a process.
//!
//! ```text
//! snn-nav-brain [--dds-interfaces loopback|all|IP,...] \
//!     [--ros-args -r __ns:=/robot1 -p phase:=test -p state_file:=brain.state]
//! ```

fn main() -> std::process::ExitCode {
    snn_nav_ros::process::exit_code(
        "snn-nav-brain",
        snn_nav_brain_node::process::run_process(std::env::args().skip(1).collect()),
    )
}
