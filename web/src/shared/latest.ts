// Latest request wins: the one scheduler behind every input that asks the
// core for something. Inputs call `soon()` (after a pause in typing) or
// `now()`; at most one run is in flight, a run asked for meanwhile waits and
// starts when the one in flight ends (however many were asked for, one), and
// the run in flight can tell it went stale, so an old answer is never drawn
// over a newer input.
//
//   const runs = new LatestRequest(async (run) => {
//     const answer = await core.call("…", request);
//     if (run.stale()) return; // a newer input is waiting: draw nothing
//     draw(answer);
//   });
//   input.addEventListener("input", () => runs.soon());
//
// Work that needs no queue (loading a robot, say: the newest load wins, the
// older ones just stop) takes a ticket from `Latest` instead.

/**
 * How long the inputs must rest before a debounced run starts (ms): long
 * enough that typing "0.45" or dragging a slider sends one request, not one
 * per keystroke, short enough to feel live. Every page uses this one value;
 * runs that are cheap and must follow a slider (forward kinematics, the
 * configuration explorer) start at once with `now()` instead.
 */
export const DEBOUNCE_MS = 350;

/** What a run can ask about itself while it waits on the core. */
export interface Run {
  /** A newer run is waiting, or `reset()` was called since this one began: show nothing of it. */
  stale(): boolean;
  /** `reset()` was called since this one began (what it computed belongs to something else). */
  cancelled(): boolean;
}

/** Tickets for latest-wins work without a queue: only the newest ticket is current. */
export class Latest {
  private epoch = 0;

  /** A new ticket; every older one stops being current. Returns whether this one still is. */
  next(): () => boolean {
    this.epoch += 1;
    const epoch = this.epoch;
    return () => epoch === this.epoch;
  }
}

export class LatestRequest {
  private timer: ReturnType<typeof setTimeout> | undefined;
  private inFlight = false;
  private waiting = false;
  private readonly tickets = new Latest();
  private current: () => boolean = this.tickets.next();

  constructor(
    private readonly task: (run: Run) => Promise<void> | void,
    private readonly delayMs = DEBOUNCE_MS,
  ) {}

  /** Runs after the inputs have rested for the debounce (each call restarts it). */
  soon(): void {
    this.cancel();
    this.timer = setTimeout(() => this.now(), this.delayMs);
  }

  /** Runs now, or as soon as the run in flight ends (which then reads as stale). */
  now(): void {
    this.cancel();
    if (this.inFlight) {
      this.waiting = true;
      return;
    }
    void this.start();
  }

  /** Forgets a debounced run that has not started. */
  cancel(): void {
    if (this.timer !== undefined) clearTimeout(this.timer);
    this.timer = undefined;
  }

  /**
   * Marks every run begun so far as cancelled (and stale), e.g. when the
   * robot they were for is replaced; returns whether nothing has been reset
   * since, for work done outside a run.
   */
  reset(): () => boolean {
    this.current = this.tickets.next();
    return this.current;
  }

  /** Whether a run is in flight. */
  get busy(): boolean {
    return this.inFlight;
  }

  private async start(): Promise<void> {
    this.inFlight = true;
    this.waiting = false;
    const current = this.current;
    const run: Run = {
      stale: () => this.waiting || !current(),
      cancelled: () => !current(),
    };
    try {
      await this.task(run);
    } finally {
      this.inFlight = false;
      if (this.waiting) this.now();
    }
  }
}
