//! No input makes the world panic; outputs stay in their documented ranges.

mod common;

use common::*;
use proptest::prelude::*;
use snn_nav_world::{Pose2, Scenario, WheelSpeeds, World, WorldConfig};

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -20.0..20.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => any::<f64>(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 512,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn commands_never_panic_and_respect_the_limit(
        seed in 0u64..50,
        cmds in proptest::collection::vec((any_f64(), any_f64(), any::<bool>()), 1..20),
    ) {
        let cfg = shipped_config();
        let max = cfg.robot.max_wheel_speed;
        let s = Scenario::generate(&cfg, seed).unwrap();
        let mut w = World::new(&cfg, s, seed).unwrap();
        for (a, b, twist) in cmds {
            let r = if twist { w.set_twist(a, b) } else { w.set_wheel_speeds(WheelSpeeds::new(a, b)) };
            let ws = w.wheel_speeds();
            match r {
                Ok(rep) => {
                    prop_assert!(a.is_finite() && b.is_finite());
                    prop_assert_eq!(rep.applied, ws);
                }
                Err(_) => {
                    prop_assert!(!(a.is_finite() && b.is_finite()));
                    prop_assert_eq!(ws, WheelSpeeds::ZERO);
                }
            }
            prop_assert!(ws.left.abs() <= max && ws.right.abs() <= max, "{:?}", ws);
            w.advance(50);
            let p = w.pose();
            prop_assert!(p.is_finite());
            prop_assert!(p.theta > -std::f64::consts::PI && p.theta <= std::f64::consts::PI);
            let r = w.sense();
            for c in r.colour {
                prop_assert!((0.0..=1.0).contains(&c.intensity));
            }
            for u in r.ultrasonic {
                prop_assert!(u.range.is_infinite() || (u.range >= u.min_range && u.range < u.max_range));
            }
            let gt = w.ground_truth();
            prop_assert!(gt.target_distance.is_finite() && gt.obstacle_clearance.is_finite());
        }
    }

    #[test]
    fn arbitrary_config_values_are_checked_not_panicked_on(
        vals in proptest::collection::vec(any_f64(), 12),
        ints in proptest::collection::vec(any::<u32>(), 3),
    ) {
        let mut cfg: WorldConfig = shipped_config();
        cfg.robot.wheel_radius = vals[0];
        cfg.robot.max_wheel_speed = vals[1].abs();
        cfg.arena.size_x = vals[2];
        cfg.ultrasonic.field_of_view = vals[3];
        cfg.ultrasonic.max_range = vals[4];
        cfg.colour.max_range = vals[5];
        cfg.obstacles.max_side = vals[6];
        cfg.target.radius = vals[7];
        cfg.episode.timeout = vals[8];
        cfg.physics.dt = vals[9].abs() * 1e-3;
        cfg.colour.left.yaw = vals[10];
        cfg.episode.min_start_target_distance = vals[11];
        cfg.ultrasonic.rays = ints[0] % 2000;
        cfg.obstacles.count = ints[1] % 20;
        cfg.episode.placement_attempts = ints[2] % 200;
        if cfg.validate().is_ok() {
            // A valid config generates (or refuses with CannotPlace) and runs.
            if let Ok(s) = Scenario::generate(&cfg, u64::from(ints[0])) {
                let mut w = World::new(&cfg, s, 0).unwrap();
                w.set_twist(0.1, 0.3).unwrap();
                w.advance(100);
                let _ = w.sense();
            }
        } else {
            prop_assert!(Scenario::generate(&cfg, 0).is_err());
        }
    }

    #[test]
    fn arbitrary_scenarios_are_validated_not_panicked_on(
        vals in proptest::collection::vec(any_f64(), 10),
    ) {
        let cfg = shipped_config();
        let s = scene(
            &cfg,
            vec![obstacle(&cfg, [vals[0], vals[1]], [vals[2], vals[3]], vals[4])],
            [vals[5], vals[6]],
            Pose2::new(vals[7], vals[8], vals[9]),
        );
        if let Ok(mut w) = World::new(&cfg, s, 0) {
            w.set_twist(0.2, 0.1).unwrap();
            w.advance(1000);
            let _ = w.sense();
            prop_assert!(w.pose().is_finite());
        }
    }

    #[test]
    fn json_parser_never_panics(text in ".{0,200}") {
        let _ = Scenario::from_json(&text);
        let _ = snn_nav_world::ScenarioSet::from_json(&text);
    }
}
