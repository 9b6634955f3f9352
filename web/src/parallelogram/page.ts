// The Parallelogram page (`#/parallelogram`, `#/parallelogram?s=<permalink
// state>`): Virgala et al. 2022's planar biped, a parallelogram leg per side on an
// ankle servo and a vertical linear actuator, its base kept level. Three
// sections, each its own module: the configuration explorer
// (`parallelogram/config.ts`: α, β, v_L, v_P for a foot, a base height, a
// CoG target and a slope, by the paper's two passes or exactly), the static
// gait (`parallelogram/gait.ts`: Fig. 10's six phases, animated, with its
// margins, loads and actuator sizing) and the turn on the rotating pad
// (`parallelogram/turn.ts`). Here: the preset and the catalogue, the
// exports (gait CSV, JSON of each response) and the permalink of every
// input. Every number comes from the WASM core.
import type { CoreClient } from "../core";
import { byId, copyText, saveText } from "../shared/dom";
import type { ErrorBox } from "../shared/errors";
import { fixed } from "../shared/format";
import { Latest } from "../shared/latest";
import { stateParam } from "../shared/permalink";
import { ConfigExplorer } from "./config";
import { GaitSection, gaitCsv } from "./gait";
import { type ParallelogramInput, decodeParallelogram, encodeParallelogram } from "./state";
import { TurnSection, turnCsv } from "./turn";
import type { ParallelogramPreset } from "../shared/schema";

const SOURCE = "parallelogram";

export class ParallelogramPage {
  private readonly section = byId<HTMLElement>("page-parallelogram");
  private readonly config: ConfigExplorer;
  private readonly gait: GaitSection;
  private readonly turn: TurnSection;
  private preset: ParallelogramPreset | undefined;
  private param: string | null = null;
  /** The permalink's encoding (asynchronous): the newest wins. */
  private readonly linking = new Latest();
  private started = false;
  private shownOnce = false;

  constructor(
    private readonly core: CoreClient,
    private readonly errors: ErrorBox,
  ) {
    const changed = (): void => void this.syncUrl();
    this.config = new ConfigExplorer(core, errors, changed);
    this.gait = new GaitSection(core, errors, () => {
      byId<HTMLButtonElement>("pg-download-csv").disabled = false;
      byId<HTMLButtonElement>("pg-download-gait-json").disabled = false;
      changed();
    });
    this.turn = new TurnSection(core, errors, () => {
      byId<HTMLButtonElement>("pg-download-turn-csv").disabled = false;
      byId<HTMLButtonElement>("pg-download-turn-json").disabled = false;
      changed();
    });
    for (const button of this.section.querySelectorAll<HTMLButtonElement>("[data-scroll]")) {
      button.addEventListener("click", () => byId(button.dataset.scroll ?? "").scrollIntoView({ block: "start", behavior: "smooth" }));
    }
    byId("pg-download-csv").addEventListener("click", () => {
      const run = this.gait.run;
      if (run !== undefined) this.exportStatus(`Saved ${saveText(gaitCsv(run.response), "gaitlab-parallelogram-gait.csv", "text/csv")} (one line per sample, SI units).`);
    });
    byId("pg-download-gait-json").addEventListener("click", () => {
      const run = this.gait.run;
      if (run !== undefined) this.exportStatus(`Saved ${saveText(JSON.stringify(run, null, 1), "gaitlab-parallelogram-gait.json", "application/json")} (the request and the core's whole response).`);
    });
    byId("pg-download-config-json").addEventListener("click", () => {
      const solved = this.config.solved;
      if (solved !== undefined) this.exportStatus(`Saved ${saveText(JSON.stringify(solved, null, 1), "gaitlab-parallelogram-configuration.json", "application/json")} (the request and the core's response).`);
    });
    byId("pg-download-turn-csv").addEventListener("click", () => {
      const run = this.turn.run;
      if (run !== undefined) this.exportStatus(`Saved ${saveText(turnCsv(run.response), "gaitlab-parallelogram-turn.csv", "text/csv")} (one line per sample, SI units).`);
    });
    byId("pg-download-turn-json").addEventListener("click", () => {
      const run = this.turn.run;
      if (run !== undefined) this.exportStatus(`Saved ${saveText(JSON.stringify(run, null, 1), "gaitlab-parallelogram-turn.json", "application/json")} (the request and the core's whole response).`);
    });
    byId("pg-copy-link").addEventListener("click", () => void this.copyLink());
  }

  /** Loads the preset and the catalogue; the explorer solves once the page is shown. */
  async start(): Promise<void> {
    const [preset, catalogue] = await Promise.all([this.core.call("parallelogram_preset", null), this.core.call("list_actuators", null)]);
    this.preset = preset;
    this.gait.start(preset, catalogue.actuators);
    this.turn.start(catalogue.actuators);
    const m = preset.model;
    byId("pg-preset-info").textContent =
      `The preset: levers l = ${fixed(m.dimensions_m.l * 1000, 0)} mm, ankle pivot n = ${fixed(m.dimensions_m.n * 1000, 0)} mm up and h = ${fixed(m.dimensions_m.h * 1000, 0)} mm ahead of the sole centre, ` +
      `soles ${fixed(m.sole_length_m * 1000, 0)} mm long, α and β within ±${fixed((m.angle_range_rad[1] ?? 0) * (180 / Math.PI), 0)}°, strokes ${fixed((m.stroke_range_m[0] ?? 0) * 1000, 0)}–${fixed((m.stroke_range_m[1] ?? 0) * 1000, 0)} mm, ` +
      `${fixed(preset.total_mass_kg * 1000, 0)} g in all (the paper's bought parts: L12 56 g, HS-645MG 55 g, HS-82MG 19 g, two 159 g batteries; our dimensions), standing base height ${fixed(preset.base_height_m * 1000, 0)} mm.`;
    this.section.dataset.ready = "1";
    this.started = true;
  }

  /** The router shows the page: restores a `#/parallelogram?s=…` link, or runs the defaults the first time. */
  async show(hash: string): Promise<void> {
    if (!this.started || this.preset === undefined) return;
    const param = stateParam(hash);
    if (param !== null && param !== this.param) {
      const decoded = await decodeParallelogram(param);
      if ("error" in decoded) {
        this.errors.show({ title: "The link cannot be read", detail: `The link's state was ignored: ${decoded.error}.` }, SOURCE);
      } else {
        this.param = param;
        const first = !this.shownOnce;
        this.shownOnce = true;
        this.restore(decoded, first);
        return;
      }
    }
    if (!this.shownOnce) {
      this.shownOnce = true;
      this.config.start(this.preset);
      this.gait.show();
      this.turn.refresh();
      return;
    }
    void this.syncUrl();
  }

  private restore(input: ParallelogramInput, first: boolean): void {
    if (this.preset === undefined) return;
    this.config.write(input.config);
    this.gait.write(input.gait);
    this.turn.write(input.turn);
    if (first) this.config.start(this.preset);
    else this.config.refresh();
    this.gait.refresh();
    this.turn.refresh();
  }

  private input(): ParallelogramInput {
    const gait = this.gait.read();
    const turn = this.turn.read();
    return {
      config: this.config.request(),
      gait: "request" in gait ? gait.request : (this.gait.run?.request ?? {}),
      turn: "request" in turn ? turn.request : (this.turn.run?.request ?? {}),
    };
  }

  private permalink(): string {
    return `${location.origin}${location.pathname}${location.search}#/parallelogram?s=${this.param ?? ""}`;
  }

  /** Keeps the address bar (and the permalink box) on the inputs last run. */
  private async syncUrl(): Promise<void> {
    const current = this.linking.next();
    // No link while the inputs' one is encoded: a link opened meanwhile (even the last one) is restored.
    // The box says so (`data-pending`) until the newest link is in it.
    this.param = null;
    const box = byId<HTMLInputElement>("pg-permalink");
    box.dataset.pending = "";
    const param = await encodeParallelogram(this.input());
    if (!current()) return; // A newer link is on its way.
    this.param = param;
    box.value = this.permalink();
    delete box.dataset.pending;
    byId<HTMLButtonElement>("pg-copy-link").disabled = false;
    byId<HTMLButtonElement>("pg-download-config-json").disabled = this.config.solved === undefined;
    if (location.hash.startsWith("#/parallelogram")) history.replaceState(null, "", `#/parallelogram?s=${this.param}`);
  }

  private async copyLink(): Promise<void> {
    if (await copyText(this.permalink())) this.exportStatus("Copied the link: it restores every input of the three sections and re-runs them.");
    else {
      byId<HTMLInputElement>("pg-permalink").select();
      this.exportStatus("The clipboard is not available here: the link is selected in the box.");
    }
  }

  private exportStatus(text: string): void {
    byId("pg-export-status").textContent = text;
  }
}
