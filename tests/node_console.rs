//! A node run by hand prints what an rclcpp node prints (rcutils' default
//! console format), quiets DDS internals unless asked, and publishes its
//! records on `/rosout` for ros2-client and Cyclone DDS readers. The nodes
//! run as child processes (`snn-nav node ...`), each test in its own domain.

mod common;

use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{client_node, context};
use ros2_client::qos::History;
use snn_nav_msgs::RosMessage;
use snn_nav_msgs::rcl_interfaces::Log;
use snn_nav_ros::rosout;
use snn_nav_testkit::{Running, inspect};

fn node(domain: u16, which: &str, ros_args: &[&str]) -> Running {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_snn-nav"));
    cmd.args(["node", which, "--ros-args"])
        .args(ros_args)
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env_remove("RUST_LOG")
        .env_remove("SNN_NAV_DDS_INTERFACES")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    Running::spawn(
        format!("snn-nav node {which}"),
        cmd,
        Duration::from_secs(60),
    )
}

/// Runs a node for `secs`, then stops it with SIGINT (as Ctrl-C does).
fn run_for(domain: u16, which: &str, ros_args: &[&str], secs: u64) -> Output {
    let mut p = node(domain, which, ros_args);
    std::thread::sleep(Duration::from_secs(secs));
    assert!(!p.poll(), "{which} exited early: {:?}", p.output());
    let ok = Command::new("kill")
        .args(["-INT", &p.id().to_string()])
        .status()
        .expect("kill")
        .success();
    assert!(ok);
    p.wait().clone()
}

/// `[SEVERITY] [seconds.nanoseconds] [name]: message`, as rcutils'
/// default `RCUTILS_CONSOLE_OUTPUT_FORMAT` prints it.
fn rcl_line(line: &str) -> Option<(&str, &str, &str)> {
    let rest = line.strip_prefix('[')?;
    let (severity, rest) = rest.split_once("] [")?;
    if !["DEBUG", "INFO", "WARN", "ERROR", "FATAL"].contains(&severity) {
        return None;
    }
    let (time, rest) = rest.split_once("] [")?;
    let (s, ns) = time.split_once('.')?;
    let digits = |t: &str, n: usize| t.len() == n && t.bytes().all(|b| b.is_ascii_digit());
    if !digits(s, 10) || !digits(ns, 9) {
        return None;
    }
    let (name, message) = rest.split_once("]: ")?;
    let name_ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.');
    name_ok.then_some((severity, name, message))
}

fn stderr_lines(out: &Output) -> Vec<String> {
    String::from_utf8_lossy(&out.stderr)
        .lines()
        .map(str::to_owned)
        .collect()
}

#[test]
fn an_idle_node_prints_a_handful_of_rcl_lines() {
    let out = run_for(
        172,
        "simulator",
        &["-p", "time_mode:=realtime", "-p", "realtime_factor:=1.0"],
        10,
    );
    assert!(out.status.success(), "{out:?}");
    let lines = stderr_lines(&out);
    let text = lines.join("\n");
    eprintln!("{} lines, {} bytes:\n{text}", lines.len(), out.stderr.len());
    assert!(lines.len() <= 10, "{} lines in 10 s:\n{text}", lines.len());
    for l in &lines {
        assert!(rcl_line(l).is_some(), "not in rcl's format: {l:?}");
    }
    assert!(
        lines
            .iter()
            .filter_map(|l| rcl_line(l))
            .any(|(s, n, m)| s == "INFO" && n == "simulator" && m.starts_with("simulator running")),
        "{text}"
    );
    assert!(!text.contains("No locators"), "{text}");
}

#[test]
fn dds_internals_stay_quiet_at_debug_unless_named() {
    let own = |name: &str| name == "reward";
    let out = run_for(173, "reward", &["--log-level", "debug"], 3);
    let lines = stderr_lines(&out);
    let text = lines.join("\n");
    for l in &lines {
        let (severity, name, _) = rcl_line(l).unwrap_or_else(|| panic!("{l:?}"));
        assert!(
            own(name) || severity == "WARN" || severity == "ERROR",
            "a DDS internal below WARN at --log-level debug: {l}"
        );
    }
    assert!(lines.len() <= 10, "{text}");

    let out = run_for(
        173,
        "reward",
        &["--log-level", "DEBUG", "--log-level", "rustdds:=debug"],
        3,
    );
    let lines = stderr_lines(&out);
    let rustdds_debug = lines
        .iter()
        .filter_map(|l| rcl_line(l))
        .filter(|(s, n, _)| *s == "DEBUG" && n.starts_with("rustdds."))
        .count();
    assert!(
        rustdds_debug > 10,
        "only {rustdds_debug} rustdds DEBUG lines with rustdds:=debug"
    );
    let ros2_client = lines
        .iter()
        .filter_map(|l| rcl_line(l))
        .filter(|(s, n, _)| n.starts_with("ros2_client.") && matches!(*s, "DEBUG" | "INFO"))
        .count();
    assert_eq!(ros2_client, 0, "ros2_client was not named");
}

#[test]
fn a_bad_log_level_is_an_error_naming_it() {
    for bad in ["loud", "rustdds:=chatty"] {
        let mut p = node(176, "reward", &["--log-level", bad]);
        let out = p.wait();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{bad}: {err}");
        assert!(err.contains(&format!("{bad:?}")), "{bad}: {err}");
    }
}

fn check_record(r: &Log) {
    assert_eq!(r.level, Log::INFO, "{r:?}");
    assert_eq!(r.name, "robot1.reward", "{r:?}");
    assert_eq!(r.msg, "reward node running mode=Lockstep", "{r:?}");
    assert!(r.file.ends_with("node.rs"), "{r:?}");
    assert!(r.function.starts_with("snn_nav_reward_node"), "{r:?}");
    assert!(r.line > 0 && r.stamp.sec > 1_600_000_000, "{r:?}");
}

#[test]
fn records_reach_a_ros2_client_subscriber_on_rosout() {
    const DOMAIN: u16 = 174;
    let ctx = context(DOMAIN);
    let mut me = client_node(&ctx, "/", "rosout_listener");
    let qos = rosout::qos().history(History::KeepLast { depth: 100 });
    let sub = me
        .subscription::<Log>("/rosout", Log::type_name(), qos)
        .unwrap();
    let _reward = node(DOMAIN, "reward", &["-r", "__ns:=/robot1"]);
    let t0 = Instant::now();
    let got = loop {
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "no record on /rosout within 20 s"
        );
        match sub.take().unwrap() {
            Some((r, _)) if r.name == "robot1.reward" => break r,
            Some(_) => {}
            None => std::thread::sleep(Duration::from_millis(10)),
        }
    };
    check_record(&got);
}

#[test]
fn cyclone_dds_echoes_rosout() {
    const DOMAIN: u16 = 175;
    let _reward = node(DOMAIN, "reward", &["-r", "__ns:=/robot1"]);
    // Transient local: the record logged at start-up comes from the
    // writer's history.
    std::thread::sleep(Duration::from_secs(2));
    let mut cmd = inspect(
        DOMAIN,
        &["echo", "/rosout", "--once", "--json", "--timeout", "20"],
    );
    cmd.env_remove("CYCLONEDDS_URI");
    let out = snn_nav_testkit::run_ok("ros2_inspect echo /rosout", cmd, Duration::from_secs(40));
    let v: serde_json::Value = serde_json::from_str(out.trim()).expect("one JSON record");
    let r = Log {
        stamp: snn_nav_msgs::builtin_interfaces::Time {
            sec: v["stamp"]["sec"].as_i64().unwrap() as i32,
            nanosec: v["stamp"]["nanosec"].as_u64().unwrap() as u32,
        },
        level: v["level"].as_u64().unwrap() as u8,
        name: v["name"].as_str().unwrap().into(),
        msg: v["msg"].as_str().unwrap().into(),
        file: v["file"].as_str().unwrap().into(),
        function: v["function"].as_str().unwrap().into(),
        line: v["line"].as_u64().unwrap() as u32,
    };
    check_record(&r);
}
