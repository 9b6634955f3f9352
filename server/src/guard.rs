//! The HTTP layer's own rules, applied to every request and response
//! before and after routing:
//!
//! - [`limit_request`]: a URI, a header block or a declared body over the
//!   limits is answered at once, before any body byte is read (so an
//!   `Expect: 100-continue` over the limit never gets `100 Continue`);
//! - [`problem_bodies`]: every non-2xx answer that is not already
//!   `application/problem+json` (the static file server's, axum's
//!   extractors', the Swagger UI's) becomes one, with the same status;
//! - [`security_headers`]: `nosniff`, no framing, no referrer, and a
//!   content security policy that allows only the server's own origin
//!   (plus WebAssembly compilation for the page).

use crate::problem_response;
use axum::body::Body;
use axum::extract::{Request, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::middleware::Next;
use axum::response::Response;
use gaitlab_core::api::{Problem, ProblemKind};

/// Longest request URI (path and query) \[bytes\]; longer ones get 414.
pub const MAX_URI_BYTES: usize = 8 * 1024;
/// Largest header block (names and values) \[bytes\]; larger gets 431.
pub const MAX_HEADER_BYTES: usize = 32 * 1024;
/// Most header lines; more get 431.
pub const MAX_HEADERS: usize = 100;
/// Longest path segment \[bytes\] (a file name on every common file
/// system is at most 255 bytes); longer ones are no route (404).
pub const MAX_SEGMENT_BYTES: usize = 255;

/// Rejects a request over the URI, header or declared-body limits.
pub async fn limit_request(State(max_body): State<usize>, req: Request, next: Next) -> Response {
    let uri_len = req.uri().path_and_query().map_or(0, |pq| pq.as_str().len());
    if uri_len > MAX_URI_BYTES {
        return problem_response(Problem::new(
            ProblemKind::UriTooLong,
            format!("the URI has {uri_len} bytes; at most {MAX_URI_BYTES} are accepted"),
        ));
    }
    let headers = req.headers();
    let header_bytes: usize = headers.iter().map(|(k, v)| k.as_str().len() + v.len()).sum();
    if headers.len() > MAX_HEADERS || header_bytes > MAX_HEADER_BYTES {
        return problem_response(Problem::new(
            ProblemKind::HeadersTooLarge,
            format!(
                "{} headers of {header_bytes} bytes; at most {MAX_HEADERS} headers of {MAX_HEADER_BYTES} bytes are accepted",
                headers.len()
            ),
        ));
    }
    if let Some(len) = headers.get(header::CONTENT_LENGTH) {
        match len.to_str().ok().and_then(|v| v.trim().parse::<u64>().ok()) {
            Some(n) if n > max_body as u64 => {
                return problem_response(Problem::field(
                    ProblemKind::PayloadTooLarge,
                    "",
                    format!("the request declares a body of {n} bytes; the server accepts at most {max_body}"),
                ));
            }
            Some(_) => {}
            None => {
                return problem_response(Problem::new(
                    ProblemKind::BadRequest,
                    "the Content-Length header is not a number of bytes",
                ));
            }
        }
    }
    if req.uri().path().split('/').any(|s| s.len() > MAX_SEGMENT_BYTES) {
        return problem_response(Problem::new(
            ProblemKind::NotFound,
            format!("no such route: a path segment is longer than {MAX_SEGMENT_BYTES} bytes"),
        ));
    }
    next.run(req).await
}

/// Replaces a non-problem error body with a problem of the same status.
pub async fn problem_bodies(req: Request, next: Next) -> Response {
    let method = req.method().clone();
    let response = next.run(req).await;
    let status = response.status();
    let is_problem = response
        .headers()
        .get(header::CONTENT_TYPE)
        .is_some_and(|v| v.as_bytes().starts_with(b"application/problem+json"));
    if !(status.is_client_error() || status.is_server_error()) || is_problem {
        return response;
    }
    let (kind, detail) = match status {
        StatusCode::NOT_FOUND => (ProblemKind::NotFound, "no such route or file; see /docs for the API"),
        StatusCode::METHOD_NOT_ALLOWED => (ProblemKind::MethodNotAllowed, "this route does not accept that method"),
        StatusCode::PAYLOAD_TOO_LARGE => (
            ProblemKind::PayloadTooLarge,
            "the request body is larger than the server's limit (see the API description)",
        ),
        StatusCode::UNSUPPORTED_MEDIA_TYPE => (ProblemKind::UnsupportedMediaType, "unsupported Content-Type"),
        StatusCode::REQUEST_TIMEOUT => (ProblemKind::RequestTimeout, "the request body did not arrive in time"),
        s if s.is_server_error() => (ProblemKind::Internal, "the server could not answer; please report it"),
        _ => (ProblemKind::BadRequest, "the HTTP request could not be read (its path, query or headers)"),
    };
    let mut problem = Problem::new(kind, detail);
    problem.status = status.as_u16();
    let mut out = problem_response(problem);
    *out.status_mut() = status;
    for name in [header::ALLOW, header::RETRY_AFTER] {
        if let Some(v) = response.headers().get(&name) {
            out.headers_mut().insert(name, v.clone());
        }
    }
    if method == axum::http::Method::HEAD {
        *out.body_mut() = Body::empty();
    }
    out
}

/// The content security policy: the page, its worker and the Swagger UI
/// load everything from this server; the WASM bundle needs
/// `wasm-unsafe-eval` to compile; the Swagger UI styles inline.
const CSP: &str = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; worker-src 'self'; \
     style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:; connect-src 'self'; object-src 'none'; \
     base-uri 'none'; frame-ancestors 'none'; form-action 'self'";

/// Adds the security headers to every response.
pub async fn security_headers(req: Request, next: Next) -> Response {
    let mut response = next.run(req).await;
    let h = response.headers_mut();
    h.insert("x-content-type-options", HeaderValue::from_static("nosniff"));
    h.insert("x-frame-options", HeaderValue::from_static("DENY"));
    h.insert("referrer-policy", HeaderValue::from_static("no-referrer"));
    h.insert("content-security-policy", HeaderValue::from_static(CSP));
    response
}
