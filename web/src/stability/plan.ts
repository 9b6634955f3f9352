// The Stability page's plan check: a gait plan (a paper's preset, or the
// plan last made on the Gait page) with a generator and a required margin,
// checked by the core — `zmp_check({plan})` for the implied ZMP and the
// capture point, `multibody_zmp({plan})` for the ZMP of the whole multibody
// motion (then checked against the same polygons with `zmp_check({points})`)
// and `gait_plan` for the footprints and the traces themselves. Shown as a
// top view coloured by margin, margin-against-time plots, a scrubber and a
// verdict. The plan checked is what the Push section pushes.
import type { CoreClient } from "../core";
import { LatestRequest, type Run } from "../shared/latest";
import { badge } from "../shared/verdict";
import { byId, html } from "../shared/dom";
import { type ErrorBox, problemOf } from "../shared/errors";
import { cm, fixed, mm } from "../shared/format";
import { clamp, numberField, readNumber } from "../shared/fields";
import { solesOf } from "../gait/page";
import { type ShownPlan, SUPPORT_FILL, type Soles, phaseAt } from "../gait/plan";
import { type GaitInput, PRESETS } from "../gait/state";
import { GENERATOR_LIST, generatorLabel, generatorSpec } from "../gait/generators";
import type { FieldError, GaitPlanRequest, MultibodyZmpResponse, Problem, RobotModel, RobotRef, SeriesCheckOut, ZmpCheckResponse } from "../shared/schema";
import { CloseUp, MarginPlane, type MarginTrace, TRACE_STYLE, type TraceKey, traceKey, traceMarker } from "./plane";
import { SeriesPlot } from "../shared/series-plot";
import { OUTSIDE, UNDER, marginBins, marginClass, marginColor, scaleLegend } from "./scale";
import { el } from "../shared/svg";

const SOURCE = "stability-plan";
const GAIT_SOURCE = "gait";

export const TRACE_LABEL: Record<TraceKey, string> = { zmp: "Implied ZMP", cp: "Capture point", mb: "Multibody ZMP" };
const TRACE_COLOR: Record<TraceKey, string> = { zmp: "#db2777", cp: "#0e7490", mb: "#7c3aed" };

/** Robot models by preset, fetched once from the core (the soles of the drawings). */
export class Models {
  private readonly cache = new Map<string, Promise<RobotModel>>();

  constructor(private readonly core: CoreClient) {}

  get(ref: RobotRef): Promise<RobotModel> {
    if ("model" in ref) return Promise.resolve(ref.model);
    let model = this.cache.get(ref.preset);
    if (model === undefined) {
      model = this.core.call("get_robot", ref.preset);
      model.catch(() => this.cache.delete(ref.preset));
      this.cache.set(ref.preset, model);
    }
    return model;
  }
}

/** A checked plan: what the Push section works on. */
export interface CheckedPlan {
  request: GaitPlanRequest;
  shown: ShownPlan;
  soles: Soles;
  model: RobotModel;
  polygons: number[][][];
  polygonOfSample: number[];
}

interface Result extends CheckedPlan {
  required: number | null;
  check: ZmpCheckResponse;
  multibody?: MultibodyZmpResponse;
  /** The multibody ZMP checked against the plan's polygons; samples without a ZMP left out. */
  multibodyCheck?: SeriesCheckOut;
  traces: Record<TraceKey, MarginTrace | undefined>;
}

function svgById(id: string): SVGSVGElement {
  return byId(id) as unknown as SVGSVGElement;
}

/** A check's per-sample arrays as a trace (`index` maps the check's samples to the plan's, when some were left out). */
function traceOf(key: TraceKey, check: SeriesCheckOut, points: readonly (readonly number[] | null | undefined)[], t: ArrayLike<number>, index?: readonly number[]): MarginTrace {
  const n = points.length;
  const xs = new Float64Array(n).fill(Number.NaN);
  const ys = new Float64Array(n).fill(Number.NaN);
  const margins = new Float64Array(n).fill(Number.NaN);
  const edges = new Int32Array(n);
  for (let i = 0; i < n; i++) {
    const p = points[i];
    if (p == null) continue;
    xs[i] = p[0] ?? Number.NaN;
    ys[i] = p[1] ?? Number.NaN;
  }
  check.margins_m.forEach((m, j) => {
    const i = index?.[j] ?? j;
    margins[i] = m;
    edges[i] = check.nearest_edge[j] ?? 0;
  });
  const sample = index?.[check.worst_sample] ?? check.worst_sample;
  return {
    key,
    label: TRACE_LABEL[key],
    xs,
    ys,
    margins,
    edges,
    worst: { sample, margin: check.worst_margin_m, t: t[sample] ?? check.worst_t_s, edge: check.worst_edge_m },
  };
}

/** Rows of two columns (the plan's `[x[], y[]]`) as points. */
function pointsOf(columns: readonly Float64Array[]): number[][] {
  const [xs, ys] = columns;
  if (xs === undefined || ys === undefined) return [];
  return Array.from(xs, (x, i) => [x, ys[i] ?? 0]);
}

export class PlanCheck {
  private readonly source = byId<HTMLSelectElement>("stab-plan-source");
  private readonly generator = byId<HTMLSelectElement>("stab-plan-generator");
  private readonly showMultibody = byId<HTMLInputElement>("stab-show-mb");
  private readonly slider = byId<HTMLInputElement>("stab-time");
  private readonly section = byId<HTMLElement>("stab-plan");
  private readonly required: HTMLInputElement;
  private readonly plane: MarginPlane;
  private readonly plots: Record<"zmp" | "cp", SeriesPlot>;
  private result: Result | undefined;
  private readonly scheduler = new LatestRequest((run) => this.run(run));
  private checks = 0;
  private frame = 0;
  private hover: number | null = null;
  private started = false;

  constructor(
    private readonly core: CoreClient,
    private readonly errors: ErrorBox,
    private readonly models: Models,
    /** The Gait page's input last planned, if any. */
    private readonly gaitInput: () => GaitInput | undefined,
    /** A new plan was checked (the Push section follows it). */
    private readonly onChecked: (plan: CheckedPlan) => void,
  ) {
    for (const preset of PRESETS) {
      const option = new Option(preset.label, preset.id);
      option.title = preset.title;
      this.source.append(option);
    }
    this.source.append(new Option("The Gait page's plan", GAIT_SOURCE));
    for (const spec of GENERATOR_LIST) this.generator.append(new Option(spec.label, spec.type));
    this.generator.dataset.pointer = "/plan/generator/type";
    const { field, input } = numberField(
      { label: "Required margin", unit: "mm", step: 1, title: "Each check passes when every margin is at least this (required_margin_m); the colour scale's amber band. Empty: no pass/fail, the inside/outside verdict only." },
      "/required_margin_m",
    );
    input.id = "stab-required-margin";
    input.value = "10";
    this.required = input;
    byId("stab-plan-margin-field").replaceWith(field);
    this.source.addEventListener("change", () => {
      this.syncGenerator();
      this.changed(true);
    });
    this.generator.addEventListener("change", () => {
      this.showGeneratorInfo();
      this.changed(true);
    });
    input.addEventListener("input", () => this.changed(false));
    this.showMultibody.addEventListener("change", () => this.draw());
    byId("stab-plan-run").addEventListener("click", () => this.scheduler.now());
    this.slider.addEventListener("input", () => this.setFrame(Number(this.slider.value)));

    this.plane = new MarginPlane(
      svgById("stab-top"),
      (k) => {
        this.hover = k;
        this.showInstant();
      },
      new CloseUp(svgById("stab-zoom")),
    );
    const plots = byId("stab-margin-plots");
    const events = {
      hover: (k: number | null) => {
        this.hover = k;
        this.showInstant();
      },
      pick: (k: number) => this.setFrame(k),
    };
    this.plots = {
      zmp: new SeriesPlot(plots, "zmp-margin", "ZMP margin", "implied ZMP (and the multibody ZMP) against the support polygon; below zero it is outside", events, "gaitlab-stab-plan"),
      cp: new SeriesPlot(plots, "cp-margin", "Capture-point margin", "ξ = c + ċ/ω against the same polygons", events, "gaitlab-stab-plan"),
    };
    this.syncGenerator();
  }

  /** The page is shown: offers the Gait page's plan if there is one; checks the first preset the first time. */
  show(): void {
    const input = this.gaitInput();
    const option = [...this.source.options].find((o) => o.value === GAIT_SOURCE);
    if (option !== undefined) {
      option.disabled = input === undefined;
      option.textContent = input === undefined ? "The Gait page's plan (plan one there first)" : `The Gait page's plan (${planSummary(input.request)})`;
    }
    if (!this.started) {
      this.started = true;
      this.scheduler.now();
    }
  }

  /** The time (s) at the scrubber, for "push at the cursor". */
  instantTime(): number | undefined {
    return this.result?.shown.gait.trajectory.t_s[this.frame];
  }

  /** The plan last checked. */
  checked(): CheckedPlan | undefined {
    return this.result;
  }

  private sourceRequest(): GaitPlanRequest | undefined {
    if (this.source.value === GAIT_SOURCE) {
      const input = this.gaitInput();
      return input === undefined ? undefined : structuredClone(input.request);
    }
    const preset = PRESETS.find((p) => p.id === this.source.value);
    return preset === undefined ? undefined : structuredClone(preset.request);
  }

  /** The generator selector follows the plan source. */
  private syncGenerator(): void {
    const type = this.sourceRequest()?.generator?.type ?? "lipm";
    this.generator.value = type;
    this.showGeneratorInfo();
    const preset = PRESETS.find((p) => p.id === this.source.value);
    byId("stab-plan-info").textContent =
      preset?.title ?? (this.gaitInput() === undefined ? "Plan a walk on the Gait page first." : "The main plan last made on the Gait page, with its robot, walk, generator settings and CoM IK option.");
  }

  private showGeneratorInfo(): void {
    byId("stab-plan-generator-info").textContent = generatorSpec(this.generator.value)?.description ?? "";
  }

  /** The request to check: the source's plan, with the selected generator (its settings kept when it is the source's own). */
  private request(): { plan: GaitPlanRequest; required: number | null } | { problem: Problem | { title: string; detail: string; errors?: FieldError[] } } {
    const plan = this.sourceRequest();
    if (plan === undefined) return { problem: { title: "No plan to check", detail: "The Gait page has not planned a walk yet: plan one there, or pick a preset." } };
    const type = this.generator.value;
    if (plan.generator?.type !== type) plan.generator = { type } as GaitPlanRequest["generator"];
    const problems: FieldError[] = [];
    const required = readNumber(this.required, "mm", problems);
    if (problems.length > 0) return { problem: { title: "An input is not a number", detail: "The required margin could not be read as a number; nothing was checked.", errors: problems } };
    return { plan, required: required ?? null };
  }

  private changed(now: boolean): void {
    if (now) this.scheduler.now();
    else this.scheduler.soon();
  }

  private locate(pointer: string): HTMLElement | null {
    if (pointer === "/required_margin_m") return this.required;
    if (pointer.startsWith("/plan/generator")) return this.generator;
    if (pointer.startsWith("/plan")) return this.source;
    return null;
  }

  private async run(run: Run): Promise<void> {
    const read = this.request();
    this.required.removeAttribute("aria-invalid");
    this.required.closest(".field")?.classList.remove("invalid");
    if ("problem" in read) {
      this.errors.show(read.problem, SOURCE, (p) => this.locate(p));
      if ((read.problem.errors ?? []).length > 0) {
        this.required.setAttribute("aria-invalid", "true");
        this.required.closest(".field")?.classList.add("invalid");
      }
      this.status("Nothing checked: see the problem above.", "failed");
      return;
    }
    const { plan, required } = read;
    this.status("Checking the plan…", "busy");
    const t0 = performance.now();
    // The trajectory for the drawing needs no joint angles: the CoM IK is the multibody check's.
    const { com_ik: _ik, ...drawn } = plan;
    const multibody = this.core.call("multibody_zmp", { plan });
    multibody.catch(() => undefined);
    try {
      const [check, gait, model] = await Promise.all([
        this.core.call("zmp_check", { plan, required_margin_m: required }),
        this.core.call("gait_plan", drawn),
        this.models.get(plan.robot),
      ]);
      if (run.stale()) return; // A newer input is waiting: do not draw this one.
      const shown: ShownPlan = { role: "main", name: generatorLabel(plan.generator?.type ?? "lipm"), request: plan, gait, roundTripS: 0 };
      const t = gait.trajectory.t_s;
      const [zmpCheck, cpCheck] = check.checks;
      const traces: Result["traces"] = {
        zmp: zmpCheck === undefined ? undefined : traceOf("zmp", zmpCheck, pointsOf(gait.trajectory.zmp_implied_m), t),
        cp: cpCheck === undefined ? undefined : traceOf("cp", cpCheck, pointsOf(gait.trajectory.capture_point_m), t),
        mb: undefined,
      };
      this.result = { request: plan, shown, soles: solesOf(model), model, polygons: check.polygons_m, polygonOfSample: check.polygon_of_sample, required, check, traces };
      this.checks += 1;
      this.section.dataset.checks = String(this.checks);
      this.errors.clear(SOURCE);
      const last = gait.plan.samples - 1;
      this.slider.max = String(Math.max(last, 0));
      this.slider.disabled = last <= 0;
      this.frame = Math.min(this.frame, last);
      this.slider.value = String(this.frame);
      this.onChecked(this.result);
      this.draw();
      const firstMs = performance.now() - t0;
      this.status(`${gait.plan.samples.toLocaleString("en")} samples checked in ${fixed(firstMs, 0)} ms; the multibody ZMP (CoM IK at every sample) is on its way…`, "busy");

      // The multibody ZMP, then its own check against the same polygons.
      try {
        const mb = await multibody;
        if (run.stale()) return;
        const index: number[] = [];
        const points: number[][] = [];
        mb.zmp_m.forEach((p, i) => {
          if (p == null) return;
          index.push(i);
          points.push([p[0] ?? 0, p[1] ?? 0]);
        });
        let mbCheck: SeriesCheckOut | undefined;
        if (points.length > 0) {
          const checked = await this.core.call("zmp_check", {
            points: { kind: "zmp", points_m: points, dt_s: mb.dt_s, polygons_m: check.polygons_m, polygon_of_sample: index.map((i) => check.polygon_of_sample[i] ?? 0) },
            required_margin_m: required,
          });
          mbCheck = checked.checks[0];
        }
        if (run.stale() || this.result === undefined) return;
        this.result.multibody = mb;
        this.result.multibodyCheck = mbCheck;
        this.result.traces.mb = mbCheck === undefined ? undefined : traceOf("mb", mbCheck, mb.zmp_m, t, index);
        this.section.dataset.multibody = "1";
        this.draw();
        this.status(`${gait.plan.samples.toLocaleString("en")} samples: ZMP and capture point in ${fixed(firstMs, 0)} ms, the multibody ZMP in ${fixed(performance.now() - t0, 0)} ms in all.`, "ready");
      } catch (error) {
        if (run.stale()) return;
        const problem = problemOf(error);
        this.errors.show({ ...problem, detail: `The multibody ZMP: ${problem.detail}` }, SOURCE, (p) => this.locate(p));
        this.status("The ZMP and capture point are checked; the multibody ZMP failed (see the problem above).", "failed");
      }
    } catch (error) {
      if (run.stale()) return;
      this.errors.show(problemOf(error), SOURCE, (p) => this.locate(p));
      this.status("The check failed: see the problem above; the views show the last plan checked.", "failed");
    }
  }

  private status(text: string, state: "ready" | "busy" | "failed"): void {
    const node = byId("stab-plan-status");
    node.textContent = text;
    node.dataset.state = state;
  }

  private visibleTraces(): MarginTrace[] {
    const r = this.result;
    if (r === undefined) return [];
    const keys: TraceKey[] = this.showMultibody.checked ? ["zmp", "cp", "mb"] : ["zmp", "cp"];
    return keys.flatMap((key) => r.traces[key] ?? []);
  }

  private draw(): void {
    const r = this.result;
    if (r === undefined) return;
    const required = r.required ?? 0;
    const bins = marginBins(required);
    const traces = this.visibleTraces();
    this.plane.set({ plan: r.shown, soles: r.soles, polygons: r.polygons, polygonOfSample: r.polygonOfSample, traces, bins });
    this.renderLegend(bins);

    const t = r.shown.gait.trajectory.t_s;
    const ribbon = r.shown.gait.plan.phases.map((p) => ({ t0: p.start_s, t1: p.end_s + r.shown.gait.plan.dt_s, fill: RIBBON[p.support] }));
    const decor = {
      hLines: [{ value: 0, color: OUTSIDE }, ...(required > 0 ? [{ value: required * 1000, color: UNDER, dash: [2, 3] }] : [])],
      zones: [
        { from: -1e6, to: 0, fill: "rgba(220, 38, 38, 0.07)" },
        ...(required > 0 ? [{ from: 0, to: required * 1000, fill: "rgba(217, 119, 6, 0.08)" }] : []),
      ],
      ribbon,
      include: [0, required * 1000],
    };
    const curve = (trace: MarginTrace | undefined) =>
      trace === undefined ? [] : [{ label: TRACE_LABEL[trace.key], color: TRACE_COLOR[trace.key], width: trace.key === "mb" ? 1.3 : 1.7, values: Array.from(trace.margins, (m) => (Number.isFinite(m) ? m * 1000 : null)) }];
    const mb = this.showMultibody.checked ? r.traces.mb : undefined;
    this.plots.zmp.set(t, [...curve(r.traces.zmp), ...curve(mb)], "margin [mm]", 2, decor);
    this.plots.cp.set(t, curve(r.traces.cp), "margin [mm]", 2, decor);
    this.renderVerdict(r);
    this.showInstant();
  }

  private setFrame(k: number): void {
    const last = (this.result?.shown.gait.plan.samples ?? 1) - 1;
    this.frame = clamp(Math.round(k), 0, last);
    this.slider.value = String(this.frame);
    this.showInstant();
  }

  /** The instant shown: the hovered sample, else the scrubber's. */
  private showInstant(): void {
    const r = this.result;
    if (r === undefined) return;
    const k = this.hover ?? this.frame;
    this.plane.setInstant(k);
    for (const plot of Object.values(this.plots)) plot.setInstant(k);
    const t = r.shown.gait.trajectory.t_s[k] ?? 0;
    const phase = phaseAt(r.shown.gait.plan.phases, k);
    const support = phase === undefined ? "" : phase.support === "double" ? "double support" : `${phase.support} foot`;
    const polygon = r.polygons[r.polygonOfSample[k] ?? -1];
    const required = r.required ?? 0;
    const bins = marginBins(required);
    const chips = this.visibleTraces().map((trace) => {
      const m = trace.margins[k] ?? Number.NaN;
      if (!Number.isFinite(m) || polygon === undefined) return html("span", { className: "instant-chip muted" }, `${trace.label}: —`);
      const e = trace.edges[k] ?? 0;
      const a = polygon[e] ?? [];
      const b = polygon[(e + 1) % polygon.length] ?? [];
      const key = el("svg", { viewBox: "0 0 16 16", class: "chip-marker", "aria-hidden": "true" });
      key.append(traceMarker(trace.key, 8, 8, marginColor(bins, m), 0.9));
      const chip = html(
        "span",
        { className: `instant-chip margin-${marginClass(m, required)}`, title: `nearest edge ${e}: from vertex ${e} to vertex ${(e + 1) % polygon.length} of this sample's polygon` },
        key,
        html("span", { className: "chip-name", text: `${TRACE_STYLE[trace.key].short}` }),
        html("strong", { text: `${fixed(m * 1000, 2)} mm` }),
        html("span", { className: "chip-edge", text: `edge (${mm(a[0] ?? 0, 0)}, ${mm(a[1] ?? 0, 0)}) → (${mm(b[0] ?? 0, 0)}, ${mm(b[1] ?? 0, 0)}) mm` }),
      );
      chip.dataset.trace = trace.key;
      return chip;
    });
    byId("stab-time-readout").replaceChildren(
      html("span", { className: "instant-time" }, html("strong", { text: `t = ${fixed(t, 3)} s` }), ` · sample ${k} · ${support}${this.hover !== null ? " · (hover)" : ""}`),
      ...chips,
    );
  }

  private renderLegend(bins: ReturnType<typeof marginBins>): void {
    const keys: TraceKey[] = this.showMultibody.checked && this.result?.traces.mb !== undefined ? ["zmp", "cp", "mb"] : ["zmp", "cp"];
    const worst = el("svg", { viewBox: "0 0 24 24", "aria-hidden": "true" });
    worst.append(el("path", { d: "M2 20L22 20", class: "worst-edge", stroke: OUTSIDE }), el("circle", { cx: 12, cy: 9, r: 8, class: "worst-ring" }), traceMarker("zmp", 12, 9, "#fff", 0.8));
    byId("stab-top-legend").replaceChildren(
      ...keys.map((key) => html("span", { className: "key" }, traceKey(key), TRACE_LABEL[key])),
      html("span", { className: "key scale-key" }, html("span", { className: "muted", text: "margin [mm]:" }), scaleLegend(bins)),
      html("span", { className: "key" }, worst, "worst instant, its nearest edge (thick) and the shortest segment to it"),
      html("span", { className: "key" }, legendBox("support-faint"), "support polygon of each phase"),
      html("span", { className: "key" }, legendBox("support-polygon"), "at the instant"),
    );
  }

  private renderVerdict(r: Result): void {
    const required = r.required;
    const card = (key: TraceKey, check: SeriesCheckOut | undefined, pending: boolean): HTMLElement => {
      const node = html("div", { className: "readout verdict-card" }, html("span", { className: "readout-label" }, traceKey(key), TRACE_LABEL[key]));
      node.dataset.trace = key;
      if (check === undefined) {
        node.append(html("output", { className: "muted", text: pending ? "computing…" : "—" }));
        return node;
      }
      const pass = check.passes ?? check.inside;
      node.dataset.verdict = pass ? "pass" : "fail";

      const cls = marginClass(check.worst_margin_m, required ?? 0);
      node.append(
        html("output", {}, badge(pass ? "pass" : "fail"), html("span", { className: `verdict-value margin-${cls}`, text: `${fixed(check.worst_margin_m * 1000, 2)} mm` })),
        html(
          "span",
          { className: "readout-sub" },
          `worst at ${fixed(check.worst_t_s, 3)} s · outside ${fixed(check.time_outside_s, 3)} s${required === null ? " · inside/outside only" : ` · required ${fixed(required * 1000, 1)} mm`}`,
        ),
      );
      return node;
    };
    const mb = r.multibody;
    const cards = [card("zmp", r.check.checks[0], false), card("cp", r.check.checks[1], false), card("mb", r.multibodyCheck, mb === undefined)];
    const distance = html("div", { className: "readout verdict-card verdict-distance" }, html("span", { className: "readout-label", text: "Multibody vs planned ZMP" }));
    distance.id = "stab-distance";
    if (mb === undefined) {
      distance.append(html("output", { className: "muted", text: "computing…" }));
    } else {
      distance.append(
        html("output", { text: `max ${mm(mb.max_distance_m, 1)} mm · RMS ${mm(mb.rms_distance_m, 1)} mm` }),
        html(
          "span",
          { className: "readout-sub" },
          `The pendulum model is off by up to ${cm(mb.max_distance_m, 1)} cm for this robot (RMS ${cm(mb.rms_distance_m, 1)} cm${mb.max_distance_t_s == null ? "" : `, worst at ${fixed(mb.max_distance_t_s, 3)} s`})${mb.samples_without_zmp > 0 ? `; ${mb.samples_without_zmp} samples have no ZMP` : ""}.`,
        ),
      );
    }
    byId("stab-verdict").replaceChildren(...cards, distance);
  }
}

const RIBBON = {
  double: "rgba(100, 116, 139, 0.45)",
  left: "rgba(29, 99, 201, 0.55)",
  right: "rgba(194, 65, 12, 0.55)",
} as const satisfies Record<keyof typeof SUPPORT_FILL, string>;

function legendBox(cls: string): SVGSVGElement {
  const svg = el("svg", { viewBox: "0 0 24 12", "aria-hidden": "true" }) as SVGSVGElement;
  svg.append(el("rect", { x: 1, y: 1, width: 22, height: 10, class: cls }));
  return svg;
}

/** A plan in a few words: robot, steps, generator. */
export function planSummary(request: GaitPlanRequest): string {
  const robot = "preset" in request.robot ? request.robot.preset : (request.robot.model.name ?? "model");
  return `${robot}, ${request.walk?.steps ?? "?"} steps, ${generatorSpec(request.generator?.type ?? "lipm")?.short ?? request.generator?.type}`;
}
