//! The ROS 2 parameter services of a node, from its declaration list
//! (`snn_nav_config::decl`) and the parameters it was loaded with.
//!
//! | service (under the node's fully qualified name) | type |
//! |---|---|
//! | `list_parameters` | `rcl_interfaces/srv/ListParameters` |
//! | `get_parameters` | `rcl_interfaces/srv/GetParameters` |
//! | `get_parameter_types` | `rcl_interfaces/srv/GetParameterTypes` |
//! | `describe_parameters` | `rcl_interfaces/srv/DescribeParameters` |
//! | `set_parameters` | `rcl_interfaces/srv/SetParameters` |
//! | `set_parameters_atomically` | `rcl_interfaces/srv/SetParametersAtomically` |
//!
//! with the request/reply mapping rmw_fastrtps speaks
//! (`ServiceMapping::Enhanced`), and every accepted change published on
//! `/parameter_events` (`rcl_interfaces/msg/ParameterEvent`, rclcpp's
//! `ParameterEventsQoS`: reliable, volatile, keep last 1000) with the
//! node's fully qualified name.
//!
//! The values served are the node's effective parameters (the merged tree
//! it was loaded from); a declaration with a `*` segment stands for the
//! keys present. Descriptions carry the unit, ranges are
//! `FloatingPointRange` or `IntegerRange`, other constraints are
//! `additional_constraints`, and only dynamic parameters are writable.
//! What may change and what is refused is [`LiveParams::set`]'s:
//! `set_parameters` takes each parameter on its own, in order;
//! `set_parameters_atomically` all or none. An accepted change reaches the
//! node through the callback given to [`serve`], which the node applies
//! between two control periods.
//!
//! ros2-client's own parameter services (`NodeOptions::
//! start_parameter_services`) are not used: they describe every parameter
//! as "(description missing, not implemented)" without ranges, and run
//! only inside its spinner.

pub mod wire;

use std::sync::{Arc, Mutex};

use futures::StreamExt;
use ros2_client::parameters::raw;
use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::rcl_interfaces::{
    DescribeParametersRequest, DescribeParametersResponse, GetParameterTypesRequest,
    GetParameterTypesResponse, GetParametersRequest, GetParametersResponse, ListParametersRequest,
    ListParametersResponse, ListParametersResult, SetParametersAtomicallyResponse,
    SetParametersRequest, SetParametersResponse,
};
use ros2_client::service::Server;
use ros2_client::{
    MessageTypeName, Name, Publisher, QosProfile, RmwRequestId, ServiceMapping, ServiceTypeName,
};
use snn_nav_config::decl::ParamValue;
use snn_nav_config::{LiveParams, NodeParams};
use tracing::{info, warn};

use crate::names::fully_qualified;
use crate::node::{NodeError, RosNode};

/// The parameter events topic.
pub const EVENTS_TOPIC: &str = "/parameter_events";

/// rclcpp's `ParameterEventsQoS`: reliable, volatile, keep last 1000.
pub fn events_qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::Wait(std::time::Duration::from_millis(100)))
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 1000 })
}

/// rmw's services default: reliable, volatile, keep last 10.
fn service_qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::Wait(std::time::Duration::from_millis(100)))
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 })
}

/// What the server and the node share: the live parameters and the events
/// writer.
struct Shared<N> {
    live: Mutex<LiveParams<N>>,
    events: Publisher<raw::ParameterEvent>,
    fqn: String,
}

impl<N> Shared<N> {
    /// Publishes one event for `changed` (none when it is empty).
    fn publish(&self, changed: &[(String, ParamValue)]) {
        if changed.is_empty() {
            return;
        }
        let event = raw::ParameterEvent {
            stamp: ros2_client::builtin_interfaces::Time::now(),
            node: self.fqn.clone(),
            new_parameters: Vec::new(),
            changed_parameters: changed
                .iter()
                .map(|(name, v)| raw::Parameter {
                    name: name.clone(),
                    value: wire::to_raw(Some(v)),
                })
                .collect(),
            deleted_parameters: Vec::new(),
        };
        if let Err(e) = self.events.publish(event) {
            warn!("{EVENTS_TOPIC}: cannot publish: {e:?}");
        }
    }
}

/// A handle of a node's parameter server: what the node itself changes
/// (its phase through a topic, say) is stored and announced through it.
pub struct ParamHandle<N> {
    shared: Arc<Shared<N>>,
}

impl<N: NodeParams + Clone> ParamHandle<N> {
    /// Records that the node changed parameter `name` to `value` itself,
    /// and publishes the event; an unknown or refused value is an error.
    pub fn note(&self, name: &str, value: ParamValue) -> Result<(), String> {
        let changed = self
            .shared
            .live
            .lock()
            .expect("parameter lock")
            .set(&[(name.to_owned(), value)])
            .map_err(|e| e.to_string())?;
        self.shared.publish(&changed);
        Ok(())
    }

    /// The value of parameter `name` now.
    pub fn get(&self, name: &str) -> Option<ParamValue> {
        self.shared
            .live
            .lock()
            .expect("parameter lock")
            .get(name)
            .cloned()
    }
}

/// The six servers.
struct Servers {
    list: Server<ListParametersRequest, ListParametersResponse>,
    get: Server<GetParametersRequest, GetParametersResponse>,
    types: Server<GetParameterTypesRequest, GetParameterTypesResponse>,
    describe: Server<DescribeParametersRequest, DescribeParametersResponse>,
    set: Server<SetParametersRequest, SetParametersResponse>,
    atomic: Server<SetParametersRequest, SetParametersAtomicallyResponse>,
}

fn server<Q, R>(
    node: &mut RosNode,
    fqn: &str,
    service: &str,
    ty: &str,
) -> Result<Server<Q, R>, NodeError>
where
    Q: ros2_client::Message + Clone + 'static,
    R: ros2_client::Message + 'static,
{
    let create = |message: String| NodeError::Create {
        what: format!("service {fqn}/{service}"),
        message,
    };
    let name = Name::new(fqn, service).map_err(|e| create(format!("{e:?}")))?;
    node.inner_mut()
        .create_server(
            ServiceMapping::Enhanced,
            &name,
            &ServiceTypeName::new("rcl_interfaces", ty),
            service_qos(),
            service_qos(),
        )
        .map_err(|e| create(e.to_string()))
}

/// Serves the parameter services of `node` over `live`, on a task of the
/// current tokio runtime (ended with the runtime). `on_change` gets the
/// node's new parameters after each accepted change (from the services or
/// through [`ParamHandle::note`]'s caller, who applies it already).
pub fn serve<N>(
    node: &mut RosNode,
    live: LiveParams<N>,
    on_change: impl Fn(&N) + Send + 'static,
) -> Result<ParamHandle<N>, NodeError>
where
    N: NodeParams + Clone + Send + 'static,
{
    let fqn = fully_qualified(node.namespace(), node.name());
    let servers = Servers {
        list: server(node, &fqn, "list_parameters", "ListParameters")?,
        get: server(node, &fqn, "get_parameters", "GetParameters")?,
        types: server(node, &fqn, "get_parameter_types", "GetParameterTypes")?,
        describe: server(node, &fqn, "describe_parameters", "DescribeParameters")?,
        set: server(node, &fqn, "set_parameters", "SetParameters")?,
        atomic: server(
            node,
            &fqn,
            "set_parameters_atomically",
            "SetParametersAtomically",
        )?,
    };
    let events = node
        .publisher(
            EVENTS_TOPIC,
            MessageTypeName::new("rcl_interfaces", "ParameterEvent"),
            events_qos(),
        )?
        .into_inner();
    let shared = Arc::new(Shared {
        live: Mutex::new(live),
        events,
        fqn,
    });
    tokio::spawn(run(servers, Arc::clone(&shared), on_change));
    Ok(ParamHandle { shared })
}

/// Answers requests until the runtime ends.
async fn run<N>(s: Servers, shared: Arc<Shared<N>>, on_change: impl Fn(&N) + Send + 'static)
where
    N: NodeParams + Clone + Send + 'static,
{
    let list = s.list.receive_request_stream();
    let get = s.get.receive_request_stream();
    let types = s.types.receive_request_stream();
    let describe = s.describe.receive_request_stream();
    let set = s.set.receive_request_stream();
    let atomic = s.atomic.receive_request_stream();
    tokio::pin!(list, get, types, describe, set, atomic);
    let lock = || shared.live.lock().expect("parameter lock");
    loop {
        tokio::select! {
            Some(r) = list.next() => {
                let Some((id, q)) = ok(r, "list_parameters") else { continue };
                let (names, prefixes) = {
                    let live = lock();
                    wire::list(live.values().iter().map(|(n, _)| n.as_str()), &q.prefixes, q.depth)
                };
                let result = ListParametersResult { names, prefixes };
                reply(&s.list, id, ListParametersResponse { result }, "list_parameters").await;
            }
            Some(r) = get.next() => {
                let Some((id, q)) = ok(r, "get_parameters") else { continue };
                let values = {
                    let live = lock();
                    q.names.iter().map(|n| wire::to_raw(live.get(n))).collect()
                };
                reply(&s.get, id, GetParametersResponse { values }, "get_parameters").await;
            }
            Some(r) = types.next() => {
                let Some((id, q)) = ok(r, "get_parameter_types") else { continue };
                let values = {
                    let live = lock();
                    q.names
                        .iter()
                        .map(|n| live.get(n).map_or(raw::ParameterType::NOT_SET, |v| wire::type_code(v.param_type())))
                        .collect()
                };
                reply(&s.types, id, GetParameterTypesResponse { values }, "get_parameter_types").await;
            }
            Some(r) = describe.next() => {
                let Some((id, q)) = ok(r, "describe_parameters") else { continue };
                let values = {
                    let live = lock();
                    q.names.iter().map(|n| wire::descriptor(n, live.declaration(n))).collect()
                };
                reply(&s.describe, id, DescribeParametersResponse { values }, "describe_parameters").await;
            }
            Some(r) = set.next() => {
                let Some((id, q)) = ok(r, "set_parameters") else { continue };
                let results = q
                    .parameter
                    .iter()
                    .map(|p| result(apply(&shared, std::slice::from_ref(p), &on_change)))
                    .collect();
                reply(&s.set, id, SetParametersResponse { results }, "set_parameters").await;
            }
            Some(r) = atomic.next() => {
                let Some((id, q)) = ok(r, "set_parameters_atomically") else { continue };
                let result = result(apply(&shared, &q.parameter, &on_change));
                reply(&s.atomic, id, SetParametersAtomicallyResponse { result }, "set_parameters_atomically").await;
            }
            else => return,
        }
    }
}

/// Applies `params` all together, publishes the event and tells the node.
fn apply<N: NodeParams + Clone>(
    shared: &Shared<N>,
    params: &[raw::Parameter],
    on_change: &impl Fn(&N),
) -> Result<(), String> {
    let changes = params
        .iter()
        .map(|p| {
            wire::from_raw(&p.value)
                .map(|v| (p.name.clone(), v))
                .map_err(|why| format!("parameter `{}`: {why}", p.name))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut live = shared.live.lock().expect("parameter lock");
    let changed = live.set(&changes).map_err(|e| e.to_string())?;
    let typed = live.typed().clone();
    drop(live);
    for (name, v) in &changed {
        info!("parameter {name} set to {}", v.to_text());
    }
    shared.publish(&changed);
    on_change(&typed);
    Ok(())
}

fn result(r: Result<(), String>) -> raw::SetParametersResult {
    match r {
        Ok(()) => raw::SetParametersResult {
            successful: true,
            reason: String::new(),
        },
        Err(reason) => raw::SetParametersResult {
            successful: false,
            reason,
        },
    }
}

fn ok<T>(
    r: ros2_client::ReadResult<(RmwRequestId, T)>,
    service: &str,
) -> Option<(RmwRequestId, T)> {
    r.map_err(|e| warn!("{service}: undecodable request dropped: {e:?}"))
        .ok()
}

async fn reply<Q, R>(server: &Server<Q, R>, id: RmwRequestId, response: R, service: &str)
where
    Q: ros2_client::Message + Clone + 'static,
    R: ros2_client::Message + 'static,
{
    if let Err(e) = server.async_send_response(id, response).await {
        warn!("{service}: cannot send the response: {e:?}");
    }
}
