//! `snn-nav run --secure`: a throw-away SROS2 keystore for the experiment's
//! nodes, made by the project's keystore script (compiled in, so an
//! installed binary needs no source tree; it needs `bash` and `openssl`).

use std::path::Path;
use std::process::Command;

use anyhow::{Context as _, bail};
use snn_nav_ros::security::SecurityOptions;

/// `scripts/keystore.sh`, the one place that knows the keystore's layout
/// and the robot's permissions.
const KEYSTORE_SCRIPT: &str = include_str!("../../../scripts/keystore.sh");

/// Makes a keystore in `dir` with the enclaves of the experiment's nodes in
/// `namespace` (simulator, brain, and the launcher's listener as a viewer)
/// and returns settings that enforce security with it.
pub fn throwaway_keystore(dir: &Path, namespace: &str) -> anyhow::Result<SecurityOptions> {
    let script = dir.with_extension("keystore.sh");
    if let Some(parent) = dir.parent() {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("creating {}", parent.display()))?;
    }
    std::fs::write(&script, KEYSTORE_SCRIPT)
        .with_context(|| format!("writing {}", script.display()))?;
    let ns = namespace.trim_end_matches('/');
    let out = Command::new("bash")
        .arg(&script)
        .arg(dir)
        .args(["--enclave", &format!("{ns}/simulator")])
        .args(["--enclave", &format!("{ns}/brain")])
        .args(["--enclave", &format!("{ns}/launcher=viewer")])
        .output()
        .context("running bash for the keystore script")?;
    let _ = std::fs::remove_file(&script);
    if !out.status.success() {
        bail!(
            "making the keystore {}: {}",
            dir.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    Ok(SecurityOptions::enforce(dir))
}
