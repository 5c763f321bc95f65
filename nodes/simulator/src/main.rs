//! `snn-nav-simulator`: the simulator node as a process.
//!
//! ```text
//! snn-nav-simulator [--dds-interfaces loopback|all|IP,...] \
//!     [--ros-args -r __ns:=/robot1 -p time_mode:=realtime --params-file FILE]
//! ```

fn main() -> std::process::ExitCode {
    snn_nav_ros::process::exit_code(
        "snn-nav-simulator",
        snn_nav_simulator_node::process::run_process(std::env::args().skip(1).collect()),
    )
}
