//! The node binaries as a ROS 2 user meets them: `--help` and `--version`
//! succeed and say where the ROS arguments and parameters are documented;
//! a bad argument fails with one line naming it; the simulator run by hand
//! with `episodes.count` ends by itself after those episodes, with a summary
//! line, and exits 0; with the shipped brain it never has to clamp a
//! command, and it warns when a brain commands more than the robot can do.

use std::process::Command;
use std::time::Duration;

use snn_nav_testkit::Running;

const DOMAIN: u16 = 53;

fn node(which: &str) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_snn-nav"));
    c.args(["node", which])
        .env("ROS_DOMAIN_ID", DOMAIN.to_string())
        .env_remove("RUST_LOG")
        .env_remove("SNN_NAV_DDS_INTERFACES")
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    c
}

#[test]
fn help_and_version_exit_0_and_name_the_ros_arguments() {
    for which in ["simulator", "brain", "reward", "scan_to_range"] {
        let out = node(which).arg("--help").output().unwrap();
        assert!(out.status.success(), "{which} --help: {:?}", out.status);
        let text = String::from_utf8_lossy(&out.stdout);
        for needle in [
            "--ros-args",
            "-r, --remap",
            "-p, --param",
            "--params-file",
            "--log-level",
            "--enclave",
            &format!("snn-nav params {which}"),
            &format!("config/{which}.yaml"),
        ] {
            assert!(
                text.contains(needle),
                "{which} --help lacks {needle:?}:\n{text}"
            );
        }
        let out = node(which).arg("--version").output().unwrap();
        assert!(out.status.success());
        assert!(String::from_utf8_lossy(&out.stdout).contains(env!("CARGO_PKG_VERSION")));
    }
}

#[test]
fn a_bad_argument_is_one_error_line_naming_it() {
    let out = node("brain").arg("--bogus").output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with("snn-nav: error: unexpected argument '--bogus'"),
        "{err}"
    );
    assert!(!err.contains("error: error"), "{err}");
    assert!(!err.contains("backtrace"), "{err}");
    let out = node("simulator")
        .args(["--ros-args", "-p", "realtime_factr:=2.0"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("realtime_factr"), "{err}");
}

#[test]
fn simulator_ends_after_its_episodes_with_a_summary() {
    // Realtime at 20x, no brain: the watchdog keeps the robot still and
    // both 1 s episodes time out.
    let mut cmd = node("simulator");
    cmd.args([
        "--ros-args",
        "-p",
        "time_mode:=realtime",
        "-p",
        "realtime_factor:=20.0",
        "-p",
        "episodes.count:=2",
        "-p",
        "world.episode.timeout:=1.0",
        // Declared on every node, as ROS 2 tools pass it.
        "-p",
        "use_sim_time:=true",
    ]);
    let mut run = Running::spawn("simulator", cmd, Duration::from_secs(60));
    let out = run.wait();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{:?}\n{err}", out.status);
    assert!(
        err.contains("2 episodes: 0 reached, 0 collided, 2 timed out"),
        "no summary line:\n{err}"
    );
}

/// The simulator and the brain as two processes in lockstep for two short
/// episodes; returns the simulator's console.
fn simulator_with_brain(domain: u16, brain_args: &[&str]) -> String {
    let mut sim = node("simulator");
    sim.env("ROS_DOMAIN_ID", domain.to_string()).args([
        "--ros-args",
        "-p",
        "episodes.count:=2",
        "-p",
        "world.episode.timeout:=15.0",
    ]);
    let mut brain = node("brain");
    brain.env("ROS_DOMAIN_ID", domain.to_string()).args([
        "--ros-args",
        "-p",
        "require_reward:=false",
    ]);
    for a in brain_args {
        brain.args(["-p", a]);
    }
    let mut sim = Running::spawn("simulator", sim, Duration::from_secs(120));
    let mut brain = Running::spawn("brain", brain, Duration::from_secs(120));
    let out = sim.wait().clone();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{:?}\n{err}", out.status);
    assert!(err.contains("2 episodes:"), "no summary line:\n{err}");
    brain.kill();
    err
}

#[test]
fn the_shipped_brain_stays_within_the_robots_limits_and_the_warning_means_it() {
    // Shipped: the brain scales its own commands to the Burger's limits
    // (decoding.limits), so the simulator never has to clamp.
    let err = simulator_with_brain(187, &[]);
    assert!(!err.contains("clamped"), "{err}");
    // A brain told of a faster robot than the simulated one commands what
    // the wheels cannot do, and the simulator says so.
    let err = simulator_with_brain(
        188,
        &[
            "decoding.limits.max_wheel_speed:=30.0",
            "decoding.limits.max_linear:=1.0",
        ],
    );
    assert!(err.contains("clamped"), "{err}");
}
