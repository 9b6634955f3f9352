//! The request-body extractors: JSON (or, for the one CSV upload, CSV),
//! size-limited, and every rejection an RFC 9457 problem instead of axum's
//! plain-text bodies.

use crate::problem_response;
use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::{StatusCode, header};
use axum::response::Response;
use gaitlab_core::api::{Problem, ProblemKind};
use std::time::Duration;

/// A request body that declared itself as JSON, as raw bytes; parsing is
/// left to `gaitlab_core::api::parse` so that the server and the WASM
/// bundle report the same errors.
pub struct JsonBody(pub Bytes);

/// A request body that declared itself as CSV (`text/csv`), as raw bytes;
/// parsed by `gaitlab_core::api` like a JSON body.
pub struct CsvBody(pub Bytes);

/// `application/json`, or any `application/*+json`, with any parameters.
fn is_json(essence: &str) -> bool {
    essence == "application/json" || (essence.starts_with("application/") && essence.ends_with("+json"))
}

/// The 415 problem unless the headers declare a media type `accepts`
/// takes (its essence, lower case); `wanted` names it for the message.
fn check_media(headers: &axum::http::HeaderMap, accepts: fn(&str) -> bool, wanted: &str) -> Result<(), Response> {
    let content_type = headers.get(header::CONTENT_TYPE).and_then(|v| v.to_str().ok()).unwrap_or("");
    if accepts(&content_type.split(';').next().unwrap_or("").trim().to_ascii_lowercase()) {
        return Ok(());
    }
    let got = if content_type.is_empty() { "no Content-Type".to_string() } else { format!("'{content_type}'") };
    Err(problem_response(Problem::new(
        ProblemKind::UnsupportedMediaType,
        format!("the body must be sent as Content-Type: {wanted}; got {got}"),
    )))
}

impl<S: Send + Sync> FromRequest<S> for JsonBody {
    type Rejection = Response;

    async fn from_request(req: Request, state: &S) -> Result<Self, Response> {
        check_media(req.headers(), is_json, "application/json")?;
        RawBody::from_request(req, state).await.map(|b| JsonBody(b.0))
    }
}

impl<S: Send + Sync> FromRequest<S> for CsvBody {
    type Rejection = Response;

    async fn from_request(req: Request, state: &S) -> Result<Self, Response> {
        check_media(req.headers(), |essence| essence == "text/csv", "text/csv")?;
        RawBody::from_request(req, state).await.map(|b| CsvBody(b.0))
    }
}

/// How long a request's body may take to arrive (set by the app as a
/// request extension from `Config::body_timeout`).
#[derive(Debug, Clone, Copy)]
pub struct BodyTimeout(pub Duration);

/// A request body of any media type, read within the body limit and the
/// body timeout; every rejection is a problem.
pub struct RawBody(pub Bytes);

impl<S: Send + Sync> FromRequest<S> for RawBody {
    type Rejection = Response;

    async fn from_request(req: Request, state: &S) -> Result<Self, Response> {
        let limit = req.extensions().get::<BodyTimeout>().map_or(Duration::from_secs(10), |t| t.0);
        let read = match tokio::time::timeout(limit, Bytes::from_request(req, state)).await {
            Ok(read) => read,
            Err(_) => {
                return Err(problem_response(Problem::new(
                    ProblemKind::RequestTimeout,
                    format!("the request body did not arrive within {} s", limit.as_secs_f64()),
                )));
            }
        };
        read.map(RawBody).map_err(|rejection| {
            let problem = if rejection.status() == StatusCode::PAYLOAD_TOO_LARGE {
                Problem::field(
                    ProblemKind::PayloadTooLarge,
                    "",
                    "the request body is larger than the server's limit (see the API description)",
                )
            } else {
                Problem::new(ProblemKind::BadRequest, format!("the request body could not be read: {rejection}"))
            };
            problem_response(problem)
        })
    }
}
