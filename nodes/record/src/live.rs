//! The live view: a Foxglove WebSocket server (protocol
//! `foxglove.websocket.v1`) that advertises the recorder's channels (ROS 2
//! encoding: `ros2msg` schemas, CDR messages, as in the MCAP file) and
//! streams each message to the clients subscribed to its channel. Loopback
//! by default, as all networking here.
//!
//! The protocol as served: on connect the server sends `serverInfo` and
//! `advertise` (JSON text frames); a client sends `subscribe` /
//! `unsubscribe`; each message goes out as a binary frame `0x01`,
//! subscription id (u32 LE), time (u64 LE, ns of sim time), payload.

use std::collections::HashMap;
use std::net::{SocketAddr, TcpListener};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use futures::{SinkExt, StreamExt};
use serde_json::{Value, json};
use tokio::sync::{broadcast, oneshot};
use tokio_tungstenite::tungstenite::handshake::server::{ErrorResponse, Request, Response};
use tokio_tungstenite::tungstenite::http::HeaderValue;
use tokio_tungstenite::tungstenite::{Bytes, Message};

/// The WebSocket subprotocol of the Foxglove protocol.
pub const SUBPROTOCOL: &str = "foxglove.websocket.v1";

/// Default port of `snn-nav run --live` (Foxglove's usual one).
pub const DEFAULT_PORT: u16 = 8765;

/// A channel as advertised.
#[derive(Debug, Clone)]
pub struct LiveChannel {
    /// Topic.
    pub topic: String,
    /// ROS type, e.g. `nav_msgs/msg/Odometry`.
    pub schema_name: String,
    /// Its `ros2msg` schema.
    pub schema: String,
    /// Whether every message goes out (markers, episode events, weights),
    /// else at most [`RATE_HZ`] a second of wall time: the lockstep runs
    /// many times faster than real time, faster than a viewer can draw.
    pub every_message: bool,
}

/// Most messages a second (wall time) of a throttled channel.
pub const RATE_HZ: f64 = 50.0;

/// One message for the clients: channel index, sim time, CDR.
type Frame = Arc<(u32, u64, Vec<u8>)>;

/// Messages that may wait for a slow client before it skips ahead.
const BACKLOG: usize = 16_384;

/// A running server.
pub struct Live {
    tx: broadcast::Sender<Frame>,
    // Per channel: throttled or not, and when it last went out.
    pace: Vec<(bool, Option<Instant>)>,
    addr: SocketAddr,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

/// Binds `addr` now (so that a port in use is an error at once, naming
/// it); serving starts with [`Live::serve`].
pub fn bind(addr: SocketAddr) -> std::io::Result<TcpListener> {
    let l = TcpListener::bind(addr)?;
    l.set_nonblocking(true)?;
    Ok(l)
}

impl Live {
    /// Serves `channels` on `listener` from a thread of its own.
    pub fn serve(listener: TcpListener, channels: Vec<LiveChannel>) -> std::io::Result<Self> {
        let addr = listener.local_addr()?;
        let (tx, _) = broadcast::channel(BACKLOG);
        let (stop, stopped) = oneshot::channel();
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()?;
        let sender = tx.clone();
        let advertise = Arc::new(advertise(&channels));
        let pace = channels.iter().map(|c| (!c.every_message, None)).collect();
        let thread = std::thread::Builder::new()
            .name("foxglove-live".into())
            .spawn(move || {
                rt.block_on(async move {
                    let listener = match tokio::net::TcpListener::from_std(listener) {
                        Ok(l) => l,
                        Err(e) => {
                            tracing::warn!("live view: {e}");
                            return;
                        }
                    };
                    let accept = async {
                        loop {
                            let Ok((stream, peer)) = listener.accept().await else {
                                continue;
                            };
                            let rx = sender.subscribe();
                            let adv = advertise.clone();
                            tokio::spawn(async move {
                                if let Err(e) = client(stream, rx, &adv).await {
                                    tracing::info!("live view: client {peer}: {e}");
                                }
                            });
                        }
                    };
                    tokio::select! {
                        _ = accept => {}
                        _ = stopped => {}
                    }
                });
            })?;
        Ok(Self {
            tx,
            pace,
            addr,
            stop: Some(stop),
            thread: Some(thread),
        })
    }

    /// The address served.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Hands one message to the clients (none connected: nothing to do),
    /// throttled as its channel says.
    pub fn send(&mut self, channel: u32, time_ns: u64, cdr: &[u8]) {
        if self.tx.receiver_count() == 0 {
            return;
        }
        if let Some((throttled, last)) = self.pace.get_mut(channel as usize) {
            let now = Instant::now();
            let gap = Duration::from_secs_f64(1.0 / RATE_HZ);
            if *throttled && last.is_some_and(|l| now.duration_since(l) < gap) {
                return;
            }
            *last = Some(now);
        }
        let _ = self.tx.send(Arc::new((channel, time_ns, cdr.to_vec())));
    }
}

impl Drop for Live {
    fn drop(&mut self) {
        if let Some(s) = self.stop.take() {
            let _ = s.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// `serverInfo` and `advertise`, channel ids = indices.
fn advertise(channels: &[LiveChannel]) -> [String; 2] {
    let info = json!({
        "op": "serverInfo",
        "name": "snn-nav",
        "capabilities": [],
        "supportedEncodings": [],
        "metadata": {},
    });
    let list: Vec<Value> = channels
        .iter()
        .enumerate()
        .map(|(i, c)| {
            json!({
                "id": i,
                "topic": c.topic,
                "encoding": "cdr",
                "schemaName": c.schema_name,
                "schema": c.schema,
                "schemaEncoding": "ros2msg",
            })
        })
        .collect();
    let adv = json!({ "op": "advertise", "channels": list });
    [info.to_string(), adv.to_string()]
}

/// Accepts only clients that speak the Foxglove subprotocol, and says so.
#[allow(clippy::result_large_err)] // tungstenite's callback signature
fn handshake(req: &Request, mut resp: Response) -> Result<Response, ErrorResponse> {
    let offered = req
        .headers()
        .get_all("sec-websocket-protocol")
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .any(|p| p.trim() == SUBPROTOCOL);
    if offered {
        resp.headers_mut().insert(
            "sec-websocket-protocol",
            HeaderValue::from_static(SUBPROTOCOL),
        );
        Ok(resp)
    } else {
        let mut e = ErrorResponse::new(Some(format!("subprotocol {SUBPROTOCOL} required")));
        *e.status_mut() = tokio_tungstenite::tungstenite::http::StatusCode::BAD_REQUEST;
        Err(e)
    }
}

/// One client: the advertisement, then its subscriptions served until it
/// leaves or the server stops.
async fn client(
    stream: tokio::net::TcpStream,
    mut rx: broadcast::Receiver<Frame>,
    adv: &[String; 2],
) -> Result<(), String> {
    let ws = tokio_tungstenite::accept_hdr_async(stream, handshake)
        .await
        .map_err(|e| e.to_string())?;
    let (mut tx, mut incoming) = ws.split();
    for text in adv {
        tx.send(Message::text(text.clone()))
            .await
            .map_err(|e| e.to_string())?;
    }
    // channel -> subscription ids
    let mut subs: HashMap<u32, Vec<u32>> = HashMap::new();
    loop {
        tokio::select! {
            m = incoming.next() => {
                let Some(m) = m else { return Ok(()) };
                match m.map_err(|e| e.to_string())? {
                    Message::Text(t) => update(&mut subs, &t),
                    Message::Close(_) => return Ok(()),
                    _ => {}
                }
            }
            f = rx.recv() => {
                let f = match f {
                    Ok(f) => f,
                    // A slow client skips what it missed.
                    Err(broadcast::error::RecvError::Lagged(_)) => continue,
                    Err(broadcast::error::RecvError::Closed) => return Ok(()),
                };
                let (channel, time, data) = &*f;
                for id in subs.get(channel).into_iter().flatten() {
                    let mut b = Vec::with_capacity(13 + data.len());
                    b.push(0x01);
                    b.extend_from_slice(&id.to_le_bytes());
                    b.extend_from_slice(&time.to_le_bytes());
                    b.extend_from_slice(data);
                    tx.send(Message::Binary(Bytes::from(b))).await.map_err(|e| e.to_string())?;
                }
            }
        }
    }
}

/// Applies a client's `subscribe` or `unsubscribe` (others are ignored).
fn update(subs: &mut HashMap<u32, Vec<u32>>, text: &str) {
    let Ok(v) = serde_json::from_str::<Value>(text) else {
        return;
    };
    let num = |v: &Value| v.as_u64().and_then(|n| u32::try_from(n).ok());
    match v["op"].as_str() {
        Some("subscribe") => {
            for s in v["subscriptions"].as_array().into_iter().flatten() {
                if let (Some(id), Some(ch)) = (num(&s["id"]), num(&s["channelId"])) {
                    subs.entry(ch).or_default().push(id);
                }
            }
        }
        Some("unsubscribe") => {
            for id in v["subscriptionIds"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(num)
            {
                for ids in subs.values_mut() {
                    ids.retain(|x| *x != id);
                }
            }
        }
        _ => {}
    }
}
