//! JSON in and out, shared by the server and the WASM bundle so that both
//! give byte-identical answers and identical errors.
//!
//! - [`parse`]: body bytes → request, with RFC 9457 problems: malformed
//!   JSON is a 400 naming line and column; JSON of the wrong shape (a
//!   `null` where a number belongs, a missing or unknown field) is a 422
//!   with a JSON pointer to the field.
//! - [`reply`]: result → [`Reply`], refusing to send a response that holds
//!   a NaN or an infinity (serde_json would silently write `null`): such a
//!   response becomes a 422 `numerical_failure` pointing at the value.
//! - [`call`]: parse, run an operation with its [`Ctx`], reply.

use super::Ctx;
use super::cancel::{Cancel, Cancelled, cancelled};
use super::problem::{Problem, ProblemKind, pointer_token};
use serde::de::DeserializeOwned;
use serde::ser::{self, Serialize};
use serde_path_to_error::{Path, Segment};
use std::fmt;

/// A response ready for the wire: HTTP status, media type and body.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reply {
    /// HTTP status code.
    pub status: u16,
    /// The body's media type: `application/json`, `text/csv` or, when
    /// `status` is not 2xx, `application/problem+json`.
    pub content_type: &'static str,
    /// The response, or a [`Problem`] when `status` is not 2xx.
    pub body: String,
}

/// The media type of CSV replies.
pub const CSV: &str = "text/csv; charset=utf-8";

impl Reply {
    /// True when the body is a problem (`application/problem+json`).
    pub fn is_problem(&self) -> bool {
        !(200..300).contains(&self.status)
    }
}

/// Parses a request body.
pub fn parse<T: DeserializeOwned>(body: &[u8]) -> Result<T, Problem> {
    let mut de = serde_json::Deserializer::from_slice(body);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let pointer = json_pointer(e.path());
        let inner = e.into_inner();
        match inner.classify() {
            serde_json::error::Category::Data => data_problem(&pointer, &inner),
            _ => Problem::field(
                ProblemKind::MalformedJson,
                "",
                format!(
                    "malformed JSON at line {} column {}: {}",
                    inner.line(),
                    inner.column(),
                    strip_position(&inner)
                ),
            ),
        }
    })?;
    de.end().map_err(|e| {
        Problem::field(
            ProblemKind::MalformedJson,
            "",
            format!("unexpected data after the JSON value at line {} column {}", e.line(), e.column()),
        )
    })?;
    Ok(value)
}

/// Runs `op` on the parsed `body` with `ctx` and serialises the outcome
/// (the serialisation, too, stops once `ctx.cancel` is set).
pub fn call<Req, Resp>(body: &[u8], ctx: &Ctx, op: impl FnOnce(Req, &Ctx) -> Result<Resp, Problem>) -> Reply
where
    Req: DeserializeOwned,
    Resp: Serialize,
{
    reply_until(parse(body).and_then(|req| op(req, ctx)), ctx.cancel)
}

/// Runs `op` on the parsed `body` with `ctx`; its text result is a CSV reply.
pub fn call_csv<Req>(body: &[u8], ctx: &Ctx, op: impl FnOnce(Req, &Ctx) -> Result<String, Problem>) -> Reply
where
    Req: DeserializeOwned,
{
    match parse(body).and_then(|req| op(req, ctx)) {
        Ok(text) => Reply { status: 200, content_type: CSV, body: text },
        Err(p) => problem_reply(p),
    }
}

/// Checks that `value` holds no NaN or infinity; the problem points at the
/// first one.
pub fn finite<T: Serialize>(value: &T) -> Result<(), Problem> {
    serde_path_to_error::serialize(value, FiniteCheck).map_err(|e| {
        Problem::field(
            ProblemKind::NumericalFailure,
            json_pointer(e.path()),
            "this result is not a finite number; the input is probably outside the range the method handles",
        )
    })
}

/// Serialises a result, checking that no non-finite number leaves.
pub fn reply<T: Serialize>(result: Result<T, Problem>) -> Reply {
    reply_until(result, Cancel::never())
}

/// [`reply`], giving up with the cancelled problem (503 `solve_timeout`)
/// once `cancel` is set: a reply at [`super::limits::MAX_OUTPUT_VALUES`]
/// is some 40 MB of JSON, whose writing is polled every
/// [`SERIALISE_POLL_BYTES`].
pub fn reply_until<T: Serialize>(result: Result<T, Problem>, cancel: &Cancel) -> Reply {
    let problem = match result.and_then(|v| finite(&v).map(|()| v)) {
        Ok(value) => {
            let mut out = PollingWriter { bytes: Vec::new(), cancel, unpolled: 0 };
            match serde_json::to_writer(&mut out, &value) {
                Ok(()) => match String::from_utf8(out.bytes) {
                    Ok(body) => return Reply { status: 200, content_type: "application/json", body },
                    Err(e) => Problem::new(ProblemKind::Internal, format!("response serialisation failed: {e}")),
                },
                Err(_) if cancel.is_cancelled() => cancelled(),
                Err(e) => Problem::new(ProblemKind::Internal, format!("response serialisation failed: {e}")),
            }
        }
        Err(p) => p,
    };
    problem_reply(problem)
}

/// How much JSON is written between two polls of the cancel token \[bytes\]:
/// 1 MiB, a few milliseconds of serde_json's writing (a 20 MB plan serialises in
/// about 60 ms).
pub const SERIALISE_POLL_BYTES: usize = 1 << 20;

/// A `Vec` writer that fails once its token is set.
struct PollingWriter<'a> {
    bytes: Vec<u8>,
    cancel: &'a Cancel,
    unpolled: usize,
}

impl std::io::Write for PollingWriter<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.unpolled += buf.len();
        if self.unpolled >= SERIALISE_POLL_BYTES {
            self.unpolled = 0;
            if self.cancel.is_cancelled() {
                return Err(std::io::Error::other(Cancelled));
            }
        }
        self.bytes.extend_from_slice(buf);
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// A problem as a reply.
pub fn problem_reply(problem: Problem) -> Reply {
    let body = serde_json::to_string(&problem).unwrap_or_else(|_| {
        r#"{"type":"urn:gaitlab:problem:internal_error","title":"Internal error","status":500,"detail":"problem serialisation failed","code":"internal_error","errors":[]}"#.to_string()
    });
    Reply { status: problem.status, content_type: "application/problem+json", body }
}

/// A 422 for JSON of the wrong shape, pointing at the field.
fn data_problem(pointer: &str, e: &serde_json::Error) -> Problem {
    let message = strip_position(e).replace("expected f64", "expected a number");
    // serde reports a missing or unknown field at its parent object; point
    // at the field itself.
    let field = ["missing field `", "unknown field `"]
        .iter()
        .find_map(|prefix| message.strip_prefix(prefix))
        .and_then(|rest| rest.split('`').next());
    let pointer = match field {
        Some(f) if !pointer.ends_with(&format!("/{}", pointer_token(f))) => {
            format!("{pointer}/{}", pointer_token(f))
        }
        _ => pointer.to_string(),
    };
    Problem::invalid(pointer, message)
}

/// serde_json's message without its " at line L column C" suffix.
fn strip_position(e: &serde_json::Error) -> String {
    let s = e.to_string();
    match s.rfind(" at line ") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}

/// A serde path as an RFC 6901 JSON pointer.
fn json_pointer(path: &Path) -> String {
    let mut out = String::new();
    for seg in path.iter() {
        out.push('/');
        match seg {
            Segment::Seq { index } => out.push_str(&index.to_string()),
            Segment::Map { key } => out.push_str(&pointer_token(key)),
            Segment::Enum { variant } => out.push_str(&pointer_token(variant)),
            Segment::Unknown => out.push('?'),
        }
    }
    if out == "/." {
        out.clear();
    }
    out
}

/// A serializer that writes nothing and fails on the first non-finite
/// float; run under `serde_path_to_error`, the failure carries its path.
#[derive(Clone, Copy)]
struct FiniteCheck;

#[derive(Debug)]
struct NonFinite;

impl fmt::Display for NonFinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("non-finite number")
    }
}

impl std::error::Error for NonFinite {}

impl ser::Error for NonFinite {
    fn custom<T: fmt::Display>(_msg: T) -> Self {
        NonFinite
    }
}

type Done = Result<(), NonFinite>;

impl ser::Serializer for FiniteCheck {
    type Ok = ();
    type Error = NonFinite;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = Self;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Self;

    fn serialize_f64(self, v: f64) -> Done {
        if v.is_finite() { Ok(()) } else { Err(NonFinite) }
    }
    fn serialize_f32(self, v: f32) -> Done {
        self.serialize_f64(f64::from(v))
    }
    fn serialize_bool(self, _: bool) -> Done {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Done {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Done {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Done {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Done {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Done {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Done {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Done {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Done {
        Ok(())
    }
    fn serialize_char(self, _: char) -> Done {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Done {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Done {
        Ok(())
    }
    fn serialize_none(self) -> Done {
        Ok(())
    }
    fn serialize_some<T: ?Sized + Serialize>(self, value: &T) -> Done {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Done {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Done {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Done {
        Ok(())
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(self, _: &'static str, value: &T) -> Done {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        value: &T,
    ) -> Done {
        value.serialize(self)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self, NonFinite> {
        Ok(self)
    }
    fn serialize_tuple(self, _: usize) -> Result<Self, NonFinite> {
        Ok(self)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self, NonFinite> {
        Ok(self)
    }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self, NonFinite> {
        Ok(self)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self, NonFinite> {
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, NonFinite> {
        Ok(self)
    }
    fn serialize_struct_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self, NonFinite> {
        Ok(self)
    }
}

/// The compound serializers only visit their elements.
macro_rules! visit_elements {
    ($($trait:ident :: $method:ident $(($name:ty))?),* $(,)?) => {$(
        impl ser::$trait for FiniteCheck {
            type Ok = ();
            type Error = NonFinite;
            fn $method<T: ?Sized + Serialize>(&mut self, $(_: $name,)? value: &T) -> Done {
                value.serialize(*self)
            }
            fn end(self) -> Done {
                Ok(())
            }
        }
    )*};
}

visit_elements!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field,
    SerializeStruct::serialize_field(&'static str),
    SerializeStructVariant::serialize_field(&'static str),
);

impl ser::SerializeMap for FiniteCheck {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_key<T: ?Sized + Serialize>(&mut self, key: &T) -> Done {
        key.serialize(*self)
    }
    fn serialize_value<T: ?Sized + Serialize>(&mut self, value: &T) -> Done {
        value.serialize(*self)
    }
    fn end(self) -> Done {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::{Deserialize, Serialize};

    #[derive(Debug, Deserialize, Serialize)]
    #[serde(deny_unknown_fields)]
    struct Inner {
        mass_kg: f64,
    }

    #[derive(Debug, Deserialize, Serialize)]
    #[serde(deny_unknown_fields)]
    struct Outer {
        links: Vec<Inner>,
    }

    fn problem(body: &str) -> Problem {
        parse::<Outer>(body.as_bytes()).unwrap_err()
    }

    #[test]
    fn malformed_json_is_a_400_with_the_position() {
        let p = problem("{\"links\": [");
        assert_eq!((p.status, p.code.as_str()), (400, "malformed_json"));
        assert!(p.detail.contains("line 1"), "{}", p.detail);
        assert_eq!(problem(r#"{"links": []} trailing"#).status, 400);
    }

    #[test]
    fn wrong_shapes_are_422s_pointing_at_the_field() {
        let cases = [
            (r#"{"links": [{"mass_kg": 1}, {"mass_kg": null}]}"#, "/links/1/mass_kg"),
            (r#"{"links": [{}]}"#, "/links/0/mass_kg"),
            (r#"{"links": [{"mass_kg": 1, "mass": 2}]}"#, "/links/0/mass"),
            (r#"{"links": {}}"#, "/links"),
        ];
        for (body, pointer) in cases {
            let p = problem(body);
            assert_eq!(p.status, 422, "{body}");
            assert_eq!(p.errors[0].pointer, pointer, "{body}: {}", p.detail);
        }
    }

    #[test]
    fn a_non_finite_result_is_refused_with_its_pointer() {
        let r = reply(Ok(Outer { links: vec![Inner { mass_kg: 1.0 }, Inner { mass_kg: f64::NAN }] }));
        assert_eq!(r.status, 422);
        let p: Problem = serde_json::from_str(&r.body).unwrap();
        assert_eq!(p.errors[0].pointer, "/links/1/mass_kg");
        assert_eq!(p.code, "numerical_failure");
    }
}
