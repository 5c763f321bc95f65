//! Subscriptions read in tasks: each message is decoded (or its decoding
//! error reported) and handed to the node's loop through a bounded queue. A
//! full queue drops the message rather than block the DDS reader, so a
//! flood on one topic can never stall a node.
//!
//! A node's readers share one task ([`Readers`]): rustdds wakes a reader's
//! task from its own DDS thread, and each wake of a task that is not yet
//! scheduled costs the runtime an eventfd write and a wake-up; a period's
//! burst of samples (four sensors and a reward for the brain) then wakes one
//! task once instead of five tasks.

use std::future::Future;
use std::pin::Pin;

use futures::StreamExt;
use ros2_client::Subscription;
use serde::de::DeserializeOwned;
use tokio::sync::mpsc;

/// One reader: runs until its queue closes.
type ReaderFuture = Pin<Box<dyn Future<Output = ()> + Send>>;

/// Readers that run together in one task once [`Readers::spawn`]ed; each
/// stops on its own when its queue closes.
#[derive(Default)]
pub struct Readers {
    readers: Vec<ReaderFuture>,
}

impl Readers {
    /// No readers yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a reader of `sub` that sends `map(message or error text)` to
    /// `tx`.
    pub fn add<T, M, F>(&mut self, sub: Subscription<T>, tx: mpsc::Sender<M>, map: F)
    where
        T: DeserializeOwned + Send + Sync + 'static,
        M: Send + 'static,
        F: Fn(Result<T, String>) -> M + Send + 'static,
    {
        self.readers.push(Box::pin(async move {
            let mut stream = Box::pin(sub.async_stream());
            while let Some(r) = stream.next().await {
                let m = map(r.map(|(msg, _info)| msg).map_err(|e| e.to_string()));
                if let Err(mpsc::error::TrySendError::Closed(_)) = tx.try_send(m) {
                    break;
                }
            }
        }));
    }

    /// Spawns the task that runs every reader added. Must be called inside
    /// a tokio runtime.
    pub fn spawn(self) {
        if self.readers.is_empty() {
            return;
        }
        tokio::spawn(async move {
            futures::future::join_all(self.readers).await;
        });
    }
}

/// Spawns a task that reads `sub` alone and sends `map(message or error
/// text)` to `tx`; stops when `tx` closes. Must be called inside a tokio
/// runtime.
pub fn spawn_reader<T, M, F>(sub: Subscription<T>, tx: mpsc::Sender<M>, map: F)
where
    T: DeserializeOwned + Send + Sync + 'static,
    M: Send + 'static,
    F: Fn(Result<T, String>) -> M + Send + 'static,
{
    let mut one = Readers::new();
    one.add(sub, tx, map);
    one.spawn();
}
