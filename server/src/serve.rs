//! The connection loop: hyper's HTTP/1.1 server under the limits that keep
//! one client from holding the server (issue 10's slowloris and fd
//! exhaustion findings).
//!
//! - **Header timeout** (`idle_timeout`): hyper's header-read timer starts
//!   whenever a connection waits for a request head, so it closes both a
//!   client that sends its headers a byte at a time and an idle keep-alive
//!   connection.
//! - **Body timeout**: enforced by the body extractor (408).
//! - **Write timeout**: a reply that makes no progress for `write_timeout`
//!   (a client that never reads) closes the connection and frees the body.
//! - **Connection cap**: at `max_connections` open connections, a new one
//!   gets an immediate 503 problem and is closed, so file descriptors stay
//!   bounded and accepted clients keep being served.
//! - **Hyper's own errors**: a request hyper cannot parse (a broken
//!   request line, a head over its buffer) is answered by hyper itself
//!   with an empty 400/414/431; [`ProblemHeads`] turns those answers into
//!   problems on the way out.
//! - **Shutdown**: on the signal the listener closes, every connection is
//!   told to finish its in-flight request and close; after
//!   `shutdown_grace` the solves still running are cancelled and the loop
//!   returns.

use crate::{Config, app_with_solver};
use gaitlab_core::api::{Problem, ProblemKind};
use hyper::server::conn::http1;
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::service::TowerToHyperService;
use std::future::Future;
use std::io::IoSlice;
use std::pin::Pin;
use std::sync::Arc;
use std::task::{Context, Poll, ready};
use std::time::Duration;
use tokio::io::{AsyncRead, AsyncWrite, AsyncWriteExt, ReadBuf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{Semaphore, watch};
use tokio_io_timeout::TimeoutStream;

/// Largest request head hyper buffers \[bytes\]. The app's own limits
/// (`MAX_URI_BYTES`, `MAX_HEADER_BYTES`, checked with a problem+json
/// answer) are well below it, so hyper's own bodiless 414/431 only meet a
/// head larger than this.
const MAX_HEAD_BUFFER_BYTES: usize = 1 << 20;
/// Most header lines hyper parses; the app answers 431 above
/// [`crate::guard::MAX_HEADERS`].
const MAX_HEADER_LINES: usize = 1000;

/// Serves `config`'s app on `listener` until `shutdown` resolves, then
/// drains as described in the module doc.
pub async fn serve(listener: TcpListener, config: Config, shutdown: impl Future<Output = ()>) -> std::io::Result<()> {
    let (router, solver) = app_with_solver(&config);
    let connections = Arc::new(Semaphore::new(config.max_connections.max(1)));
    let (stop_tx, stop_rx) = watch::channel(false);
    tokio::pin!(shutdown);
    loop {
        let (tcp, _peer) = tokio::select! {
            () = &mut shutdown => break,
            accepted = listener.accept() => match accepted {
                Ok(a) => a,
                Err(e) => {
                    // EMFILE and the like: the connection cap keeps this rare;
                    // back off briefly instead of spinning.
                    tracing::warn!("accept error: {e}");
                    tokio::time::sleep(Duration::from_millis(20)).await;
                    continue;
                }
            },
        };
        let Ok(permit) = connections.clone().try_acquire_owned() else {
            tokio::spawn(refuse(tcp, config.max_connections));
            continue;
        };
        let _ = tcp.set_nodelay(true);
        let mut io = TimeoutStream::new(tcp);
        io.set_write_timeout(Some(config.write_timeout));
        let io = TokioIo::new(ProblemHeads::new(Box::pin(io)));
        let service = TowerToHyperService::new(router.clone());
        let mut stop = stop_rx.clone();
        let idle = config.idle_timeout;
        tokio::spawn(async move {
            let _permit = permit;
            let conn = http1::Builder::new()
                .timer(TokioTimer::new())
                .header_read_timeout(idle)
                .max_buf_size(MAX_HEAD_BUFFER_BYTES)
                .max_headers(MAX_HEADER_LINES)
                .serve_connection(io, service);
            tokio::pin!(conn);
            tokio::select! {
                _ = conn.as_mut() => {}
                () = async { let _ = stop.wait_for(|s| *s).await; } => {
                    conn.as_mut().graceful_shutdown();
                    let _ = conn.await;
                }
            }
        });
    }
    drop(listener);
    let _ = stop_tx.send(true);
    let all = u32::try_from(config.max_connections.max(1)).unwrap_or(u32::MAX);
    if tokio::time::timeout(config.shutdown_grace, connections.acquire_many(all)).await.is_err() {
        solver.cancel_all();
        tracing::warn!("shutdown grace of {:?} over: in-flight solves cancelled", config.shutdown_grace);
        // Cancelled solves answer within milliseconds; connections stuck on
        // a client are abandoned with the process.
        let _ = tokio::time::timeout(Duration::from_millis(500), connections.acquire_many(all)).await;
    }
    Ok(())
}

/// Answers a connection over the cap with a 503 problem and closes it.
async fn refuse(mut tcp: TcpStream, max: usize) {
    let problem = Problem::new(
        ProblemKind::Overloaded,
        format!("the server already holds its limit of {max} connections; retry shortly"),
    );
    let body = gaitlab_core::api::json::problem_reply(problem).body;
    let head = format!(
        "HTTP/1.1 503 Service Unavailable\r\ncontent-type: application/problem+json\r\nretry-after: 1\r\n\
         content-length: {}\r\nconnection: close\r\n\r\n",
        body.len()
    );
    let write = async {
        tcp.write_all(head.as_bytes()).await?;
        tcp.write_all(body.as_bytes()).await?;
        tcp.shutdown().await
    };
    let _ = tokio::time::timeout(Duration::from_secs(1), write).await;
}

/// A connection's byte stream with hyper's bodiless error answers
/// rewritten as problems. The app's own 4xx answers always carry a
/// `content-type`, so a 4xx head without one can only be hyper's: it is
/// replaced whole (hyper closes the connection after it). Vectored writes
/// are declared unsupported so that hyper writes each head in one buffer.
struct ProblemHeads<T> {
    inner: T,
    /// Bytes of a rewritten answer still to be written.
    pending: Vec<u8>,
}

impl<T> ProblemHeads<T> {
    fn new(inner: T) -> Self {
        ProblemHeads { inner, pending: Vec::new() }
    }
}

/// The problem answer for hyper's bodiless error head `buf`, if it is one.
fn rewrite_error_head(buf: &[u8]) -> Option<Vec<u8>> {
    let end = buf.windows(4).position(|w| w == b"\r\n\r\n")?;
    let head = std::str::from_utf8(&buf[..end]).ok()?.to_ascii_lowercase();
    let status: u16 = head.strip_prefix("http/1.1 ")?.get(..3)?.parse().ok()?;
    if !(400..500).contains(&status) || head.contains("\r\ncontent-type:") || !head.contains("\r\ncontent-length: 0") {
        return None;
    }
    let (kind, detail) = match status {
        414 => (ProblemKind::UriTooLong, "the request URI is too long"),
        431 => (ProblemKind::HeadersTooLarge, "the request head is larger than the server reads"),
        _ => (ProblemKind::BadRequest, "the request is not valid HTTP/1.1"),
    };
    let mut problem = Problem::new(kind, detail);
    problem.status = status;
    let body = gaitlab_core::api::json::problem_reply(problem).body;
    let reason = hyper::StatusCode::from_u16(status).ok().and_then(|s| s.canonical_reason()).unwrap_or("Bad Request");
    Some(
        format!(
            "HTTP/1.1 {status} {reason}\r\ncontent-type: application/problem+json\r\ncontent-length: {}\r\n\
             connection: close\r\nx-content-type-options: nosniff\r\n\r\n{body}",
            body.len()
        )
        .into_bytes(),
    )
}

impl<T: AsyncWrite + Unpin> ProblemHeads<T> {
    /// Writes what is pending; ready when nothing is.
    fn poll_pending(&mut self, cx: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        while !self.pending.is_empty() {
            let n = ready!(Pin::new(&mut self.inner).poll_write(cx, &self.pending))?;
            if n == 0 {
                return Poll::Ready(Err(std::io::ErrorKind::WriteZero.into()));
            }
            self.pending.drain(..n);
        }
        Poll::Ready(Ok(()))
    }
}

impl<T: AsyncRead + Unpin> AsyncRead for ProblemHeads<T> {
    fn poll_read(self: Pin<&mut Self>, cx: &mut Context<'_>, buf: &mut ReadBuf<'_>) -> Poll<std::io::Result<()>> {
        Pin::new(&mut self.get_mut().inner).poll_read(cx, buf)
    }
}

impl<T: AsyncWrite + Unpin> AsyncWrite for ProblemHeads<T> {
    fn poll_write(self: Pin<&mut Self>, cx: &mut Context<'_>, buf: &[u8]) -> Poll<std::io::Result<usize>> {
        let this = self.get_mut();
        ready!(this.poll_pending(cx))?;
        if let Some(answer) = rewrite_error_head(buf) {
            this.pending = answer;
            return Poll::Ready(Ok(buf.len()));
        }
        Pin::new(&mut this.inner).poll_write(cx, buf)
    }

    fn poll_write_vectored(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[IoSlice<'_>],
    ) -> Poll<std::io::Result<usize>> {
        let buf = bufs.iter().find(|b| !b.is_empty()).map_or(&[][..], |b| &**b);
        self.poll_write(cx, buf)
    }

    fn is_write_vectored(&self) -> bool {
        false
    }

    fn poll_flush(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        let this = self.get_mut();
        ready!(this.poll_pending(cx))?;
        Pin::new(&mut this.inner).poll_flush(cx)
    }

    fn poll_shutdown(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        let this = self.get_mut();
        ready!(this.poll_pending(cx))?;
        Pin::new(&mut this.inner).poll_shutdown(cx)
    }
}

#[cfg(test)]
mod tests {
    use super::rewrite_error_head;

    #[test]
    fn hyper_error_heads_become_problems_and_app_answers_pass() {
        let hyper = b"HTTP/1.1 431 Request Header Fields Too Large\r\ncontent-length: 0\r\ndate: x\r\n\r\n";
        let out = String::from_utf8(rewrite_error_head(hyper).expect("rewritten")).expect("utf-8");
        assert!(
            out.starts_with("HTTP/1.1 431 Request Header Fields Too Large\r\ncontent-type: application/problem+json")
        );
        let body = out.split_once("\r\n\r\n").expect("a body").1;
        let problem: serde_json::Value = serde_json::from_str(body).expect("JSON");
        assert_eq!(problem["status"], 431);
        assert_eq!(problem["code"], "headers_too_large");
        let app = b"HTTP/1.1 404 Not Found\r\ncontent-type: application/problem+json\r\ncontent-length: 0\r\n\r\n";
        assert!(rewrite_error_head(app).is_none());
        let ok = b"HTTP/1.1 200 OK\r\ncontent-length: 0\r\n\r\n";
        assert!(rewrite_error_head(ok).is_none());
    }
}
