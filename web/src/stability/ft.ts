// The Stability page's F/T section: a CSV of six-axis force/torque readings
// of both feet (dropped, chosen, or the example generated here), sent with
// the set-up as the query parameters of `POST /v1/stability/ft-zmp/csv`
// (`ft_zmp_csv` in the worker); each foot's centre of pressure, the combined
// ZMP, the normal forces and, with μ, the friction-cone utilisation come
// back from the core and are drawn: a top view of both soles with the paths,
// and plots against time. The soles are drawn as rectangles of the size
// given here (the CSV carries no outline).
import type { CoreClient } from "../core";
import { LatestRequest, type Run } from "../shared/latest";
import { byId, html } from "../shared/dom";
import { type ErrorBox, problemOf } from "../shared/errors";
import { type InputUnit, fixed, mm } from "../shared/format";
import { numberField, readNumber, shownDefault } from "../shared/fields";
import { SPEC_DEFAULTS } from "../spec-defaults";
import { SIDE_COLOR, soleAt } from "../gait/plan";
import { fitPlane } from "../gait/plane";
import { type Frame, clippedScene, drawGrid, niceStep, polygonPath, polyline } from "../shared/svg-frame";
import { el } from "../shared/svg";
import type { FieldError, FtCsvQuery, FtZmpResponse, SideName } from "../shared/schema";
import { SeriesPlot } from "../shared/series-plot";

const SOURCE = "stability-ft";
const ZMP_COLOR = "#111827";

interface FieldSpec {
  key: keyof FtCsvQuery;
  label: string;
  unit: InputUnit;
  step: number;
  value: string;
  placeholder?: string;
  title: string;
}

/** The core's defaults of the query parameters. */
const QUERY = SPEC_DEFAULTS.ft_zmp_csv;

/** The set-up: the query parameters, in display units. */
const SETUP: readonly FieldSpec[] = [
  { key: "sensor_height_m", label: "Sensor height", unit: "mm", step: 1, value: "40", placeholder: shownDefault(QUERY.sensor_height_m, "mm"), title: "Both sensors' height above their sole (sensor axes parallel to the sole)." },
  { key: "threshold_n", label: "Contact threshold", unit: "newton", step: 1, value: "", placeholder: shownDefault(QUERY.threshold_n, "newton"), title: "Least normal force of a loaded foot; below it the foot has no CoP." },
  { key: "left_x_m", label: "Left sole x", unit: "mm", step: 5, value: "0", placeholder: shownDefault(QUERY.left_x_m, "mm"), title: "Left sole origin in the world (when the CSV has no left_x_m column)." },
  { key: "left_y_m", label: "Left sole y", unit: "mm", step: 5, value: "100", placeholder: shownDefault(QUERY.left_y_m, "mm"), title: "Left sole origin in the world." },
  { key: "right_x_m", label: "Right sole x", unit: "mm", step: 5, value: "0", placeholder: shownDefault(QUERY.right_x_m, "mm"), title: "Right sole origin in the world." },
  { key: "right_y_m", label: "Right sole y", unit: "mm", step: 5, value: "-100", placeholder: shownDefault(QUERY.right_y_m, "mm"), title: "Right sole origin in the world." },
  { key: "left_yaw_rad", label: "Left sole yaw", unit: "deg", step: 1, value: "0", placeholder: shownDefault(QUERY.left_yaw_rad, "deg"), title: "Left sole heading about z." },
  { key: "right_yaw_rad", label: "Right sole yaw", unit: "deg", step: 1, value: "0", placeholder: shownDefault(QUERY.right_yaw_rad, "deg"), title: "Right sole heading about z." },
  { key: "mu", label: "Friction μ", unit: "plain", step: 0.05, value: "0.8", placeholder: "none", title: "Friction coefficient for the friction-cone check; empty: no check. Virgala et al. 2022 uses 0.8 (rubber on dry concrete)." },
  { key: "dt_s", label: "Sample period", unit: "ms", step: 1, value: "", placeholder: shownDefault(QUERY.dt_s, "ms"), title: "Only for a CSV without a t_s column." },
];

/** The drawn sole: a rectangle in the sole frame (mm), the CSV having no outline. */
const SOLE: readonly { id: string; label: string; value: string; title: string }[] = [
  { id: "ft-sole-length", label: "Sole length", value: "240", title: "Length of the rectangle drawn for each sole (the drawing only)." },
  { id: "ft-sole-width", label: "Sole width", value: "120", title: "Width of the rectangle drawn for each sole (the drawing only)." },
  { id: "ft-sole-offset", label: "Centre ahead of origin", value: "30", title: "How far the rectangle's centre lies ahead of the sole origin (the drawing only)." },
];

const smooth = (u: number): number => {
  const s = Math.max(0, Math.min(1, u));
  return s * s * (3 - 2 * s);
};

/**
 * The example: 2 s at 200 Hz of a robot weighing 300 N. The left foot carries
 * it all while its CoP rolls from heel (−60 mm) to toe (+110 mm) with a
 * push-off shear; then the weight shifts to the right foot, whose CoP moves
 * from its heel toward the middle, until the left foot is unloaded. Forces
 * and moments are in sensor axes at `height` (m) above the sole, so the core
 * finds these CoPs again: m_x = p_y f_z + f_y h, m_y = −p_x f_z − f_x h.
 */
export function exampleCsv(height: number): string {
  const weight = 300;
  const dt = 0.005;
  const rows = ["t_s,left_fx_n,left_fy_n,left_fz_n,left_mx_nm,left_my_nm,left_mz_nm,right_fx_n,right_fy_n,right_fz_n,right_mx_nm,right_my_nm,right_mz_nm"];
  const wrench = (fz: number, px: number, py: number, fx: number, fy: number): number[] => (fz <= 0 ? [0, 0, 0, 0, 0, 0] : [fx, fy, fz, py * fz + fy * height, -px * fz - fx * height, 0.002 * fz * Math.sin(7 * px)]);
  for (let i = 0; i <= 400; i++) {
    const t = i * dt;
    const roll = smooth(t / 1.2);
    const shift = smooth((t - 1.2) / 0.8);
    const ripple = 1 + 0.02 * Math.sin(2 * Math.PI * 9 * t);
    const fzL = weight * (1 - shift) * ripple;
    const fzR = weight * shift * ripple;
    const left = wrench(
      i === 400 ? 0 : fzL,
      -0.06 + 0.17 * roll + 0.01 * shift,
      0.012 - 0.02 * roll + 0.008 * Math.sin(Math.PI * roll),
      fzL * (0.04 + 0.2 * smooth((t - 0.8) / 0.5)),
      -0.03 * fzL,
    );
    const right = wrench(fzR, -0.04 + 0.07 * shift, -0.01 + 0.012 * shift, 0.05 * fzR, 0.02 * fzR);
    rows.push([t, ...left, ...right].map((v) => (Math.abs(v) < 1e-12 ? "0" : Number(v.toPrecision(8)).toString())).join(","));
  }
  return `${rows.join("\n")}\n`;
}

/** A per-sample list of optional points as x and y columns (NaN where null). */
function columns(points: readonly (readonly number[] | null)[]): [Float64Array, Float64Array] {
  const xs = new Float64Array(points.length).fill(Number.NaN);
  const ys = new Float64Array(points.length).fill(Number.NaN);
  points.forEach((p, i) => {
    if (p == null) return;
    xs[i] = p[0] ?? Number.NaN;
    ys[i] = p[1] ?? Number.NaN;
  });
  return [xs, ys];
}

/** Polyline through the finite points, broken where a point is missing. */
function brokenPath(frame: Frame, xs: Float64Array, ys: Float64Array): string {
  const parts: string[] = [];
  let start = -1;
  for (let i = 0; i <= xs.length; i++) {
    const ok = i < xs.length && Number.isFinite(xs[i] ?? Number.NaN) && Number.isFinite(ys[i] ?? Number.NaN);
    if (ok && start < 0) start = i;
    if (!ok && start >= 0) {
      parts.push(polyline(frame, xs.subarray(start, i), ys.subarray(start, i)));
      start = -1;
    }
  }
  return parts.join("");
}

const mmValues = (column: Float64Array): (number | null)[] => Array.from(column, (v) => (Number.isFinite(v) ? v * 1000 : null));

export class FtSection {
  private readonly inputs = new Map<keyof FtCsvQuery, { spec: FieldSpec; input: HTMLInputElement }>();
  private readonly sole = new Map<string, HTMLInputElement>();
  private readonly svg = byId("ft-top") as unknown as SVGSVGElement;
  private readonly section = byId<HTMLElement>("stab-ft");
  private readonly plots: SeriesPlot[];
  private csv: { text: string; name: string } | undefined;
  private result: FtZmpResponse | undefined;
  private frame: Frame | undefined;
  private instantLayer: SVGElement | undefined;
  private runs = 0;
  private readonly scheduler = new LatestRequest((run) => this.run(run));
  private hover: number | null = null;
  /** Screen coordinates of the drawn paths' samples, for picking the sample under the pointer. */
  private screen: { x: Float64Array; y: Float64Array }[] = [];

  constructor(
    private readonly core: CoreClient,
    private readonly errors: ErrorBox,
  ) {
    const grid = byId("ft-setup-fields");
    for (const spec of SETUP) {
      const { field, input } = numberField(spec, `/${spec.key}`);
      input.value = spec.value;
      input.dataset.query = spec.key;
      input.addEventListener("input", () => this.changed());
      this.inputs.set(spec.key, { spec, input });
      grid.append(field);
    }
    const soleGrid = byId("ft-sole-fields");
    for (const spec of SOLE) {
      const { field, input } = numberField({ label: spec.label, unit: "mm", step: 5, title: spec.title }, "");
      input.id = spec.id;
      input.value = spec.value;
      input.addEventListener("input", () => this.draw());
      this.sole.set(spec.id, input);
      soleGrid.append(field);
    }
    const file = byId<HTMLInputElement>("ft-file");
    file.addEventListener("change", () => {
      const chosen = file.files?.[0];
      if (chosen !== undefined) void this.readFile(chosen);
    });
    const drop = byId("ft-drop");
    drop.addEventListener("dragover", (event) => {
      event.preventDefault();
      drop.classList.add("drag-over");
    });
    drop.addEventListener("dragleave", () => drop.classList.remove("drag-over"));
    drop.addEventListener("drop", (event) => {
      event.preventDefault();
      drop.classList.remove("drag-over");
      const dropped = event.dataTransfer?.files[0];
      if (dropped !== undefined) void this.readFile(dropped);
    });
    byId("ft-example").addEventListener("click", () => {
      const height = this.number("sensor_height_m") ?? 0;
      this.csv = { text: exampleCsv(height), name: `the example (generated in the page for a sensor height of ${fixed(height * 1000, 0)} mm)` };
      this.scheduler.now();
    });
    this.svg.addEventListener("mouseleave", () => this.setHover(null));
    this.svg.addEventListener("mousemove", (event) => this.pick(event));
    const plots = byId("ft-plots");
    const events = { hover: (k: number | null) => this.setHover(k), pick: (k: number) => this.setHover(k) };
    this.plots = [
      new SeriesPlot(plots, "ft-cop-x", "CoP and ZMP — x(t)", "world x of each loaded foot's CoP and of the combined ZMP", events, "gaitlab-stab-ft", 180),
      new SeriesPlot(plots, "ft-cop-y", "CoP and ZMP — y(t)", "world y", events, "gaitlab-stab-ft", 180),
      new SeriesPlot(plots, "ft-force", "Normal forces", "along each sole's normal; below the threshold the foot is unloaded", events, "gaitlab-stab-ft", 180),
      new SeriesPlot(plots, "ft-friction", "Friction utilisation", "|f_t| / (μ f_n); at 1 the foot slips", events, "gaitlab-stab-ft", 180),
    ];
    this.drawEmpty();
  }

  private number(key: keyof FtCsvQuery): number | undefined {
    const entry = this.inputs.get(key);
    if (entry === undefined) return undefined;
    return readNumber(entry.input, entry.spec.unit, []);
  }

  private async readFile(file: File): Promise<void> {
    try {
      this.csv = { text: await file.text(), name: file.name };
      this.scheduler.now();
    } catch (error) {
      this.errors.show(problemOf(error), SOURCE);
    }
  }

  private changed(): void {
    if (this.csv === undefined) return;
    this.scheduler.soon();
  }

  private locate(pointer: string): HTMLElement | null {
    const key = pointer.replace(/^\//, "") as keyof FtCsvQuery;
    return this.inputs.get(key)?.input ?? null;
  }

  private async run(run: Run): Promise<void> {
    const csv = this.csv;
    if (csv === undefined) return;
    const problems: FieldError[] = [];
    const query: Record<string, number> = {};
    for (const [key, { spec, input }] of this.inputs) {
      input.removeAttribute("aria-invalid");
      input.closest(".field")?.classList.remove("invalid");
      const value = readNumber(input, spec.unit, problems);
      if (value !== undefined) query[key] = value;
    }
    if (problems.length > 0) {
      for (const p of problems) this.locate(p.pointer)?.closest(".field")?.classList.add("invalid");
      this.errors.show({ title: "An input is not a number", detail: "A set-up field could not be read as a number; the CSV was not sent.", errors: problems }, SOURCE, (p) => this.locate(p));
      return;
    }
    this.status(`Reading ${csv.name}…`, "busy");
    const t0 = performance.now();
    try {
      const result = await this.core.call("ft_zmp_csv", { csv: csv.text, query: query as FtCsvQuery });
      if (run.stale()) return;
      this.result = result;
      this.runs += 1;
      this.section.dataset.runs = String(this.runs);
      this.section.dataset.state = "ready";
      this.errors.clear(SOURCE);
      this.hover = null;
      this.draw();
      this.status(`${csv.name}: ${result.samples.toLocaleString("en")} samples, computed in ${fixed(performance.now() - t0, 0)} ms.`, "ready");
    } catch (error) {
      if (run.stale()) return;
      const problem = problemOf(error);
      this.errors.show({ ...problem, detail: `${csv.name}: ${problem.detail}` }, SOURCE, (p) => this.locate(p));
      for (const e of problem.errors ?? []) this.locate(e.pointer)?.closest(".field")?.classList.add("invalid");
      this.result = undefined;
      this.section.dataset.state = "failed";
      this.drawEmpty(`none: ${csv.name} was rejected (see the problem above)`);
      this.status(`${csv.name} was rejected: see the problem above.`, "failed");
    }
  }

  private status(text: string, state: "ready" | "busy" | "failed"): void {
    const node = byId("ft-status");
    node.textContent = text;
    node.dataset.state = state;
  }

  /** The soles' outline (m, sole frame): the rectangle of the inputs. */
  private outline(): number[][] {
    const value = (id: string, fallback: number): number => {
      const input = this.sole.get(id);
      const v = input === undefined ? undefined : readNumber(input, "mm", []);
      return v ?? fallback;
    };
    const length = Math.max(value("ft-sole-length", 0.24), 0.01);
    const width = Math.max(value("ft-sole-width", 0.12), 0.01);
    const offset = value("ft-sole-offset", 0.03);
    return [
      [offset - length / 2, -width / 2],
      [offset + length / 2, -width / 2],
      [offset + length / 2, width / 2],
      [offset - length / 2, width / 2],
    ];
  }

  private solePose(side: SideName): [number, number, number] {
    const prefix = side === "left" ? "left" : "right";
    return [this.number(`${prefix}_x_m`) ?? 0, this.number(`${prefix}_y_m`) ?? 0, this.number(`${prefix}_yaw_rad`) ?? 0];
  }

  private drawEmpty(why = "none yet: drop a CSV, choose a file, or load the example"): void {
    this.result = undefined;
    for (const plot of this.plots) plot.clear();
    byId("ft-readouts").replaceChildren(html("div", { className: "readout readout-wide" }, html("span", { className: "readout-label", text: "Readings" }), html("output", { className: "muted", text: why })));
    this.draw();
  }

  private draw(): void {
    const r = this.result;
    const outline = this.outline();
    const soles = (["left", "right"] as const).map((side) => {
      const [x, y, yaw] = this.solePose(side);
      return { side, world: soleAt(outline, x, y, yaw) };
    });
    // The ZMP first, under the CoPs it coincides with while one foot carries the robot.
    const paths = r === undefined ? [] : [{ key: "zmp", color: ZMP_COLOR, points: columns(r.zmp_m) }, { key: "left", color: SIDE_COLOR.left, points: columns(r.left_cop_m) }, { key: "right", color: SIDE_COLOR.right, points: columns(r.right_cop_m) }];
    let hMin = Infinity;
    let hMax = -Infinity;
    let vMin = Infinity;
    let vMax = -Infinity;
    const grow = (x: number, y: number): void => {
      if (!Number.isFinite(x) || !Number.isFinite(y)) return;
      hMin = Math.min(hMin, x);
      hMax = Math.max(hMax, x);
      vMin = Math.min(vMin, y);
      vMax = Math.max(vMax, y);
    };
    for (const s of soles) for (const [x, y] of s.world) grow(x, y);
    for (const p of paths) p.points[0].forEach((x, i) => grow(x, p.points[1][i] ?? Number.NaN));
    this.svg.replaceChildren();
    const frame = fitPlane({ hMin, hMax, vMin, vMax }, 560, { left: 54, right: 14, top: 12, bottom: 40 }, 300, 520);
    this.frame = frame;
    this.svg.setAttribute("viewBox", `0 0 560 ${frame.height.toFixed(0)}`);
    drawGrid(this.svg, frame, { h: "x [mm] (forward →)", v: "y [mm] (left ↑)" }, niceStep(Math.max(frame.spanH, frame.spanV), 8));
    const scene = clippedScene(this.svg, frame, "ft-top-clip");
    const pt = ([x = 0, y = 0]: readonly number[]): readonly [number, number] => [frame.sx(x), frame.sy(y)];
    for (const s of soles) {
      scene.append(el("path", { d: polygonPath(s.world.map(pt)), class: `footprint footprint-${s.side} ft-sole`, stroke: SIDE_COLOR[s.side] }));
      const [x, y] = this.solePose(s.side);
      scene.append(el("path", { d: `M${frame.sx(x) - 5} ${frame.sy(y)}H${frame.sx(x) + 5}M${frame.sx(x)} ${frame.sy(y) - 5}V${frame.sy(y) + 5}`, class: "sole-origin", stroke: SIDE_COLOR[s.side] }));
    }
    let drawn = 0;
    for (const p of paths) {
      const d = brokenPath(frame, p.points[0], p.points[1]);
      if (d === "") continue;
      const path = el("path", { d, fill: "none", stroke: p.color, "stroke-width": p.key === "zmp" ? 5 : 2, opacity: p.key === "zmp" ? 0.25 : 1, class: `cop-path cop-${p.key}` });
      path.dataset.path = p.key;
      scene.append(path);
      drawn += 1;
      // Where the path starts and ends.
      const first = p.points[0].findIndex((v) => Number.isFinite(v));
      let last = -1;
      for (let i = p.points[0].length - 1; i >= 0; i--) {
        if (Number.isFinite(p.points[0][i] ?? Number.NaN)) {
          last = i;
          break;
        }
      }
      if (first >= 0) scene.append(el("circle", { cx: frame.sx(p.points[0][first] ?? 0), cy: frame.sy(p.points[1][first] ?? 0), r: 3, fill: "#fff", stroke: p.color, "stroke-width": 1.5 }));
      if (last >= 0) scene.append(el("path", { d: `M${frame.sx(p.points[0][last] ?? 0) - 3.5} ${frame.sy(p.points[1][last] ?? 0) - 3.5}l7 7m0 -7l-7 7`, stroke: p.color, "stroke-width": 1.8 }));
    }
    this.svg.dataset.paths = String(drawn);
    this.screen = paths.map((p) => ({ x: p.points[0].map((x) => frame.sx(x)), y: p.points[1].map((y) => frame.sy(y)) }));
    this.instantLayer = el("g", { class: "instant" });
    scene.append(this.instantLayer);
    if (r !== undefined) {
      this.renderPlots(r);
      this.renderReadouts(r);
      this.showInstant();
    }
  }

  private renderPlots(r: FtZmpResponse): void {
    const [lx, ly] = columns(r.left_cop_m);
    const [rx, ry] = columns(r.right_cop_m);
    const [zx, zy] = columns(r.zmp_m);
    const t = r.t_s;
    const loadBands = r.loaded.flatMap((l, i) => (l === "none" ? [{ t0: t[i] ?? 0, t1: t[i + 1] ?? t[i] ?? 0, fill: "rgba(100, 116, 139, 0.15)" }] : []));
    const [px, py, pf, pu] = this.plots;
    px?.set(t, [{ label: "left CoP", color: SIDE_COLOR.left, values: mmValues(lx) }, { label: "right CoP", color: SIDE_COLOR.right, values: mmValues(rx) }, { label: "ZMP", color: ZMP_COLOR, dash: [5, 3], width: 1.4, values: mmValues(zx) }], "x [mm]", 1, { bands: loadBands });
    py?.set(t, [{ label: "left CoP", color: SIDE_COLOR.left, values: mmValues(ly) }, { label: "right CoP", color: SIDE_COLOR.right, values: mmValues(ry) }, { label: "ZMP", color: ZMP_COLOR, dash: [5, 3], width: 1.4, values: mmValues(zy) }], "y [mm]", 1, { bands: loadBands });
    const threshold = this.number("threshold_n") ?? 1;
    pf?.set(t, [{ label: "left f_n", color: SIDE_COLOR.left, values: r.left_normal_force_n }, { label: "right f_n", color: SIDE_COLOR.right, values: r.right_normal_force_n }], "force [N]", 1, { hLines: [{ value: threshold, color: "#6b7280", dash: [2, 3] }], include: [0] });
    const friction = r.friction ?? [];
    const [fl, fr] = friction;
    if (fl === undefined || fr === undefined) pu?.clear();
    else
      pu?.set(t, [{ label: "left", color: SIDE_COLOR.left, values: fl.utilisation }, { label: "right", color: SIDE_COLOR.right, values: fr.utilisation }], "utilisation", 3, {
        hLines: [{ value: 1, color: "#c62828" }],
        zones: [{ from: 1, to: 1e6, fill: "rgba(220, 38, 38, 0.07)" }],
        include: [0, 1],
      });
  }

  private renderReadouts(r: FtZmpResponse): void {
    const t = r.t_s;
    const duration = (t[t.length - 1] ?? 0) - (t[0] ?? 0);
    const dt = t.length > 1 ? (t[1] ?? 0) - (t[0] ?? 0) : 0;
    const count = (which: string): number => r.loaded.filter((l) => l === which).length;
    const peak = (values: readonly number[]): number => values.reduce((m, v) => Math.max(m, v), 0);
    const readout = (label: string, value: string, sub: string, cls = ""): HTMLElement =>
      html("div", { className: `readout ${cls}`.trim() }, html("span", { className: "readout-label", text: label }), html("output", { text: value }), html("span", { className: "readout-sub", text: sub }));
    const friction = r.friction ?? [];
    const frictionText = friction.length === 0 ? ["—", "no μ: no friction check"] : [
      friction.map((f, i) => `${i === 0 ? "L" : "R"} ${f.worst_margin_n == null ? "—" : `${fixed(f.worst_margin_n, 1)} N`}`).join(" · "),
      `worst margin μ f_n − |f_t|; slipping samples: ${friction.map((f) => f.samples_slipping).join(" / ")}`,
    ];
    const slipping = friction.some((f) => f.samples_slipping > 0);
    byId("ft-readouts").replaceChildren(
      readout("Readings", `${r.samples.toLocaleString("en")} samples · ${fixed(duration, 3)} s`, `dt ${fixed(dt * 1000, 2)} ms`),
      readout("Feet loaded", `both ${count("both")} · L ${count("left")} · R ${count("right")}`, `${count("none")} samples with no foot loaded (no ZMP)`),
      readout("Peak normal force", `L ${fixed(peak(r.left_normal_force_n), 1)} N · R ${fixed(peak(r.right_normal_force_n), 1)} N`, "along each sole's normal"),
      readout("Friction", frictionText[0] ?? "—", frictionText[1] ?? "", slipping ? "readout-bad" : ""),
    );
  }

  /** Hovering the top view picks the sample nearest the pointer on any path. */
  private pick(event: MouseEvent): void {
    const matrix = this.svg.getScreenCTM();
    if (matrix === null || this.result === undefined) return;
    const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(matrix.inverse());
    let best = 30 * 30;
    let k: number | null = null;
    for (const { x, y } of this.screen) {
      for (let i = 0; i < x.length; i++) {
        const d = ((x[i] ?? Number.NaN) - p.x) ** 2 + ((y[i] ?? Number.NaN) - p.y) ** 2;
        if (d < best) {
          best = d;
          k = i;
        }
      }
    }
    if (k !== null) this.setHover(k);
  }

  private setHover(k: number | null): void {
    this.hover = k;
    this.showInstant();
  }

  private showInstant(): void {
    const r = this.result;
    const frame = this.frame;
    const layer = this.instantLayer;
    if (r === undefined || frame === undefined || layer === undefined) return;
    layer.replaceChildren();
    const k = this.hover;
    for (const plot of this.plots) plot.setInstant(k);
    if (k === null) return;
    const marker = (p: readonly number[] | null | undefined, color: string, r0: number): void => {
      if (p == null) return;
      layer.append(el("circle", { cx: frame.sx(p[0] ?? 0), cy: frame.sy(p[1] ?? 0), r: r0, fill: color, stroke: "#fff", "stroke-width": 1.2 }));
    };
    marker(r.left_cop_m[k], SIDE_COLOR.left, 4.5);
    marker(r.right_cop_m[k], SIDE_COLOR.right, 4.5);
    marker(r.zmp_m[k], ZMP_COLOR, 3.5);
    const z = r.zmp_m[k];
    layer.append(el("text", { x: frame.margin.left + 8, y: frame.margin.top + 16, class: "instant-label" }, `t = ${fixed(r.t_s[k] ?? 0, 3)} s${z == null ? " · no foot loaded" : ` · ZMP (${mm(z[0] ?? 0, 1)}, ${mm(z[1] ?? 0, 1)}) mm`}`));
  }
}
