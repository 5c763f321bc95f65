//! Subscriptions read in their own tasks: each message is decoded (or its
//! decoding error reported) and handed to the node's loop through a bounded
//! queue. A full queue drops the message rather than block the DDS reader,
//! so a flood on one topic can never stall a node.

use futures::StreamExt;
use ros2_client::Subscription;
use serde::de::DeserializeOwned;
use tokio::sync::mpsc;

/// Spawns a task that reads `sub` and sends `map(message or error text)` to
/// `tx`; stops when `tx` closes. Must be called inside a tokio runtime.
pub fn spawn_reader<T, M, F>(sub: Subscription<T>, tx: mpsc::Sender<M>, map: F)
where
    T: DeserializeOwned + Send + Sync + 'static,
    M: Send + 'static,
    F: Fn(Result<T, String>) -> M + Send + 'static,
{
    tokio::spawn(async move {
        let mut stream = Box::pin(sub.async_stream());
        while let Some(r) = stream.next().await {
            let m = map(r.map(|(msg, _info)| msg).map_err(|e| e.to_string()));
            if let Err(mpsc::error::TrySendError::Closed(_)) = tx.try_send(m) {
                break;
            }
        }
    });
}
