//! The listening connection: one dedicated connection (not pooled) that LISTENs on the
//! model and job channels and hands each notification to [`Shared::notified`]. When the
//! connection breaks it is opened again; notifications sent meanwhile are lost, so every
//! (re)connection starts with a re-sync.

use super::{Shared, TICK};
use crate::http::state::AppState;
use crate::store::pg::MODELS_CHANNEL;
use crate::store::pg::jobs::{CANCEL_CHANNEL, QUEUED_CHANNEL};
use std::sync::Arc;
use tokio::sync::mpsc;
use tokio_postgres::{AsyncMessage, Client, NoTls, Notification};

pub(super) async fn listen(shared: Arc<Shared>, st: Arc<AppState>) {
    loop {
        match connect(shared.db.config()).await {
            Ok((client, mut notes)) => {
                tracing::info!("listening for model and job notifications");
                if let Err(e) = shared.resync(&st.models).await {
                    shared.set_fault(Some(e.to_string()));
                }
                // A job may have been queued while nobody listened.
                shared.wake.notify_one();
                while let Some(n) = notes.recv().await {
                    shared.notified(&st, n.channel(), n.payload()).await;
                }
                drop(client);
                tracing::warn!("the listening connection closed; reconnecting");
            }
            Err(e) => tracing::debug!(error = %e, "listening connection failed"),
        }
        tokio::time::sleep(TICK).await;
    }
}

/// Opens the connection and LISTENs; the receiver ends when the connection does.
async fn connect(
    config: &tokio_postgres::Config,
) -> Result<(Client, mpsc::UnboundedReceiver<Notification>), tokio_postgres::Error> {
    let (client, mut connection) = config.connect(NoTls).await?;
    let (tx, rx) = mpsc::unbounded_channel();
    // The connection must be polled for the client to work and for notifications to
    // arrive: drive it here, forwarding notifications, until it ends.
    tokio::spawn(async move {
        loop {
            match std::future::poll_fn(|cx| connection.poll_message(cx)).await {
                Some(Ok(AsyncMessage::Notification(n))) => {
                    if tx.send(n).is_err() {
                        return;
                    }
                }
                Some(Ok(_)) => {}
                Some(Err(_)) | None => return,
            }
        }
    });
    client
        .batch_execute(&format!(
            "LISTEN {MODELS_CHANNEL}; LISTEN {QUEUED_CHANNEL}; LISTEN {CANCEL_CHANNEL}"
        ))
        .await?;
    Ok((client, rx))
}
