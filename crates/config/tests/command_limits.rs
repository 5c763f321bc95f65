//! The brain's command limits (`decoding.limits`): the shipped brain knows
//! the shipped robot, no command it decodes exceeds the robot's wheels, and
//! a brain configured for another robot than the simulated one is refused
//! by name.

use snn_nav_brain::{command, config::DecodingConfig};
use snn_nav_config::Configs;
use snn_nav_world::DiffDrive;

fn shipped() -> Configs {
    Configs::load(&[], &[]).expect("shipped configs")
}

#[test]
fn no_decoded_command_exceeds_the_shipped_robot() {
    let c = shipped();
    let d: &DecodingConfig = &c.brain.brain.decoding;
    let robot = &c.sim.world.robot;
    let drive = DiffDrive::of(robot);
    let mut limited = 0;
    // Turn rates past max_angular both ways, and every governor factor from
    // stopped (touching) to full speed (nothing in range).
    for i in -40..=40 {
        let angular = f64::from(i) * 0.1;
        for r in [f32::NEG_INFINITY, 0.1, 0.25, 0.4, 0.55, 0.7, f32::INFINITY] {
            let a = command(angular, [r, f32::INFINITY], d);
            let w = drive.wheel_speeds(a.linear, a.angular);
            let m = w.left.abs().max(w.right.abs());
            assert!(
                m <= robot.max_wheel_speed * (1.0 + 1e-12),
                "angular {angular}, range {r}: wheels {w:?} beyond {}",
                robot.max_wheel_speed
            );
            assert!(a.linear.abs() <= d.limits.max_linear);
            assert!(a.angular.abs() <= d.limits.max_angular);
            // The turning radius is kept: the sign and the ratio.
            let raw_linear = d.base_speed * snn_nav_brain::governor([r, f32::INFINITY], d);
            let raw_angular = angular.clamp(-d.max_angular, d.max_angular);
            if a.linear != raw_linear {
                limited += 1;
                let k = a.linear / raw_linear;
                assert!(k > 0.0 && k < 1.0);
                assert!((a.angular - raw_angular * k).abs() < 1e-12);
            } else {
                assert_eq!(a.angular, raw_angular, "within the limits, untouched");
            }
        }
    }
    // The shipped decoding (0.2 m/s, up to 1.5 rad/s) does reach the
    // Burger's wheel limit when it turns hard: the limit is exercised.
    assert!(limited > 0);
}

#[test]
fn a_brain_for_another_robot_is_refused_by_name() {
    let e = Configs::load(&[], &["brain:decoding.limits.wheel_radius:=0.0205".into()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("decoding.limits.wheel_radius") && e.contains("world.robot.wheel_radius"),
        "{e}"
    );
    let e = Configs::load(&[], &["brain:decoding.limits.max_wheel_speed:=0.0".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("decoding.limits.max_wheel_speed"), "{e}");
    // Both changed together is a consistent (smaller) robot.
    Configs::load(
        &[],
        &[
            "brain:decoding.limits.max_wheel_speed:=5.0".into(),
            "simulator:world.robot.max_wheel_speed:=5.0".into(),
        ],
    )
    .expect("consistent limits");
}
