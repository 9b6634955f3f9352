// The markers and curves of one plan's quantities (CoM, reference and implied
// ZMP, capture point) on the Gait page's plane and figure, and the
// Stability page's: the quantity's colour, the plan's dash.
import type { PlanRole } from "./form";
import { PLAN_DASH, type Quantity, QUANTITIES } from "./plan";
import { comMarker, el } from "../shared/svg";

/** A curve of one plan as an SVG path: its quantity's colour, the plan's dash. */
export function curvePath(d: string, q: Quantity, role: PlanRole, extra = ""): SVGElement {
  const style = QUANTITIES[q];
  return el("path", {
    d,
    class: `curve curve-${q} ${extra}`.trim(),
    stroke: style.color,
    "stroke-width": style.width,
    "stroke-dasharray": PLAN_DASH[role].join(" "),
    fill: "none",
  });
}

/**
 * The marker of a quantity at one instant: the CoM symbol, a diamond for the
 * reference ZMP, a dot for the implied ZMP, a ring for the capture point.
 * The comparison plan's markers are hollow and dashed.
 */
export function marker(q: Quantity, x: number, y: number, role: PlanRole): SVGElement {
  const color = QUANTITIES[q].color;
  const hollow = role === "compare";
  const paint = { stroke: color, fill: hollow ? "#fff" : color, "stroke-width": 1.5 };
  switch (q) {
    case "com":
      if (!hollow) return comMarker(x, y, 6.5);
      return el("circle", { cx: x, cy: y, r: 6.5, fill: "none", stroke: color, "stroke-width": 1.6, "stroke-dasharray": "3 2", class: "marker-com-ghost" });
    case "zmpRef":
      return el("path", { d: `M${x} ${y - 5.5}L${x + 5.5} ${y}L${x} ${y + 5.5}L${x - 5.5} ${y}Z`, ...paint, "fill-opacity": hollow ? 1 : 0.9 });
    case "zmp":
      return el("circle", { cx: x, cy: y, r: 3.2, ...paint });
    case "cp":
      return el("circle", { cx: x, cy: y, r: 5, stroke: color, fill: "none", "stroke-width": 2, "stroke-dasharray": hollow ? "2.5 2" : "" });
  }
}
