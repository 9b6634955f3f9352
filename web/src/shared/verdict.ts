// The verdict badge every page shows: a coloured "pass", "fail" or neutral
// word (`not_sized` reads "not sized"; any other verdict is shown as is).
import { html } from "./dom";

/** A verdict as a coloured badge: green for "pass", red for "fail", grey otherwise. */
export function badge(verdict: string): HTMLElement {
  const cls = verdict === "pass" ? "badge-pass" : verdict === "fail" ? "badge-fail" : "badge-none";
  return html("span", { className: `badge ${cls}`, text: verdict === "not_sized" ? "not sized" : verdict });
}
