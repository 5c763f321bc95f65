//! The scan_to_range node's parameter declarations
//! (`config/scan_to_range.yaml`). Ranges and constraints are those of
//! `ScanParams::validate`.

use crate::decl::{Declaration as D, ParamType as T};

/// Every parameter of the scan_to_range node.
pub(crate) static DECLARATIONS: &[D] = &[
    super::ROBOT,
    D::new(
        "use_sim_time",
        T::Bool,
        "",
        "Accepted as every ROS 2 node accepts it; the published Range keeps the scan's stamp either way",
    ),
    D::new(
        "left.angle",
        T::Double,
        "rad",
        "Centre of the sector published on ultrasonic/left (CCW from the scanner's x axis, REP-103)",
    )
    .range(-std::f64::consts::PI, std::f64::consts::PI),
    D::new(
        "left.width",
        T::Double,
        "rad",
        "Opening of the left sector (the Range's field_of_view)",
    )
    .range(0.0, std::f64::consts::TAU)
    .constraints("> 0"),
    D::new(
        "left.frame_id",
        T::String,
        "",
        "Frame id of the Range on ultrasonic/left",
    ),
    D::new(
        "right.angle",
        T::Double,
        "rad",
        "Centre of the sector published on ultrasonic/right",
    )
    .range(-std::f64::consts::PI, std::f64::consts::PI),
    D::new(
        "right.width",
        T::Double,
        "rad",
        "Opening of the right sector",
    )
    .range(0.0, std::f64::consts::TAU)
    .constraints("> 0"),
    D::new(
        "right.frame_id",
        T::String,
        "",
        "Frame id of the Range on ultrasonic/right",
    ),
    D::new(
        "max_range",
        T::Double,
        "m",
        "Largest range published (0: the scan's range_max); returns beyond it read +inf (REP-117)",
    )
    .constraints(">= 0"),
    D::new(
        "radiation_type",
        T::String,
        "",
        "What the published Range says it is",
    )
    .constraints("one of: ultrasound, infrared"),
    D::new(
        "scan_qos.reliability",
        T::String,
        "",
        "Reliability of the scan subscription: best_effort matches every writer, reliable matches only reliable writers",
    )
    .constraints("one of: best_effort, reliable"),
    D::new(
        "scan_qos.depth",
        T::Integer,
        "",
        "History depth (keep last) of the scan subscription",
    )
    .range(1.0, 10000.0),
];
