//! Rewards on the wire: a judge's verdict as `snn_nav_msgs/Reward`, and the
//! value and cause the brain takes from it.

use snn_nav_msgs::msg::Reward as RewardMsg;
use snn_nav_reward::{Cause, Reward};

use crate::time::header;

/// The message code of a cause (the constants of `Reward.msg`).
pub fn cause_code(c: Cause) -> u8 {
    match c {
        Cause::None => RewardMsg::NONE,
        Cause::TargetReached => RewardMsg::TARGET_REACHED,
        Cause::Collision => RewardMsg::COLLISION,
        Cause::ObstacleNear => RewardMsg::OBSTACLE_NEAR,
        Cause::Shaping => RewardMsg::SHAPING,
    }
}

/// `snn_nav_msgs/Reward` of a verdict, stamped `ns` in `frame`.
pub fn reward_message(ns: u64, frame: &str, r: &Reward) -> RewardMsg {
    RewardMsg {
        header: header(ns, frame),
        reward: r.value as f32,
        cause: cause_code(r.cause),
    }
}

/// The value and cause code of a `Reward` message; a non-finite value is
/// refused.
pub fn reward_value(m: &RewardMsg) -> Result<(f32, u8), String> {
    if m.reward.is_finite() {
        Ok((m.reward, m.cause))
    } else {
        Err(format!("non-finite reward {}", m.reward))
    }
}
