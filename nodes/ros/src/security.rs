//! DDS Security the way ROS 2 does it (SROS2): participants that
//! authenticate with an enclave's identity certificate, are granted topics
//! by signed permissions, and encrypt what the domain's governance says.
//!
//! The settings are rcl's environment variables:
//!
//! | variable | meaning |
//! |---|---|
//! | `ROS_SECURITY_ENABLE` | `true` turns security on (anything else: off) |
//! | `ROS_SECURITY_STRATEGY` | `Enforce`: refuse to start without valid security files; anything else (`Permissive`, the default): start unsecured, with a warning, when the enclave's files are missing |
//! | `ROS_SECURITY_KEYSTORE` | the keystore folder (`scripts/keystore.sh` makes one) |
//! | `ROS_SECURITY_ENCLAVE_OVERRIDE` | an enclave that replaces the one the node asked for |
//!
//! The enclave is rcl's `--ros-args --enclave /name`, which the caller
//! passes in (by convention the node's fully qualified name, e.g.
//! `/robot1/brain`); its folder is `<keystore>/enclaves<enclave>`, holding
//! `identity_ca.cert.pem`, `cert.pem`, `key.pem`, `permissions_ca.cert.pem`,
//! `governance.p7s` and `permissions.p7s` (SROS2's names).
//!
//! Before rustdds sees them, [`check_enclave`] verifies those files with
//! OpenSSL (which rustdds' `security` feature links anyway), so that a bad
//! file is refused with an error naming it: certificates that have expired
//! or are not yet valid (rustdds does not look at validity dates), an
//! identity certificate not issued by the enclave's identity CA, a key that
//! does not belong to the certificate or that rustdds cannot read (it takes
//! unencrypted PKCS#8 only), and S/MIME documents whose signature does not
//! verify against the permissions CA (tampered, or signed by another CA).
//! The secured participant is still limited to the [`DdsScope`] (loopback
//! by default), like every participant of this project.
//!
//! Limitations of rustdds 0.15's built-in plugins, measured
//! (`nodes/ros/tests/security.rs`):
//!
//! - it checks no certificate dates, neither its own (this module does,
//!   for the local enclave) nor a remote peer's: a peer that skips these
//!   checks and holds an expired certificate of the right CA, with a valid
//!   grant, is authenticated and served; it reads no revocation list;
//! - it reads only unencrypted PKCS#8 keys (the password is ignored), and
//!   verifies signed documents only with ECDSA P-256 (an RSA permissions CA
//!   is refused: "RSA-PSS not yet supported");
//! - its own errors do not name files ("My own identity certificate does not
//!   verify against identity CA."), hence the checks here.
//!
//! ros2-client's `ContextOptions::enable_security` cannot limit the
//! participant to loopback (it has no `with_only_networks`), so the
//! participant is built here with rustdds' builder and handed to
//! `Context::from_domain_participant`.

use std::fmt;
use std::path::{Path, PathBuf};

use openssl::asn1::Asn1Time;
use openssl::pkcs7::{Pkcs7, Pkcs7Flags};
use openssl::pkey::PKey;
use openssl::stack::Stack;
use openssl::x509::store::X509StoreBuilder;
use openssl::x509::verify::X509VerifyFlags;
use openssl::x509::{X509, X509StoreContext};
use ros2_client::Context;
use rustdds::{DomainParticipantBuilder, DomainParticipantSecurityConfigFiles};
use tracing::{info, warn};

use crate::dds::{self, DdsError, DdsScope};

/// `ROS_SECURITY_ENABLE`: `true` enables security.
pub const ENABLE_ENV: &str = "ROS_SECURITY_ENABLE";
/// `ROS_SECURITY_STRATEGY`: `Enforce` or `Permissive` (the default).
pub const STRATEGY_ENV: &str = "ROS_SECURITY_STRATEGY";
/// `ROS_SECURITY_KEYSTORE`: the keystore folder.
pub const KEYSTORE_ENV: &str = "ROS_SECURITY_KEYSTORE";
/// `ROS_SECURITY_ENCLAVE_OVERRIDE`: an enclave used instead of the node's.
pub const ENCLAVE_OVERRIDE_ENV: &str = "ROS_SECURITY_ENCLAVE_OVERRIDE";

/// The files of an enclave folder, by SROS2's names.
pub const ENCLAVE_FILES: [&str; 6] = [
    "identity_ca.cert.pem",
    "cert.pem",
    "key.pem",
    "permissions_ca.cert.pem",
    "governance.p7s",
    "permissions.p7s",
];

/// What to do when the enclave's security files are missing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Strategy {
    /// Refuse to start.
    Enforce,
    /// Start without security, with a warning (rcl's default).
    #[default]
    Permissive,
}

impl fmt::Display for Strategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Enforce => "Enforce",
            Self::Permissive => "Permissive",
        })
    }
}

/// Security settings, as rcl reads them from the environment.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SecurityOptions {
    /// `ROS_SECURITY_ENABLE=true`.
    pub enable: bool,
    /// `ROS_SECURITY_STRATEGY`.
    pub strategy: Strategy,
    /// `ROS_SECURITY_KEYSTORE`, if set and not empty.
    pub keystore: Option<PathBuf>,
    /// `ROS_SECURITY_ENCLAVE_OVERRIDE`, if set and not empty.
    pub enclave_override: Option<String>,
}

/// Why a secured participant could not be set up. Every error about a file
/// names it.
#[derive(Debug, thiserror::Error)]
pub enum SecurityError {
    /// The enclave name is not an absolute ROS 2 name.
    #[error("enclave {name:?} is not an absolute ROS 2 name (like /robot1/brain)")]
    BadEnclaveName {
        /// The name given.
        name: String,
    },
    /// Enforce, and no keystore is set.
    #[error(
        "{ENABLE_ENV}=true and {STRATEGY_ENV}=Enforce, but {KEYSTORE_ENV} is not set: \
         point it at a keystore (scripts/keystore.sh DIR makes one)"
    )]
    NoKeystore,
    /// Enforce, and the enclave has no folder (or it cannot be read).
    #[error(
        "{STRATEGY_ENV}=Enforce: no usable folder for enclave {enclave} at {}: {reason} \
         (scripts/keystore.sh KEYSTORE --enclave {enclave} makes one)",
        path.display()
    )]
    MissingEnclave {
        /// The enclave.
        enclave: String,
        /// `<keystore>/enclaves<enclave>`.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// Enforce, and one of the enclave's files is missing.
    #[error("{STRATEGY_ENV}=Enforce: security file {} is missing", path.display())]
    MissingFile {
        /// The file.
        path: PathBuf,
    },
    /// A file cannot be read.
    #[error("cannot read security file {}: {source}", path.display())]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file cannot be parsed, or is not what rustdds accepts.
    #[error("bad security file {}: {reason}", path.display())]
    BadFile {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A certificate's validity period has ended.
    #[error("certificate {} expired on {not_after}", path.display())]
    Expired {
        /// The certificate file.
        path: PathBuf,
        /// Its notAfter.
        not_after: String,
    },
    /// A certificate's validity period has not begun.
    #[error("certificate {} is not valid before {not_before}", path.display())]
    NotYetValid {
        /// The certificate file.
        path: PathBuf,
        /// Its notBefore.
        not_before: String,
    },
    /// An identity certificate was not issued by the identity CA.
    #[error(
        "certificate {} was not issued by the identity CA {}: {reason}",
        path.display(),
        ca.display()
    )]
    NotIssuedByCa {
        /// The certificate file.
        path: PathBuf,
        /// The CA certificate file.
        ca: PathBuf,
        /// OpenSSL's verdict.
        reason: String,
    },
    /// The private key does not belong to the certificate.
    #[error("private key {} does not belong to certificate {}", key.display(), cert.display())]
    KeyMismatch {
        /// The key file.
        key: PathBuf,
        /// The certificate file.
        cert: PathBuf,
    },
    /// A signed document does not verify against the permissions CA.
    #[error(
        "signed document {} does not verify against the permissions CA {} \
         (tampered with, or signed by another CA): {reason}",
        path.display(),
        ca.display()
    )]
    BadSignature {
        /// The `.p7s` file.
        path: PathBuf,
        /// The permissions CA certificate file.
        ca: PathBuf,
        /// OpenSSL's verdict.
        reason: String,
    },
    /// rustdds refused the enclave after the checks passed.
    #[error("DDS security refused enclave folder {}: {message}", dir.display())]
    Refused {
        /// The enclave folder.
        dir: PathBuf,
        /// rustdds' message.
        message: String,
    },
    /// The participant could not be created for another reason.
    #[error(transparent)]
    Dds(#[from] DdsError),
}

/// What a participant got: security, or why not.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SecurityStatus {
    /// Security is off (`ROS_SECURITY_ENABLE` is not `true`).
    Disabled,
    /// Secured with this enclave folder.
    Enabled {
        /// The enclave.
        enclave: String,
        /// Its folder.
        dir: PathBuf,
    },
    /// Permissive, and the enclave's files are missing: unsecured. The
    /// warning has been logged.
    Unsecured {
        /// The warning.
        warning: String,
    },
}

impl SecurityOptions {
    /// The settings from the process environment.
    pub fn from_env() -> Self {
        Self::from_lookup(|k| std::env::var(k).ok())
    }

    /// The settings from `lookup` (an environment), as rcl reads them:
    /// enabled only by `true`, enforced only by `Enforce`. Other values
    /// than those and `false`/`Permissive` are logged as warnings.
    pub fn from_lookup(lookup: impl Fn(&str) -> Option<String>) -> Self {
        let get = |k: &str| lookup(k).filter(|v| !v.is_empty());
        let enable = match get(ENABLE_ENV).as_deref() {
            Some("true") => true,
            None | Some("false") => false,
            Some(other) => {
                warn!("{ENABLE_ENV}={other:?} is not \"true\": security stays off");
                false
            }
        };
        let strategy = match get(STRATEGY_ENV).as_deref() {
            Some("Enforce") => Strategy::Enforce,
            None | Some("Permissive") => Strategy::Permissive,
            Some(other) => {
                warn!(
                    "{STRATEGY_ENV}={other:?} is not \"Enforce\": taken as Permissive (as rcl does)"
                );
                Strategy::Permissive
            }
        };
        Self {
            enable,
            strategy,
            keystore: get(KEYSTORE_ENV).map(PathBuf::from),
            enclave_override: get(ENCLAVE_OVERRIDE_ENV),
        }
    }

    /// Settings that enforce security with `keystore`.
    pub fn enforce(keystore: impl Into<PathBuf>) -> Self {
        Self {
            enable: true,
            strategy: Strategy::Enforce,
            keystore: Some(keystore.into()),
            enclave_override: None,
        }
    }

    /// The enclave used for a node that asks for `enclave`: the override if
    /// one is set.
    pub fn effective_enclave<'a>(&'a self, enclave: &'a str) -> &'a str {
        self.enclave_override.as_deref().unwrap_or(enclave)
    }
}

/// Checks that `name` is an absolute ROS 2 name (`/`, or `/a/b_1`).
pub fn validate_enclave(name: &str) -> Result<(), SecurityError> {
    let ok = name == "/"
        || (name.starts_with('/')
            && name[1..].split('/').all(|c| {
                let mut ch = c.chars();
                ch.next()
                    .is_some_and(|f| f.is_ascii_alphabetic() || f == '_')
                    && ch.all(|x| x.is_ascii_alphanumeric() || x == '_')
            }));
    if ok {
        Ok(())
    } else {
        Err(SecurityError::BadEnclaveName { name: name.into() })
    }
}

/// The folder of `enclave` in `keystore`, as rcl resolves it:
/// `<keystore>/enclaves<enclave>`.
pub fn enclave_dir(keystore: &Path, enclave: &str) -> Result<PathBuf, SecurityError> {
    validate_enclave(enclave)?;
    let mut dir = keystore.join("enclaves");
    for c in enclave.split('/').filter(|c| !c.is_empty()) {
        dir.push(c);
    }
    Ok(dir)
}

/// The enclave folder to secure a participant with, or `None` to go
/// unsecured (security disabled, or Permissive with missing files: then
/// the returned status carries the warning, already logged).
pub fn resolve(
    opts: &SecurityOptions,
    enclave: &str,
) -> Result<(Option<PathBuf>, SecurityStatus), SecurityError> {
    if !opts.enable {
        return Ok((None, SecurityStatus::Disabled));
    }
    let enclave = opts.effective_enclave(enclave);
    validate_enclave(enclave)?;
    let enforce = opts.strategy == Strategy::Enforce;
    let fallback = |what: String| {
        let warning = format!(
            "{ENABLE_ENV}=true but {what}; {STRATEGY_ENV}=Permissive: \
             starting WITHOUT security (anyone on the domain can read and write this node's topics)"
        );
        warn!("{warning}");
        Ok((None, SecurityStatus::Unsecured { warning }))
    };
    let Some(keystore) = &opts.keystore else {
        return if enforce {
            Err(SecurityError::NoKeystore)
        } else {
            fallback(format!("{KEYSTORE_ENV} is not set"))
        };
    };
    let dir = enclave_dir(keystore, enclave)?;
    let problem = match std::fs::read_dir(&dir) {
        Ok(_) => None,
        Err(e) => Some(e.to_string()),
    };
    if let Some(reason) = problem {
        return if enforce {
            Err(SecurityError::MissingEnclave {
                enclave: enclave.into(),
                path: dir,
                reason,
            })
        } else {
            fallback(format!(
                "enclave {enclave} has no usable folder {} ({reason})",
                dir.display()
            ))
        };
    }
    for f in ENCLAVE_FILES {
        let path = dir.join(f);
        if !path.exists() {
            return if enforce {
                Err(SecurityError::MissingFile { path })
            } else {
                fallback(format!("security file {} is missing", path.display()))
            };
        }
    }
    Ok((
        Some(dir.clone()),
        SecurityStatus::Enabled {
            enclave: enclave.into(),
            dir,
        },
    ))
}

fn read(path: &Path) -> Result<Vec<u8>, SecurityError> {
    std::fs::read(path).map_err(|source| SecurityError::Unreadable {
        path: path.to_owned(),
        source,
    })
}

fn bad(path: &Path, reason: impl fmt::Display) -> SecurityError {
    SecurityError::BadFile {
        path: path.to_owned(),
        reason: reason.to_string(),
    }
}

/// Reads a PEM certificate and checks its validity period against now.
fn load_cert(path: &Path) -> Result<X509, SecurityError> {
    let pem = read(path)?;
    let cert =
        X509::from_pem(&pem).map_err(|e| bad(path, format!("not a PEM certificate: {e}")))?;
    let now = Asn1Time::days_from_now(0).map_err(|e| bad(path, e))?;
    if cert.not_after() < now {
        return Err(SecurityError::Expired {
            path: path.to_owned(),
            not_after: cert.not_after().to_string(),
        });
    }
    if cert.not_before() > now {
        return Err(SecurityError::NotYetValid {
            path: path.to_owned(),
            not_before: cert.not_before().to_string(),
        });
    }
    Ok(cert)
}

/// Verifies an S/MIME signed document (`.p7s`) against the CA certificate
/// `ca` and returns the signed content (with its `Content-Type` header).
fn verify_signed(path: &Path, ca: &X509, ca_path: &Path) -> Result<Vec<u8>, SecurityError> {
    let data = read(path)?;
    const FORM: &str = "DDS Security (and rustdds) read multipart/signed S/MIME with a detached \
                        signature, as `openssl smime -sign -text` writes by default";
    let (p7, content) = Pkcs7::from_smime(&data).map_err(|e| {
        bad(
            path,
            format!("not an S/MIME signed document (DER or PEM PKCS#7?): {FORM}; OpenSSL: {e}"),
        )
    })?;
    let content = content.ok_or_else(|| {
        bad(
            path,
            format!("S/MIME without a detached signature (-nodetach?): {FORM}"),
        )
    })?;
    let mut store = X509StoreBuilder::new().map_err(|e| bad(path, e))?;
    store.add_cert(ca.clone()).map_err(|e| bad(ca_path, e))?;
    let store = store.build();
    let certs = Stack::new().map_err(|e| bad(path, e))?;
    p7.verify(&certs, &store, Some(&content), None, Pkcs7Flags::empty())
        .map_err(|e| SecurityError::BadSignature {
            path: path.to_owned(),
            ca: ca_path.to_owned(),
            reason: e.to_string(),
        })?;
    Ok(content)
}

/// Checks an enclave folder's files (see the module documentation) and
/// returns an error naming the first bad one.
pub fn check_enclave(dir: &Path) -> Result<(), SecurityError> {
    let p = |f: &str| dir.join(f);
    for f in ENCLAVE_FILES {
        if !p(f).exists() {
            return Err(SecurityError::MissingFile { path: p(f) });
        }
    }
    // Identity: the CA, our certificate issued by it, our key.
    let id_ca_path = p("identity_ca.cert.pem");
    let id_ca = load_cert(&id_ca_path)?;
    let cert_path = p("cert.pem");
    let cert = load_cert(&cert_path)?;
    let mut store = X509StoreBuilder::new().map_err(|e| bad(&id_ca_path, e))?;
    store.add_cert(id_ca).map_err(|e| bad(&id_ca_path, e))?;
    // Dates are checked above, with clearer messages.
    store
        .set_flags(X509VerifyFlags::NO_CHECK_TIME)
        .map_err(|e| bad(&id_ca_path, e))?;
    let store = store.build();
    let chain = Stack::new().map_err(|e| bad(&cert_path, e))?;
    let mut ctx = X509StoreContext::new().map_err(|e| bad(&cert_path, e))?;
    let verdict = ctx
        .init(&store, &cert, &chain, |c| {
            let ok = c.verify_cert()?;
            Ok((ok, c.error()))
        })
        .map_err(|e| bad(&cert_path, e))?;
    if !verdict.0 {
        return Err(SecurityError::NotIssuedByCa {
            path: cert_path,
            ca: id_ca_path,
            reason: verdict.1.error_string().into(),
        });
    }
    match cert.public_key().map(|k| k.id()) {
        Ok(openssl::pkey::Id::EC) | Ok(openssl::pkey::Id::RSA) => {}
        _ => {
            return Err(bad(
                &cert_path,
                "the key is neither EC prime256v1 nor RSA 2048, which are all DDS Security's PKI-DH takes",
            ));
        }
    }
    let key_path = p("key.pem");
    let key_pem = read(&key_path)?;
    if !String::from_utf8_lossy(&key_pem).contains("-----BEGIN PRIVATE KEY-----") {
        return Err(bad(
            &key_path,
            "not an unencrypted PKCS#8 PEM key (-----BEGIN PRIVATE KEY-----), the only form rustdds reads",
        ));
    }
    let key = PKey::private_key_from_pem(&key_pem).map_err(|e| bad(&key_path, e))?;
    let matches = cert
        .public_key()
        .map(|pubkey| pubkey.public_eq(&key))
        .unwrap_or(false);
    if !matches {
        return Err(SecurityError::KeyMismatch {
            key: key_path,
            cert: cert_path,
        });
    }
    // Access control: governance and permissions signed by the permissions CA.
    let perm_ca_path = p("permissions_ca.cert.pem");
    let perm_ca = load_cert(&perm_ca_path)?;
    for doc in ["governance.p7s", "permissions.p7s"] {
        verify_signed(&p(doc), &perm_ca, &perm_ca_path)?;
    }
    Ok(())
}

/// A DDS participant on `domain`, limited to `scope`, secured with the
/// enclave folder `dir` (after [`check_enclave`]).
pub fn secure_participant(
    domain: u16,
    scope: &DdsScope,
    dir: &Path,
) -> Result<rustdds::DomainParticipant, SecurityError> {
    check_enclave(dir)?;
    let mut builder = DomainParticipantBuilder::new(domain);
    if let Some(addrs) = scope.addresses() {
        builder = builder.with_only_networks(addrs);
    }
    // SROS2 keys are unencrypted; rustdds does not decrypt keys anyway.
    builder = builder.builtin_security(
        DomainParticipantSecurityConfigFiles::with_ros_default_names(dir, String::new()),
    );
    let building = crate::logging::ParticipantBuild::start();
    let dp = builder.build().map_err(|e| SecurityError::Refused {
        dir: dir.to_owned(),
        message: e.to_string(),
    })?;
    building.built(&dp);
    Ok(dp)
}

/// A ROS 2 context on `domain`, limited to `scope`, secured as `opts` say
/// for a node in `enclave` (the node's `--enclave`, by convention its fully
/// qualified name), and what security it got.
pub fn context(
    domain: u16,
    scope: &DdsScope,
    opts: &SecurityOptions,
    enclave: &str,
) -> Result<(Context, SecurityStatus), SecurityError> {
    let (dir, status) = resolve(opts, enclave)?;
    let Some(dir) = dir else {
        return Ok((dds::context(domain, scope)?, status));
    };
    let dp = secure_participant(domain, scope, &dir)?;
    let ctx = Context::from_domain_participant(dp).map_err(|e| SecurityError::Refused {
        dir: dir.clone(),
        message: e.to_string(),
    })?;
    info!(
        "DDS security on: enclave {} ({})",
        opts.effective_enclave(enclave),
        dir.display()
    );
    Ok((ctx, status))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn opts(vars: &[(&str, &str)]) -> SecurityOptions {
        let m: HashMap<String, String> = vars
            .iter()
            .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
            .collect();
        SecurityOptions::from_lookup(|k| m.get(k).cloned())
    }

    #[test]
    fn environment_as_rcl_reads_it() {
        let o = opts(&[]);
        assert!(!o.enable);
        assert_eq!(o.strategy, Strategy::Permissive);
        let o = opts(&[
            (ENABLE_ENV, "true"),
            (STRATEGY_ENV, "Enforce"),
            (KEYSTORE_ENV, "/ks"),
        ]);
        assert!(o.enable);
        assert_eq!(o.strategy, Strategy::Enforce);
        assert_eq!(o.keystore.as_deref(), Some(Path::new("/ks")));
        // rcl compares exactly.
        assert!(!opts(&[(ENABLE_ENV, "TRUE")]).enable);
        assert_eq!(
            opts(&[(STRATEGY_ENV, "enforce")]).strategy,
            Strategy::Permissive
        );
        let o = opts(&[(ENCLAVE_OVERRIDE_ENV, "/other")]);
        assert_eq!(o.effective_enclave("/brain"), "/other");
    }

    #[test]
    fn enclave_folder_as_rcl_resolves_it() {
        let d = enclave_dir(Path::new("/ks"), "/robot1/brain").unwrap();
        assert_eq!(d, Path::new("/ks/enclaves/robot1/brain"));
        assert_eq!(
            enclave_dir(Path::new("/ks"), "/").unwrap(),
            Path::new("/ks/enclaves")
        );
        for bad in ["brain", "/robot1/", "/1a", "/a/../b", "/a b", ""] {
            assert!(validate_enclave(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn disabled_and_permissive_without_keystore_go_unsecured() {
        let (d, s) = resolve(&opts(&[]), "/brain").unwrap();
        assert!(d.is_none());
        assert_eq!(s, SecurityStatus::Disabled);
        let (d, s) = resolve(&opts(&[(ENABLE_ENV, "true")]), "/brain").unwrap();
        assert!(d.is_none());
        assert!(
            matches!(s, SecurityStatus::Unsecured { ref warning } if warning.contains(KEYSTORE_ENV))
        );
        let e = resolve(
            &opts(&[(ENABLE_ENV, "true"), (STRATEGY_ENV, "Enforce")]),
            "/brain",
        )
        .unwrap_err();
        assert!(matches!(e, SecurityError::NoKeystore), "{e}");
    }
}
