//! JSON in and out, shared by the server and the WASM bundle so that both
//! give byte-identical answers and identical errors.
//!
//! - [`parse`]: body bytes → request, with RFC 9457 problems: malformed
//!   JSON is a 400 naming line and column; JSON of the wrong shape (a
//!   `null` where a number belongs, a missing, unknown or duplicated field,
//!   an array where an object belongs, an array of the wrong length) is a
//!   422 with a JSON pointer to the field.
//!
//! serde_json reading the text straight into a request called some shape
//! errors syntax ("trailing characters" for a fixed-size array one too
//! long, "expected value" for an empty object where an enum belongs), and
//! let a JSON array stand for any struct. So a request that fails the
//! fast one-pass read (which refuses arrays for structs, `ObjectsOnly`)
//! is read again in two steps that cannot confuse the two kinds of error:
//! the text becomes a [`Value`] (only syntax can fail there: 400), then
//! the request is read from that value through `Strict` under
//! `serde_path_to_error` (only shape can fail there: 422), which also
//! says what an enum or a fixed-size array takes. Hand-written
//! `Deserialize` impls that read a nested value (`nested`,
//! `internally_tagged`) pass the inner path out in their error message
//! (`at "/ratings/0": …`), which [`parse`] appends to the outer one.
//! - [`reply`]: result → [`Reply`], refusing to send a response that holds
//!   a NaN or an infinity (serde_json would silently write `null`): such a
//!   response becomes a 422 `numerical_failure` pointing at the value.
//! - [`call`]: parse, run an operation with its [`Ctx`], reply.

use super::Ctx;
use super::cancel::{Cancel, Cancelled, cancelled};
use super::problem::{Problem, ProblemKind, pointer_token};
use serde::de::value::BorrowedStrDeserializer;
use serde::de::{self, DeserializeOwned, DeserializeSeed, Deserializer, IntoDeserializer, Unexpected, Visitor};
use serde::ser::{self, Serialize};
use serde_json::{Map, Value};
use serde_path_to_error::{Path, Segment, Track};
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
///
/// One pass first, serde_json reading the text straight into `T` through
/// `ObjectsOnly` (an array never stands for a struct): most requests are
/// valid, and this is the cost of serde_json alone (a 2 MB F/T body takes
/// about a third of the two steps' time). Only when it fails are the two
/// steps run to say why: the text as a [`Value`] (a 400 with line and
/// column if that fails), then `T` from the value through `Strict` (a
/// 422 at the field). If the value reads where the text did not, the text
/// held what a value cannot (a field given twice), and the first pass's
/// error is the answer.
pub fn parse<T: DeserializeOwned>(body: &[u8]) -> Result<T, Problem> {
    let mut de = serde_json::Deserializer::from_slice(body);
    let mut track = Track::new();
    let first = T::deserialize(serde_path_to_error::Deserializer::new(ObjectsOnly(&mut de), &mut track))
        .and_then(|v| de.end().map(|()| v));
    let first_error = match first {
        Ok(v) => return Ok(v),
        Err(e) => e,
    };
    let value = parse_value(body)?;
    let mut value_track = Track::new();
    let error = match T::deserialize(serde_path_to_error::Deserializer::new(Strict(&value), &mut value_track)) {
        Ok(_) => (track, strip_position(&first_error)),
        Err(e) => (value_track, e.to_string()),
    };
    let (track, message) = error;
    let (inner, message) = unmark(&message);
    Err(data_problem(&format!("{}{inner}", json_pointer(&track.path(), false)), message))
}

/// The body as a JSON value, or the 400 for malformed JSON.
fn parse_value(body: &[u8]) -> Result<Value, Problem> {
    let mut de = serde_json::Deserializer::from_slice(body);
    let value = <Value as serde::Deserialize>::deserialize(&mut de).map_err(|e| {
        Problem::field(
            ProblemKind::MalformedJson,
            "",
            format!("malformed JSON at line {} column {}: {}", e.line(), e.column(), strip_position(&e)),
        )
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
            json_pointer(e.path(), false),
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
fn data_problem(pointer: &str, message: &str) -> Problem {
    let message = message.replace("expected f64", "expected a number");
    // serde reports a missing, unknown or duplicated field at its parent
    // object; point at the field itself.
    let field = ["missing field `", "unknown field `", "duplicate field `"]
        .iter()
        .find_map(|prefix| message.strip_prefix(prefix))
        .and_then(|rest| rest.split('`').next());
    let mut pointer = match field {
        Some(f) if !pointer.ends_with(&format!("/{}", pointer_token(f))) => {
            format!("{pointer}/{}", pointer_token(f))
        }
        _ => pointer.to_string(),
    };
    // A variant that takes a value given as a bare string ([`Variant::content`])
    // is reported under the variant's key; point at the string.
    if message.contains("\", expected an object {\"")
        && let Some(variant) = message.strip_prefix("invalid type: string \"").and_then(|r| r.split('"').next())
        && let Some(parent) = pointer.strip_suffix(&format!("/{}", pointer_token(variant)))
    {
        pointer = parent.to_string();
    }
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

/// A serde path as an RFC 6901 JSON pointer. An enum's variant is a key
/// of the JSON (`{"model": …}`), except for an internally tagged enum's
/// (`skip_first_variant`: the variant came from its tag field).
fn json_pointer(path: &Path, skip_first_variant: bool) -> String {
    let mut out = String::new();
    let mut skip = skip_first_variant;
    for seg in path.iter() {
        match seg {
            Segment::Enum { .. } if std::mem::take(&mut skip) => continue,
            Segment::Seq { index } => out.push_str(&format!("/{index}")),
            Segment::Map { key } => out.push_str(&format!("/{}", pointer_token(key))),
            Segment::Enum { variant } => out.push_str(&format!("/{}", pointer_token(variant))),
            Segment::Unknown => out.push_str("/?"),
        }
    }
    if out == "/." {
        out.clear();
    }
    out
}

/// The message of an error found at `pointer` inside a nested value, for
/// the enclosing [`parse`] to append to its own pointer: `at "/p": message`
/// (the pointer as a JSON string; an inner mark is folded in).
fn mark(pointer: &str, message: &str) -> String {
    let (inner, message) = unmark(message);
    let pointer = format!("{pointer}{inner}");
    if pointer.is_empty() {
        return message.to_string();
    }
    format!("at {}: {message}", Value::String(pointer))
}

/// A [`mark`]ed message as (inner pointer, message); `("", message)` if unmarked.
fn unmark(message: &str) -> (String, &str) {
    let unmarked = (String::new(), message);
    let Some(rest) = message.strip_prefix("at \"") else { return unmarked };
    let mut stream = serde_json::Deserializer::from_str(&message[3..]).into_iter::<String>();
    match stream.next() {
        Some(Ok(pointer)) => match rest.get(stream.byte_offset() - 1..).and_then(|r| r.strip_prefix(": ")) {
            Some(message) => (pointer, message),
            None => unmarked,
        },
        _ => unmarked,
    }
}

/// Reads `T` from `value` strictly, as [`parse`] does, for a hand-written
/// `Deserialize` impl that has taken its input as a [`Value`]; a problem's
/// path inside `value` is kept in the error message ([`mark`]).
pub(crate) fn nested<T: DeserializeOwned, E: de::Error>(value: &Value) -> Result<T, E> {
    let mut track = Track::new();
    T::deserialize(serde_path_to_error::Deserializer::new(Strict(value), &mut track))
        .map_err(|e| E::custom(mark(&json_pointer(&track.path(), false), &e.to_string())))
}

/// An enum whose variant is named by a field of its object
/// (`{"type": "gear", "ratio": 10}`). serde's derive for such enums
/// buffers the object and loses the path into it (an error in a field
/// points at the enum, and an array is taken for the object), so these
/// enums deserialize through [`internally_tagged`] and a twin: the same
/// variants and fields under `#[derive(Serialize, Deserialize)]
/// #[serde(remote = "Enum")]` without the `tag`, read externally tagged.
/// The compiler checks the twin's fields against the enum's (and, through
/// the remote `Serialize`, that no variant is missing); the `default`s
/// must be copied. [`deserialize_internally_tagged!`] implements the two traits.
pub(crate) trait InternallyTagged: Sized {
    /// The tag field (`"type"`, `"kind"`).
    const TAG: &'static str;
    /// The twin's deserializer: the variants externally tagged.
    fn externally_tagged<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error>;
}

/// Deserializes an [`InternallyTagged`] enum with the paths into it kept.
pub(crate) fn internally_tagged<'de, T: InternallyTagged, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
    use de::Error;
    let tag = T::TAG;
    let UniqueKeys(value) = serde::Deserialize::deserialize(d)?;
    let mut object = match value {
        Value::Object(map) => map,
        other => {
            return Err(D::Error::custom(format!(
                "invalid type: {}, expected an object with a `{tag}` field",
                unexpected(&other)
            )));
        }
    };
    let variant = match object.remove(tag) {
        Some(Value::String(v)) => v,
        Some(other) => {
            let message = format!("invalid type: {}, expected a string", unexpected(&other));
            return Err(D::Error::custom(mark(&format!("/{tag}"), &message)));
        }
        None => return Err(D::Error::missing_field(tag)),
    };
    let rest = Value::Object(object);
    let mut track = Track::new();
    let de = TaggedDe { tag, variant: &variant, rest: &rest };
    T::externally_tagged(serde_path_to_error::Deserializer::new(de, &mut track))
        .map_err(|e| D::Error::custom(mark(&json_pointer(&track.path(), true), &e.to_string())))
}

/// `deserialize_internally_tagged!(Enum, "tag", EnumTwin)`: `Deserialize` for an
/// internally tagged enum through its externally tagged twin
/// ([`InternallyTagged`]).
macro_rules! deserialize_internally_tagged {
    ($enum:ty, $tag:literal, $twin:ident) => {
        impl $crate::api::json::InternallyTagged for $enum {
            const TAG: &'static str = $tag;
            fn externally_tagged<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                $twin::deserialize(d)
            }
        }

        impl<'de> serde::Deserialize<'de> for $enum {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                $crate::api::json::internally_tagged(d)
            }
        }
    };
}
pub(crate) use deserialize_internally_tagged;

/// An internally tagged object presented as an externally tagged enum:
/// the tag's value is the variant, the other fields its content.
struct TaggedDe<'a> {
    tag: &'static str,
    variant: &'a str,
    rest: &'a Value,
}

impl<'de> Deserializer<'de> for TaggedDe<'de> {
    type Error = serde_json::Error;

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Self::Error> {
        visitor.visit_enum(self)
    }

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Self::Error> {
        visitor.visit_enum(self)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf option unit
        unit_struct newtype_struct seq tuple tuple_struct map struct identifier ignored_any
    }
}

impl<'de> de::EnumAccess<'de> for TaggedDe<'de> {
    type Error = serde_json::Error;
    type Variant = Strict<'de>;

    fn variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<(S::Value, Strict<'de>), Self::Error> {
        use de::Error;
        let variant = seed
            .deserialize(BorrowedStrDeserializer::<serde_json::Error>::new(self.variant))
            .map_err(|e| serde_json::Error::custom(mark(&format!("/{}", self.tag), &e.to_string())))?;
        Ok((variant, Strict(self.rest)))
    }
}

/// The object's other fields as a variant's content: none for a unit
/// variant, the fields of a struct variant.
impl<'de> de::VariantAccess<'de> for Strict<'de> {
    type Error = serde_json::Error;

    fn unit_variant(self) -> Result<(), Self::Error> {
        use de::Error;
        match self.0 {
            Value::Object(m) => match m.keys().next() {
                Some(key) => Err(serde_json::Error::custom(format!("unknown field `{key}`, there are none"))),
                None => Ok(()),
            },
            _ => Ok(()),
        }
    }

    fn newtype_variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<S::Value, Self::Error> {
        seed.deserialize(self)
    }

    fn tuple_variant<V: Visitor<'de>>(self, _len: usize, visitor: V) -> Result<V::Value, Self::Error> {
        self.deserialize_seq(visitor)
    }

    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Self::Error> {
        self.deserialize_struct("", fields, visitor)
    }
}

/// A JSON value's kind, for "invalid type" messages.
fn unexpected(v: &Value) -> Unexpected<'_> {
    match v {
        Value::Null => Unexpected::Unit,
        Value::Bool(b) => Unexpected::Bool(*b),
        Value::Number(n) => match (n.as_u64(), n.as_i64(), n.as_f64()) {
            (Some(u), ..) => Unexpected::Unsigned(u),
            (_, Some(i), _) => Unexpected::Signed(i),
            (.., Some(f)) => Unexpected::Float(f),
            _ => Unexpected::Other("number"),
        },
        Value::String(s) => Unexpected::Str(s),
        Value::Array(_) => Unexpected::Seq,
        Value::Object(_) => Unexpected::Map,
    }
}

/// A JSON value that refuses a key given twice in an object, for the
/// enums that read their input as a [`Value`] first ([`internally_tagged`]):
/// a `Value` keeps the last silently, where serde reading a struct says
/// "duplicate field".
struct UniqueKeys(Value);

impl<'de> serde::Deserialize<'de> for UniqueKeys {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(UniqueKeysVisitor).map(UniqueKeys)
    }
}

struct UniqueKeysVisitor;

impl<'de> Visitor<'de> for UniqueKeysVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }
    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
    fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut items = Vec::new();
        while let Some(UniqueKeys(v)) = seq.next_element()? {
            items.push(v);
        }
        Ok(Value::Array(items))
    }
    fn visit_map<A: de::MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if out.contains_key(&key) {
                return Err(de::Error::custom(format!("duplicate field `{key}`")));
            }
            let UniqueKeys(v) = map.next_value()?;
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

/// A deserializer (serde_json's, on the text) that refuses a JSON array
/// where a struct or a struct variant belongs, in the value and in
/// everything below it; otherwise it changes nothing. Only [`parse`]'s
/// first pass uses it, and its refusal is never what the client reads:
/// the two-step read that follows finds the same array and says so.
struct ObjectsOnly<D>(D);

/// `ObjectsOnly` around a visitor, an access or a seed: whatever they hand
/// on is wrapped in turn.
struct Wrap<X>(X);

/// A struct's visitor, refusing a sequence.
struct StructOnly<V>(V);

macro_rules! wrap_visitor_methods {
    ($($method:ident($($arg:ident: $ty:ty),*);)*) => {$(
        fn $method<E: de::Error>(self, $($arg: $ty),*) -> Result<Self::Value, E> {
            self.0.$method($($arg),*)
        }
    )*};
}

macro_rules! wrap_deserializer_methods {
    ($($method:ident($($arg:ident: $ty:ty),*);)*) => {$(
        fn $method<V: Visitor<'de>>(self, $($arg: $ty,)* visitor: V) -> Result<V::Value, Self::Error> {
            self.0.$method($($arg,)* Wrap(visitor))
        }
    )*};
}

impl<'de, D: Deserializer<'de>> Deserializer<'de> for ObjectsOnly<D> {
    type Error = D::Error;

    wrap_deserializer_methods! {
        deserialize_any(); deserialize_bool(); deserialize_i8(); deserialize_i16(); deserialize_i32();
        deserialize_i64(); deserialize_i128(); deserialize_u8(); deserialize_u16(); deserialize_u32();
        deserialize_u64(); deserialize_u128(); deserialize_f32(); deserialize_f64(); deserialize_char();
        deserialize_str(); deserialize_string(); deserialize_bytes(); deserialize_byte_buf();
        deserialize_option(); deserialize_unit(); deserialize_unit_struct(name: &'static str);
        deserialize_newtype_struct(name: &'static str); deserialize_seq(); deserialize_tuple(len: usize);
        deserialize_tuple_struct(name: &'static str, len: usize); deserialize_map();
        deserialize_enum(name: &'static str, variants: &'static [&'static str]); deserialize_identifier();
        deserialize_ignored_any();
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Self::Error> {
        self.0.deserialize_struct(name, fields, StructOnly(visitor))
    }

    fn is_human_readable(&self) -> bool {
        self.0.is_human_readable()
    }
}

impl<'de, V: Visitor<'de>> Visitor<'de> for Wrap<V> {
    type Value = V::Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.expecting(f)
    }

    wrap_visitor_methods! {
        visit_bool(v: bool); visit_i64(v: i64); visit_i128(v: i128); visit_u64(v: u64); visit_u128(v: u128);
        visit_f64(v: f64); visit_char(v: char); visit_str(v: &str); visit_borrowed_str(v: &'de str);
        visit_string(v: String); visit_bytes(v: &[u8]); visit_borrowed_bytes(v: &'de [u8]);
        visit_byte_buf(v: Vec<u8>); visit_none(); visit_unit();
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        self.0.visit_some(ObjectsOnly(d))
    }
    fn visit_newtype_struct<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        self.0.visit_newtype_struct(ObjectsOnly(d))
    }
    fn visit_seq<A: de::SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
        self.0.visit_seq(Wrap(seq))
    }
    fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
        self.0.visit_map(Wrap(map))
    }
    fn visit_enum<A: de::EnumAccess<'de>>(self, data: A) -> Result<Self::Value, A::Error> {
        self.0.visit_enum(Wrap(data))
    }
}

impl<'de, V: Visitor<'de>> Visitor<'de> for StructOnly<V> {
    type Value = V::Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.expecting(f)
    }
    fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
        self.0.visit_map(Wrap(map))
    }
    fn visit_seq<A: de::SeqAccess<'de>>(self, _seq: A) -> Result<Self::Value, A::Error> {
        Err(de::Error::invalid_type(Unexpected::Seq, &"an object"))
    }
}

impl<'de, S: DeserializeSeed<'de>> DeserializeSeed<'de> for Wrap<S> {
    type Value = S::Value;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        self.0.deserialize(ObjectsOnly(d))
    }
}

impl<'de, A: de::SeqAccess<'de>> de::SeqAccess<'de> for Wrap<A> {
    type Error = A::Error;
    fn next_element_seed<S: DeserializeSeed<'de>>(&mut self, seed: S) -> Result<Option<S::Value>, A::Error> {
        self.0.next_element_seed(Wrap(seed))
    }
    fn size_hint(&self) -> Option<usize> {
        self.0.size_hint()
    }
}

impl<'de, A: de::MapAccess<'de>> de::MapAccess<'de> for Wrap<A> {
    type Error = A::Error;
    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, A::Error> {
        self.0.next_key_seed(seed)
    }
    fn next_value_seed<S: DeserializeSeed<'de>>(&mut self, seed: S) -> Result<S::Value, A::Error> {
        self.0.next_value_seed(Wrap(seed))
    }
    fn size_hint(&self) -> Option<usize> {
        self.0.size_hint()
    }
}

impl<'de, A: de::EnumAccess<'de>> de::EnumAccess<'de> for Wrap<A> {
    type Error = A::Error;
    type Variant = Wrap<A::Variant>;
    fn variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<(S::Value, Self::Variant), A::Error> {
        self.0.variant_seed(seed).map(|(v, variant)| (v, Wrap(variant)))
    }
}

impl<'de, A: de::VariantAccess<'de>> de::VariantAccess<'de> for Wrap<A> {
    type Error = A::Error;
    fn unit_variant(self) -> Result<(), A::Error> {
        self.0.unit_variant()
    }
    fn newtype_variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<S::Value, A::Error> {
        self.0.newtype_variant_seed(Wrap(seed))
    }
    fn tuple_variant<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, A::Error> {
        self.0.tuple_variant(len, Wrap(visitor))
    }
    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, A::Error> {
        self.0.struct_variant(fields, StructOnly(visitor))
    }
}

/// Reads a request from a [`Value`] like serde_json's own deserializer
/// does, but strictly: a struct must be a JSON object (serde lets an
/// array stand for one, field by field), a fixed-size array must have its
/// length, and an enum that is not a string or a one-key object is told
/// which keys it takes.
#[derive(Clone, Copy)]
struct Strict<'a>(&'a Value);

/// `a`, `a` or `b`, one of `a`, `b`, `c`.
struct OneOf(&'static [&'static str]);

impl fmt::Display for OneOf {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            [] => f.write_str("nothing"),
            [a] => write!(f, "`{a}`"),
            [a, b] => write!(f, "`{a}` or `{b}`"),
            many => write!(f, "one of {}", many.iter().map(|v| format!("`{v}`")).collect::<Vec<_>>().join(", ")),
        }
    }
}

impl de::Expected for OneOf {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

macro_rules! forward_to_value {
    ($($method:ident)*) => {$(
        fn $method<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Self::Error> {
            self.0.$method(visitor)
        }
    )*};
}

impl<'de> Deserializer<'de> for Strict<'de> {
    type Error = serde_json::Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Self::Error> {
        match self.0 {
            Value::Array(items) => visit_array(items, visitor),
            Value::Object(map) => visit_object(map, visitor),
            other => other.deserialize_any(visitor),
        }
    }

    forward_to_value! {
        deserialize_bool deserialize_i8 deserialize_i16 deserialize_i32 deserialize_i64 deserialize_i128
        deserialize_u8 deserialize_u16 deserialize_u32 deserialize_u64 deserialize_u128 deserialize_f32
        deserialize_f64 deserialize_char deserialize_str deserialize_string deserialize_bytes
        deserialize_byte_buf deserialize_unit deserialize_identifier
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Self::Error> {
        match self.0 {
            Value::Null => visitor.visit_none(),
            _ => visitor.visit_some(self),
        }
    }

    fn deserialize_unit_struct<V: Visitor<'de>>(self, name: &'static str, visitor: V) -> Result<V::Value, Self::Error> {
        self.0.deserialize_unit_struct(name, visitor)
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, Self::Error> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Self::Error> {
        match self.0 {
            Value::Array(items) => visit_array(items, visitor),
            other => other.deserialize_seq(visitor),
        }
    }

    fn deserialize_tuple<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, Self::Error> {
        match self.0 {
            Value::Array(items) if items.len() != len => Err(de::Error::invalid_length(items.len(), &visitor)),
            _ => self.deserialize_seq(visitor),
        }
    }

    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, Self::Error> {
        self.deserialize_tuple(len, visitor)
    }

    fn deserialize_map<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Self::Error> {
        match self.0 {
            Value::Object(map) => visit_object(map, visitor),
            other => other.deserialize_map(visitor),
        }
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Self::Error> {
        match self.0 {
            Value::Object(map) => visit_object(map, visitor),
            other => Err(de::Error::invalid_type(unexpected(other), &"an object")),
        }
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Self::Error> {
        use de::Error;
        match self.0 {
            Value::String(variant) => visitor.visit_enum(Variant { variant, value: None }),
            Value::Object(map) if map.len() == 1 => {
                let (variant, value) = map.iter().next().expect("one entry");
                visitor.visit_enum(Variant { variant, value: Some(value) })
            }
            Value::Object(map) => Err(serde_json::Error::custom(format!(
                "expected an object with exactly one key, {}; got {} keys",
                OneOf(variants),
                map.len()
            ))),
            other => Err(serde_json::Error::invalid_type(unexpected(other), &OneOf(variants))),
        }
    }

    fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Self::Error> {
        visitor.visit_unit()
    }
}

fn visit_array<'de, V: Visitor<'de>>(items: &'de [Value], visitor: V) -> Result<V::Value, serde_json::Error> {
    let mut seq = de::value::SeqDeserializer::new(items.iter().map(Strict));
    let out = visitor.visit_seq(&mut seq)?;
    seq.end()?;
    Ok(out)
}

fn visit_object<'de, V: Visitor<'de>>(map: &'de Map<String, Value>, visitor: V) -> Result<V::Value, serde_json::Error> {
    let mut access = de::value::MapDeserializer::new(map.iter().map(|(k, v)| (k.as_str(), Strict(v))));
    let out = visitor.visit_map(&mut access)?;
    access.end()?;
    Ok(out)
}

impl<'de> IntoDeserializer<'de, serde_json::Error> for Strict<'de> {
    type Deserializer = Self;
    fn into_deserializer(self) -> Self {
        self
    }
}

/// An externally tagged enum's variant: a string (`"left"`), or the one
/// key of an object and its value (`{"preset": "forrest"}`).
struct Variant<'a> {
    variant: &'a str,
    value: Option<&'a Value>,
}

impl<'de> de::EnumAccess<'de> for Variant<'de> {
    type Error = serde_json::Error;
    type Variant = Self;

    fn variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<(S::Value, Self), Self::Error> {
        let v = seed.deserialize(BorrowedStrDeserializer::<serde_json::Error>::new(self.variant))?;
        Ok((v, self))
    }
}

impl<'de> de::VariantAccess<'de> for Variant<'de> {
    type Error = serde_json::Error;

    fn unit_variant(self) -> Result<(), Self::Error> {
        use de::Error;
        match self.value {
            None | Some(Value::Null) => Ok(()),
            Some(_) => Err(serde_json::Error::custom(format!(
                "`{}` takes no value: give it as the string \"{}\"",
                self.variant, self.variant
            ))),
        }
    }

    fn newtype_variant_seed<S: DeserializeSeed<'de>>(self, seed: S) -> Result<S::Value, Self::Error> {
        seed.deserialize(Strict(self.content()?))
    }

    fn tuple_variant<V: Visitor<'de>>(self, _len: usize, visitor: V) -> Result<V::Value, Self::Error> {
        Strict(self.content()?).deserialize_seq(visitor)
    }

    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Self::Error> {
        Strict(self.content()?).deserialize_struct("", fields, visitor)
    }
}

impl<'a> Variant<'a> {
    /// The value of a variant that takes one: given as a string, it has none.
    fn content(&self) -> Result<&'a Value, serde_json::Error> {
        use de::Error;
        self.value.ok_or_else(|| {
            serde_json::Error::custom(format!(
                "invalid type: string \"{v}\", expected an object {{\"{v}\": …}}",
                v = self.variant
            ))
        })
    }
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

    #[derive(Debug, PartialEq, Deserialize, Serialize)]
    #[serde(deny_unknown_fields)]
    struct Inner {
        mass_kg: f64,
    }

    #[derive(Debug, Deserialize, Serialize)]
    #[serde(deny_unknown_fields)]
    struct Outer {
        links: Vec<Inner>,
    }

    #[derive(Debug, PartialEq, Deserialize, Serialize)]
    #[serde(rename_all = "snake_case", deny_unknown_fields)]
    enum Body {
        Preset(String),
        Model(Inner2),
    }

    #[derive(Debug, PartialEq, Deserialize, Serialize)]
    #[serde(deny_unknown_fields)]
    struct Inner2 {
        xyz_m: [f64; 3],
        #[serde(default)]
        shape: Option<Shape>,
    }

    #[derive(Debug, PartialEq, Serialize)]
    #[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
    enum Shape {
        Point,
        Box {
            size_m: [f64; 3],
            #[serde(default)]
            inner: Option<Box<Shape>>,
            #[serde(default)]
            origin: Option<Inner>,
        },
    }

    #[derive(Serialize, Deserialize)]
    #[serde(remote = "Shape", rename_all = "snake_case", deny_unknown_fields)]
    enum ShapeTwin {
        Point,
        Box {
            size_m: [f64; 3],
            #[serde(default)]
            inner: Option<Box<Shape>>,
            #[serde(default)]
            origin: Option<Inner>,
        },
    }

    deserialize_internally_tagged!(Shape, "type", ShapeTwin);

    #[derive(Debug, Deserialize, Serialize)]
    #[serde(deny_unknown_fields)]
    struct Request {
        body: Body,
        #[serde(default)]
        side: Option<Side>,
    }

    #[derive(Debug, PartialEq, Deserialize, Serialize)]
    #[serde(rename_all = "snake_case")]
    enum Side {
        Left,
        Right,
    }

    /// (status, pointer, message) of a request that must fail.
    fn rejected(body: &str) -> (u16, String, String) {
        let p = parse::<Request>(body.as_bytes()).unwrap_err();
        (p.status, p.errors[0].pointer.clone(), p.errors[0].message.clone())
    }

    fn problem(body: &str) -> Problem {
        parse::<Outer>(body.as_bytes()).unwrap_err()
    }

    #[test]
    fn malformed_json_is_a_400_with_the_position() {
        let p = problem("{\"links\": [");
        assert_eq!((p.status, p.code), (400, ProblemKind::MalformedJson));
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
    fn valid_json_of_the_wrong_shape_is_a_422_at_the_field_never_a_400() {
        let cases = [
            // serde_json straight from the text: 400 "trailing characters".
            (r#"{"body": {"model": {"xyz_m": [0, 0, 0, 0]}}}"#, "/body/model/xyz_m", "invalid length 4"),
            (r#"{"body": {"model": {"xyz_m": [0, 0]}}}"#, "/body/model/xyz_m", "invalid length 2"),
            // 400 "expected value".
            (r#"{"body": {}}"#, "/body", "exactly one key, `preset` or `model`; got 0"),
            (r#"{"body": {"preset": "a", "model": {}}}"#, "/body", "got 2 keys"),
            (r#"{"body": "preset"}"#, "/body", r#"expected an object {"preset": …}"#),
            (r#"{"body": 3}"#, "/body", "expected `preset` or `model`"),
            (r#"{"body": {"preset": "a"}, "side": {"left": 1}}"#, "/side/left", "takes no value"),
            (r#"{"body": {"preset": "a"}, "body": {"preset": "b"}}"#, "/body", "duplicate field `body`"),
        ];
        for (body, pointer, message) in cases {
            let (status, at, said) = rejected(body);
            assert_eq!((status, at.as_str()), (422, pointer), "{body}: {said}");
            assert!(said.contains(message), "{body}: {said}");
        }
    }

    #[derive(Debug, Deserialize, Serialize)]
    #[serde(deny_unknown_fields)]
    struct AllOptional {
        #[serde(default)]
        a: Option<f64>,
        #[serde(default)]
        b: Option<Inner>,
    }

    #[test]
    fn an_array_never_stands_for_an_object() {
        // serde takes a sequence for a struct, field by field.
        for body in ["[null, null]", "[]", "[1, [2]]", r#"{"b": [1]}"#] {
            let p = parse::<AllOptional>(body.as_bytes()).unwrap_err();
            assert_eq!(p.status, 422, "{body}");
            assert!(p.errors[0].message.contains("expected an object"), "{body}: {}", p.detail);
        }
        for (body, pointer) in [
            (r#"[{"preset": "a"}]"#, ""),
            (r#"{"body": {"model": [[0, 0, 0]]}}"#, "/body/model"),
            (r#"{"body": {"model": {"xyz_m": [0, 0, 0], "shape": ["box", [1, 1, 1]]}}}"#, "/body/model/shape"),
            (
                r#"{"body": {"model": {"xyz_m": [0, 0, 0], "shape": {"type": "box", "size_m": [1, 1, 1], "origin": [1]}}}}"#,
                "/body/model/shape/origin",
            ),
        ] {
            let (status, at, said) = rejected(body);
            assert_eq!((status, at.as_str()), (422, pointer), "{body}: {said}");
            assert!(said.contains("expected an object"), "{body}: {said}");
        }
    }

    #[test]
    fn errors_inside_internally_tagged_enums_point_at_their_field() {
        let shape = |s: &str| format!(r#"{{"body": {{"model": {{"xyz_m": [0, 0, 0], "shape": {s}}}}}}}"#);
        let cases = [
            (r#"{"type": "box", "size_m": [1, "a", 1]}"#, "/body/model/shape/size_m/1"),
            (r#"{"type": "box"}"#, "/body/model/shape/size_m"),
            (r#"{"type": "box", "size_m": [1, 1, 1], "colour": 1}"#, "/body/model/shape/colour"),
            (r#"{"type": "cone"}"#, "/body/model/shape/type"),
            (r#"{"type": 1}"#, "/body/model/shape/type"),
            (r#"{"size_m": [1, 1, 1]}"#, "/body/model/shape/type"),
            (r#"{"type": "point", "size_m": [1, 1, 1]}"#, "/body/model/shape/size_m"),
            (r#"{"type": "box", "size_m": [1, 1, 1], "size_m": [2, 2, 2]}"#, "/body/model/shape/size_m"),
            (
                r#"{"type": "box", "size_m": [1, 1, 1], "origin": {"mass_kg": 1, "mass_kg": 2}}"#,
                "/body/model/shape/origin/mass_kg",
            ),
            // Nested: an internally tagged enum in one, a struct in that.
            (
                r#"{"type": "box", "size_m": [1, 1, 1], "inner": {"type": "box", "size_m": null}}"#,
                "/body/model/shape/inner/size_m",
            ),
            (
                r#"{"type": "box", "size_m": [1, 1, 1], "inner": {"type": "box", "size_m": [1, 1, 1], "origin": {"mass_kg": "x"}}}"#,
                "/body/model/shape/inner/origin/mass_kg",
            ),
        ];
        for (s, pointer) in cases {
            let body = shape(s);
            let (status, at, said) = rejected(&body);
            assert_eq!((status, at.as_str()), (422, pointer), "{body}: {said}");
            assert!(!said.starts_with("at "), "the inner path is moved into the pointer: {said}");
        }
        let ok: Request = parse(shape(r#"{"size_m": [1, 2, 3], "type": "box"}"#).as_bytes()).unwrap();
        let Body::Model(m) = ok.body else { panic!() };
        assert_eq!(m.shape, Some(Shape::Box { size_m: [1.0, 2.0, 3.0], inner: None, origin: None }));
        let ok: Request = parse(shape(r#"{"type": "point"}"#).as_bytes()).unwrap();
        let Body::Model(m) = ok.body else { panic!() };
        assert_eq!(m.shape, Some(Shape::Point));
    }

    #[test]
    fn marks_carry_any_pointer_and_leave_other_messages_alone() {
        for pointer in ["/a", "/a b/0", "/with \"quotes\"/and: colons", "/~0~1"] {
            let marked = mark(pointer, "invalid type: null");
            assert_eq!(unmark(&marked), (pointer.to_string(), "invalid type: null"), "{marked}");
        }
        assert_eq!(unmark(&mark("/a", &mark("/b", "m"))), ("/a/b".to_string(), "m"));
        assert_eq!(unmark("at \"broken"), (String::new(), "at \"broken"));
        assert_eq!(mark("", "plain"), "plain");
    }

    #[test]
    fn a_non_finite_result_is_refused_with_its_pointer() {
        let r = reply(Ok(Outer { links: vec![Inner { mass_kg: 1.0 }, Inner { mass_kg: f64::NAN }] }));
        assert_eq!(r.status, 422);
        let p: Problem = serde_json::from_str(&r.body).unwrap();
        assert_eq!(p.errors[0].pointer, "/links/1/mass_kg");
        assert_eq!(p.code, ProblemKind::NumericalFailure);
    }
}
