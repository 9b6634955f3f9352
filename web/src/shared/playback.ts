// Playing an animation's frames in (scaled) real time, for the Gait and
// Parallelogram pages. The frame shown is the start frame plus the whole
// samples of elapsed time — never accumulated frame by frame — so playback
// keeps time however often the browser paints.

/** What a page animates: its frames and how to show one. */
export interface Frames {
  /** The frame shown now. */
  frame(): number;
  /** The last frame's index (0 or less: nothing to play). */
  last(): number;
  /** Seconds per frame. */
  dt(): number;
  /** Playback speed, × real time. */
  speed(): number;
  /** Shows frame `k`. */
  show(k: number): void;
}

export class Playback {
  private playing: { k0: number; t0: number } | null = null;

  constructor(
    private readonly button: HTMLButtonElement,
    private readonly frames: Frames,
  ) {}

  get active(): boolean {
    return this.playing !== null;
  }

  toggle(): void {
    if (this.playing === null) this.play();
    else this.pause();
  }

  /** Plays from the frame shown (from the start after the last frame). */
  play(): void {
    if (this.frames.last() <= 0) return;
    const k0 = this.frames.frame() >= this.frames.last() ? 0 : this.frames.frame();
    const first = this.playing === null;
    this.playing = { k0, t0: performance.now() };
    this.button.textContent = "Pause";
    this.button.setAttribute("aria-pressed", "true");
    if (first) requestAnimationFrame((now) => this.tick(now));
  }

  pause(): void {
    this.playing = null;
    this.button.textContent = "Play";
    this.button.setAttribute("aria-pressed", "false");
  }

  /** While playing, counts time again from the frame shown (after a jump). */
  restart(): void {
    if (this.playing !== null) this.playing = { k0: this.frames.frame(), t0: performance.now() };
  }

  private tick(now: number): void {
    const playing = this.playing;
    if (playing === null) return;
    const last = this.frames.last();
    if (last <= 0) {
      this.pause();
      return;
    }
    const dt = this.frames.dt();
    const elapsed = (Math.max(now - playing.t0, 0) / 1000) * this.frames.speed();
    const k = dt > 0 ? playing.k0 + Math.floor(elapsed / dt) : last;
    if (k >= last) {
      this.frames.show(last);
      this.pause();
      return;
    }
    if (k !== this.frames.frame()) this.frames.show(k);
    requestAnimationFrame((next) => this.tick(next));
  }
}
