// SVG elements: `el` makes one (numbers rounded to 0.01), `comMarker` the
// centre-of-mass symbol every page draws.
const SVG_NS = "http://www.w3.org/2000/svg";

type Attrs = Record<string, string | number>;

export function el(tag: string, attrs: Attrs = {}, text?: string): SVGElement {
  const node = document.createElementNS(SVG_NS, tag);
  for (const [key, value] of Object.entries(attrs)) {
    node.setAttribute(key, typeof value === "number" ? String(Math.round(value * 100) / 100) : value);
  }
  if (text !== undefined) node.textContent = text;
  return node;
}

/** The centre-of-mass symbol: a circle with a cross, two quarters filled. */
export function comMarker(cx: number, cy: number, r = 7): SVGElement {
  const g = el("g", { class: "com-marker" });
  g.append(el("circle", { cx, cy, r, class: "com-disc" }));
  g.append(el("path", { d: `M${cx} ${cy} V${cy - r} A${r} ${r} 0 0 1 ${cx + r} ${cy} Z`, class: "com-quarter" }));
  g.append(el("path", { d: `M${cx} ${cy} V${cy + r} A${r} ${r} 0 0 1 ${cx - r} ${cy} Z`, class: "com-quarter" }));
  g.append(el("path", { d: `M${cx - r - 3} ${cy} H${cx + r + 3} M${cx} ${cy - r - 3} V${cy + r + 3}`, class: "com-cross" }));
  return g;
}
