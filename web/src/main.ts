// The calculator page's shell: hash routing between pages, the core's status,
// and start-up. Every number on the page comes from the WASM core, which runs
// in a worker; the page never calls the server.
import "./style.css";
import { ActuatorsPage } from "./actuators/page";
import { CoreClient } from "./core";
import { ErrorBox } from "./shared/errors";
import { GaitPage } from "./gait/page";
import { ParallelogramPage } from "./parallelogram/page";
import { RobotPage } from "./robot/page";
import { StabilityPage } from "./stability/page";

/** Pages that exist; the others are listed in the navigation as planned. */
const ROUTES = ["robot", "gait", "stability", "actuators", "parallelogram"] as const;
type Route = (typeof ROUTES)[number];

/** The page a hash names: `#/gait?s=…` is the Gait page with a state (`#/actuators?s=…` the Actuators page's, `#/parallelogram?s=…` the Parallelogram page's). */
function currentRoute(): Route {
  const name = location.hash.replace(/^#\/?/, "").split("?")[0] ?? "";
  return (ROUTES as readonly string[]).includes(name) ? (name as Route) : "robot";
}

let gaitPage: GaitPage | undefined;
let stabilityPage: StabilityPage | undefined;
let actuatorsPage: ActuatorsPage | undefined;
let parallelogramPage: ParallelogramPage | undefined;
let shownRoute: Route | undefined;

function route(errors: ErrorBox): void {
  const active = currentRoute();
  if (!location.hash.startsWith(`#/${active}`)) history.replaceState(null, "", `#/${active}`);
  for (const page of document.querySelectorAll<HTMLElement>("section.page")) {
    page.hidden = page.id !== `page-${active}`;
  }
  for (const link of document.querySelectorAll<HTMLAnchorElement>("a[data-route]")) {
    if (link.dataset.route === active) link.setAttribute("aria-current", "page");
    else link.removeAttribute("aria-current");
  }
  // A problem belongs to the page that raised it.
  if (shownRoute !== undefined && shownRoute !== active) errors.clear();
  shownRoute = active;
  if (active === "gait") void gaitPage?.show(location.hash);
  else gaitPage?.hide();
  if (active === "stability") stabilityPage?.show();
  if (active === "actuators") void actuatorsPage?.show(location.hash);
  if (active === "parallelogram") void parallelogramPage?.show(location.hash);
}

async function main(): Promise<void> {
  const errors = new ErrorBox();
  window.addEventListener("hashchange", () => route(errors));
  route(errors);
  const status = document.getElementById("core-status");
  const core = new CoreClient();
  try {
    const health = await core.call("health", null);
    if (status !== null) {
      status.textContent = `WebAssembly core v${health.version} · running locally`;
      status.classList.add("ready");
    }
    const gait = new GaitPage(core, errors);
    const robot = new RobotPage(core, errors, (model, label) => gait.addModel(model, label));
    const stability = new StabilityPage(core, errors, () => gait.input());
    const actuators = new ActuatorsPage(core, errors, () => gait.input());
    const parallelogram = new ParallelogramPage(core, errors);
    await Promise.all([robot.start(), gait.start(), stability.start(), actuators.start(), parallelogram.start()]);
    gaitPage = gait;
    stabilityPage = stability;
    actuatorsPage = actuators;
    parallelogramPage = parallelogram;
    if (currentRoute() === "gait") void gait.show(location.hash);
    if (currentRoute() === "stability") stability.show();
    if (currentRoute() === "actuators") void actuators.show(location.hash);
    if (currentRoute() === "parallelogram") void parallelogram.show(location.hash);
  } catch (error) {
    if (status !== null) {
      status.textContent = "WebAssembly core unavailable";
      status.classList.add("failed");
    }
    const problem =
      error !== null && typeof error === "object" && "problem" in error
        ? (error as { problem: { title: string; detail: string } }).problem
        : { title: "The page could not start", detail: String(error) };
    errors.show(problem, "start");
  }
}

void main();
