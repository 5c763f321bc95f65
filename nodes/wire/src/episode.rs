//! Episodes on the wire: the session's events as
//! `snn_nav_msgs/EpisodeEvent`, and outcomes back from their codes.

use snn_nav_msgs::msg::EpisodeEvent;
use snn_nav_session::Event;
use snn_nav_world::Outcome;

use crate::time::header;

/// The event code of an outcome (the constants of `EpisodeEvent.msg`).
pub fn outcome_code(o: Outcome) -> u8 {
    match o {
        Outcome::Reached => EpisodeEvent::REACHED,
        Outcome::Collided => EpisodeEvent::COLLIDED,
        Outcome::TimedOut => EpisodeEvent::TIMED_OUT,
    }
}

/// The outcome of an event code; `None` for `STARTED`, `TRUNCATED` and
/// unknown codes.
pub fn outcome_of_code(code: u8) -> Option<Outcome> {
    match code {
        EpisodeEvent::REACHED => Some(Outcome::Reached),
        EpisodeEvent::COLLIDED => Some(Outcome::Collided),
        EpisodeEvent::TIMED_OUT => Some(Outcome::TimedOut),
        _ => None,
    }
}

/// `snn_nav_msgs/EpisodeEvent` of a session event at `ns`, labelled
/// `phase`, poses in `frame`; `None` for `Finished`, which has no message.
pub fn episode_event(e: &Event, ns: u64, phase: &str, frame: &str) -> Option<EpisodeEvent> {
    let mut m = EpisodeEvent {
        header: header(ns, frame),
        phase: phase.to_owned(),
        ..Default::default()
    };
    match e {
        Event::Started {
            episode,
            scenario_seed,
            start,
            target,
        } => {
            m.episode = *episode;
            m.event = EpisodeEvent::STARTED;
            m.scenario_seed = scenario_seed.unwrap_or(0);
            m.start_x = start.x;
            m.start_y = start.y;
            m.start_theta = start.theta;
            m.target_x = target[0];
            m.target_y = target[1];
        }
        Event::Ended {
            episode,
            outcome,
            stats,
            scenario_seed,
            distance_to_target,
        } => {
            m.episode = *episode;
            m.distance_to_target = *distance_to_target;
            m.event = outcome_code(*outcome);
            m.scenario_seed = scenario_seed.unwrap_or(0);
            m.duration = stats.elapsed;
            m.path_length = stats.path_length;
            m.straight_line_distance = stats.straight_line_distance;
        }
        Event::Truncated {
            episode,
            stats,
            scenario_seed,
            distance_to_target,
        } => {
            m.episode = *episode;
            m.distance_to_target = *distance_to_target;
            m.event = EpisodeEvent::TRUNCATED;
            m.scenario_seed = scenario_seed.unwrap_or(0);
            m.duration = stats.elapsed;
            m.path_length = stats.path_length;
            m.straight_line_distance = stats.straight_line_distance;
        }
        Event::Finished => return None,
    }
    Some(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outcome_codes_round_trip() {
        for o in [Outcome::Reached, Outcome::Collided, Outcome::TimedOut] {
            assert_eq!(outcome_of_code(outcome_code(o)), Some(o));
        }
        assert_eq!(outcome_of_code(EpisodeEvent::STARTED), None);
        assert_eq!(outcome_of_code(EpisodeEvent::TRUNCATED), None);
        assert_eq!(outcome_of_code(200), None);
    }
}
