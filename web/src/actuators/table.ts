// The Actuators page's table: one row per joint group with its drive and
// actuator pickers (`actuators/joints.ts`), the group's verdict, and per
// actuator (two for a parallel ankle) the smallest margin, every check's
// margin with its verdict colour and worst time (its reason on hover), the
// peak and RMS effort, the peak speed, power and energy; the lightest
// passing catalogue entry with a button to use it; under each row the
// group's reason in a sentence, and a details row with the drive's
// settings, the custom-actuator form, every check in full and where the
// actuator's numbers come from. Also the CSV export of the same table.
import { KIND_LABEL, ratingsText, shortName, shown, sourcesList } from "./catalogue";
import { CUSTOM, type GroupControl } from "./joints";
import { badge } from "../shared/verdict";
import { html } from "../shared/dom";
import { type EffortUnits, effortScale, fixed, marginText, sig4 } from "../shared/format";
import type { ActuatorReportOut, ActuatorSpec, CheckOut, JointSizingOut, SizingRequest, SizingResponse } from "../shared/schema";

/** The checks, in the table's column order. */
export const CHECKS = ["peak", "rms", "torque_speed", "speed", "duty_cycle", "holding"] as const;
export const CHECK_LABEL: Record<(typeof CHECKS)[number], string> = {
  peak: "peak",
  rms: "RMS (continuous)",
  torque_speed: "torque–speed envelope",
  speed: "speed",
  duty_cycle: "duty cycle",
  holding: "holding unpowered",
};
const COLUMNS = 14;

/** A sizing and the request it answers. */
export interface Sized {
  request: SizingRequest;
  response: SizingResponse;
}

export interface TableEvents {
  /** Use the recommended catalogue entry on a group. */
  use: (group: GroupControl, id: string) => void;
  /** Show a group's plots. */
  jump: (group: GroupControl) => void;
}

/** The group's result: the response's group with the same joints. */
export function resultOf(response: SizingResponse | undefined, joints: readonly string[]): JointSizingOut | undefined {
  return response?.joints.find((j) => j.joints.length === joints.length && j.joints.every((n, i) => n === joints[i]));
}

/** A check's cell: its margin coloured by its verdict, its worst time; its reason on hover (shared with the Parallelogram page). */
export function checkCell(check: CheckOut | undefined): HTMLTableCellElement {
  const cell = html("td", { className: "num act-check" });
  if (check === undefined) {
    cell.append(html("span", { className: "muted", text: "—" }));
    cell.title = "Not a check for this actuator.";
    return cell;
  }
  cell.dataset.check = check.check;
  cell.dataset.verdict = check.verdict;
  cell.title = check.reason;
  if (check.margin != null) cell.dataset.margin = String(check.margin);
  if (check.verdict === "not_rated") {
    cell.classList.add("act-not-rated");
    cell.append(html("span", { text: "n/r" }));
    return cell;
  }
  cell.classList.add(check.verdict === "pass" ? "act-pass" : "act-fail");
  cell.append(html("span", { className: "act-margin", text: check.margin == null ? "no load" : marginText(check.margin) }));
  if (check.worst_t_s != null) cell.append(html("span", { className: "act-when", text: `at ${fixed(check.worst_t_s, 3)} s` }));
  return cell;
}

/** The full checks of one report, as a small table. */
function checksTable(report: ActuatorReportOut, units: EffortUnits, caption: string): HTMLElement {
  const rows = report.checks.map((c) => {
    const { factor, unit } = effortScale(c.unit, units);
    const tr = html(
      "tr",
      {},
      html("td", { text: CHECK_LABEL[c.check as (typeof CHECKS)[number]] ?? c.check }),
      html("td", {}, badge(c.verdict === "not_rated" ? "n/r" : c.verdict)),
      html("td", { className: "num", text: `${sig4(c.demand * factor)} ${unit}` }),
      html("td", { className: "num", text: c.available == null ? "—" : `${sig4(c.available * factor)} ${unit}` }),
      html("td", { className: "num", text: c.margin == null ? "—" : marginText(c.margin) }),
      html("td", { className: "num", text: c.worst_t_s == null ? "—" : `${fixed(c.worst_t_s, 3)} s` }),
      html("td", { className: "small", text: c.reason }),
    );
    tr.dataset.check = c.check;
    return tr;
  });
  const head = html("tr", {}, ...["Check", "Verdict", "Demand (× S)", "Available", "Margin", "Worst at", "Reason"].map((t) => html("th", { text: t })));
  return html("table", { className: "act-checks" }, html("caption", { text: caption }), html("thead", {}, head), html("tbody", {}, ...rows));
}

/** A group's rows, kept while the group lives, so its pickers and inputs are never moved (and never lose focus). */
interface RowSet {
  first: HTMLTableRowElement;
  /** The second motor's row of a parallel ankle. */
  extra: HTMLTableRowElement[];
  pickers: HTMLTableCellElement;
  reason: HTMLTableRowElement;
  details: HTMLTableRowElement;
  detailsCell: HTMLTableCellElement;
  toggle: HTMLButtonElement;
}

export class JointTable {
  /** Keys of the groups whose details are open. */
  readonly open = new Set<string>();
  private readonly sets = new WeakMap<GroupControl, RowSet>();

  constructor(
    private readonly tbody: HTMLTableSectionElement,
    private readonly events: TableEvents,
  ) {}

  /** Draws every group: its pickers, and its result when `sized` has one. */
  render(groups: readonly GroupControl[], sized: Sized | undefined, catalogue: readonly ActuatorSpec[], units: EffortUnits): void {
    const rows: HTMLTableRowElement[] = [];
    for (const group of groups) rows.push(...this.groupRows(group, resultOf(sized?.response, group.joints), catalogue, units));
    // Only a change of rows moves them (a focused input in a row that stays keeps its focus).
    const same = rows.length === this.tbody.children.length && rows.every((row, i) => this.tbody.children[i] === row);
    if (!same) this.tbody.replaceChildren(...rows);
  }

  /** Opens a group's details (its drive settings or custom form were just asked for). */
  reveal(group: GroupControl): void {
    const set = this.sets.get(group);
    this.open.add(group.key);
    if (set === undefined) return;
    set.details.hidden = false;
    set.toggle.textContent = "details ▾";
    set.toggle.setAttribute("aria-expanded", "true");
  }

  private rowSet(group: GroupControl): RowSet {
    let set = this.sets.get(group);
    if (set !== undefined) return set;
    const toggle = html("button", { className: "link-button act-details-toggle" });
    toggle.type = "button";
    const details = html("tr", { className: "act-details-row" });
    const detailsCell = html("td", {}, group.settings);
    detailsCell.colSpan = COLUMNS;
    details.append(detailsCell);
    set = {
      first: html("tr", { className: "act-row" }),
      extra: [],
      pickers: html("td", { className: "act-pickers" }, group.driveSelect, group.actuatorSelect),
      reason: html("tr", { className: "act-reason-row" }),
      details,
      detailsCell,
      toggle,
    };
    set.first.append(set.pickers);
    const open = this.open.has(group.key);
    details.hidden = !open;
    toggle.textContent = open ? "details ▾" : "details ▸";
    toggle.setAttribute("aria-expanded", String(open));
    toggle.addEventListener("click", () => {
      const show = details.hidden;
      details.hidden = !show;
      if (show) this.open.add(group.key);
      else this.open.delete(group.key);
      toggle.textContent = show ? "details ▾" : "details ▸";
      toggle.setAttribute("aria-expanded", String(show));
    });
    this.sets.set(group, set);
    return set;
  }

  private groupRows(group: GroupControl, out: JointSizingOut | undefined, catalogue: readonly ActuatorSpec[], units: EffortUnits): HTMLTableRowElement[] {
    const set = this.rowSet(group);
    const reports: (ActuatorReportOut | undefined)[] = out === undefined || out.reports.length === 0 ? [undefined] : out.reports;
    const span = reports.length;
    const [effortUnit = "N·m", speedUnit = "rad/s"] = out?.actuator_units ?? [];

    const jump = html("button", { className: "link-button act-jump", text: "plots", title: "Show this joint's torque–speed plane and torque against time" });
    jump.type = "button";
    jump.addEventListener("click", () => this.events.jump(group));
    const names = html("div", { className: "act-joint-names" }, ...group.joints.map((n) => html("code", { text: n })));
    const jointCell = html("td", { className: "act-joint" }, names, html("div", { className: "act-row-links" }, set.toggle, jump));
    const verdict = out?.verdict ?? "";
    const verdictCell = html("td", { className: "act-verdict" }, out === undefined ? html("span", { className: "muted", text: "…" }) : badge(verdict));
    const rec = this.recommendation(group, out);
    for (const cell of [jointCell, set.pickers, verdictCell, rec]) cell.rowSpan = span;

    while (set.extra.length < span - 1) set.extra.push(html("tr", { className: "act-row" }));
    set.extra.length = span - 1;
    const rows = [set.first, ...set.extra];
    reports.forEach((report, r) => {
      const row = rows[r] as HTMLTableRowElement;
      row.dataset.joint = group.key;
      row.dataset.joints = group.joints.join(" ");
      row.dataset.verdict = verdict;
      row.dataset.motor = String(r);
      const cells: HTMLTableCellElement[] = [];
      const margin = html("td", { className: "num act-margin-cell" });
      if (span > 1) margin.append(html("span", { className: "act-motor", text: `motor ${r + 1}` }));
      if (report === undefined) {
        margin.append(html("span", { className: "muted", text: out === undefined ? "…" : "—" }));
      } else {
        if (report.margin != null) margin.dataset.margin = String(report.margin);
        margin.dataset.verdict = report.verdict;
        margin.append(html("span", { className: report.verdict === "pass" ? "act-pass-text" : "act-fail-text", text: report.margin == null ? "—" : marginText(report.margin) }));
      }
      cells.push(margin);
      for (const name of CHECKS) cells.push(report === undefined ? html("td", { className: "num muted", text: "" }) : checkCell(report.checks.find((c) => c.check === name)));
      const effort = html("td", { className: "num act-effort" });
      const speed = html("td", { className: "num act-speed" });
      const power = html("td", { className: "num act-power" });
      if (report !== undefined) {
        const e = effortScale(effortUnit, units);
        const s = effortScale(speedUnit, units);
        effort.dataset.peak = String(report.peak_effort);
        effort.dataset.unit = e.unit;
        effort.append(html("span", { className: "act-peak-effort", text: sig4(report.peak_effort * e.factor) }), " · ", html("span", { className: "act-rms-effort", text: sig4(report.rms_effort * e.factor) }), ` ${e.unit}`);
        effort.title = `peak |effort| at ${fixed(report.peak_effort_t_s, 3)} s (no safety factor); RMS over the motion`;
        speed.dataset.peak = String(report.peak_speed);
        speed.append(html("span", { className: "act-peak-speed", text: sig4(report.peak_speed * s.factor) }), ` ${s.unit}`);
        power.append(`${sig4(report.peak_power_w)} W · ${sig4(report.energy_j)} J`);
        power.title = `peak |mechanical power|; energy ${report.energy_includes_losses ? "with copper losses" : "(positive mechanical work; no motor constants, so no copper losses)"}; moving ${fixed(report.duty_cycle * 100, 0)} % of the time${report.holding_power_w == null ? "" : `; holding ${sig4(report.holding_power_w)} W`}`;
      }
      cells.push(effort, speed, power);
      if (r === 0) {
        // Every cell but the pickers is new; the pickers' cell stays where it is.
        for (const child of [...row.children]) if (child !== set.pickers) child.remove();
        if (set.pickers.parentElement !== row) row.append(set.pickers);
        row.insertBefore(jointCell, set.pickers);
        set.pickers.after(verdictCell, ...cells, rec);
      } else {
        row.replaceChildren(...cells);
      }
    });

    set.reason.dataset.joint = group.key;
    const text = out === undefined ? "Not sized yet." : out.reason + (out.drive_limit_samples > 0 ? ` The drive's own parts are out of range on ${out.drive_limit_samples} samples (screw or rod travel, spring force).` : "");
    const reasonCell = html("td", { className: `act-reason ${verdict === "fail" ? "act-fail-text" : "muted"}`, text });
    reasonCell.colSpan = COLUMNS;
    set.reason.replaceChildren(reasonCell);

    set.details.dataset.joint = group.key;
    for (const child of [...set.detailsCell.children]) if (child !== group.settings) child.remove();
    if (group.settings.parentElement !== set.detailsCell) set.detailsCell.prepend(group.settings);
    set.detailsCell.append(...this.details(group, out, catalogue, units));
    return [...rows, set.reason, set.details];
  }

  private recommendation(group: GroupControl, out: JointSizingOut | undefined): HTMLTableCellElement {
    const cell = html("td", { className: "act-rec" });
    const rec = out?.recommendation;
    if (out === undefined) return cell;
    if (rec == null) {
      cell.append(html("span", { className: "muted small", text: "none in the catalogue passes" }));
      return cell;
    }
    cell.dataset.recommendation = rec.id;
    cell.append(html("span", { className: "act-rec-name", text: shortName(rec.name), title: `${rec.name} (${rec.id})` }));
    const facts = [rec.margin == null ? "" : marginText(rec.margin), rec.mass_kg == null ? "mass unknown" : `${fixed(rec.mass_kg * 1000, 0)} g`].filter((s) => s !== "");
    cell.append(html("span", { className: "act-rec-facts small muted", text: ` ${facts.join(" · ")}` }));
    if (group.choice !== rec.id) {
      const use = html("button", { className: "act-use", text: "use", title: `Size this joint with ${rec.name}` });
      use.type = "button";
      use.addEventListener("click", () => this.events.use(group, rec.id));
      cell.append(" ", use);
    }
    return cell;
  }

  /** The details after the group's settings: every check, the actuator's ratings and sources, the envelope used. */
  private details(group: GroupControl, out: JointSizingOut | undefined, catalogue: readonly ActuatorSpec[], units: EffortUnits): HTMLElement[] {
    const parts: HTMLElement[] = [];
    if (out !== undefined) {
      out.reports.forEach((report, r) => {
        const caption = out.reports.length > 1 ? `Motor ${r + 1} of the ${out.drive.replace("_", " ")}: every check` : "Every check";
        parts.push(checksTable(report, units, caption));
      });
    }
    const spec = catalogue.find((a) => a.id === group.choice);
    if (spec !== undefined) {
      parts.push(
        html(
          "div",
          { className: "act-spec" },
          html("h4", {}, `${spec.name} `, html("span", { className: "muted small", text: `(${KIND_LABEL[spec.kind]}, ${spec.id})` })),
          html("p", { className: "small", text: ratingsText(spec, units) }),
          html("p", { className: "small muted", text: "Where these numbers come from:" }),
          sourcesList(spec),
        ),
      );
    } else if (group.choice === CUSTOM) {
      parts.push(html("p", { className: "small muted", text: "A custom actuator: the numbers are yours, no source." }));
    } else if (out?.recommendation != null) {
      const rec = catalogue.find((a) => a.id === out.recommendation?.id);
      if (rec !== undefined) parts.push(html("div", { className: "act-spec" }, html("h4", { text: `Recommended: ${rec.name}` }), html("p", { className: "small", text: ratingsText(rec, units) }), sourcesList(rec)));
    }
    if (out?.actuator != null && out.actuator.envelope.length > 0) {
      const [effortUnit = "N·m", speedUnit = "rad/s"] = out.actuator_units;
      const corners = out.actuator.envelope.map(([w = 0, e = 0]) => `(${shown(w, speedUnit, units)}, ${shown(e, effortUnit, units)})`).join(" → ");
      parts.push(html("p", { className: "small muted act-envelope", text: `Envelope used (speed, effort): ${corners}${out.actuator.continuous_torque_nm == null ? "; no continuous rating" : `; continuous ${shown(out.actuator.continuous_torque_nm, effortUnit, units)}`}.` }));
    }
    return parts;
  }
}

const csvField = (value: unknown): string => {
  if (value === null || value === undefined) return "";
  const text = String(value);
  return /[",\n]/.test(text) ? `"${text.replaceAll('"', '""')}"` : text;
};

/** The table as CSV, one line per actuator (two for a parallel ankle), in the wire's SI units. */
export function tableCsv(sized: Sized): string {
  const head = [
    "joints",
    "drive",
    "actuator_id",
    "actuator_name",
    "motor",
    "group_verdict",
    "verdict",
    "margin",
    ...CHECKS.flatMap((c) => [`${c}_verdict`, `${c}_demand`, `${c}_available`, `${c}_margin`, `${c}_worst_t_s`, `${c}_unit`]),
    "peak_effort",
    "peak_effort_t_s",
    "rms_effort",
    "effort_unit",
    "peak_speed",
    "speed_unit",
    "peak_power_w",
    "energy_j",
    "duty_cycle",
    "holding_power_w",
    "recommendation_id",
    "recommendation_margin",
    "safety_factor",
    "reason",
  ];
  const lines = [head.join(",")];
  for (const group of sized.response.joints) {
    const reports: (ActuatorReportOut | undefined)[] = group.reports.length === 0 ? [undefined] : group.reports;
    reports.forEach((report, r) => {
      const checks = CHECKS.flatMap((name): (string | number | null | undefined)[] => {
        const c = report?.checks.find((x) => x.check === name);
        return c === undefined ? ["", "", "", "", "", ""] : [c.verdict, c.demand, c.available, c.margin, c.worst_t_s, c.unit];
      });
      const row = [
        group.joints.join(" "),
        group.drive,
        group.actuator?.id,
        group.actuator?.name,
        report === undefined ? "" : r + 1,
        group.verdict,
        report?.verdict,
        report?.margin,
        ...checks,
        report?.peak_effort,
        report?.peak_effort_t_s,
        report?.rms_effort,
        group.actuator_units[0],
        report?.peak_speed,
        group.actuator_units[1],
        report?.peak_power_w,
        report?.energy_j,
        report?.duty_cycle,
        report?.holding_power_w,
        group.recommendation?.id,
        group.recommendation?.margin,
        sized.response.safety_factor,
        group.reason,
      ];
      lines.push(row.map(csvField).join(","));
    });
  }
  return `${lines.join("\n")}\n`;
}
