//! `sensor_period`: a realtime simulator may publish its sensors slower
//! than its control period; anything else is an error naming it.

use snn_nav_config::SimulatorParams;

fn load(overrides: &[&str]) -> Result<SimulatorParams, String> {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    snn_nav_config::load::<SimulatorParams>("/", "simulator", &[], &o).map_err(|e| e.to_string())
}

#[test]
fn a_slower_sensor_period_is_for_realtime_only() {
    let p = load(&["time_mode:=realtime", "sensor_period:=0.05"]).unwrap();
    assert_eq!(p.sensor_period, 0.05);
    assert_eq!(load(&[]).unwrap().sensor_period, 0.0);
    for (bad, says) in [
        (vec!["sensor_period:=0.1"], "lockstep"),
        (
            vec!["time_mode:=realtime", "sensor_period:=0.005"],
            "control_period",
        ),
        (vec!["time_mode:=realtime", "sensor_period:=-1.0"], ">= 0"),
    ] {
        let e = load(&bad).unwrap_err();
        assert!(
            e.contains("sensor_period") && e.contains(says),
            "{bad:?}: {e}"
        );
    }
}
