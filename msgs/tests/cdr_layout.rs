//! CDR (XCDR1, little endian) byte layouts of a few messages, written out by
//! hand from the CDR rules that rmw uses: primitives aligned to their size
//! (8 for float64, relative to the start of the body after the 4-byte
//! encapsulation header), strings as a u32 length that counts the NUL, the
//! bytes and the NUL, sequences as a u32 count then the elements, fixed
//! arrays as the bare elements.

use snn_nav_msgs::{
    builtin_interfaces::Time,
    from_cdr,
    geometry_msgs::{Twist, TwistStamped, Vector3},
    msg::{EpisodeEvent, SpikeCounts},
    nav_msgs::Odometry,
    sensor_msgs::Range,
    std_msgs::{Float64MultiArray, Header, MultiArrayDimension, MultiArrayLayout},
    to_cdr,
};

const CDR_LE: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

fn le_f32(v: f32) -> [u8; 4] {
    v.to_le_bytes()
}

fn le_f64(v: f64) -> [u8; 8] {
    v.to_le_bytes()
}

/// Asserts that `value` encodes to exactly `body` (after the header) and
/// decodes back to itself.
fn check<T>(value: &T, body: &[u8])
where
    T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
{
    let bytes = to_cdr(value).unwrap();
    assert_eq!(&bytes[..4], &CDR_LE, "encapsulation header");
    assert_eq!(&bytes[4..], body, "CDR body of {value:?}");
    let back: T = from_cdr(&bytes).unwrap();
    assert_eq!(&back, value);
}

#[test]
fn range_jazzy_layout_with_variance_and_inf() {
    let range = Range {
        header: Header::new(Time { sec: 1, nanosec: 2 }, "us_l"),
        radiation_type: Range::ULTRASOUND,
        field_of_view: 0.5,
        min_range: 0.02,
        max_range: 4.0,
        range: f32::INFINITY,
        variance: 0.25,
    };
    let mut body = vec![];
    body.extend([1, 0, 0, 0]); // stamp.sec        @0
    body.extend([2, 0, 0, 0]); // stamp.nanosec    @4
    body.extend([5, 0, 0, 0]); // frame_id length incl. NUL @8
    body.extend(b"us_l\0"); //                     @12..17
    body.push(0); // radiation_type = ULTRASOUND   @17
    body.extend([0, 0]); // padding to 4           @18
    body.extend(le_f32(0.5)); // field_of_view     @20
    body.extend(le_f32(0.02)); // min_range        @24
    body.extend(le_f32(4.0)); // max_range         @28
    body.extend([0x00, 0x00, 0x80, 0x7f]); // range = +inf @32
    body.extend(le_f32(0.25)); // variance (Jazzy) @36
    assert_eq!(body.len(), 40);
    check(&range, &body);
}

#[test]
fn header_string_padding_before_float64() {
    let cmd = TwistStamped {
        header: Header::new(
            Time {
                sec: -3,
                nanosec: 999_999_999,
            },
            "base",
        ),
        twist: Twist {
            linear: Vector3 {
                x: 0.1,
                y: 0.0,
                z: 0.0,
            },
            angular: Vector3 {
                x: 0.0,
                y: 0.0,
                z: -0.5,
            },
        },
    };
    let mut body = vec![];
    body.extend((-3i32).to_le_bytes()); // @0
    body.extend(999_999_999u32.to_le_bytes()); // @4
    body.extend(5u32.to_le_bytes()); // @8
    body.extend(b"base\0"); // @12..17
    body.extend([0; 7]); // padding to 8 @17..24
    for v in [0.1, 0.0, 0.0, 0.0, 0.0, -0.5] {
        body.extend(le_f64(v)); // @24..72
    }
    check(&cmd, &body);
}

#[test]
fn empty_frame_id_is_one_nul() {
    let h = Header::default();
    check(&h, &[0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0]);
}

#[test]
fn sequences_and_nested_strings() {
    let array = Float64MultiArray {
        layout: MultiArrayLayout {
            dim: vec![MultiArrayDimension {
                label: "wheels".into(),
                size: 2,
                stride: 2,
            }],
            data_offset: 0,
        },
        data: vec![1.5, -2.0],
    };
    let mut body = vec![];
    body.extend(1u32.to_le_bytes()); // dim count       @0
    body.extend(7u32.to_le_bytes()); // label length    @4
    body.extend(b"wheels\0"); //                        @8..15
    body.push(0); // padding to 4                       @15
    body.extend(2u32.to_le_bytes()); // size            @16
    body.extend(2u32.to_le_bytes()); // stride          @20
    body.extend(0u32.to_le_bytes()); // data_offset     @24
    body.extend(2u32.to_le_bytes()); // data count      @28
    body.extend(le_f64(1.5)); // aligned already        @32
    body.extend(le_f64(-2.0)); //                       @40
    check(&array, &body);

    let counts = SpikeCounts {
        header: Header::new(Time { sec: 0, nanosec: 0 }, ""),
        groups: vec!["ML".into(), "MR".into()],
        counts: vec![3, 4],
        neurons: vec![100, 100],
        window: 0.1,
    };
    let mut body = vec![0; 8];
    body.extend([1, 0, 0, 0, 0]); // frame_id ""    @8..13
    body.extend([0, 0, 0]); // pad                  @13..16
    body.extend(2u32.to_le_bytes()); //             @16
    body.extend(3u32.to_le_bytes());
    body.extend(b"ML\0");
    body.push(0); //                                @27
    body.extend(3u32.to_le_bytes()); //             @28
    body.extend(b"MR\0");
    body.push(0); //                                @35
    body.extend(2u32.to_le_bytes()); // counts      @36
    body.extend(3u32.to_le_bytes());
    body.extend(4u32.to_le_bytes());
    body.extend(2u32.to_le_bytes()); // neurons     @48
    body.extend(100u32.to_le_bytes());
    body.extend(100u32.to_le_bytes());
    body.extend([0; 4]); // pad to 8                @60
    body.extend(le_f64(0.1)); // window             @64
    check(&counts, &body);
}

#[test]
fn odometry_covariance_is_36_bare_doubles() {
    let mut odom = Odometry::default();
    odom.header.frame_id = "odom".into();
    odom.child_frame_id = "base_link".into();
    odom.pose.covariance[0] = 0.01;
    odom.pose.covariance[35] = 0.04;
    odom.twist.covariance[7] = 0.5;
    let bytes = to_cdr(&odom).unwrap();
    // header 8 + (4 + 5) = 17; child_frame_id at 20: 4 + 10 = 34; pad to 40;
    // pose 7 doubles, pose covariance 36, twist 6, twist covariance 36.
    assert_eq!(bytes.len() - 4, 40 + 8 * (7 + 36 + 6 + 36));
    let body = &bytes[4..];
    let f64_at = |offset: usize| f64::from_le_bytes(body[offset..offset + 8].try_into().unwrap());
    assert_eq!(f64_at(40 + 6 * 8), 1.0, "orientation.w defaults to 1");
    assert_eq!(
        f64_at(40 + 7 * 8),
        0.01,
        "pose.covariance[0] right after the pose, no length"
    );
    assert_eq!(f64_at(40 + (7 + 35) * 8), 0.04);
    assert_eq!(f64_at(40 + (7 + 36 + 6 + 7) * 8), 0.5);
    let back: Odometry = from_cdr(&bytes).unwrap();
    assert_eq!(back, odom);
}

#[test]
fn uint64_aligns_to_8() {
    let event = EpisodeEvent {
        episode: 7,
        event: EpisodeEvent::REACHED,
        phase: "test".into(),
        scenario_seed: u64::MAX - 1,
        ..Default::default()
    };
    let bytes = to_cdr(&event).unwrap();
    let body = &bytes[4..];
    // header 13 bytes, pad to 16: episode @16, event @20, pad, phase len @24,
    // "test\0" @28..33, pad to 40: four float64 @40..72, seed @72.
    assert_eq!(u32::from_le_bytes(body[16..20].try_into().unwrap()), 7);
    assert_eq!(body[20], 1);
    assert_eq!(&body[28..33], b"test\0");
    assert_eq!(
        u64::from_le_bytes(body[72..80].try_into().unwrap()),
        u64::MAX - 1
    );
    assert_eq!(body.len(), 80 + 5 * 8);
    assert_eq!(from_cdr::<EpisodeEvent>(&bytes).unwrap(), event);
}

#[test]
fn decodes_big_endian_and_refuses_other_layouts() {
    // Range with an empty frame id, big endian (CDR_BE 00 00).
    let mut bytes = vec![0x00, 0x00, 0x00, 0x00];
    bytes.extend(10i32.to_be_bytes());
    bytes.extend(20u32.to_be_bytes());
    bytes.extend(1u32.to_be_bytes());
    bytes.push(0); // "" @12
    bytes.push(1); // INFRARED @13
    bytes.extend([0, 0]);
    for v in [0.1f32, 0.0, 1.0, 0.5, 0.0] {
        bytes.extend(v.to_be_bytes());
    }
    let range: Range = from_cdr(&bytes).unwrap();
    assert_eq!(
        range.header.stamp,
        Time {
            sec: 10,
            nanosec: 20
        }
    );
    assert_eq!(range.radiation_type, Range::INFRARED);
    assert_eq!(
        (range.field_of_view, range.max_range, range.range),
        (0.1, 1.0, 0.5)
    );

    // Humble's Range lacks `variance`: told apart by its length, it reads
    // with `variance` 0 (unknown) and every other field as sent.
    let humble = &bytes[..bytes.len() - 4];
    let h: Range = from_cdr(humble).unwrap();
    assert_eq!(h.variance, 0.0);
    assert_eq!(
        Range {
            variance: range.variance,
            ..h
        },
        range
    );
    // Up to 3 bytes of final padding are fine, more means another layout.
    let mut padded = bytes.clone();
    padded.extend([0, 0]);
    assert_eq!(from_cdr::<Range>(&padded).unwrap(), range);
    padded.extend([0, 0, 0, 0]);
    assert!(from_cdr::<Range>(&padded).is_err());
    // Unknown encapsulations are refused.
    let mut xcdr2 = bytes.clone();
    xcdr2[1] = 0x07;
    assert!(from_cdr::<Range>(&xcdr2).is_err());
}
