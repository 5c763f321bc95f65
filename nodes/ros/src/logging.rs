//! Logging set-up shared by the node binaries: `tracing` to stderr, level
//! from `--ros-args --log-level`, else `RUST_LOG`, else `info`.

/// Installs the global subscriber (once; later calls do nothing).
pub fn init(level: Option<&str>) {
    let filter = match level {
        Some(l) => tracing_subscriber::EnvFilter::new(l),
        None => tracing_subscriber::EnvFilter::try_from_default_env()
            .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
    };
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .try_init();
}
