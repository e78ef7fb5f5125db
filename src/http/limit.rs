//! Request bodies are read whole, under the size limit, before any handler runs, and an
//! over-limit body is answered so that the client can read the answer.
//!
//! A server that answers 413 and closes while the client is still writing makes the
//! client's kernel see a reset: a client that writes its whole body before reading (most
//! do) gets a broken pipe instead of the problem. So the 413 is sent only after the rest of
//! the body has been read and thrown away (at most [`DRAIN_CAP`] bytes, each piece under
//! the client timeout), or, when the client asked `Expect: 100-continue`, at once: hyper
//! sends `100 Continue` only when a body is first polled, so such a client never sends it.

use super::error::Problem;
use axum::body::{Body, Bytes};
use axum::extract::{Request, State};
use axum::http::{HeaderMap, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use http_body_util::BodyExt;

/// Most bytes of an over-limit body read and discarded before the 413 is sent. Past it
/// the connection is closed with the rest unread (the client may then see a reset).
pub const DRAIN_CAP: usize = 64 << 20;

/// A failed body read: too slow (408) or cut off / broken (400). (Size is counted by
/// [`read_body`] itself, so no length-limit error reaches here.)
fn body_read_problem(err: &(dyn std::error::Error + 'static)) -> Problem {
    let mut cause = Some(err);
    while let Some(e) = cause {
        if e.is::<tower_http::timeout::TimeoutError>() {
            return Problem::body_timeout();
        }
        cause = e.source();
    }
    Problem::malformed(format!("reading the request body failed: {err}"))
}

fn expects_continue(headers: &HeaderMap) -> bool {
    headers
        .get(header::EXPECT)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.trim().eq_ignore_ascii_case("100-continue"))
}

/// Reads and discards up to `cap` more bytes of `body`; stops at its end, an error or the cap.
async fn drain(body: &mut Body, mut cap: usize) {
    while cap > 0 {
        match body.frame().await {
            Some(Ok(frame)) => {
                let n = frame.data_ref().map_or(0, Bytes::len);
                cap = cap.saturating_sub(n.max(1));
            }
            _ => return,
        }
    }
}

/// Middleware: buffers the body under `limit` bytes and hands it on, or answers 413
/// (after draining, see the module notes), 408 or 400.
pub async fn read_body(State(limit): State<usize>, req: Request, next: Next) -> Response {
    let (parts, mut body) = req.into_parts();
    let declared = parts
        .headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.trim().parse::<u64>().ok());
    if declared.is_some_and(|n| n > limit as u64) {
        if !expects_continue(&parts.headers) {
            drain(&mut body, DRAIN_CAP).await;
        }
        return Problem::too_large().into_response();
    }
    // Grown by what arrives, not by the declared length: a client that declares the
    // limit and sends nothing must not make the server allocate it.
    let mut buf = Vec::new();
    while let Some(frame) = body.frame().await {
        let frame = match frame {
            Ok(f) => f,
            Err(e) => return body_read_problem(&e).into_response(),
        };
        let Some(data) = frame.data_ref() else {
            continue;
        };
        if buf.len() + data.len() > limit {
            drain(&mut body, DRAIN_CAP).await;
            return Problem::too_large().into_response();
        }
        buf.extend_from_slice(data);
    }
    let bytes = Bytes::from(buf);
    let mut parts = parts;
    if super::work::prefers_async(&parts.headers) {
        // Kept for a job of the shared queue, which stores the request as it arrived
        // (the same bytes, not a copy).
        parts.extensions.insert(RawBody(bytes.clone()));
    }
    next.run(Request::from_parts(parts, Body::from(bytes)))
        .await
}

/// The body of a `Prefer: respond-async` request, as read.
#[derive(Clone)]
pub struct RawBody(pub Bytes);
