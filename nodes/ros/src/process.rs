//! A node as an operating-system process: its command line
//! (`--dds-interfaces`, then `--ros-args ...` as `ros2 run` passes them),
//! logging, the DDS domain and scope, and a runtime.

use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches, Parser};
use ros2_client::Context;

use crate::args::{ArgsError, RosArgs};
use crate::dds::{DdsError, DdsScope, domain_id_from_env};
use crate::security::SecurityOptions;

/// Why a node process could not start.
#[derive(Debug, thiserror::Error)]
pub enum ProcessError {
    /// The ROS arguments are malformed.
    #[error(transparent)]
    Args(#[from] ArgsError),
    /// The domain or interface scope is malformed.
    #[error(transparent)]
    Dds(#[from] DdsError),
    /// The program's own options are malformed (or help was asked for).
    #[error("{0}")]
    Cli(String),
    /// DDS Security refused (Enforce without valid files, or bad files).
    #[error(transparent)]
    Security(#[from] crate::security::SecurityError),
    /// The runtime could not start.
    #[error("cannot start the runtime: {0}")]
    Runtime(#[from] std::io::Error),
}

#[derive(Parser, Debug)]
#[command(
    version,
    about = "An snn-nav ROS 2 node. ROS arguments follow --ros-args."
)]
struct Cli {
    /// Interfaces DDS may use: `loopback` (default), `all`, or local IP
    /// addresses separated by commas. Also read from SNN_NAV_DDS_INTERFACES.
    #[arg(long)]
    dds_interfaces: Option<String>,
}

/// A node process's settings.
#[derive(Debug, Clone)]
pub struct NodeProcess {
    /// The `--ros-args` part.
    pub ros: RosArgs,
    /// Interfaces DDS may use.
    pub scope: DdsScope,
    /// `ROS_DOMAIN_ID`.
    pub domain: u16,
    /// `__ns`, or `/`.
    pub namespace: String,
    /// `__node`, or the default name.
    pub name: String,
}

impl NodeProcess {
    /// Parses `args` (without the program name) for the node whose default
    /// name is `default_name`, and starts logging: the console as rcl's,
    /// levels from `--log-level` (or `RUST_LOG`), the node's records also
    /// on `/rosout` once its [`RosNode`](crate::RosNode) exists (see
    /// [`crate::logging`]). `None`: `--help` or `--version` was asked for
    /// and printed, and the process should exit with success.
    pub fn from_args(
        program: &'static str,
        default_name: &str,
        args: impl IntoIterator<Item = String>,
    ) -> Result<Option<Self>, ProcessError> {
        let (ros, rest) = RosArgs::split(args)?;
        let command = Cli::command()
            .name(program)
            .about(format!(
                "The snn-nav {default_name} node. ROS arguments follow --ros-args, as `ros2 run` passes them."
            ))
            .after_help(ros_help(default_name));
        let matches = match command
            .try_get_matches_from(std::iter::once(program.to_owned()).chain(rest))
        {
            Ok(m) => m,
            Err(e)
                if matches!(
                    e.kind(),
                    clap::error::ErrorKind::DisplayHelp | clap::error::ErrorKind::DisplayVersion
                ) =>
            {
                print!("{e}");
                return Ok(None);
            }
            Err(e) => {
                let text = e.to_string();
                let text = text.strip_prefix("error: ").unwrap_or(&text);
                return Err(ProcessError::Cli(text.trim_end().to_owned()));
            }
        };
        let cli = Cli::from_arg_matches(&matches).map_err(|e| ProcessError::Cli(e.to_string()))?;
        let namespace = ros.namespace.clone().unwrap_or_else(|| "/".into());
        let name = ros.node_name.clone().unwrap_or_else(|| default_name.into());
        crate::logging::init(&namespace, &name, &ros.log_levels);
        let scope = match &cli.dds_interfaces {
            Some(s) => DdsScope::parse(s)?,
            None => DdsScope::from_env()?,
        };
        Ok(Some(Self {
            namespace,
            name,
            domain: domain_id_from_env()?,
            scope,
            ros,
        }))
    }

    /// Runs a node: `node` gets a ROS 2 context on the process's domain and
    /// scope (and the process's settings) and runs on a fresh
    /// [`runtime`](Self::runtime). The runtime, with every task the node
    /// spawned and the subscriptions they hold, ends before the DDS
    /// participant does, so that rustdds removes those readers cleanly
    /// (else it logs `Cannot remove Reader ...` errors at every exit).
    pub fn run<T, E, F, Fut>(self, node: F) -> Result<T, E>
    where
        F: FnOnce(Context, Self) -> Fut,
        Fut: Future<Output = Result<T, E>>,
        E: From<ProcessError>,
    {
        let rt = Self::runtime()?;
        let (ctx, _) = crate::security::context(
            self.domain,
            &self.scope,
            &SecurityOptions::from_env(),
            &self.enclave(),
        )
        .map_err(ProcessError::from)?;
        let out = rt.block_on(node(ctx.clone(), self));
        drop(rt);
        drop(ctx);
        out
    }

    /// The node's DDS Security enclave: `--enclave`, else its fully
    /// qualified name (`/brain`, `/robot1/brain`), whose folder
    /// `scripts/keystore.sh` makes.
    pub fn enclave(&self) -> String {
        self.ros
            .enclave
            .clone()
            .unwrap_or_else(|| crate::names::fully_qualified(&self.namespace, &self.name))
    }

    /// A runtime for the node: two worker threads, timers and I/O.
    pub fn runtime() -> Result<tokio::runtime::Runtime, ProcessError> {
        Ok(tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()?)
    }
}

/// What `--help` says after the program's own options: the ROS arguments
/// and where the node's parameters are documented.
fn ros_help(node: &str) -> String {
    format!(
        "ROS arguments (after --ros-args, up to -- or the end):
  -r, --remap FROM:=TO       remap a topic or service name; __ns:=/robot1 sets the
                             namespace, __node:=NAME the node's name
  -p, --param NAME:=VALUE    set a parameter (dotted names: decoding.turn_gain:=25.0)
  --params-file FILE         a ROS 2 parameter file (YAML, `{node}:` or `/**:` sections)
  --log-level [NAME:=]LEVEL  debug, info, warn, error or fatal, for the node or a logger
  -e, --enclave PATH         the DDS Security enclave (with ROS_SECURITY_ENABLE=true)

Parameters: `snn-nav params {node}` lists them with types, units and ranges
(also docs/parameters.md); the shipped defaults are config/{node}.yaml.
Environment: ROS_DOMAIN_ID (default 0), SNN_NAV_DDS_INTERFACES (default loopback),
ROS_SECURITY_ENABLE, ROS_SECURITY_STRATEGY, ROS_SECURITY_KEYSTORE.
"
    )
}

/// The exit code of a node process's result, after printing an error as
/// `PROGRAM: error: ...` with its causes (never a backtrace).
pub fn exit_code(program: &str, result: anyhow::Result<()>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{program}: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
