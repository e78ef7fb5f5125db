//! How the database's failures map to [`StoreError`]: a database that is away, stopping or
//! slow is [`StoreError::Unavailable`] (a 503 to retry), anything it answered otherwise a
//! storage fault; and the time bound on every operation.

use crate::store::StoreError;
use std::future::Future;
use std::time::Duration;

/// `work` within `limit`, a timeout being [`StoreError::Unavailable`].
pub(crate) async fn bounded<T>(
    limit: Duration,
    work: impl Future<Output = Result<T, StoreError>>,
) -> Result<T, StoreError> {
    tokio::time::timeout(limit, work).await.unwrap_or_else(|_| {
        Err(StoreError::Unavailable(format!(
            "database: no answer within {} s",
            limit.as_secs_f64()
        )))
    })
}

impl From<tokio_postgres::Error> for StoreError {
    /// Lost or refused connections, and a server saying it is going away or cannot take
    /// the connection now (`transient_state`), are the database being unavailable;
    /// anything else the database itself answered is a storage fault.
    fn from(e: tokio_postgres::Error) -> Self {
        match e.as_db_error() {
            Some(db) if db.code() == &tokio_postgres::error::SqlState::UNIQUE_VIOLATION => {
                StoreError::Conflict(db.message().to_string())
            }
            Some(db) if transient_state(db.code().code()) => {
                StoreError::Unavailable(format!("database: {}", db.message()))
            }
            Some(db) => StoreError::Io(format!("database: {}", db.message())),
            None if e.is_closed() || io_caused(&e) => {
                StoreError::Unavailable(format!("database: {e}"))
            }
            None => StoreError::Io(format!("database: {e}")),
        }
    }
}

/// SQLSTATEs of a server that is stopping, starting or out of connections: class 08
/// (connection exception), class 57 (operator intervention: `57P01` admin shutdown, which
/// a fast `pg_ctl stop` sends to every session mid-transaction, `57P03` cannot connect
/// now, ...) and `53300` (too many connections). A training committed at that moment
/// answered 500 before; it is a 503 to retry, like a refused connection.
fn transient_state(code: &str) -> bool {
    code.starts_with("08") || code.starts_with("57") || code == "53300"
}

/// Whether an I/O error (refused, reset, timed out) lies under `e`.
fn io_caused(e: &tokio_postgres::Error) -> bool {
    let mut cause = std::error::Error::source(e);
    while let Some(c) = cause {
        if c.is::<std::io::Error>() {
            return true;
        }
        cause = c.source();
    }
    false
}

#[cfg(test)]
mod tests {
    use super::transient_state;
    use tokio_postgres::error::SqlState;

    #[test]
    fn shutdown_and_connection_states_are_transient_others_are_faults() {
        for s in [
            SqlState::ADMIN_SHUTDOWN,
            SqlState::CRASH_SHUTDOWN,
            SqlState::CANNOT_CONNECT_NOW,
            SqlState::CONNECTION_FAILURE,
            SqlState::TOO_MANY_CONNECTIONS,
        ] {
            assert!(transient_state(s.code()), "{s:?}");
        }
        for s in [
            SqlState::UNDEFINED_TABLE,
            SqlState::DISK_FULL,
            SqlState::UNIQUE_VIOLATION,
        ] {
            assert!(!transient_state(s.code()), "{s:?}");
        }
    }
}
