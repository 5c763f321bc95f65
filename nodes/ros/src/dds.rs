//! DDS participants on loopback, and the ROS domain id.
//!
//! DDS discovers peers by multicast on every interface unless told
//! otherwise. Every participant this project creates is limited to the
//! addresses of a [`DdsScope`], loopback by default, as ROS 2's
//! `ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST` does. A real multi-host robot
//! widens it explicitly (`--dds-interfaces 192.168.1.10` on the command
//! line, or `SNN_NAV_DDS_INTERFACES`).
//!
//! The scope's addresses ([`DdsScope::addresses`]) go to rustdds'
//! `with_only_networks`. rustdds 0.15.1 bound its sockets to `0.0.0.0`
//! whatever that filter said; the workspace uses a patched copy
//! (`vendor/rustdds`, see its `SNN-NAV.md`) in which the filter also decides
//! where each socket binds. Per participant (`P` its participant id, ports
//! of DDS's mapping for domain `D`):
//!
//! | socket | [`DdsScope::Loopback`] | [`DdsScope::Addresses`] |
//! |---|---|---|
//! | SPDP unicast listener, `7410 + 250 D + 2 P` | `127.0.0.1` | each address given, and `127.0.0.1` (one socket each, same port) |
//! | user-traffic unicast listener, `7411 + 250 D + 2 P` | `127.0.0.1` | as above |
//! | multicast listeners, `7400`/`7401 + 250 D` | none (`lo` cannot multicast) | the group `239.255.0.1`, joined on the interfaces of the addresses that can multicast; none if no such interface |
//! | unicast sender, ephemeral port | `127.0.0.1` | the first non-loopback address given (else the first) |
//! | multicast senders | none | one per multicast interface of the addresses, bound to its address |
//!
//! rustdds' unicast transport is IPv4 only: IPv6 addresses in the scope
//! bind nothing. The participant advertises exactly its bound unicast addresses (and the
//! group when it joined one). In loopback scope peers on this host find it
//! by unicast SPDP to `127.0.0.1` at the well-known ports of the first
//! participant ids, which rustdds sends and Cyclone DDS
//! (`scripts/cyclonedds-loopback.xml`) and the Fast DDS test peer (initial
//! peers) send too. [`DdsScope::AllInterfaces`] is rustdds' own default:
//! `0.0.0.0` everywhere. `tests/sockets.rs` lists a running robot's sockets.

use std::net::{IpAddr, Ipv4Addr};

use ros2_client::Context;
use rustdds::DomainParticipantBuilder;

/// Environment variable naming the interfaces DDS may use: `loopback`
/// (default), `all`, or a comma-separated list of local IP addresses.
pub const INTERFACES_ENV: &str = "SNN_NAV_DDS_INTERFACES";

/// Which local interfaces DDS uses for discovery and data.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum DdsScope {
    /// 127.0.0.1 only: nothing leaves the host.
    #[default]
    Loopback,
    /// The interfaces holding these local addresses (always plus loopback,
    /// so that nodes on the same host still meet).
    Addresses(Vec<IpAddr>),
    /// Every interface, DDS's own default. Only on explicit request.
    AllInterfaces,
}

/// Why a DDS participant could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum DdsError {
    /// `ROS_DOMAIN_ID` is not a valid domain id.
    #[error("ROS_DOMAIN_ID={value:?} is not a valid domain id (an integer 0..=232)")]
    BadDomainId {
        /// The value found.
        value: String,
    },
    /// The interface scope could not be parsed.
    #[error(
        "bad DDS interface scope {value:?}: expected `loopback`, `all`, or comma-separated IP addresses"
    )]
    BadScope {
        /// The value found.
        value: String,
    },
    /// rustdds refused to create the participant.
    #[error("cannot create a DDS participant on domain {domain}: {message}")]
    Create {
        /// The domain.
        domain: u16,
        /// rustdds' message.
        message: String,
    },
}

impl DdsScope {
    /// Parses `loopback`, `all`, or `10.0.0.2,10.0.0.3`.
    pub fn parse(s: &str) -> Result<Self, DdsError> {
        let t = s.trim();
        match t {
            "" | "loopback" | "localhost" | "lo" => Ok(Self::Loopback),
            "all" => Ok(Self::AllInterfaces),
            _ => t
                .split(',')
                .map(|p| p.trim().parse::<IpAddr>())
                .collect::<Result<Vec<_>, _>>()
                .map(Self::Addresses)
                .map_err(|_| DdsError::BadScope { value: s.into() }),
        }
    }

    /// The scope named by [`INTERFACES_ENV`], loopback when unset.
    pub fn from_env() -> Result<Self, DdsError> {
        match std::env::var(INTERFACES_ENV) {
            Ok(v) => Self::parse(&v),
            Err(_) => Ok(Self::Loopback),
        }
    }

    /// The addresses given to rustdds' `with_only_networks`, or `None` for
    /// every interface.
    pub fn addresses(&self) -> Option<Vec<IpAddr>> {
        let lo = IpAddr::V4(Ipv4Addr::LOCALHOST);
        match self {
            Self::Loopback => Some(vec![lo]),
            Self::Addresses(a) => {
                let mut v = a.clone();
                if !v.contains(&lo) {
                    v.push(lo);
                }
                Some(v)
            }
            Self::AllInterfaces => None,
        }
    }
}

/// The ROS domain id from `ROS_DOMAIN_ID` (0 when unset, as in ROS 2).
/// ros2-client does not read it itself.
pub fn domain_id_from_env() -> Result<u16, DdsError> {
    match std::env::var("ROS_DOMAIN_ID") {
        Ok(v) if v.trim().is_empty() => Ok(0),
        Ok(v) => parse_domain_id(&v),
        Err(_) => Ok(0),
    }
}

/// Parses a domain id (0..=232, the range DDS's port mapping allows).
pub fn parse_domain_id(v: &str) -> Result<u16, DdsError> {
    v.trim()
        .parse::<u16>()
        .ok()
        .filter(|d| *d <= 232)
        .ok_or_else(|| DdsError::BadDomainId { value: v.into() })
}

/// A ROS 2 context over a new DDS participant on `domain`, limited to
/// `scope`.
pub fn context(domain: u16, scope: &DdsScope) -> Result<Context, DdsError> {
    let mut builder = DomainParticipantBuilder::new(domain);
    if let Some(addrs) = scope.addresses() {
        builder = builder.with_only_networks(addrs);
    }
    let building = crate::logging::ParticipantBuild::start();
    let dp = builder.build().map_err(|e| DdsError::Create {
        domain,
        message: e.to_string(),
    })?;
    building.built(&dp);
    Context::from_domain_participant(dp).map_err(|e| DdsError::Create {
        domain,
        message: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scope_parsing() {
        assert_eq!(DdsScope::parse("loopback").unwrap(), DdsScope::Loopback);
        assert_eq!(DdsScope::parse("all").unwrap(), DdsScope::AllInterfaces);
        let s = DdsScope::parse("10.0.0.2, 10.0.0.3").unwrap();
        assert_eq!(s.addresses().unwrap().len(), 3, "loopback is always added");
        assert!(DdsScope::parse("eth0").is_err());
        assert_eq!(
            DdsScope::Loopback.addresses().unwrap(),
            vec![IpAddr::V4(Ipv4Addr::LOCALHOST)]
        );
    }

    #[test]
    fn domain_id_parsing() {
        assert_eq!(parse_domain_id("42").unwrap(), 42);
        assert!(parse_domain_id("233").is_err());
        assert!(parse_domain_id("-1").is_err());
        let e = parse_domain_id("abc").unwrap_err().to_string();
        assert!(e.contains("ROS_DOMAIN_ID=\"abc\""), "{e}");
    }
}
