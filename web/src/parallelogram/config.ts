// The Parallelogram page's configuration explorer (Virgala et al. 2022 §6.2, Figs
// 7–9): sliders for the right foot (x_P, y_P), the base height v_Z, the CoG
// target x_T and the slope φ, the method (two-pass, the paper's, or
// exact) and the support foot. Every input calls `parallelogram_configuration`
// in the core (one call in flight, the last input wins) and shows α, β, v_L,
// v_P, the CoG's miss after each pass, the static loads and the robot in the
// gravity frame on its slope. An infeasible input keeps the last drawing
// (faded) and shows the core's problem, which names the coordinate and the
// limit it hits.
import type { CoreClient } from "../core";
import { LatestRequest, type Run } from "../shared/latest";
import { byId, html } from "../shared/dom";
import { type ErrorBox, problemOf } from "../shared/errors";
import { INPUT_UNITS, type InputUnit, deg, fixed, mm, small } from "../shared/format";
import { type FigureGround, drawParallelogram, modelWindow } from "./figure";
import { DEFAULT_CONFIG, PAPER } from "./state";
import type { ParallelogramConfigurationRequest, ParallelogramConfigurationResponse, ParallelogramPreset, Problem } from "../shared/schema";

const SOURCE = "parallelogram-config";

type SliderKey = "x_p_m" | "y_p_m" | "v_z_m" | "x_t_m" | "slope_rad";

interface SliderSpec {
  key: SliderKey;
  label: string;
  unit: InputUnit;
  min: number;
  max: number;
  step: number;
  title: string;
}

const SLIDERS: readonly SliderSpec[] = [
  { key: "x_p_m", label: "x_P", unit: "mm", min: -180, max: 180, step: 0.5, title: "x_P: the right sole centre along the ground from the left one (> 0: the right foot ahead)." },
  { key: "y_p_m", label: "y_P", unit: "mm", min: -40, max: 60, step: 0.5, title: "y_P: the right sole's height above the left sole's plane (< 0 when the left foot is lifted)." },
  { key: "v_z_m", label: "v_Z", unit: "mm", min: 20, max: 200, step: 0.5, title: "v_Z: the base (point Z) above the left sole's plane." },
  { key: "x_t_m", label: "x_T", unit: "mm", min: -120, max: 220, step: 0.5, title: "x_T: where the CoG's vertical projection should meet the support sole's plane, along the ground from the left sole centre." },
  { key: "slope_rad", label: "φ slope", unit: "deg", min: -30, max: 30, step: 0.1, title: "The slope in the walking direction, > 0 uphill (the paper's −φ)." },
];

interface Slider {
  spec: SliderSpec;
  range: HTMLInputElement;
  number: HTMLInputElement;
}

/** What the explorer shows: the request and the core's answer to it. */
export interface Solved {
  request: ParallelogramConfigurationRequest;
  response: ParallelogramConfigurationResponse;
}

export class ConfigExplorer {
  private readonly section = byId<HTMLElement>("pg-config");
  private readonly svg = byId("pg-config-svg") as unknown as SVGSVGElement;
  private readonly support = byId<HTMLSelectElement>("pg-config-support");
  private readonly sliders = new Map<SliderKey, Slider>();
  private preset: ParallelogramPreset | undefined;
  private readonly scheduler = new LatestRequest((run) => this.run(run));
  private runs = 0;
  private started = false;
  /** The last configuration solved. */
  solved: Solved | undefined;

  constructor(
    private readonly core: CoreClient,
    private readonly errors: ErrorBox,
    /** Called after every solve (the permalink follows). */
    private readonly onSolved: () => void,
  ) {
    const rows: HTMLElement[] = [];
    for (const spec of SLIDERS) {
      const range = html("input");
      range.type = "range";
      range.min = String(spec.min);
      range.max = String(spec.max);
      range.step = String(spec.step);
      range.id = `pg-${spec.key}`;
      range.dataset.pointer = `/${spec.key}`;
      range.setAttribute("aria-label", `${spec.label} [${INPUT_UNITS[spec.unit].label}]`);
      const number = html("input", { className: "joint-number" });
      number.type = "number";
      number.step = String(spec.step);
      number.id = `pg-${spec.key}-number`;
      number.dataset.pointer = `/${spec.key}`;
      number.setAttribute("aria-label", `${spec.label} value [${INPUT_UNITS[spec.unit].label}]`);
      const [main = spec.label, sub] = spec.label.split("_");
      const label = html("label", { className: "joint-name pg-slider-name", title: spec.title }, main, ...(sub === undefined ? [] : [html("sub", { text: sub })]));
      label.htmlFor = range.id;
      range.addEventListener("input", () => {
        number.value = range.value;
        this.scheduler.now();
      });
      number.addEventListener("input", () => {
        const v = Number(number.value);
        if (number.value.trim() === "" || !Number.isFinite(v)) return;
        // The number may go past the slider's ends (an infeasible x_P, say): the request takes the number.
        range.value = String(v);
        this.scheduler.now();
      });
      this.sliders.set(spec.key, { spec, range, number });
      const row = html(
        "div",
        { className: "joint-row", title: spec.title },
        label,
        range,
        html("span", { className: "joint-value" }, number, html("span", { className: "unit", text: INPUT_UNITS[spec.unit].label })),
        html("span", { className: "joint-limits", text: `slider ${fixed(spec.min, 0)} … ${fixed(spec.max, 0)} ${INPUT_UNITS[spec.unit].label}` }),
      );
      row.dataset.key = spec.key;
      rows.push(row);
    }
    byId("pg-config-sliders").replaceChildren(...rows);
    this.write(DEFAULT_CONFIG);
    for (const radio of this.section.querySelectorAll<HTMLInputElement>('input[name="pg-config-method"]')) radio.addEventListener("change", () => this.scheduler.now());
    this.support.addEventListener("change", () => this.scheduler.now());
    for (const button of this.section.querySelectorAll<HTMLButtonElement>("[data-slope-deg]")) {
      button.addEventListener("click", () => {
        const slider = this.sliders.get("slope_rad");
        if (slider === undefined) return;
        slider.range.value = slider.number.value = button.dataset.slopeDeg ?? "0";
        this.scheduler.now();
      });
    }
    byId("pg-config-reset").addEventListener("click", () => {
      this.write(DEFAULT_CONFIG);
      this.scheduler.now();
    });
  }

  /** The preset is known: the drawing's window and the first solve. */
  start(preset: ParallelogramPreset): void {
    this.preset = preset;
    const v = this.sliders.get("v_z_m");
    if (v !== undefined && this.solved === undefined && v.number.value === String(INPUT_UNITS.mm.fromWire(DEFAULT_CONFIG.v_z_m))) {
      v.range.value = v.number.value = String(INPUT_UNITS.mm.fromWire(preset.base_height_m));
    }
    this.started = true;
    this.scheduler.now();
  }

  /** The request the inputs make. */
  request(): ParallelogramConfigurationRequest {
    const value = (key: SliderKey): number => {
      const slider = this.sliders.get(key);
      if (slider === undefined) return 0;
      const n = Number(slider.number.value);
      return INPUT_UNITS[slider.spec.unit].toWire(Number.isFinite(n) ? n : Number(slider.range.value));
    };
    const method = this.section.querySelector<HTMLInputElement>('input[name="pg-config-method"]:checked')?.value === "exact" ? "exact" : "two_pass";
    return {
      x_p_m: value("x_p_m"),
      y_p_m: value("y_p_m"),
      v_z_m: value("v_z_m"),
      x_t_m: value("x_t_m"),
      slope_rad: value("slope_rad"),
      support: this.support.value === "right" ? "right" : "left",
      method,
    };
  }

  /** Shows a request in the inputs (the default, or a permalink's). */
  write(request: ParallelogramConfigurationRequest): void {
    for (const slider of this.sliders.values()) {
      const wire = (request as unknown as Record<string, unknown>)[slider.spec.key];
      const fallback = (DEFAULT_CONFIG as unknown as Record<string, number>)[slider.spec.key] ?? 0;
      const display = INPUT_UNITS[slider.spec.unit].fromWire(typeof wire === "number" ? wire : fallback);
      slider.number.value = String(display);
      slider.range.value = String(display);
    }
    this.support.value = request.support === "right" ? "right" : "left";
    const method = request.method === "exact" ? "exact" : "two_pass";
    for (const radio of this.section.querySelectorAll<HTMLInputElement>('input[name="pg-config-method"]')) radio.checked = radio.value === method;
  }

  /** Re-solves (a restored link). */
  refresh(): void {
    this.scheduler.now();
  }

  private locate(pointer: string): HTMLElement | null {
    const key = pointer.replace(/^\//, "") as SliderKey;
    const slider = this.sliders.get(key);
    if (slider !== undefined) return slider.number;
    if (pointer === "/support") return this.support;
    if (pointer === "/method") return this.section.querySelector<HTMLInputElement>('input[name="pg-config-method"]');
    return null;
  }

  private async run(run: Run): Promise<void> {
    if (!this.started) return;
    const request = this.request();
    try {
      const response = await this.core.call("parallelogram_configuration", request);
      if (run.stale()) return;
      this.runs += 1;
      this.section.dataset.runs = String(this.runs);
      this.section.dataset.state = "ok";
      this.errors.clear(SOURCE);
      this.mark([]);
      this.solved = { request, response };
      this.renderProblem(null);
      this.render(request, response);
      this.onSolved();
    } catch (error) {
      if (run.stale()) return;
      const problem = problemOf(error);
      this.runs += 1;
      this.section.dataset.runs = String(this.runs);
      this.section.dataset.state = "infeasible";
      this.errors.show(problem, SOURCE, (p) => this.locate(p));
      this.mark((problem.errors ?? []).map((e) => e.pointer));
      this.renderProblem(problem);
    }
  }

  private mark(pointers: readonly string[]): void {
    for (const slider of this.sliders.values()) {
      const bad = pointers.includes(`/${slider.spec.key}`);
      if (bad) slider.number.setAttribute("aria-invalid", "true");
      else slider.number.removeAttribute("aria-invalid");
      slider.range.closest(".joint-row")?.classList.toggle("warn", bad);
    }
  }

  /** The problem in the explorer itself (the drawing and the read-out stay, faded, at the last feasible input). */
  private renderProblem(problem: Problem | null): void {
    const box = byId("pg-config-problem");
    this.section.classList.toggle("pg-stale", problem !== null);
    box.hidden = problem === null;
    if (problem === null) {
      box.replaceChildren();
      return;
    }
    const items = (problem.errors ?? []).map((e) => html("li", {}, html("code", { text: e.pointer }), `: ${e.message}`));
    box.replaceChildren(
      html("strong", { text: `${problem.title}: ` }),
      html("span", { className: "pg-problem-detail", text: problem.detail }),
      ...(items.length > 0 ? [html("ul", {}, ...items)] : []),
      html("p", { className: "small muted", text: "The read-out and the drawing below are the last input the core could solve." }),
    );
  }

  private render(request: ParallelogramConfigurationRequest, r: ParallelogramConfigurationResponse): void {
    const q = r.coordinates;
    const set = (id: string, text: string, data?: Record<string, number>): void => {
      const node = byId(id);
      node.textContent = text;
      for (const [key, value] of Object.entries(data ?? {})) node.dataset[key] = String(value);
    };
    set("pg-alpha", `${deg(q.alpha_rad, 2)}°`, { rad: q.alpha_rad });
    set("pg-beta", `${deg(q.beta_rad, 2)}°`, { rad: q.beta_rad });
    set("pg-vl", `${mm(q.v_l_m, 2)} mm`, { m: q.v_l_m });
    set("pg-vp", `${mm(q.v_p_m, 2)} mm`, { m: q.v_p_m });
    const first = r.first_pass ?? undefined;
    byId("pg-coords-sub").textContent =
      first === undefined ? `exact: ${r.iterations ?? 0} Newton–bisection iterations` : `pass 1 gave α ${deg(first.alpha_rad, 2)}°, β ${deg(first.beta_rad, 2)}°, v_L ${mm(first.v_l_m, 2)} mm, v_P ${mm(first.v_p_m, 2)} mm`;

    const micro = (m: number): string => `${small(m * 1e6, 2)} µm`;
    const [pass1, pass2] = r.pass_deviations_m ?? [];
    if (r.method === "two_pass" && pass1 !== undefined && pass2 !== undefined) {
      set("pg-dev1", micro(pass1), { m: pass1 });
      set("pg-dev2", micro(pass2), { m: pass2 });
      byId("pg-dev1-sub").textContent = `${small(pass1 * 1000, 4)} mm · the paper: ±1 mm ${Math.abs(pass1) <= PAPER.pass1M ? "✓ within" : "✗ beyond"}`;
      byId("pg-dev2-sub").textContent = `${small(pass2 * 1000, 4)} mm · the paper: within ±0.1 mm ${Math.abs(pass2) <= PAPER.pass2M ? "✓" : "✗"}`;
      byId("pg-dev1-label").textContent = "CoG miss after pass 1";
      byId("pg-dev2-label").textContent = "CoG miss after pass 2";
    } else {
      set("pg-dev1", "—", { m: Number.NaN });
      byId("pg-dev1-sub").textContent = "the exact method has no passes";
      byId("pg-dev1-label").textContent = "CoG miss after pass 1";
      set("pg-dev2", micro(r.cog_deviation_m), { m: r.cog_deviation_m });
      byId("pg-dev2-sub").textContent = `${small(r.cog_deviation_m * 1000, 4)} mm after ${r.iterations ?? 0} iterations`;
      byId("pg-dev2-label").textContent = "CoG miss (exact)";
    }
    const loads = r.static_loads;
    set("pg-load-ankle", `${fixed(loads.alpha_nm * 1000, 1)} · ${fixed(loads.beta_nm * 1000, 1)} N·mm`, { alpha: loads.alpha_nm, beta: loads.beta_nm });
    set("pg-load-linear", `${fixed(loads.v_l_n, 2)} · ${fixed(loads.v_p_n, 2)} N`, { vl: loads.v_l_n, vp: loads.v_p_n });
    byId("pg-load-sub").textContent = `holding the pose at rest (${(request.y_p_m ?? 0) === 0 ? "both feet down" : `standing on the ${request.support ?? "left"} foot`}); + turns α, β up, + pushes (extends)`;
    set("pg-projection", `${mm(r.cog_projection_m, 2)} mm`, { m: r.cog_projection_m });
    byId("pg-projection-sub").textContent = `target x_T ${mm(request.x_t_m, 2)} mm · total mass ${fixed(r.total_mass_kg * 1000, 0)} g`;
    this.draw(request, r);
  }

  private draw(request: ParallelogramConfigurationRequest, r: ParallelogramConfigurationResponse): void {
    const preset = this.preset;
    if (preset === undefined) return;
    const model = preset.model;
    const sole = model.sole_length_m;
    const xp = request.x_p_m;
    const yp = request.y_p_m ?? 0;
    const onRight = request.support === "right";
    const both = yp === 0;
    const supportZ = onRight ? yp : 0;
    const feet = both ? [0, xp] : onRight ? [xp] : [0];
    const ground: FigureGround = {
      slope: request.slope_rad ?? 0,
      z: supportZ,
      projection: r.cog_projection_m,
      target: request.x_t_m,
      support: [Math.min(...feet) - sole / 2, Math.max(...feet) + sole / 2],
      lifted: { left: !both && onRight, right: !both && !onRight },
    };
    drawParallelogram(this.svg, modelWindow(model), model, { joints: r.pose.ground.joints_m, parts: r.pose.ground.parts_m, cog: r.pose.gravity.cog_m }, ground, { clipId: "pg-config-clip", width: 720, symbols: r.part_symbols });
  }
}
