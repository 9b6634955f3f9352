// The Stability page's diverging colour scale for margins (signed distance
// to the support polygon's edge, m): reds outside (darker the farther out),
// amber inside but under the required margin, greens comfortably inside.
// Bins, not a gradient, so a trace splits into a few paths and the legend
// reads exactly; the bin edges are −50, −20, 0 mm, the required margin and
// 20 mm beyond it.
import { fixed } from "../shared/format";
import { el } from "../shared/svg";

export interface MarginBin {
  color: string;
  /** Lower edge (m); −∞ for the first bin. */
  lo: number;
  label: string;
}

export const OUTSIDE = "#dc2626";
export const UNDER = "#d97706";
export const COMFORTABLE = "#15803d";

/** The bins for a required margin `required` (m, ≥ 0). */
export function marginBins(required: number): MarginBin[] {
  const req = Math.max(required, 0);
  const bins: MarginBin[] = [
    { color: "#7f1d1d", lo: -Infinity, label: "more than 50 mm outside" },
    { color: "#b91c1c", lo: -0.05, label: "20–50 mm outside" },
    { color: "#f05252", lo: -0.02, label: "0–20 mm outside" },
  ];
  if (req > 0) bins.push({ color: "#f0a020", lo: 0, label: `inside, under the required ${fixed(req * 1000, 0)} mm` });
  bins.push({ color: "#4caf50", lo: req, label: `${fixed(req * 1000, 0)}–${fixed((req + 0.02) * 1000, 0)} mm inside` });
  bins.push({ color: "#166534", lo: req + 0.02, label: `more than ${fixed((req + 0.02) * 1000, 0)} mm inside` });
  return bins;
}

/** The bin index of margin `m`. */
export function binOf(bins: readonly MarginBin[], m: number): number {
  for (let i = bins.length - 1; i > 0; i--) if (m >= (bins[i]?.lo ?? Infinity)) return i;
  return 0;
}

export function marginColor(bins: readonly MarginBin[], m: number): string {
  return bins[binOf(bins, m)]?.color ?? "#6b7280";
}

/** The three-way class of a margin: outside, under the required margin, or comfortable. */
export function marginClass(m: number, required: number): "outside" | "under" | "ok" {
  if (m < 0) return "outside";
  return m < required ? "under" : "ok";
}

/** The legend: one cell per bin, the bin edges labelled in millimetres underneath. */
export function scaleLegend(bins: readonly MarginBin[]): SVGSVGElement {
  const cell = 46;
  const height = 12;
  const svg = el("svg", { viewBox: `0 0 ${bins.length * cell + 24} 28`, class: "margin-scale", role: "img", "aria-label": "Margin colour scale" }) as SVGSVGElement;
  bins.forEach((bin, i) => {
    const rect = el("rect", { x: 12 + i * cell, y: 2, width: cell, height, fill: bin.color });
    rect.append(el("title", {}, bin.label));
    svg.append(rect);
    if (i > 0) svg.append(el("text", { x: 12 + i * cell, y: height + 13, "text-anchor": "middle", class: "scale-tick" }, fixed(bin.lo * 1000, 0)));
  });
  svg.append(el("rect", { x: 12, y: 2, width: bins.length * cell, height, fill: "none", stroke: "#9aa1ac", "stroke-width": 0.6 }));
  return svg;
}
