//! What DDS Security costs the main job: the experiment over DDS in
//! lockstep (both nodes in one process, loopback, as `snn-nav run` runs it)
//! with security enforced (`snn-nav run --secure`: authentication, access
//! control, discovery and data encrypted) against the same run without.
//! A bench binary: `cargo bench -p snn-nav-launcher --bench security_cost`.
//!
//! The two settings alternate, `REPS` runs each, every run on a domain of
//! its own; node start-up (and, secured, the authentication handshake) is
//! included. The keystore is made once, outside the timing. The machine is
//! shared: compare the figures of one run.

mod common;

use std::time::Instant;

use common::{median, training_only};
use snn_nav_launcher::{dds, secure};
use snn_nav_ros::security::SecurityOptions;

const SIM_S: f64 = 100.0;
const REPS: u16 = 3;

fn main() {
    let c = training_only(SIM_S);
    let ks = tempfile::tempdir().expect("temporary folder");
    let secured = secure::throwaway_keystore(&ks.path().join("keystore"), "/").expect("keystore");
    let run = |domain: u16, security: &SecurityOptions| -> f64 {
        let mut place = dds::Placement::loopback(domain);
        place.security = security.clone();
        let t0 = Instant::now();
        let r = dds::run_dds_blocking(&c, &place, true).expect("DDS run");
        r.train.sim_seconds / t0.elapsed().as_secs_f64()
    };
    let (mut plain, mut secure) = (Vec::new(), Vec::new());
    for k in 0..REPS {
        plain.push(run(100 + 2 * k, &SecurityOptions::default()));
        secure.push(run(101 + 2 * k, &secured));
    }
    let (p, plo, phi) = median(plain);
    let (s, slo, shi) = median(secure);
    println!(
        "DDS lockstep, unsecured: median {p:.0}x real time (min {plo:.0}, max {phi:.0}; {REPS} runs of {SIM_S} simulated s)"
    );
    println!(
        "DDS lockstep, security enforced: median {s:.0}x real time (min {slo:.0}, max {shi:.0})"
    );
    println!("ratio secured / unsecured speed: {:.2}", s / p);
}
