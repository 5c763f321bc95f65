//! `snn-nav-scan-to-range`: the scan_to_range node as a process.
//!
//! ```text
//! snn-nav-scan-to-range [--dds-interfaces loopback|all|IP,...] [--ros-args ...]
//! ```

fn main() -> std::process::ExitCode {
    snn_nav_ros::process::exit_code(
        "snn-nav-scan-to-range",
        snn_nav_scan_node::process::run_process(std::env::args().skip(1).collect()),
    )
}
