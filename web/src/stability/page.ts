// The Stability page: four sections on one numerical core, each its own
// module — the plan check (ZMP, capture point and multibody ZMP against the
// support polygons, `stability/plan.ts`), F/T sensors (CoPs and ZMP from a
// CSV, `stability/ft.ts`), the static slope check (`stability/static.ts`)
// and the push test on the checked plan (`stability/push.ts`). Each shows
// its problems in the shared error box under its own source.
import type { CoreClient } from "../core";
import { byId } from "../shared/dom";
import type { ErrorBox } from "../shared/errors";
import type { GaitInput } from "../gait/state";
import { FtSection } from "./ft";
import { Models, PlanCheck } from "./plan";
import { PushSection } from "./push";
import { StaticSection } from "./static";

export class StabilityPage {
  private readonly plan: PlanCheck;
  private readonly push: PushSection;
  private readonly statics: StaticSection;
  private started = false;

  constructor(core: CoreClient, errors: ErrorBox, gaitInput: () => GaitInput | undefined) {
    const models = new Models(core);
    let check: PlanCheck | undefined;
    this.push = new PushSection(core, errors, () => check?.instantTime());
    check = new PlanCheck(core, errors, models, gaitInput, (plan) => this.push.setPlan(plan));
    this.plan = check;
    new FtSection(core, errors);
    this.statics = new StaticSection(core, errors);
    byId("stab-time").addEventListener("input", () => this.push.syncCursor());
    for (const button of document.querySelectorAll<HTMLButtonElement>("#page-stability [data-scroll]")) {
      button.addEventListener("click", () => byId(button.dataset.scroll ?? "").scrollIntoView({ block: "start", behavior: "smooth" }));
    }
  }

  async start(): Promise<void> {
    await this.statics.start();
    this.started = true;
  }

  /** The router shows the page. */
  show(): void {
    if (!this.started) return;
    this.plan.show();
    this.statics.show();
  }
}
