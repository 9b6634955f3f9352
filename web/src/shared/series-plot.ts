// The Stability page's plots against time (uPlot, canvas): margins, CoPs,
// forces, friction and push errors. One `SeriesPlot` is one card like the
// Gait page's (title, caption, the plot, the values at the cursor); the
// plots of one section share a cursor (`syncKey`) and report the sample
// under it, so the section can move its instant there. Horizontal lines
// (zero, the required margin, utilisation 1), shaded value zones (outside,
// under the required margin), time bands (saturation) and a support-phase
// ribbon are drawn under the curves. The x axis is time unless `decor.x`
// names another (the Actuators page plots a knee drive against the knee
// angle). An area between two curves can be shaded (the Parallelogram
// page's support interval). Display code only: every value comes from the
// core.
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import { html, lineSwatch } from "./dom";
import { fixed } from "./format";

export interface PlotSeries {
  label: string;
  color: string;
  width?: number;
  dash?: number[];
  /** One value per time sample, in display units; null leaves a gap. */
  values: ArrayLike<number | null>;
}

export interface PlotDecor {
  /** Horizontal lines (display units). */
  hLines?: readonly { value: number; color: string; dash?: number[] }[];
  /** Value ranges shaded across the whole plot (display units). */
  zones?: readonly { from: number; to: number; fill: string }[];
  /** Time ranges shaded over the whole height (s). */
  bands?: readonly { t0: number; t1: number; fill: string }[];
  /** Time ranges drawn as a thin strip along the top (support phases) (s). */
  ribbon?: readonly { t0: number; t1: number; fill: string }[];
  /** Vertical lines (s). */
  vLines?: readonly { t: number; color: string; dash?: number[] }[];
  /** Areas shaded between two of the series (indices into the series list): an interval that moves with time. */
  fills?: readonly { upper: number; lower: number; fill: string }[];
  /** Keep these values inside the y range (display units). */
  include?: readonly number[];
  /** A fixed y range (display units) instead of the data's: curves that run off to infinity are clipped. */
  yRange?: readonly [number, number];
  /** The x axis when it is not time: its axis title, the symbol and unit of the cursor readout, its decimals. */
  x?: { label: string; symbol: string; unit: string; digits: number };
}

export interface PlotEvents {
  /** The cursor is over sample `k` (null: it left). */
  hover?: (k: number | null) => void;
  /** A click at sample `k`. */
  pick?: (k: number) => void;
}

const FONT = 'system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, "Noto Sans", "Liberation Sans", sans-serif';
const AXIS: uPlot.Axis = {
  stroke: "#5a6270",
  font: `11px ${FONT}`,
  labelFont: `12px ${FONT}`,
  grid: { stroke: "#eceef2", width: 1 },
  ticks: { stroke: "#cfd4dc", width: 1, size: 4 },
};

export class SeriesPlot {
  readonly card: HTMLElement;
  private readonly host: HTMLElement;
  private readonly values: HTMLElement;
  private readonly heading: HTMLElement;
  private u: uPlot | undefined;
  private marker: HTMLDivElement | undefined;
  private t: ArrayLike<number> = [];
  private xAxis: { symbol: string; unit: string; digits: number } = { symbol: "t", unit: " s", digits: 3 };
  private cells: { text: Text; column: ArrayLike<number | null> }[] = [];
  private timeText: Text | undefined;
  private digits = 1;
  private instant: number | null = null;
  private hovered: number | null = null;

  constructor(
    container: HTMLElement,
    readonly id: string,
    title: string,
    caption: string,
    private readonly events: PlotEvents,
    private readonly syncKey: string,
    private readonly height = 210,
  ) {
    this.heading = html("strong", { text: title });
    this.host = html("div", { className: "uplot-host" });
    this.values = html("div", { className: "plot-values" });
    this.card = html("figure", { className: "plot-card" }, html("figcaption", {}, this.heading, ` · ${caption}`), this.host, this.values);
    this.card.dataset.plot = id;
    this.card.hidden = true;
    container.append(this.card);
    new ResizeObserver(() => this.resize()).observe(this.host);
  }

  /** Draws the series against `t` (s); an empty list hides the card. */
  set(t: ArrayLike<number>, series: readonly PlotSeries[], yLabel: string, digits: number, decor: PlotDecor = {}): void {
    this.u?.destroy();
    this.u = undefined;
    this.t = t;
    this.digits = digits;
    this.card.hidden = series.length === 0 || t.length === 0;
    this.card.dataset.series = String(this.card.hidden ? 0 : series.length);
    if (this.card.hidden) {
      this.values.replaceChildren();
      return;
    }
    const { hLines = [], zones = [], bands = [], ribbon = [], vLines = [], include = [], yRange, fills = [] } = decor;
    this.xAxis = decor.x === undefined ? { symbol: "t", unit: " s", digits: 3 } : decor.x;
    const opts: uPlot.Options = {
      width: Math.max(this.host.clientWidth, 200),
      height: this.height,
      scales: {
        x: { time: false },
        y: {
          range: (_u, min, max) => {
            if (yRange !== undefined) return [yRange[0], yRange[1]];
            const lo = Math.min(min, ...include);
            const hi = Math.max(max, ...include);
            const pad = (hi - lo) * 0.06 || Math.abs(hi) * 0.1 || 1;
            return [lo - pad, hi + pad];
          },
        },
      },
      axes: [
        { ...AXIS, label: decor.x?.label ?? "t [s]", size: 28, labelSize: 16, labelGap: 0 },
        { ...AXIS, label: yLabel, size: 54, labelSize: 18, labelGap: 0 },
      ],
      series: [
        { label: "t" },
        ...series.map((s) => ({ label: s.label, stroke: s.color, width: s.width ?? 1.6, dash: s.dash ?? [], points: { show: false }, spanGaps: false })),
      ],
      legend: { show: false },
      bands: fills.map((f) => ({ series: [f.upper + 1, f.lower + 1] as [number, number], fill: f.fill })),
      cursor: { y: false, sync: { key: this.syncKey, setSeries: false }, drag: { x: true, y: false }, points: { show: false } },
      hooks: {
        drawClear: [
          (u) => {
            const { left, top, width, height } = u.bbox;
            const ctx = u.ctx;
            ctx.save();
            for (const zone of zones) {
              const y0 = Math.max(Math.min(u.valToPos(zone.from, "y", true), top + height), top);
              const y1 = Math.max(Math.min(u.valToPos(zone.to, "y", true), top + height), top);
              if (Math.abs(y1 - y0) < 0.5) continue;
              ctx.fillStyle = zone.fill;
              ctx.fillRect(left, Math.min(y0, y1), width, Math.abs(y1 - y0));
            }
            for (const band of bands) {
              const x0 = Math.max(u.valToPos(band.t0, "x", true), left);
              const x1 = Math.min(u.valToPos(band.t1, "x", true), left + width);
              if (x1 <= x0) continue;
              ctx.fillStyle = band.fill;
              ctx.fillRect(x0, top, x1 - x0, height);
            }
            const strip = 5 * uPlot.pxRatio;
            for (const part of ribbon) {
              const x0 = Math.max(u.valToPos(part.t0, "x", true), left);
              const x1 = Math.min(u.valToPos(part.t1, "x", true), left + width);
              if (x1 <= x0) continue;
              ctx.fillStyle = part.fill;
              ctx.fillRect(x0, top, x1 - x0, strip);
            }
            ctx.restore();
          },
        ],
        draw: [
          (u) => {
            const { left, top, width, height } = u.bbox;
            const ctx = u.ctx;
            ctx.save();
            ctx.lineWidth = 1.2 * uPlot.pxRatio;
            for (const line of hLines) {
              const y = u.valToPos(line.value, "y", true);
              if (y < top || y > top + height) continue;
              ctx.strokeStyle = line.color;
              ctx.setLineDash((line.dash ?? [5, 4]).map((d) => d * uPlot.pxRatio));
              ctx.beginPath();
              ctx.moveTo(left, Math.round(y) + 0.5);
              ctx.lineTo(left + width, Math.round(y) + 0.5);
              ctx.stroke();
            }
            for (const line of vLines) {
              const x = u.valToPos(line.t, "x", true);
              if (x < left || x > left + width) continue;
              ctx.strokeStyle = line.color;
              ctx.setLineDash((line.dash ?? [4, 3]).map((d) => d * uPlot.pxRatio));
              ctx.beginPath();
              ctx.moveTo(Math.round(x) + 0.5, top);
              ctx.lineTo(Math.round(x) + 0.5, top + height);
              ctx.stroke();
            }
            ctx.restore();
          },
        ],
        setCursor: [(u) => this.onCursor(u)],
        setScale: [() => this.placeMarker()],
      },
    };
    const data: uPlot.AlignedData = [Float64Array.from(t), ...series.map((s) => Array.from(s.values as ArrayLike<number | null>))];
    const u = new uPlot(opts, data, this.host);
    this.u = u;
    const marker = html("div", { className: "plot-time-marker" });
    marker.hidden = true;
    u.over.append(marker);
    this.marker = marker;
    u.over.addEventListener("click", () => {
      const idx = u.cursor.idx;
      if (idx != null) this.events.pick?.(idx);
    });
    this.buildValues(series);
    this.placeMarker();
    this.showValues(this.hovered ?? this.instant ?? 0);
  }

  /** Hides the card. */
  clear(): void {
    this.set([], [], "", 1);
  }

  /** Moves the instant's marker to sample `k` (null hides it). */
  setInstant(k: number | null): void {
    this.instant = k;
    this.placeMarker();
    if (this.hovered === null && k !== null) this.showValues(k);
  }

  /** Whether the canvas is drawn (for the page's self-description). */
  get drawn(): boolean {
    return this.u !== undefined;
  }

  private buildValues(series: readonly PlotSeries[]): void {
    this.timeText = document.createTextNode(`${this.xAxis.symbol} = —`);
    this.cells = [];
    const groups: HTMLElement[] = [html("span", { className: "pv-time" }, this.timeText)];
    for (const s of series) {
      const text = document.createTextNode("—");
      this.cells.push({ text, column: s.values });
      groups.push(html("span", { className: "pv", title: s.label }, lineSwatch(s.color, s.dash ?? []), html("span", { className: "pv-label", text: s.label }), html("span", { className: "pv-value" }, text)));
    }
    this.values.replaceChildren(...groups);
  }

  private showValues(k: number): void {
    const t = this.t[Math.min(k, this.t.length - 1)];
    const { symbol, unit, digits } = this.xAxis;
    if (this.timeText !== undefined) this.timeText.data = t === undefined ? `${symbol} = —` : `${symbol} = ${fixed(t, digits)}${unit}`;
    for (const cell of this.cells) {
      const v = k < cell.column.length ? cell.column[k] : undefined;
      cell.text.data = v == null || !Number.isFinite(v) ? "—" : fixed(v, this.digits);
    }
  }

  private placeMarker(): void {
    const { u, marker } = this;
    if (u === undefined || marker === undefined) return;
    const t = this.instant === null ? undefined : this.t[Math.min(this.instant, this.t.length - 1)];
    const x = t === undefined ? Number.NaN : u.valToPos(t, "x");
    const inside = Number.isFinite(x) && x >= 0 && x <= u.over.clientWidth;
    marker.hidden = !inside;
    if (inside) marker.style.transform = `translateX(${x.toFixed(1)}px)`;
  }

  private onCursor(u: uPlot): void {
    const left = u.cursor.left ?? -1;
    const k = left < 0 ? null : (u.cursor.idx ?? null);
    if (k === this.hovered) return;
    this.hovered = k;
    this.showValues(k ?? this.instant ?? 0);
    // Only the plot under the pointer reports; the synced ones just follow.
    if (u.over.matches(":hover") || k === null) this.events.hover?.(k);
  }

  private resize(): void {
    const width = this.host.clientWidth;
    if (this.u !== undefined && width > 0 && Math.abs(this.u.width - width) > 1) this.u.setSize({ width, height: this.height });
    this.placeMarker();
  }
}
