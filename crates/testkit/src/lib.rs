//! Test helpers shared by the integration tests (a dev-dependency only):
//! child processes that are drained and killed at a deadline, the
//! project's Python inspection tool (`scripts/ros2_inspect.py`, PyPI
//! `cyclonedds`) and the eProsima Fast DDS test peer
//! (`target/fastdds-peer/snn-nav-fastdds-peer`), both run on loopback in a
//! given domain. And the process's own UDP sockets, from `/proc`.

use std::collections::HashSet;
use std::io::Read;
use std::net::{IpAddr, Ipv4Addr, Ipv6Addr, SocketAddr};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::thread;
use std::time::{Duration, Instant};

/// The repository root.
pub fn repo_root() -> PathBuf {
    // This crate lives in crates/testkit.
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("repository root")
        .to_owned()
}

/// The venv's Python; panics with the fix when the venv is missing.
pub fn python() -> PathBuf {
    let python = repo_root().join(".venv/bin/python");
    assert!(
        python.exists(),
        "{} is missing: run scripts/setup-python.sh first (it creates .venv/ with \
         cyclonedds==11.0.1, which the interop tests need)",
        python.display()
    );
    python
}

/// `ros2_inspect.py ARGS` in `domain`, loopback only (the tool's default
/// Cyclone configuration), output piped.
pub fn inspect(domain: u16, args: &[&str]) -> Command {
    let mut cmd = Command::new(python());
    cmd.arg(repo_root().join("scripts/ros2_inspect.py"))
        .args(args)
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env_remove("CYCLONEDDS_URI")
        .env("PYTHONUNBUFFERED", "1")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    cmd
}

/// The Fast DDS test peer binary; panics with the fix when it is missing.
pub fn fastdds_peer() -> PathBuf {
    let peer = repo_root().join("target/fastdds-peer/snn-nav-fastdds-peer");
    assert!(
        peer.exists(),
        "{} is missing: run scripts/setup-fastdds.sh first (it installs Debian's \
         libfastrtps-dev when needed and builds the peer from tests/fastdds/; \
         scripts/test.sh runs it), which the Fast DDS interop tests need",
        peer.display()
    );
    peer
}

/// `snn-nav-fastdds-peer ARGS` in `domain` (always loopback only), output
/// piped. Fast DDS settings from the environment that could widen the
/// network (a discovery server, XML profiles) are removed.
pub fn fastdds(domain: u16, args: &[&str]) -> Command {
    let mut cmd = Command::new(fastdds_peer());
    cmd.args(args)
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env_remove("ROS_DISCOVERY_SERVER")
        .env_remove("FASTRTPS_DEFAULT_PROFILES_FILE")
        .env_remove("FASTDDS_DEFAULT_PROFILES_FILE")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    cmd
}

/// A child process whose output is drained by threads (so it never blocks
/// on a full pipe) and that is killed if it outlives its deadline.
pub struct Running {
    what: String,
    child: Child,
    stdout: Option<thread::JoinHandle<String>>,
    stderr: Option<thread::JoinHandle<String>>,
    deadline: Instant,
    timeout: Duration,
    output: Option<Output>,
}

impl Running {
    /// Starts `cmd` (its stdout and stderr must be piped), to be done
    /// within `timeout`.
    pub fn spawn(what: impl Into<String>, mut cmd: Command, timeout: Duration) -> Running {
        let what = what.into();
        let mut child = cmd
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {what}: {e}"));
        let drain = |mut pipe: Box<dyn Read + Send>| {
            thread::spawn(move || {
                let mut s = String::new();
                let _ = pipe.read_to_string(&mut s);
                s
            })
        };
        let stdout = child.stdout.take().map(|p| drain(Box::new(p)));
        let stderr = child.stderr.take().map(|p| drain(Box::new(p)));
        Running {
            what,
            child,
            stdout,
            stderr,
            deadline: Instant::now() + timeout,
            timeout,
            output: None,
        }
    }

    /// What it is, as given to [`Running::spawn`].
    pub fn what(&self) -> &str {
        &self.what
    }

    /// Its output, once it has exited.
    pub fn output(&self) -> Option<&Output> {
        self.output.as_ref()
    }

    /// The process id.
    pub fn id(&self) -> u32 {
        self.child.id()
    }

    /// Whether it has exited (collecting its output); kills it and panics
    /// once past its deadline.
    pub fn poll(&mut self) -> bool {
        if self.output.is_some() {
            return true;
        }
        let status = match self.child.try_wait().expect("try_wait") {
            Some(status) => status,
            None if Instant::now() < self.deadline => return false,
            None => {
                let _ = self.child.kill();
                let _ = self.child.wait();
                let err = self.stderr.take().map(|h| h.join().unwrap_or_default());
                panic!(
                    "{} did not finish within {:?}; stderr:\n{}",
                    self.what,
                    self.timeout,
                    err.unwrap_or_default()
                );
            }
        };
        let join = |h: Option<thread::JoinHandle<String>>| {
            h.map(|h| h.join().unwrap_or_default()).unwrap_or_default()
        };
        self.output = Some(Output {
            status,
            stdout: join(self.stdout.take()).into_bytes(),
            stderr: join(self.stderr.take()).into_bytes(),
        });
        true
    }

    /// Waits for it to exit (or panics at the deadline).
    pub fn wait(&mut self) -> &Output {
        while !self.poll() {
            thread::sleep(Duration::from_millis(10));
        }
        self.output.as_ref().expect("finished")
    }

    /// Its stdout once finished, after checking that it succeeded.
    pub fn stdout(&mut self) -> String {
        let what = self.what.clone();
        let out = self.wait();
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(
            out.status.success(),
            "{what} failed ({}):\nstdout:\n{stdout}\nstderr:\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
        stdout
    }

    /// Kills it now (SIGKILL), if still running.
    pub fn kill(&mut self) {
        if self.output.is_none() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        self.kill();
    }
}

/// Runs `cmd` to completion within `timeout` and returns its stdout,
/// panicking (with its stderr) if it fails.
pub fn run_ok(what: &str, cmd: Command, timeout: Duration) -> String {
    Running::spawn(what, cmd, timeout).stdout()
}

/// The inodes of the sockets this process holds open (`/proc/self/fd`).
fn own_socket_inodes() -> HashSet<u64> {
    let mut inodes = HashSet::new();
    for entry in std::fs::read_dir("/proc/self/fd").expect("/proc/self/fd") {
        let Ok(entry) = entry else { continue };
        // An fd closed since the listing has no link any more.
        let Ok(target) = std::fs::read_link(entry.path()) else {
            continue;
        };
        let t = target.to_string_lossy();
        if let Some(n) = t.strip_prefix("socket:[").and_then(|r| r.strip_suffix(']')) {
            inodes.insert(n.parse().expect("socket inode"));
        }
    }
    inodes
}

/// A local address of `/proc/net/udp*`: the IPv4 address in hex as one
/// host-order word, IPv6 as four; then the port.
pub fn parse_proc_net_address(s: &str) -> SocketAddr {
    let (ip, port) = s.split_once(':').expect("ADDR:PORT");
    let port = u16::from_str_radix(port, 16).expect("port");
    let word = |i: usize| u32::from_str_radix(&ip[8 * i..8 * i + 8], 16).expect("address word");
    let ip = if ip.len() == 8 {
        IpAddr::V4(Ipv4Addr::from(word(0).to_ne_bytes()))
    } else {
        let mut b = [0u8; 16];
        for i in 0..4 {
            b[4 * i..4 * i + 4].copy_from_slice(&word(i).to_ne_bytes());
        }
        IpAddr::V6(Ipv6Addr::from(b))
    };
    SocketAddr::new(ip, port)
}

/// The local addresses of this process's UDP sockets (IPv4 and IPv6),
/// sorted: the socket inodes of `/proc/self/fd` looked up in
/// `/proc/net/udp` and `/proc/net/udp6`.
pub fn own_udp_sockets() -> Vec<SocketAddr> {
    let own = own_socket_inodes();
    let mut found = Vec::new();
    for table in ["/proc/net/udp", "/proc/net/udp6"] {
        let text = std::fs::read_to_string(table).unwrap_or_default();
        for line in text.lines().skip(1) {
            let f: Vec<&str> = line.split_whitespace().collect();
            let inode: u64 = f[9].parse().expect("inode column");
            if own.contains(&inode) {
                found.push(parse_proc_net_address(f[1]));
            }
        }
    }
    found.sort();
    found
}

/// The first JSON object line of `r`'s stdout (the tools print one object
/// per line: `ros2_inspect.py echo --json`, the Fast DDS peer), once it
/// has exited successfully.
pub fn first_json(r: &mut Running) -> serde_json::Value {
    let out = r.stdout();
    let line = out
        .lines()
        .find(|l| l.starts_with('{'))
        .unwrap_or_else(|| panic!("{}: no JSON line in {out:?}", r.what()));
    serde_json::from_str(line).unwrap_or_else(|e| panic!("{}: bad JSON {line:?}: {e}", r.what()))
}

/// The number at dotted `path` in `v` (`""`: `v` itself). The tools write
/// non-finite floats as the strings "inf", "-inf" and "nan".
pub fn json_f64(v: &serde_json::Value, path: &str) -> f64 {
    let mut x = v;
    for p in path.split('.').filter(|p| !p.is_empty()) {
        x = &x[p];
    }
    match x {
        serde_json::Value::Number(n) => n.as_f64().expect("a JSON number is an f64"),
        serde_json::Value::String(s) if s == "inf" => f64::INFINITY,
        serde_json::Value::String(s) if s == "-inf" => f64::NEG_INFINITY,
        serde_json::Value::String(s) if s == "nan" => f64::NAN,
        other => panic!("{path}: not a number: {other} in {v}"),
    }
}

/// The remote user endpoints `dp` has discovered, readers and writers, as
/// (GUID, topic name): what a participant knows of the others' topics.
pub fn discovered_endpoints(dp: &rustdds::DomainParticipant) -> Vec<(rustdds::GUID, String)> {
    dp.discovered_readers()
        .iter()
        .map(|r| {
            (
                r.reader_proxy.remote_reader_guid,
                r.subscription_topic_data.topic_name().clone(),
            )
        })
        .chain(dp.discovered_writers().iter().map(|w| {
            (
                w.writer_proxy.remote_writer_guid,
                w.publication_topic_data.topic_name.clone(),
            )
        }))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proc_net_addresses_parse() {
        let p = parse_proc_net_address;
        assert_eq!(p("0100007F:1CF2"), "127.0.0.1:7410".parse().unwrap());
        assert_eq!(p("00000000:0000"), "0.0.0.0:0".parse().unwrap());
        assert_eq!(
            p("00000000000000000000000001000000:0035"),
            "[::1]:53".parse().unwrap()
        );
    }

    #[test]
    fn a_bound_socket_is_listed() {
        let s = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
        assert!(own_udp_sockets().contains(&s.local_addr().unwrap()));
    }
}
