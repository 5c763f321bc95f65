//! The console of a node process, as rcl's, and the records that go to
//! `/rosout`.
//!
//! A node run by hand prints what an rclcpp node prints, on stderr:
//!
//! ```text
//! [INFO] [1734412345.123456789] [robot1.brain]: phase switched phase=test
//! ```
//!
//! that is rcutils' default `RCUTILS_CONSOLE_OUTPUT_FORMAT`,
//! `[{severity}] [{time}] [{name}]: {message}`: severity `DEBUG`, `INFO`,
//! `WARN`, `ERROR` or `FATAL`; wall-clock seconds and nanoseconds since
//! the Unix epoch; the logger name, which for the node's own records is the
//! node's logger name as rcl makes it (namespace and name joined by dots,
//! without the leading slash: `brain`, `robot1.brain`). Structured fields
//! of a `tracing` record follow the message as `key=value`. Records of
//! dependencies (rustdds, ros2-client, mio, anything through the `log`
//! crate) are named after their module path with dots
//! (`rustdds.dds.participant`), as rcl names its own loggers (`rcl`,
//! `rmw_fastrtps_cpp`).
//!
//! # Levels
//!
//! By default the node's own records (every `snn_nav*` crate) are shown at
//! INFO and above, and DDS internals (every other crate) at WARN and above.
//! `--ros-args --log-level LEVEL` (`debug`, `info`, `warn`, `error`,
//! `fatal`, any case, as rcl takes it) sets the node's level; dependencies
//! then stay at WARN, or at LEVEL when that is stricter. `--log-level
//! NAME:=LEVEL` sets one logger's level: the node's logger name (or a
//! parent of it, `robot1:=debug`), or a module path with `.` or `::`
//! (`rustdds:=debug`, `rustdds.rtps.writer:=info`); the longest match wins.
//! `--log-level` may be given several times; a later one for the same
//! name wins. tracing has no FATAL: `fatal` shows none of the node's
//! records (all of them are ERROR at most).
//!
//! Precedence, highest first: `RUST_LOG` (a developer override: when set
//! and not empty it replaces all of the rules above with an `EnvFilter`
//! of its directives), `--log-level NAME:=LEVEL`, `--log-level LEVEL`, the
//! defaults.
//!
//! # /rosout
//!
//! Every record of the node that passes the filter also goes to
//! `/rosout` as `rcl_interfaces/msg/Log` (see [`crate::rosout`]): through
//! a bounded queue, so logging never blocks the node.
//!
//! [`NodeProcess::from_args`](crate::process::NodeProcess::from_args)
//! installs all of this; the launcher and the in-process tests do not (they
//! keep their own subscriber, or none).

use std::borrow::Cow;
use std::fmt::{self, Write as _};
use std::io::Write as _;
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{SystemTime, UNIX_EPOCH};

use tracing::field::{Field, Visit};
use tracing::subscriber::Interest;
use tracing::{Event, Level, Metadata, Subscriber};
use tracing_log::{AsLog, NormalizeEvent};
use tracing_subscriber::filter::{EnvFilter, LevelFilter};
use tracing_subscriber::layer::{Context, Layer, SubscriberExt};

use crate::rosout;

/// A log severity as rcl names and numbers it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// `DEBUG` (10); also tracing's TRACE.
    Debug,
    /// `INFO` (20).
    Info,
    /// `WARN` (30).
    Warn,
    /// `ERROR` (40).
    Error,
    /// `FATAL` (50); tracing has no such level.
    Fatal,
}

impl Severity {
    /// Parses `debug`, `info`, `warn`, `error`, `fatal` in any case.
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "debug" => Some(Self::Debug),
            "info" => Some(Self::Info),
            "warn" => Some(Self::Warn),
            "error" => Some(Self::Error),
            "fatal" => Some(Self::Fatal),
            _ => None,
        }
    }

    /// The severity as rcutils prints it: `INFO`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Debug => "DEBUG",
            Self::Info => "INFO",
            Self::Warn => "WARN",
            Self::Error => "ERROR",
            Self::Fatal => "FATAL",
        }
    }

    /// The number `rcl_interfaces/msg/Log` gives it: DEBUG 10 ... FATAL 50.
    pub fn rcl_level(self) -> u8 {
        match self {
            Self::Debug => 10,
            Self::Info => 20,
            Self::Warn => 30,
            Self::Error => 40,
            Self::Fatal => 50,
        }
    }

    /// The severity of a tracing record (TRACE counts as DEBUG).
    pub fn of(level: &Level) -> Self {
        match *level {
            Level::ERROR => Self::Error,
            Level::WARN => Self::Warn,
            Level::INFO => Self::Info,
            _ => Self::Debug,
        }
    }

    /// The tracing filter that shows this severity and above.
    pub fn filter(self) -> LevelFilter {
        match self {
            Self::Debug => LevelFilter::DEBUG,
            Self::Info => LevelFilter::INFO,
            Self::Warn => LevelFilter::WARN,
            Self::Error => LevelFilter::ERROR,
            Self::Fatal => LevelFilter::OFF,
        }
    }
}

/// A `--log-level` value that is neither a level nor `NAME:=LEVEL`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "bad --log-level value {value:?}: expected debug, info, warn, error or fatal (any case), or NAME:=LEVEL"
)]
pub struct BadLogLevel {
    /// The value given.
    pub value: String,
}

/// The `--log-level` arguments of a command line.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LogLevels {
    /// `--log-level LEVEL`: the node's level.
    pub default: Option<Severity>,
    /// `--log-level NAME:=LEVEL`, in order, one per name (the last given).
    pub loggers: Vec<(String, Severity)>,
}

impl LogLevels {
    /// Adds one `--log-level` value: `LEVEL` or `NAME:=LEVEL`.
    pub fn add(&mut self, spec: &str) -> Result<(), BadLogLevel> {
        let bad = || BadLogLevel {
            value: spec.to_owned(),
        };
        match spec.split_once(":=") {
            None => self.default = Some(Severity::parse(spec).ok_or_else(bad)?),
            Some((name, level)) => {
                let name = name.trim();
                let level = Severity::parse(level).ok_or_else(bad)?;
                let valid = !name.is_empty()
                    && name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | ':'));
                if !valid {
                    return Err(bad());
                }
                self.loggers.retain(|(n, _)| n != name);
                self.loggers.push((name.to_owned(), level));
            }
        }
        Ok(())
    }
}

/// The logger name rcl gives node `name` in namespace `ns`: `brain` in
/// `/`, `robot1.brain` in `/robot1`, `a.b.brain` in `/a/b`.
pub fn logger_name(ns: &str, name: &str) -> String {
    let ns = ns.trim_matches('/');
    if ns.is_empty() {
        name.to_owned()
    } else {
        format!("{}.{name}", ns.replace('/', "."))
    }
}

/// Whether a record's target is one of this project's crates (the node's
/// own records) rather than a dependency's.
fn is_own(target: &str) -> bool {
    target.starts_with("snn_nav")
}

/// The levels resolved from [`LogLevels`] for one node.
#[derive(Debug, Clone)]
struct Rules {
    node: LevelFilter,
    deps: LevelFilter,
    /// Module-path prefixes (`::`-separated) and their levels.
    targets: Vec<(String, LevelFilter)>,
}

impl Rules {
    fn new(logger: &str, levels: &LogLevels) -> Self {
        let node_default = levels.default.unwrap_or(Severity::Info).filter();
        // Named levels for the node's logger or one of its parents
        // (`robot1:=debug` covers `robot1.brain`): the longest name wins.
        let node = levels
            .loggers
            .iter()
            .filter(|(n, _)| {
                logger == n
                    || logger
                        .strip_prefix(n.as_str())
                        .is_some_and(|r| r.starts_with('.'))
            })
            .max_by_key(|(n, _)| n.len())
            .map_or(node_default, |(_, s)| s.filter());
        let targets = levels
            .loggers
            .iter()
            .map(|(n, s)| (n.replace('.', "::"), s.filter()))
            .collect();
        Self {
            node,
            deps: node_default.min(LevelFilter::WARN),
            targets,
        }
    }

    fn level_for(&self, target: &str) -> LevelFilter {
        let named = self
            .targets
            .iter()
            .filter(|(p, _)| {
                target == p
                    || target
                        .strip_prefix(p.as_str())
                        .is_some_and(|r| r.starts_with("::"))
            })
            .max_by_key(|(p, _)| p.len());
        match named {
            Some((_, l)) => *l,
            None if is_own(target) => self.node,
            None => self.deps,
        }
    }

    fn enabled_for(&self, meta: &Metadata<'_>) -> bool {
        self.level_for(meta.target()) >= *meta.level()
    }
}

impl<S: Subscriber> Layer<S> for Rules {
    fn register_callsite(&self, meta: &'static Metadata<'static>) -> Interest {
        if meta.fields().field("log.target").is_some() {
            // One callsite per level for every `log` record: decided per
            // record, on its real target.
            Interest::sometimes()
        } else if self.enabled_for(meta) {
            Interest::always()
        } else {
            Interest::never()
        }
    }

    fn enabled(&self, meta: &Metadata<'_>, _cx: Context<'_, S>) -> bool {
        self.enabled_for(meta)
    }

    fn max_level_hint(&self) -> Option<LevelFilter> {
        self.targets
            .iter()
            .map(|(_, l)| *l)
            .chain([self.node, self.deps])
            .max()
    }
}

/// Where the console lines go.
#[derive(Clone, Default)]
pub enum Console {
    /// stderr, as rcutils writes by default.
    #[default]
    Stderr,
    /// Appended to a buffer (for tests).
    Buffer(Arc<Mutex<Vec<u8>>>),
    /// Nowhere.
    Discard,
}

impl Console {
    fn write_line(&self, line: &str) {
        match self {
            Self::Stderr => {
                let _ = std::io::stderr().lock().write_all(line.as_bytes());
            }
            Self::Buffer(b) => {
                if let Ok(mut b) = b.lock() {
                    b.extend_from_slice(line.as_bytes());
                }
            }
            Self::Discard => {}
        }
    }
}

/// What [`init_with`] installs.
#[derive(Clone)]
pub struct LogConfig {
    /// The node's namespace (`/`, `/robot1`).
    pub namespace: String,
    /// The node's name.
    pub name: String,
    /// `--log-level` arguments.
    pub levels: LogLevels,
    /// `RUST_LOG`'s value, which replaces the level rules when set.
    pub rust_log: Option<String>,
    /// Where console lines go.
    pub console: Console,
    /// Whether the node's records also go to `/rosout`.
    pub rosout: bool,
}

impl LogConfig {
    /// The configuration of a node process: stderr, `/rosout`, `RUST_LOG`
    /// from the environment.
    pub fn for_node(namespace: &str, name: &str, levels: &LogLevels) -> Self {
        Self {
            namespace: namespace.to_owned(),
            name: name.to_owned(),
            levels: levels.clone(),
            rust_log: std::env::var("RUST_LOG")
                .ok()
                .filter(|v| !v.trim().is_empty()),
            console: Console::Stderr,
            rosout: true,
        }
    }
}

/// Installs the console and `/rosout` logging of node `name` in `namespace`
/// as the process's global subscriber (once: later calls, or a process
/// that already has a global subscriber, change nothing and return false).
pub fn init(namespace: &str, name: &str, levels: &LogLevels) -> bool {
    init_with(LogConfig::for_node(namespace, name, levels))
}

/// [`init`] with every setting given.
pub fn init_with(config: LogConfig) -> bool {
    let logger = logger_name(&config.namespace, &config.name);
    let rules = Rules::new(&logger, &config.levels);
    let mut notice = None;
    let filter: Box<dyn Layer<tracing_subscriber::Registry> + Send + Sync> =
        match config.rust_log.as_deref().map(EnvFilter::try_new) {
            Some(Ok(f)) => Box::new(f),
            Some(Err(e)) => {
                notice = Some(format!(
                    "RUST_LOG={:?} is not a valid filter ({e}); using the --log-level rules",
                    config.rust_log.as_deref().unwrap_or_default()
                ));
                Box::new(rules)
            }
            None => Box::new(rules),
        };
    let layer = NodeLayer {
        logger: logger.clone(),
        console: config.console.clone(),
        rosout: config.rosout,
    };
    let subscriber = tracing_subscriber::registry().with(filter).with(layer);
    if tracing::subscriber::set_global_default(subscriber).is_err() {
        return false;
    }
    let _ = CONSOLE.set(config.console.clone());
    // `log` records (rustdds, ros2-client, mio) into tracing, skipped early
    // above the most verbose level that any rule enables.
    let _ = tracing_log::LogTracer::builder()
        .with_max_level(LevelFilter::current().as_log())
        .init();
    if config.rosout {
        rosout::install(&crate::names::fully_qualified(
            &config.namespace,
            &config.name,
        ));
    }
    if let Some(n) = notice {
        config
            .console
            .write_line(&format_line(Severity::Warn, SystemTime::now(), &logger, &n));
    }
    true
}

/// One console line (with its newline) in rcutils' default format.
pub fn format_line(severity: Severity, time: SystemTime, name: &str, message: &str) -> String {
    let t = time.duration_since(UNIX_EPOCH).unwrap_or_default();
    format!(
        "[{}] [{}.{:09}] [{name}]: {message}\n",
        severity.name(),
        t.as_secs(),
        t.subsec_nanos()
    )
}

/// The message of a record and its other fields, `key=value`.
#[derive(Default)]
struct Text {
    message: String,
    fields: String,
}

impl Text {
    fn field_name(&mut self, field: &Field) -> bool {
        if field.name().starts_with("log.") {
            return false; // the `log` bridge's metadata, already used
        }
        let _ = write!(self.fields, " {}=", field.name());
        true
    }

    fn joined(self) -> String {
        if self.fields.is_empty() {
            self.message
        } else if self.message.is_empty() {
            self.fields.trim_start().to_owned()
        } else {
            self.message + &self.fields
        }
    }
}

impl Visit for Text {
    fn record_str(&mut self, field: &Field, value: &str) {
        if field.name() == "message" {
            self.message.push_str(value);
        } else if self.field_name(field) {
            if value.is_empty() || value.contains(|c: char| c.is_whitespace() || c == '=') {
                let _ = write!(self.fields, "{value:?}");
            } else {
                self.fields.push_str(value);
            }
        }
    }

    fn record_debug(&mut self, field: &Field, value: &dyn fmt::Debug) {
        if field.name() == "message" {
            let _ = write!(self.message, "{value:?}");
        } else if self.field_name(field) {
            let _ = write!(self.fields, "{value:?}");
        }
    }
}

/// What [`is_known_noise`] needs to know about this process's
/// participants.
struct OwnParticipants {
    /// GUID prefixes, as rustdds prints them.
    prefixes: Vec<String>,
    /// Participants being built: until they are known, their records wait.
    building: usize,
    /// Held-back records: the reader's GUID prefix and the console line.
    pending: Vec<(String, String)>,
}

static OWN: Mutex<OwnParticipants> = Mutex::new(OwnParticipants {
    prefixes: Vec::new(),
    building: 0,
    pending: Vec::new(),
});

/// The console of the installed logger, for held-back records.
static CONSOLE: OnceLock<Console> = OnceLock::new();

/// A participant of this process under construction: rustdds' event loop
/// starts inside `DomainParticipantBuilder::build`, before the GUID is
/// known, so records about its readers are held back until
/// [`ParticipantBuild::built`] names it, or it is dropped.
pub(crate) struct ParticipantBuild(());

impl ParticipantBuild {
    /// Call before `DomainParticipantBuilder::build`.
    pub(crate) fn start() -> Self {
        if let Ok(mut o) = OWN.lock() {
            o.building += 1;
        }
        Self(())
    }

    /// The participant that was built.
    pub(crate) fn built(self, dp: &rustdds::DomainParticipant) {
        if let Ok(mut o) = OWN.lock() {
            o.prefixes
                .push(format!("{:?}", rustdds::RTPSEntity::guid(dp).prefix));
        }
    }
}

impl Drop for ParticipantBuild {
    fn drop(&mut self) {
        let Ok(mut o) = OWN.lock() else { return };
        o.building -= 1;
        if o.building > 0 {
            return;
        }
        let pending = std::mem::take(&mut o.pending);
        for (prefix, line) in pending {
            if !o.prefixes.contains(&prefix)
                && let Some(c) = CONSOLE.get()
            {
                c.write_line(&line);
            }
        }
    }
}

const NO_LOCATORS: &str =
    "send_message_to_readers: No locators for RtpsReaderProxy { remote_reader_guid: GUID {";

/// The one rustdds record that the console drops: rustdds 0.15.1 matches a
/// participant's writers with its own builtin readers
/// (`rtps/dp_event_loop.rs`, `DPEventLoop::update_participant`, called
/// for our own GUID prefix after `Discovery::initialize_participant`,
/// although a comment there says self-matching is skipped). Those reader
/// proxies take our own metatraffic locators, which in loopback scope are
/// 127.0.0.1 only: `RtpsReaderProxy::normalize_loopback` moves them into
/// the same-host bucket, which `DefaultRouteSelector::select`
/// (`rtps/transmit.rs`) uses only once a packet from that participant has
/// come from a loopback address, and none ever comes from ourselves;
/// `lo` has no multicast, so there is no multicast locator either. Every
/// heartbeat to those proxies then ends in `Writer::send_message_to_readers`
/// (`rtps/writer.rs`, the fallback route with neither locator) and logs
/// this WARN, about 2 KB, dozens of times a second. Nothing is lost: the
/// participant reaches its own endpoints locally. Only the record about a
/// reader of one of this process's own participants is dropped; the same
/// record about a remote reader is kept.
///
/// Returns what to do with the record: `None` to print it, `Some(None)` to
/// drop it, `Some(Some(prefix))` to hold it back until the participants
/// being built are known.
fn is_known_noise(meta: &Metadata<'_>, message: &str) -> Option<Option<String>> {
    if *meta.level() != Level::WARN {
        return None;
    }
    if meta.target() == "rustdds::rtps::dp_event_loop" {
        return is_secure_self_match(message).then_some(None);
    }
    if meta.target() != "rustdds::rtps::writer" {
        return None;
    }
    let rest = message.strip_prefix(NO_LOCATORS)?;
    let prefix = rest.get(..24)?;
    let o = OWN.lock().ok()?;
    if o.prefixes.iter().any(|p| p == prefix) {
        Some(None)
    } else if o.building > 0 {
        Some(Some(prefix.to_owned()))
    } else {
        None
    }
}

/// The other self-matching record: a secured participant (DDS Security
/// on) matches its own builtin endpoints as above, finds no remote
/// security info for them and warns, once per builtin endpoint (about 24
/// lines at start-up), that local and remote "have incompatible security,
/// ignoring the remote" (`DPEventLoop::update_participant` in rustdds
/// 0.15.1). Dropped only when both GUIDs carry the same prefix, that is,
/// when the "remote" is the participant itself.
fn is_secure_self_match(message: &str) -> bool {
    let Some(body) = message.strip_suffix("have incompatible security, ignoring the remote.")
    else {
        return false;
    };
    let prefix_after = |tag: &str| {
        body.find(tag)
            .and_then(|i| body.get(i + tag.len()..i + tag.len() + 24))
    };
    let local = prefix_after("Local reader GUID {").or_else(|| prefix_after("Local writer GUID {"));
    let remote =
        prefix_after("remote writer GUID {").or_else(|| prefix_after("remote reader GUID {"));
    matches!((local, remote), (Some(l), Some(r)) if l == r)
}

fn hold_back(prefix: String, line: String, console: &Console) {
    let Ok(mut o) = OWN.lock() else { return };
    if o.prefixes.contains(&prefix) {
        return;
    }
    if o.building == 0 {
        // Built (and not ours) since is_known_noise looked.
        return console.write_line(&line);
    }
    if o.pending.len() < 64 {
        o.pending.push((prefix, line));
    }
}

/// Formats the records that pass the filter, writes them to the console
/// and hands the node's own to `/rosout`.
struct NodeLayer {
    logger: String,
    console: Console,
    rosout: bool,
}

impl<S: Subscriber> Layer<S> for NodeLayer {
    fn on_event(&self, event: &Event<'_>, _cx: Context<'_, S>) {
        let normalized = event.normalized_metadata();
        let meta = normalized.as_ref().unwrap_or_else(|| event.metadata());
        let mut text = Text::default();
        event.record(&mut text);
        let noise = is_known_noise(meta, &text.message);
        if let Some(None) = noise {
            return;
        }
        let text = text.joined();
        let severity = Severity::of(meta.level());
        let own = is_own(meta.target());
        let name: Cow<'_, str> = if own {
            Cow::Borrowed(&self.logger)
        } else {
            Cow::Owned(meta.target().replace("::", "."))
        };
        let now = SystemTime::now();
        let line = format_line(severity, now, &name, &text);
        if let Some(Some(prefix)) = noise {
            return hold_back(prefix, line, &self.console);
        }
        self.console.write_line(&line);
        if own && self.rosout && meta.target() != rosout::OWN_TARGET {
            rosout::offer(rosout::record(severity, now, &name, text, meta));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn severities_as_rcl() {
        assert_eq!(Severity::parse("DEBUG"), Some(Severity::Debug));
        assert_eq!(Severity::parse("Info"), Some(Severity::Info));
        assert_eq!(Severity::parse("warn"), Some(Severity::Warn));
        assert_eq!(Severity::parse("fatal"), Some(Severity::Fatal));
        assert_eq!(Severity::parse("loud"), None);
        assert_eq!(Severity::Warn.rcl_level(), 30);
        assert_eq!(Severity::of(&Level::TRACE), Severity::Debug);
    }

    #[test]
    fn only_a_secured_participants_match_with_itself_is_dropped() {
        let own = "Local reader GUID {c65fb3137e48bd46fed620aa EntityId::SPDP_BUILTIN_PARTICIPANT_READER} and remote writer GUID {c65fb3137e48bd46fed620aa EntityId::SPDP_BUILTIN_PARTICIPANT_WRITER} have incompatible security, ignoring the remote.";
        let other = "Local writer GUID {c65fb3137e48bd46fed620aa EntityId {[0, 0, 9] EntityKind::WRITER_NO_KEY_USER_DEFINED}} and remote reader GUID {a2418f9ac32ee3c190484b27 EntityId {[0, 0, 7] EntityKind::READER_NO_KEY_USER_DEFINED}} have incompatible security, ignoring the remote.";
        assert!(is_secure_self_match(own));
        assert!(!is_secure_self_match(other));
        assert!(!is_secure_self_match(
            "have incompatible security, ignoring the remote."
        ));
    }

    #[test]
    fn logger_names_as_rcl() {
        assert_eq!(logger_name("/", "brain"), "brain");
        assert_eq!(logger_name("/robot1", "brain"), "robot1.brain");
        assert_eq!(logger_name("/a/b/", "sim"), "a.b.sim");
    }

    #[test]
    fn line_format_is_rcutils_default() {
        let t = UNIX_EPOCH + std::time::Duration::new(1_734_412_345, 123_456_789);
        assert_eq!(
            format_line(Severity::Info, t, "brain", "hello x=1"),
            "[INFO] [1734412345.123456789] [brain]: hello x=1\n"
        );
        let t = UNIX_EPOCH + std::time::Duration::new(1_734_412_345, 5);
        assert!(
            format_line(Severity::Warn, t, "a.b", "m")
                .starts_with("[WARN] [1734412345.000000005] [a.b]: ")
        );
    }

    fn rules(args: &[&str]) -> Rules {
        let mut l = LogLevels::default();
        for a in args {
            l.add(a).unwrap();
        }
        Rules::new("robot1.brain", &l)
    }

    #[test]
    fn default_levels() {
        let r = rules(&[]);
        assert_eq!(r.level_for("snn_nav_brain_node::node"), LevelFilter::INFO);
        assert_eq!(r.level_for("snn_nav"), LevelFilter::INFO);
        assert_eq!(r.level_for("rustdds::rtps::writer"), LevelFilter::WARN);
        assert_eq!(r.level_for("ros2_client"), LevelFilter::WARN);
        assert_eq!(r.level_for("mio::poll"), LevelFilter::WARN);
    }

    #[test]
    fn node_level_leaves_dependencies_at_warn_unless_stricter() {
        let r = rules(&["debug"]);
        assert_eq!(r.level_for("snn_nav_brain_node"), LevelFilter::DEBUG);
        assert_eq!(r.level_for("rustdds"), LevelFilter::WARN);
        let r = rules(&["error"]);
        assert_eq!(r.level_for("rustdds"), LevelFilter::ERROR);
        let r = rules(&["fatal"]);
        assert_eq!(r.level_for("snn_nav_brain_node"), LevelFilter::OFF);
    }

    #[test]
    fn named_levels() {
        let r = rules(&["debug", "rustdds:=debug", "rustdds.rtps.writer:=error"]);
        assert_eq!(r.level_for("rustdds::dds::participant"), LevelFilter::DEBUG);
        assert_eq!(r.level_for("rustdds::rtps::writer"), LevelFilter::ERROR);
        assert_eq!(r.level_for("rustdds_other"), LevelFilter::WARN);
        assert_eq!(r.level_for("ros2_client::node"), LevelFilter::WARN);
        let r = rules(&["robot1.brain:=warn"]);
        assert_eq!(r.level_for("snn_nav_brain_node::node"), LevelFilter::WARN);
        let r = rules(&["robot1:=debug"]);
        assert_eq!(r.level_for("snn_nav_brain_node::node"), LevelFilter::DEBUG);
        let r = rules(&["robot1.brain:=warn", "robot1:=debug"]);
        assert_eq!(r.level_for("snn_nav_brain_node::node"), LevelFilter::WARN);
        let r = rules(&["other.brain:=debug"]);
        assert_eq!(r.level_for("snn_nav_brain_node::node"), LevelFilter::INFO);
    }

    #[test]
    fn log_level_values() {
        let mut l = LogLevels::default();
        l.add("rustdds:=debug").unwrap();
        l.add("rustdds:=info").unwrap();
        assert_eq!(l.loggers, vec![("rustdds".into(), Severity::Info)]);
        for bad in [
            "",
            "loud",
            "rustdds:=",
            ":=debug",
            "a b:=info",
            "rustdds=debug",
        ] {
            let e = l.add(bad).unwrap_err();
            assert_eq!(e.value, bad);
            assert!(e.to_string().contains(&format!("{bad:?}")), "{e}");
        }
    }
}
