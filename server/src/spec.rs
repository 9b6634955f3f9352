//! The OpenAPI document: generated from the routes, completed with the
//! service description, the limits, and the error responses every
//! operation shares.

use crate::guard::{MAX_HEADER_BYTES, MAX_HEADERS, MAX_URI_BYTES};
use crate::{Config, routes};
use gaitlab_core::api::Problem;
use gaitlab_core::api::limits::CAPS;
use utoipa::OpenApi as _;
use utoipa::openapi::info::{ContactBuilder, LicenseBuilder};
use utoipa::openapi::schema::{Discriminator, Object, Schema, SchemaType, Type};
use utoipa::openapi::{HttpMethod, OpenApi, Ref, RefOr, ResponseBuilder, content::ContentBuilder};

#[derive(utoipa::OpenApi)]
#[openapi(
    info(title = "gaitlab"),
    servers((url = "/", description = "The server that serves this document (`gaitlab-server`, by default on http://127.0.0.1:8080)")),
    components(schemas(Problem)),
    tags(
        (name = "robots", description = "Built-in robot models and URDF import"),
        (name = "kinematics", description = "Forward kinematics, centre of mass, support polygon"),
        (name = "gait", description = "Walking patterns: footsteps to CoM, ZMP, capture point and feet"),
        (name = "stability", description = "ZMP, CoP and capture-point checks against support polygons"),
        (name = "dynamics", description = "Inverse dynamics: joint torques and contact wrenches"),
        (name = "actuators", description = "Actuator catalogue, drive models and sizing"),
        (name = "parallelogram", description = "Virgala et al. 2022's parallelogram biped: configuration, slopes, static gait, turning, actuator checks"),
        (name = "service", description = "Health")
    )
)]
struct ApiDoc;

/// The spec of the server with default settings (what `openapi/openapi.json` holds).
pub fn openapi() -> OpenApi {
    let config = Config::default();
    let (_, spec) = routes::router(crate::Solver::new(
        1,
        config.solve_timeout,
        config.solve_memory_bytes,
        config.reply_budget_bytes,
    ))
    .split_for_parts();
    finish(spec, &config)
}

/// Adds the description, limits and shared error responses to the spec
/// the routes generated.
pub(crate) fn finish(spec: OpenApi, config: &Config) -> OpenApi {
    let mut doc = ApiDoc::openapi().merge_from(spec);
    doc.info.version = env!("CARGO_PKG_VERSION").into();
    // The licence and the project's address, from Cargo.toml.
    doc.info.license =
        Some(LicenseBuilder::new().name(env!("CARGO_PKG_LICENSE")).identifier(Some(env!("CARGO_PKG_LICENSE"))).build());
    doc.info.contact =
        Some(ContactBuilder::new().name(Some("gaitlab")).url(Some(env!("CARGO_PKG_REPOSITORY"))).build());
    // No operation needs credentials.
    doc.security = Some(Vec::new());
    doc.info.description = Some(format!(
        "gaitlab is a calculator for people who design and program walking robots: gait solves, actuator \
         sizing and ZMP checks on one numerical core.\n\n\
         **Conventions.** SI units and radians; world frame x forward, y left, z up (ROS REP 103); field \
         names carry their unit (`mass_kg`, `xyz_m`). Every request carries its robot, as a preset id or an \
         inline model. No NaN or infinity is ever returned.\n\n\
         **Errors** are RFC 9457 `application/problem+json` with a stable `code` and, for validation \
         errors, `errors: [{{pointer, message}}]` naming each offending field by JSON pointer: malformed \
         JSON → 400, wrong content type → 415, body too large → 413, invalid or infeasible → 422, busy or \
         too slow → 503 with `Retry-After`.\n\n\
         **Limits.** Request body ≤ {body} bytes (413 beyond; server flag `--max-body-bytes`); each solve \
         ≤ {timeout} s including queueing (503 `solve_timeout`; `--solve-timeout-ms`): a solve past it is \
         stopped, and the 503 is sent once its slot is free again; concurrent solves bounded \
         (`--max-concurrent-solves`; 503 `overloaded` when none frees up in time). A request's sizes, its \
         work and its reply are capped before anything is solved, and a physical constant it sets must be \
         in range (422 `invalid_request` naming the field to shrink and what fits; ranges are open at 0):\n\n\
         {caps}\n\n\
         **Connections.** URI ≤ {MAX_URI_BYTES} bytes (414); ≤ {MAX_HEADERS} headers of ≤ {MAX_HEADER_BYTES} bytes \
         in all (431); a declared `Content-Length` over the body limit is answered 413 before the body is read \
         (and `Expect: 100-continue` then gets no `100 Continue`). A request's headers must arrive within \
         {idle} s, and an idle keep-alive connection is closed after as long (`--idle-timeout-ms`); its body \
         within {body_s} s (408; `--body-timeout-ms`); a reply whose write makes no progress for {write} s is \
         dropped with its connection (`--write-timeout-ms`); at most {conns} connections are open at once, \
         more get 503 `overloaded` and are closed (`--max-connections`). Solves in flight share {memory} MiB \
         (`--solve-memory-mb`): each reserves its estimated peak memory (from the request's samples, its work \
         per sample and its reply's numbers) before it starts, waits in its slot for room and gets 503 \
         `solve_timeout` at its deadline; one estimated over the whole budget gets 422 naming the field to \
         shrink. Replies in flight share {budget} MiB \
         (`--reply-budget-mb`): a reply waits for room and gets 503 `overloaded` at its deadline. Cheap \
         operations (URDF import, forward kinematics, Jacobians, RNEA and mass matrices of state batches, static \
         checks, F/T ZMP, drive curves, the parallelogram's \
         configuration and forward kinematics) have solve slots of their own. Every error, the HTTP layer's own \
         included, is `application/problem+json`.",
        body = config.max_body_bytes,
        timeout = config.solve_timeout.as_secs_f64(),
        idle = config.idle_timeout.as_secs_f64(),
        body_s = config.body_timeout.as_secs_f64(),
        write = config.write_timeout.as_secs_f64(),
        conns = config.max_connections,
        budget = config.reply_budget_bytes >> 20,
        memory = config.solve_memory_bytes >> 20,
        caps = CAPS.iter().map(|c| format!("- {}", c.line())).collect::<Vec<_>>().join("\n"),
    ));
    name_union_variants(&mut doc);
    for (path, item) in doc.paths.paths.iter_mut() {
        for (method, op) in [(HttpMethod::Get, &mut item.get), (HttpMethod::Post, &mut item.post)] {
            let Some(op) = op else { continue };
            let mut errors = vec![
                ("500", "A bug in gaitlab"),
                ("414", "The URI is longer than the server accepts"),
                ("431", "The headers are larger than the server accepts"),
            ];
            if method == HttpMethod::Post {
                errors.extend([
                    ("400", "The body is not valid JSON, or the HTTP request is malformed"),
                    ("408", "The body did not arrive within the body timeout"),
                    ("413", "The body is larger than the server accepts"),
                    ("415", "The body is not application/json"),
                    ("422", "Invalid values, an invalid model, or an infeasible request; `errors` points at the fields"),
                    ("503", "Every solver slot is busy, or the solve exceeded the time limit; retry after `Retry-After` seconds"),
                ]);
            }
            if path.contains('{') {
                errors.push(("404", "No such resource"));
            }
            for (status, description) in errors {
                op.responses.responses.entry(status.into()).or_insert_with(|| {
                    RefOr::T(
                        ResponseBuilder::new()
                            .description(description)
                            .content(
                                "application/problem+json",
                                ContentBuilder::new().schema(Some(Ref::from_schema_name("Problem"))).build(),
                            )
                            .build(),
                    )
                });
            }
        }
    }
    doc
}

/// Gives every variant of the wire's unions a schema of its own, named,
/// in place of the inline objects utoipa writes for an enum's variants:
///
/// - internally tagged (`#[serde(tag = "type")]`: every variant an object
///   whose tag property is one required string): the variant's tag value in
///   PascalCase followed by the union's name without its `In`/`Spec` suffix
///   (`GeneratorIn`'s `zmp_qp` → `ZmpQpGenerator`, `DriveSpec`'s `gear` →
///   `GearDrive`), with a `discriminator` on the tag and `type: object`;
/// - externally tagged (every variant an object of one required
///   property): the union's name followed by the property's
///   (`RobotRef`'s `{"preset": …}` → `RobotRefPreset`).
///
/// The wire is unchanged; generated clients get a type per variant.
fn name_union_variants(doc: &mut OpenApi) {
    let Some(components) = doc.components.as_mut() else { return };
    let mut named = Vec::new();
    for (union, schema) in components.schemas.iter_mut() {
        let RefOr::T(Schema::OneOf(one_of)) = schema else { continue };
        let objects: Vec<&Object> = one_of
            .items
            .iter()
            .filter_map(|item| match item {
                RefOr::T(Schema::Object(o)) => Some(o),
                _ => None,
            })
            .collect();
        if objects.len() != one_of.items.len() || objects.is_empty() {
            continue;
        }
        let base = union.strip_suffix("In").or_else(|| union.strip_suffix("Spec")).unwrap_or(union);
        let names: Vec<(String, Option<(String, String)>)> = if let Some(tag) = internal_tag(&objects) {
            objects
                .iter()
                .map(|o| {
                    let value = tag_value(o, &tag).unwrap_or_default();
                    let pascal = pascal_case(&value);
                    let name = if pascal.ends_with(base) { pascal } else { format!("{pascal}{base}") };
                    (name, Some((tag.clone(), value)))
                })
                .collect()
        } else if objects.iter().all(|o| o.properties.len() == 1 && o.required.len() == 1) {
            objects.iter().map(|o| (format!("{union}{}", pascal_case(&o.required[0])), None)).collect()
        } else {
            continue;
        };
        let mut discriminator = None;
        for (item, (name, tag)) in one_of.items.iter_mut().zip(names) {
            if let Some((property, value)) = tag {
                discriminator
                    .get_or_insert_with(|| Discriminator::new(property))
                    .mapping
                    .insert(value, format!("#/components/schemas/{name}"));
            }
            let variant = std::mem::replace(item, RefOr::Ref(Ref::from_schema_name(name.clone())));
            named.push((union.clone(), name, variant));
        }
        if discriminator.is_some() {
            // Every variant is an object; saying so on the union keeps a
            // validator that reads the discriminator from taking a string
            // for a variant (`ActuatorRef` is a string or an `ActuatorSpec`).
            one_of.schema_type = SchemaType::Type(Type::Object);
        }
        one_of.discriminator = discriminator;
    }
    for (union, name, variant) in named {
        let clash = components.schemas.insert(name.clone(), variant);
        assert!(clash.is_none(), "{union}'s variant schema {name} clashes with a schema of that name");
    }
}

/// The property every object has as one required single-string enum (the
/// tag of an internally tagged enum).
fn internal_tag(objects: &[&Object]) -> Option<String> {
    let first = objects.first()?;
    first.required.iter().find(|p| objects.iter().all(|o| tag_value(o, p).is_some())).cloned()
}

/// The one value of `o`'s required string property `p`, if it has one.
fn tag_value(o: &Object, p: &str) -> Option<String> {
    if !o.required.iter().any(|r| r == p) {
        return None;
    }
    match o.properties.get(p)? {
        RefOr::T(Schema::Object(s)) => match s.enum_values.as_deref()? {
            [serde_json::Value::String(v)] => Some(v.clone()),
            _ => None,
        },
        _ => None,
    }
}

/// `zmp_qp` → `ZmpQp`.
fn pascal_case(snake: &str) -> String {
    snake
        .split(['_', '-'])
        .map(|w| {
            let mut c = w.chars();
            c.next().map(|f| f.to_uppercase().chain(c).collect::<String>()).unwrap_or_default()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spec's limits are the core's caps table, every entry of it.
    #[test]
    fn the_spec_lists_every_cap() {
        let description = openapi().info.description.unwrap_or_default();
        let missing: Vec<_> = CAPS.iter().filter(|c| !description.contains(&format!("- {}", c.line()))).collect();
        assert!(missing.is_empty(), "caps missing from the spec's limits: {missing:?}");
        assert!(description.contains("- samples of a gait plan: ≤ 60,000\n"), "{description}");
    }
}
