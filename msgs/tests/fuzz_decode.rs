//! Hostile bytes from the network: every message type's decoder, fed random
//! bytes, truncations and bit flips of valid encodings, and absurd sequence
//! lengths, returns an error or a value — never panics, never allocates
//! beyond what the input holds.

use proptest::prelude::*;
use serde::Serialize;
use serde::de::DeserializeOwned;
use snn_nav_msgs::geometry_msgs::{Twist, TwistStamped};
use snn_nav_msgs::msg::{ColourReading, EpisodeEvent, GroupWeights, Reward, SpikeCounts};
use snn_nav_msgs::nav_msgs::Odometry;
use snn_nav_msgs::rosgraph_msgs::Clock;
use snn_nav_msgs::sensor_msgs::Range;
use snn_nav_msgs::std_msgs::{Float32, Float64MultiArray, String as RosString};
use snn_nav_msgs::{from_cdr, to_cdr};

/// Decodes `bytes` as every type the nodes read or write.
fn decode_all(bytes: &[u8]) {
    fn one<T: DeserializeOwned>(b: &[u8]) {
        let _ = from_cdr::<T>(b);
    }
    one::<Range>(bytes);
    one::<ColourReading>(bytes);
    one::<Reward>(bytes);
    one::<EpisodeEvent>(bytes);
    one::<GroupWeights>(bytes);
    one::<SpikeCounts>(bytes);
    one::<Twist>(bytes);
    one::<TwistStamped>(bytes);
    one::<Float64MultiArray>(bytes);
    one::<Float32>(bytes);
    one::<RosString>(bytes);
    one::<Odometry>(bytes);
    one::<Clock>(bytes);
}

fn encoded<T: Serialize + Default>() -> Vec<u8> {
    to_cdr(&T::default()).unwrap()
}

fn valid_samples() -> Vec<Vec<u8>> {
    let weights = GroupWeights {
        pre_groups: vec!["tarL".into(); 4],
        post_groups: vec!["ML".into(); 4],
        mean_weight: vec![1.0; 4],
        ..Default::default()
    };
    vec![
        encoded::<Range>(),
        encoded::<ColourReading>(),
        encoded::<Reward>(),
        encoded::<EpisodeEvent>(),
        to_cdr(&weights).unwrap(),
        encoded::<Float64MultiArray>(),
        encoded::<Odometry>(),
        encoded::<TwistStamped>(),
    ]
}

proptest! {
    // Deterministic: a fixed seed, no failure-persistence files.
    #![proptest_config(ProptestConfig {
        cases: 512,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2048)) {
        decode_all(&bytes);
    }

    #[test]
    fn random_bytes_behind_a_valid_header_never_panic(body in proptest::collection::vec(any::<u8>(), 0..1024)) {
        let mut b = vec![0x00, 0x01, 0x00, 0x00];
        b.extend(body);
        decode_all(&b);
    }

    #[test]
    fn truncated_and_flipped_encodings_never_panic(which in 0usize..8, cut in 0usize..400, flip in 0usize..4000) {
        let samples = valid_samples();
        let s = &samples[which % samples.len()];
        decode_all(&s[..cut.min(s.len())]);
        let mut f = s.clone();
        let i = flip / 8 % f.len();
        f[i] ^= 1 << (flip % 8);
        decode_all(&f);
    }
}

#[test]
fn absurd_sequence_lengths_fail_fast_without_allocating_them() {
    // GroupWeights: header (stamp 8 bytes, empty frame id 4 + 1 + pad), then
    // a string sequence claiming 2^32 - 1 elements, and nothing behind it.
    let mut b = vec![0x00, 0x01, 0x00, 0x00];
    b.extend([0u8; 8]); // stamp
    b.extend(1u32.to_le_bytes()); // frame_id length 1 ("")
    b.extend([0, 0, 0, 0]); // NUL + padding
    b.extend(u32::MAX.to_le_bytes()); // pre_groups: 4 billion strings
    assert!(from_cdr::<GroupWeights>(&b).is_err());
    // The same for a float sequence (Float64MultiArray.data).
    let mut b = vec![0x00, 0x01, 0x00, 0x00];
    b.extend(0u32.to_le_bytes()); // no dims
    b.extend(0u32.to_le_bytes()); // data_offset
    b.extend(u32::MAX.to_le_bytes()); // 4 billion doubles
    // Had the decoder pre-allocated the claimed sizes it would have needed
    // tens of GiB (and aborted); it stops at the end of the input instead.
    assert!(from_cdr::<Float64MultiArray>(&b).is_err());
}
