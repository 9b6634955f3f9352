// The actuator catalogue as the Actuators page shows it: each entry's
// ratings in a line (in the page's display units), and its sources — the
// document, revision, address, whether its text was read (primary) or
// quoted by someone else (secondary, and by whom), and the note with the
// published values and conversions — so every number can be traced. The
// sources show in each joint's details and in the catalogue table.
import { html } from "../shared/dom";
import { type EffortUnits, effortScale, fixed, sig4 } from "../shared/format";
import type { ActuatorSpec, SourceSpec } from "../shared/schema";

export const KIND_LABEL: Record<ActuatorSpec["kind"], string> = {
  rotary_servo: "servo / motor",
  joint_drive: "joint drive",
  linear_actuator: "linear actuator",
};

/** An entry's name without its trailing parenthesis: `FORREST hip 1 (SENSODRIVE: …)` → `FORREST hip 1` (the full name goes in titles). */
export function shortName(name: string): string {
  const short = name.replace(/\s*\([^()]*(\([^()]*\)[^()]*)*\)$/, "");
  return short === "" ? name : short;
}

/** A wire value in its display unit: `58.37 N·m`. */
export function shown(value: number, wireUnit: string, units: EffortUnits): string {
  const { factor, unit } = effortScale(wireUnit, units);
  return `${sig4(value * factor)} ${unit}`;
}

/** An entry's ratings in a few words, in display units. */
export function ratingsText(spec: ActuatorSpec, units: EffortUnits): string {
  const parts: string[] = [];
  switch (spec.kind) {
    case "rotary_servo":
      for (const r of spec.ratings) {
        const speed = r.no_load_speed_radps == null ? "no-load speed not published" : `no-load ${shown(r.no_load_speed_radps, "rad/s", units)}`;
        parts.push(`${fixed(r.supply_v, 1)} V: stall ${shown(r.stall_torque_nm, "N·m", units)}, ${speed}`);
      }
      break;
    case "joint_drive":
      for (const r of spec.ratings) {
        parts.push(`${r.supply_v == null ? "" : `${fixed(r.supply_v, 1)} V: `}max ${shown(r.max_torque_nm, "N·m", units)}, max ${shown(r.max_speed_radps, "rad/s", units)}`);
      }
      break;
    case "linear_actuator": {
      parts.push(`max force ${shown(spec.max_force_n, "N", units)}`);
      if (spec.no_load_speed_mps != null) parts.push(`no-load ${shown(spec.no_load_speed_mps, "m/s", units)}`);
      if (spec.peak_power != null) parts.push(`peak power at ${shown(spec.peak_power.force_n, "N", units)}, ${shown(spec.peak_power.speed_mps, "m/s", units)}`);
      if (spec.stroke_m != null) parts.push(`stroke ${fixed(spec.stroke_m * 1000, 0)} mm`);
      if (spec.duty_cycle_limit != null) parts.push(`duty ≤ ${fixed(spec.duty_cycle_limit * 100, 0)} %`);
      if (spec.back_drive_force_n != null) parts.push(`back-drive ${shown(spec.back_drive_force_n, "N", units)}`);
      parts.push(spec.self_locking ? "self-locking" : "not self-locking");
      const supplies = spec.rated_supply_v ?? [];
      if (supplies.length > 0) parts.push(`at ${supplies.map((v) => fixed(v, 0)).join(" / ")} V`);
      break;
    }
  }
  if (spec.kind !== "linear_actuator" && spec.continuous_torque_nm != null) parts.push(`continuous ${shown(spec.continuous_torque_nm, "N·m", units)}`);
  return parts.join("; ");
}

/** Where an entry's numbers come from, one item per source. */
export function sourcesList(spec: ActuatorSpec): HTMLElement {
  const sources = spec.sources ?? [];
  if (sources.length === 0) return html("p", { className: "muted small", text: "No source given (an inline actuator: the numbers are the request's)." });
  return html("ul", { className: "act-sources small" }, ...sources.map(sourceItem));
}

function sourceItem(source: SourceSpec): HTMLLIElement {
  const head = html("span", { className: "act-source-doc" }, source.document);
  const access = html("span", {
    className: `act-access act-access-${source.access}`,
    text: source.access,
    title: source.access === "primary" ? "The document's own text was read." : "The document's text was not read here: the numbers are quoted by someone else (see “via”).",
  });
  const item = html("li", {}, access, " ", head);
  if (source.revision != null) item.append(html("span", { className: "muted", text: ` · ${source.revision}` }));
  if (source.url != null) {
    const link = html("a", { text: source.url });
    link.href = source.url;
    link.target = "_blank";
    link.rel = "noopener noreferrer";
    item.append(html("br"), link);
  }
  if (source.what.length > 0) item.append(html("div", { className: "act-source-what" }, "gives ", ...source.what.flatMap((w, i) => [...(i > 0 ? [", "] : []), html("code", { text: w })])));
  if (source.via != null) item.append(html("div", { className: "act-source-via" }, html("strong", { text: "via: " }), source.via));
  if (source.note != null) item.append(html("div", { className: "act-source-note" }, source.note));
  return item;
}

/** The catalogue table: one row per entry, its sources in a disclosure. */
export function renderCatalogue(tbody: HTMLTableSectionElement, catalogue: readonly ActuatorSpec[], units: EffortUnits): void {
  tbody.replaceChildren(
    ...catalogue.map((spec) => {
      const sources = html("details", { className: "act-source-details" }, html("summary", { text: `${(spec.sources ?? []).length} source${(spec.sources ?? []).length === 1 ? "" : "s"}` }), sourcesList(spec));
      const row = html(
        "tr",
        {},
        html("td", {}, html("strong", { text: spec.name }), html("br"), html("code", { className: "small", text: spec.id })),
        html("td", { text: KIND_LABEL[spec.kind] }),
        html("td", { className: "small", text: ratingsText(spec, units) }),
        html("td", { className: "num", text: spec.mass_kg == null ? "—" : `${fixed(spec.mass_kg * 1000, 0)} g` }),
        html("td", {}, sources),
      );
      row.dataset.actuator = spec.id;
      return row;
    }),
  );
}
