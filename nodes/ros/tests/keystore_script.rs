//! `scripts/keystore.sh`: the SROS2 keystore layout, signatures that
//! OpenSSL and rustdds accept, permissions that fit the robot's roles,
//! re-runs that keep the CA and the keys, and clear errors.

use std::collections::BTreeSet;
use std::net::Ipv4Addr;
use std::path::Path;
use std::process::{Command, Output};

use snn_nav_ros::security;
use snn_nav_testkit::repo_root;

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(repo_root().join("scripts/keystore.sh"))
        .arg(dir)
        .args(args)
        .output()
        .expect("run scripts/keystore.sh")
}

fn keystore(dir: &Path, args: &[&str]) {
    let out = run(dir, args);
    assert!(
        out.status.success(),
        "keystore.sh {args:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn openssl_ok(args: &[&str]) {
    let out = Command::new("openssl").args(args).output().unwrap();
    assert!(
        out.status.success(),
        "openssl {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn read(p: impl AsRef<Path>) -> String {
    std::fs::read_to_string(p.as_ref()).unwrap_or_else(|e| panic!("{}: {e}", p.as_ref().display()))
}

const ROLES: [&str; 5] = ["simulator", "brain", "reward", "viewer", "operator"];

#[test]
fn layout_is_sros2s_and_everything_verifies() {
    let ks = tempfile::tempdir().unwrap();
    let k = ks.path();
    keystore(k, &[]);
    for f in [
        "public/ca.cert.pem",
        "public/identity_ca.cert.pem",
        "public/permissions_ca.cert.pem",
        "private/ca.key.pem",
        "private/identity_ca.key.pem",
        "private/permissions_ca.key.pem",
        "enclaves/governance.xml",
        "enclaves/governance.p7s",
    ] {
        assert!(k.join(f).is_file(), "{f} missing");
    }
    // One CA for both roles, as `ros2 security create_keystore`.
    assert_eq!(
        std::fs::read_link(k.join("public/identity_ca.cert.pem")).unwrap(),
        Path::new("ca.cert.pem")
    );
    let ca = k.join("public/ca.cert.pem");
    let ca = ca.to_str().unwrap();
    openssl_ok(&[
        "smime",
        "-verify",
        "-in",
        k.join("enclaves/governance.p7s").to_str().unwrap(),
        "-CAfile",
        ca,
        "-out",
        "/dev/null",
    ]);
    let gov = read(k.join("enclaves/governance.xml"));
    for want in [
        "<allow_unauthenticated_participants>false</allow_unauthenticated_participants>",
        "<enable_join_access_control>true</enable_join_access_control>",
        "<discovery_protection_kind>ENCRYPT</discovery_protection_kind>",
        "<liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>",
        "<metadata_protection_kind>ENCRYPT</metadata_protection_kind>",
        "<data_protection_kind>ENCRYPT</data_protection_kind>",
        "<min>0</min>",
        "<max>232</max>",
    ] {
        assert!(gov.contains(want), "governance lacks {want}");
    }

    for role in ROLES {
        let dir = k.join("enclaves").join(role);
        for f in security::ENCLAVE_FILES.iter().chain(&["permissions.xml"]) {
            assert!(dir.join(f).is_file(), "{role}: {f} missing");
        }
        let cert = dir.join("cert.pem");
        openssl_ok(&["verify", "-CAfile", ca, cert.to_str().unwrap()]);
        let subject = Command::new("openssl")
            .args(["x509", "-noout", "-subject", "-in", cert.to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(
            String::from_utf8_lossy(&subject.stdout).trim(),
            format!("subject=CN = /{role}")
        );
        let key = read(dir.join("key.pem"));
        assert!(
            key.starts_with("-----BEGIN PRIVATE KEY-----"),
            "{role}: PKCS#8"
        );
        let text = Command::new("openssl")
            .args([
                "pkey",
                "-noout",
                "-text",
                "-in",
                dir.join("key.pem").to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(
            String::from_utf8_lossy(&text.stdout).contains("prime256v1"),
            "{role}"
        );
        openssl_ok(&[
            "smime",
            "-verify",
            "-in",
            dir.join("permissions.p7s").to_str().unwrap(),
            "-CAfile",
            ca,
            "-out",
            "/dev/null",
        ]);
        security::check_enclave(&dir).unwrap_or_else(|e| panic!("{role}: {e}"));
        assert!(
            read(dir.join("permissions.xml"))
                .contains(&format!("<subject_name>CN=/{role}</subject_name>"))
        );
    }
}

/// The topics an enclave's permissions allow it to publish and subscribe.
fn grants(ks: &Path, enclave: &str) -> (BTreeSet<String>, BTreeSet<String>) {
    let xml = read(
        security::enclave_dir(ks, enclave)
            .unwrap()
            .join("permissions.xml"),
    );
    let section = |tag: &str| -> BTreeSet<String> {
        let open = format!("<{tag}>");
        let close = format!("</{tag}>");
        let mut out = BTreeSet::new();
        let mut rest = xml.as_str();
        while let Some(a) = rest.find(&open) {
            let b = rest[a..].find(&close).unwrap() + a;
            for t in rest[a..b].split("<topic>").skip(1) {
                out.insert(t.split("</topic>").next().unwrap().to_owned());
            }
            rest = &rest[b..];
        }
        out
    };
    (section("publish"), section("subscribe"))
}

#[test]
fn permissions_fit_the_robots_roles() {
    let ks = tempfile::tempdir().unwrap();
    let k = ks.path();
    keystore(k, &["--namespace", "/robot1"]);
    let publishers = |topic: &str| -> Vec<&str> {
        ROLES
            .iter()
            .copied()
            .filter(|r| grants(k, &format!("/robot1/{r}")).0.contains(topic))
            .collect()
    };
    assert_eq!(publishers("rt/robot1/cmd_vel"), ["brain"]);
    assert_eq!(publishers("rt/robot1/wheel_commands"), ["operator"]);
    assert_eq!(publishers("rt/robot1/reward"), ["simulator", "reward"]);
    assert_eq!(publishers("rt/robot1/brain/phase"), ["operator"]);
    assert_eq!(publishers("rt/robot1/odom"), ["simulator"]);
    assert_eq!(publishers("rt/robot1/brain/dopamine"), ["brain"]);

    let (vp, vs) = grants(k, "/robot1/viewer");
    let plumbing: BTreeSet<String> = [
        "ros_discovery_info",
        "rt/rosout",
        "rt/parameter_events",
        "rr/robot1/viewer/*",
    ]
    .map(String::from)
    .into();
    assert_eq!(
        vp, plumbing,
        "the viewer publishes nothing but ROS 2 plumbing"
    );
    assert!(vs.contains("rt/robot1/*"), "{vs:?}");

    let (bp, bs) = grants(k, "/robot1/brain");
    for t in [
        "rt/robot1/ultrasonic/left",
        "rt/robot1/colour/right",
        "rt/robot1/reward",
        "rt/robot1/brain/phase",
        "rt/clock",
        "rq/robot1/brain/*",
        "ros_discovery_info",
    ] {
        assert!(bs.contains(t), "brain subscribes {t}: {bs:?}");
    }
    assert!(bp.contains("rr/robot1/brain/*"));
    assert!(!bs.contains("rt/robot1/cmd_vel"));
    let (sp, ss) = grants(k, "/robot1/simulator");
    assert!(ss.contains("rt/robot1/cmd_vel") && ss.contains("rt/robot1/wheel_commands"));
    assert!(sp.contains("rt/clock") && sp.contains("rt/robot1/clock"));
    assert!(!sp.contains("rt/robot1/cmd_vel"));
}

#[test]
fn rerun_keeps_the_ca_and_keys_force_renews_keys() {
    let ks = tempfile::tempdir().unwrap();
    let k = ks.path();
    keystore(k, &["--enclave", "/brain"]);
    let ca = read(k.join("public/ca.cert.pem"));
    let ca_key = read(k.join("private/ca.key.pem"));
    let key = read(k.join("enclaves/brain/key.pem"));
    keystore(
        k,
        &["--enclave", "/brain", "--enclave", "/robot2/simulator"],
    );
    assert_eq!(read(k.join("public/ca.cert.pem")), ca);
    assert_eq!(read(k.join("private/ca.key.pem")), ca_key);
    assert_eq!(read(k.join("enclaves/brain/key.pem")), key);
    security::check_enclave(&k.join("enclaves/robot2/simulator")).unwrap();
    keystore(k, &["--enclave", "/brain", "--force"]);
    assert_eq!(
        read(k.join("public/ca.cert.pem")),
        ca,
        "--force keeps the CA"
    );
    assert_ne!(
        read(k.join("enclaves/brain/key.pem")),
        key,
        "--force renews the key"
    );
    security::check_enclave(&k.join("enclaves/brain")).unwrap();
    // A role given explicitly.
    keystore(k, &["--enclave", "/robot2/teleop=operator"]);
    assert!(
        grants(k, "/robot2/teleop")
            .0
            .contains("rt/robot2/wheel_commands")
    );
}

#[test]
fn clear_errors() {
    let ks = tempfile::tempdir().unwrap();
    let err = |out: Output| {
        assert!(!out.status.success());
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    // openssl missing.
    let out = Command::new("/bin/bash")
        .arg(repo_root().join("scripts/keystore.sh"))
        .arg(ks.path())
        .env("PATH", "/nonexistent")
        .output()
        .unwrap();
    let e = err(out);
    assert!(e.contains("openssl not found"), "{e}");
    // Not a directory, or not creatable.
    let file = ks.path().join("file");
    std::fs::write(&file, "x").unwrap();
    let e = err(run(&file, &[]));
    assert!(e.contains("is not a directory"), "{e}");
    let e = err(run(Path::new("/proc/version/ks"), &[]));
    assert!(
        e.contains("cannot create the keystore directory '/proc/version/ks'"),
        "{e}"
    );
    // Not writable (only testable when not root: root writes anywhere).
    let ro = ks.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    let status = Command::new("chmod")
        .args(["555"])
        .arg(&ro)
        .status()
        .unwrap();
    assert!(status.success());
    let is_root = Command::new("id").arg("-u").output().unwrap().stdout == b"0\n";
    if !is_root {
        let e = err(run(&ro, &[]));
        assert!(e.contains("not writable"), "{e}");
    }
    // Bad names and roles.
    let e = err(run(&ks.path().join("k"), &["--enclave", "brain"]));
    assert!(e.contains("not an absolute ROS 2 name"), "{e}");
    let e = err(run(&ks.path().join("k"), &["--enclave", "/brain=pilot"]));
    assert!(e.contains("unknown role 'pilot'"), "{e}");
    let e = err(run(&ks.path().join("k"), &["--namespace", "robot1"]));
    assert!(e.contains("namespace"), "{e}");
}

/// rustdds reads S/MIME (multipart/signed, what `openssl smime -sign`
/// writes by default and SROS2 writes), not a DER or PEM PKCS#7 blob: both
/// the module's check and rustdds refuse those.
#[test]
fn der_signed_permissions_are_refused() {
    let ks = tempfile::tempdir().unwrap();
    let k = ks.path();
    keystore(k, &["--enclave", "/brain"]);
    let dir = k.join("enclaves/brain");
    for form in ["DER", "PEM"] {
        openssl_ok(&[
            "smime",
            "-sign",
            "-text",
            "-nodetach",
            "-outform",
            form,
            "-in",
            dir.join("permissions.xml").to_str().unwrap(),
            "-out",
            dir.join("permissions.p7s").to_str().unwrap(),
            "-signer",
            k.join("public/permissions_ca.cert.pem").to_str().unwrap(),
            "-inkey",
            k.join("private/permissions_ca.key.pem").to_str().unwrap(),
        ]);
        let e = security::check_enclave(&dir).unwrap_err().to_string();
        assert!(e.contains("permissions.p7s"), "{form}: {e}");
        let alone = rustdds::DomainParticipantBuilder::new(168)
            .with_only_networks([Ipv4Addr::LOCALHOST])
            .builtin_security(
                rustdds::DomainParticipantSecurityConfigFiles::with_ros_default_names(
                    &dir,
                    String::new(),
                ),
            )
            .build()
            .map(drop)
            .map_err(|e| e.to_string());
        eprintln!("{form}: ours: {e}\n{form}: rustdds alone: {alone:?}");
        assert!(alone.is_err(), "{form}");
    }
}
