// The Parallelogram page's sizing table: one row per actuator of a
// `SizingResponse` (the gait's four: α, β, v_L, v_P; the turn's pad servo)
// with its verdict, its smallest margin, the tightest check (margin and
// worst instant), every check's cell as the Actuators page draws it
// (`checkCell`, its reason on hover), the peak effort, the reason in a
// sentence (a row under the actuator's) and the lightest passing catalogue
// entry. The Actuators page's
// table needs its joint pickers; this one only reads the response.
import { CHECKS, CHECK_LABEL, checkCell } from "../actuators/table";
import { badge } from "../shared/verdict";
import { html } from "../shared/dom";
import { fixed, marginText, sig4 } from "../shared/format";
import type { CheckOut, JointSizingOut, SizingResponse } from "../shared/schema";

/** The table's columns (the reason spans them all, in a row under its actuator). */
const COLUMNS = 13;

/** The tightest rated check of a group's reports: the smallest margin. */
export function tightestCheck(group: JointSizingOut): CheckOut | undefined {
  let best: CheckOut | undefined;
  for (const report of group.reports) {
    for (const check of report.checks) {
      if (check.margin == null) continue;
      if (best === undefined || check.margin < (best.margin ?? Infinity)) best = check;
    }
  }
  return best;
}

/** Display scale of an effort unit: N·m as N·mm, N as N. */
export function effortDisplay(unit: string): { factor: number; unit: string } {
  return unit === "N·m" ? { factor: 1000, unit: "N·mm" } : { factor: 1, unit };
}

/** The peak rating of a group's actuator (the envelope's largest effort, else what its peak check had available; wire units), if any. */
export function peakRating(group: JointSizingOut | undefined): number | undefined {
  const envelope = group?.actuator?.envelope ?? [];
  const peak = Math.max(0, ...envelope.map(([, effort = 0]) => effort));
  if (peak > 0) return peak;
  const available = group?.reports[0]?.checks.find((c) => c.check === "peak")?.available;
  return available != null && available > 0 ? available : undefined;
}

/** Fills `tbody` with one row per group of `response`; `labels` names each group by its first joint. */
export function renderSizing(tbody: HTMLTableSectionElement, response: SizingResponse, labels: Readonly<Record<string, string>>): void {
  const rows: HTMLTableRowElement[] = [];
  for (const group of response.joints) {
    const key = group.joints.join("+");
    const report = group.reports[0];
    const row = html("tr", { className: "pg-sizing-row" });
    row.dataset.joint = key;
    row.dataset.verdict = group.verdict;
    const name = html("td", { className: "pg-sizing-joint" }, html("strong", { text: labels[group.joints[0] ?? ""] ?? key }), html("code", { className: "small", text: ` ${key}` }));
    const actuator = html("td", { className: "small pg-device", text: group.actuator?.name ?? "none (recommendation only)" });
    if (group.actuator?.rating_supply_v != null) actuator.append(html("span", { className: "muted", text: ` · rated at ${fixed(group.actuator.rating_supply_v, 1)} V` }));
    const verdict = html("td", {}, badge(group.verdict));
    const margin = html("td", { className: "num" });
    if (report?.margin != null) {
      margin.dataset.margin = String(report.margin);
      margin.append(html("span", { className: report.verdict === "pass" ? "act-pass-text" : "act-fail-text", text: marginText(report.margin) }));
    } else margin.append(html("span", { className: "muted", text: "—" }));
    const tight = tightestCheck(group);
    const tightCell = html("td", { className: "pg-tightest small" });
    if (tight !== undefined) {
      tightCell.dataset.check = tight.check;
      tightCell.title = tight.reason;
      tightCell.append(
        html("span", { text: CHECK_LABEL[tight.check as (typeof CHECKS)[number]] ?? tight.check }),
        " ",
        html("strong", { className: tight.verdict === "pass" ? "act-pass-text" : "act-fail-text", text: marginText(tight.margin ?? 0) }),
        tight.worst_t_s == null ? "" : html("span", { className: "muted", text: ` at ${fixed(tight.worst_t_s, 2)} s` }),
      );
    } else tightCell.append(html("span", { className: "muted", text: "—" }));
    const checks = CHECKS.map((c) => (report === undefined ? html("td", { className: "num muted", text: "" }) : checkCell(report.checks.find((x) => x.check === c))));
    const effort = html("td", { className: "num" });
    if (report !== undefined) {
      const scale = effortDisplay(group.actuator_units[0] ?? "");
      effort.dataset.peak = String(report.peak_effort);
      effort.append(`${sig4(report.peak_effort * scale.factor)} ${scale.unit}`, html("span", { className: "act-when", text: ` at ${fixed(report.peak_effort_t_s, 2)} s` }));
    }
    const reason = html("td", { className: `pg-sizing-reason ${group.verdict === "fail" ? "act-fail-text" : "muted"}`, text: group.reason });
    reason.colSpan = COLUMNS;
    const reasonRow = html("tr", { className: "pg-reason-row" }, reason);
    reasonRow.dataset.joint = key;
    const rec = html("td", { className: "small" });
    const r = group.recommendation;
    if (r == null) rec.append(html("span", { className: "muted", text: "none in the catalogue passes" }));
    else {
      rec.dataset.recommendation = r.id;
      rec.append(html("span", { text: r.name, title: r.id }), html("span", { className: "muted", text: ` ${[r.margin == null ? "" : marginText(r.margin), r.mass_kg == null ? "" : `${fixed(r.mass_kg * 1000, 0)} g`].filter((s) => s !== "").join(" · ")}` }));
    }
    row.append(name, actuator, verdict, margin, tightCell, ...checks, effort, rec);
    rows.push(row, reasonRow);
  }
  tbody.replaceChildren(...rows);
}

/** The table's header cells (the same for the gait's and the turn's table). */
export function sizingHead(): HTMLTableRowElement {
  const heads: [string, string, boolean][] = [
    ["Actuator", "", false],
    ["Device", "The catalogue entry sized, and the supply voltage its rating is taken at", false],
    ["Verdict", "", false],
    ["Margin", "The smallest margin of its checks (available / demand × S); ×1 or more passes", true],
    ["Tightest check", "The check with the smallest margin, and when it is worst; its reason on hover", false],
    ["Peak", "S·max|effort| against the peak (stall) rating", true],
    ["RMS", "S·RMS effort against the continuous rating", true],
    ["Torque–speed", "S·|effort| at every sample against the envelope at that speed", true],
    ["Speed", "max|speed| against the no-load speed", true],
    ["Duty", "Linear actuators: the fraction of time moving against the duty-cycle limit", true],
    ["Holding", "Self-locking actuators: the load while still against the back-drive force", true],
    ["Peak effort", "max|effort| without the safety factor", true],
    ["Lightest passing (catalogue)", "", false],
  ];
  return html("tr", {}, ...heads.map(([text, title, num]) => html("th", { className: num ? "num" : "", text, title })));
}
