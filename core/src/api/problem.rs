//! RFC 9457 problem details: the one error shape of the API.

use serde::{Deserialize, Serialize};

/// One offending field: a JSON pointer (RFC 6901) into the request and what
/// is wrong with it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FieldError {
    /// JSON pointer to the field in the request body (`/robot/model/links/3/mass_kg`);
    /// `""` is the whole body.
    pub pointer: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

/// An error response (`application/problem+json`, RFC 9457).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "type": "urn:gaitlab:problem:invalid_model",
    "title": "The robot model is invalid",
    "status": 422,
    "detail": "1 problem in the robot model",
    "code": "invalid_model",
    "errors": [{"pointer": "/robot/model/links/0/mass_kg", "message": "link 'base': mass -1 kg must be finite and ≥ 0"}]
})))]
pub struct Problem {
    /// A URI naming the problem type: `urn:gaitlab:problem:<code>`.
    #[serde(rename = "type")]
    pub type_uri: String,
    /// A short, fixed summary of the problem type.
    pub title: String,
    /// The HTTP status code.
    pub status: u16,
    /// What happened in this case, in a sentence.
    pub detail: String,
    /// Stable snake_case identifier of the problem type, for programs.
    pub code: ProblemKind,
    /// The offending fields, for validation problems; may be empty.
    #[serde(default)]
    pub errors: Vec<FieldError>,
}

/// The problem types the API returns, with their status and title; on
/// the wire, a problem's `code`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum ProblemKind {
    /// 400: the body is not JSON.
    MalformedJson,
    /// 404: no such resource or route.
    NotFound,
    /// 405: the route exists with another method.
    MethodNotAllowed,
    /// 413: the body is larger than the server accepts.
    PayloadTooLarge,
    /// 415: the body is not `application/json`.
    UnsupportedMediaType,
    /// 422: JSON of the wrong shape or with invalid values.
    InvalidRequest,
    /// 422: the robot model fails validation.
    InvalidModel,
    /// 422: the URDF cannot be parsed or converted.
    InvalidUrdf,
    /// 422: a computation produced a non-finite number.
    NumericalFailure,
    /// 422: valid input that has no solution (a solver failed or is infeasible).
    Infeasible,
    /// 503: all solver slots are busy.
    Overloaded,
    /// 503: the solve exceeded the server's time limit.
    SolveTimeout,
    /// 500: a bug in gaitlab.
    #[serde(rename = "internal_error")]
    Internal,
    /// 400: the HTTP request itself is broken (a path that is not UTF-8, a bad header).
    BadRequest,
    /// 408: the request's body did not arrive in time.
    RequestTimeout,
    /// 414: the request's URI is longer than the server accepts.
    UriTooLong,
    /// 431: the request's headers are larger than the server accepts.
    HeadersTooLarge,
}

impl ProblemKind {
    /// (status, code, title).
    fn describe(self) -> (u16, &'static str, &'static str) {
        match self {
            ProblemKind::MalformedJson => (400, "malformed_json", "The request body is not valid JSON"),
            ProblemKind::NotFound => (404, "not_found", "Not found"),
            ProblemKind::MethodNotAllowed => (405, "method_not_allowed", "Method not allowed"),
            ProblemKind::PayloadTooLarge => (413, "payload_too_large", "The request body is too large"),
            ProblemKind::UnsupportedMediaType => {
                (415, "unsupported_media_type", "The request body must be application/json")
            }
            ProblemKind::InvalidRequest => (422, "invalid_request", "The request is invalid"),
            ProblemKind::InvalidModel => (422, "invalid_model", "The robot model is invalid"),
            ProblemKind::InvalidUrdf => (422, "invalid_urdf", "The URDF cannot be imported"),
            ProblemKind::NumericalFailure => (422, "numerical_failure", "The computation produced a non-finite number"),
            ProblemKind::Infeasible => (422, "infeasible", "The request has no solution"),
            ProblemKind::Overloaded => (503, "overloaded", "The server is busy; retry shortly"),
            ProblemKind::SolveTimeout => (503, "solve_timeout", "The solve took longer than the server allows"),
            ProblemKind::Internal => (500, "internal_error", "Internal error"),
            ProblemKind::BadRequest => (400, "bad_request", "The HTTP request is malformed"),
            ProblemKind::RequestTimeout => (408, "request_timeout", "The request body did not arrive in time"),
            ProblemKind::UriTooLong => (414, "uri_too_long", "The request URI is too long"),
            ProblemKind::HeadersTooLarge => (431, "headers_too_large", "The request headers are too large"),
        }
    }
}

impl Problem {
    /// A problem of `kind` with a sentence of detail and no field errors.
    pub fn new(kind: ProblemKind, detail: impl Into<String>) -> Problem {
        let (status, code, title) = kind.describe();
        Problem {
            type_uri: format!("urn:gaitlab:problem:{code}"),
            title: title.into(),
            status,
            detail: detail.into(),
            code: kind,
            errors: Vec::new(),
        }
    }

    /// A problem of `kind` about one field.
    pub fn field(kind: ProblemKind, pointer: impl Into<String>, message: impl Into<String>) -> Problem {
        let message = message.into();
        let mut p = Problem::new(kind, message.clone());
        p.errors.push(FieldError { pointer: pointer.into(), message });
        p
    }

    /// The same problem for a request nested at `prefix` (a JSON pointer):
    /// every field pointer is moved under it.
    pub fn under(mut self, prefix: &str) -> Problem {
        for e in &mut self.errors {
            e.pointer = format!("{prefix}{}", e.pointer);
        }
        self
    }

    /// A 422 `invalid_request` about one field.
    pub fn invalid(pointer: impl Into<String>, message: impl Into<String>) -> Problem {
        Problem::field(ProblemKind::InvalidRequest, pointer, message)
    }
}

/// Escapes one JSON-pointer reference token (RFC 6901: `~` → `~0`, `/` → `~1`).
pub fn pointer_token(token: &str) -> String {
    token.replace('~', "~0").replace('/', "~1")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_kind_is_its_code_on_the_wire() {
        use ProblemKind::*;
        let all = [
            MalformedJson,
            NotFound,
            MethodNotAllowed,
            PayloadTooLarge,
            UnsupportedMediaType,
            InvalidRequest,
            InvalidModel,
            InvalidUrdf,
            NumericalFailure,
            Infeasible,
            Overloaded,
            SolveTimeout,
            Internal,
            BadRequest,
            RequestTimeout,
            UriTooLong,
            HeadersTooLarge,
        ];
        for kind in all {
            let p = Problem::new(kind, "x");
            let wire = serde_json::to_value(&p).unwrap_or_default();
            assert_eq!(
                wire["type"],
                format!("urn:gaitlab:problem:{}", wire["code"].as_str().unwrap_or("?")),
                "{kind:?}"
            );
            assert_eq!(serde_json::from_value::<Problem>(wire).ok(), Some(p), "{kind:?}");
        }
    }
}
