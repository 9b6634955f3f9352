#!/usr/bin/env node
// Drives Debian's chromium (never a downloaded browser) over the calculator
// page's Gait view, the way a user would:
//
//   node tests/browser/gait-page.mjs <baseUrl> <screenshotPath>
//
// It opens <baseUrl>/#/gait, cuts the network off (every plan is computed by
// the WASM core in a worker), clicks the Şanlıtürk & Kocabaş 2024 preset and runs it, and
// checks that the uPlot canvases, the x–y plane and the diagnostics (a max
// ZMP error value) are drawn. The preset asks for Newton CoM IK: the joint
// plot must be drawn (inked canvas, one value-row entry per joint, half as
// many for one leg), the walking figure's side view must be drawn by
// forward kinematics (more than 4 leg segments, not the 2 straight legs),
// and moving the time slider must change its geometry. It then switches to
// CCGD and reads its mean iterations in the diagnostics (the comparison
// below is solved with CCGD too). It then enters an invalid step count (the
// error box must name /walk/steps and the field must be highlighted), puts
// it back, selects a comparison generator and checks that both plans are
// plotted (twice the curves, two diagnostics columns), downloads the
// comparison's JSON and CSV (names and first bytes checked). It takes a full-page
// screenshot, goes back online, opens the permalink in a new page, checks
// every input is restored and both plans are planned again, and plans a
// 100-step walk there (its time is reported, never asserted). It prints one
// JSON line. It fails (exit 1, reason on stderr) on any request to another
// host, any request to the API, any console error or warning, any page
// error, a missing drawing, or a wait longer than 15 s.
import { mkdir, readFile } from "node:fs/promises";
import path from "node:path";
import { WAIT_MS, fail, finish, launch, main, start } from "./harness.mjs";

const { baseUrl, screenshotPath } = start("gait-page", 150_000);

/** Every input of the form, by JSON pointer (and plan): what a permalink must restore. */
function formState(page) {
  return page.$$eval("#page-gait [data-pointer]", (nodes) =>
    Object.fromEntries(nodes.map((node) => [`${node.dataset.plan ?? ""}${node.id ? `#${node.id}` : ""}${node.dataset.pointer}`, node.value])),
  );
}

/** Waits until the page has computed more than `before` plans and is idle. */
async function waitForPlans(page, before, what) {
  try {
    await page.waitForFunction(
      (n) => {
        const section = document.querySelector("#page-gait");
        const state = document.querySelector("#gait-status")?.dataset.state;
        return Number(section?.dataset.plans ?? 0) > n && (state === "ready" || state === "failed");
      },
      before,
      { timeout: WAIT_MS },
    );
  } catch {
    const status = await page.textContent("#gait-status");
    await fail(`${what}: no plan within ${WAIT_MS / 1000} s (status: ${status})`);
  }
  return Number(await page.getAttribute("#page-gait", "data-plans"));
}

async function plansOf(page) {
  return Number((await page.getAttribute("#page-gait", "data-plans")) ?? 0);
}

async function run() {
  const { context, page, watch, guards } = await launch(baseUrl, { acceptDownloads: true });
  await page.goto(new URL("#/gait", baseUrl).href, { waitUntil: "load", timeout: WAIT_MS });
  await page.waitForSelector("#page-gait:not([hidden])", { state: "attached" });
  await page.waitForSelector('button[data-preset="sanliturk-kocabas-2024"]');
  await page.waitForSelector('#gait-robot option[value="preset:itu-biped"]', { state: "attached" });
  // The first visit plans the first preset by itself: let that land.
  await waitForPlans(page, 0, "the first visit");

  // From here on the server is unreachable: planning must not need it.
  await context.setOffline(true);

  let before = await plansOf(page);
  await page.click('button[data-preset="sanliturk-kocabas-2024"]');
  await page.click("#gait-run");
  await waitForPlans(page, before, "Şanlıtürk & Kocabaş 2024");
  const steps = await page.inputValue('[data-pointer="/walk/steps"]');
  const robot = await page.inputValue("#gait-robot");
  const comHeight = await page.inputValue('[data-pointer="/com_height_m"]');
  if (steps !== "6" || robot !== "preset:itu-biped" || comHeight !== "450") {
    await fail(`the Şanlıtürk & Kocabaş 2024 preset set steps ${steps}, robot ${robot}, CoM height ${comHeight} mm`);
  }
  const canvases = await page.$$eval("#gait-time-plots .plot-card:not([hidden]) .uplot canvas", (nodes) =>
    nodes.filter((c) => c.width > 0 && c.height > 0).length,
  );
  if (canvases < 5) await fail(`${canvases} uPlot canvases drawn, expected 5 (four plots and the joint angles)`);
  const inked = await page.$eval("#gait-time-plots .plot-card[data-plot='x'] canvas", (canvas) => {
    const ctx = canvas.getContext("2d");
    const { data } = ctx.getImageData(0, 0, canvas.width, canvas.height);
    let dark = 0;
    for (let i = 0; i < data.length; i += 4) if (data[i + 3] > 0 && data[i] < 90 && data[i + 1] < 90 && data[i + 2] < 90) dark += 1;
    return dark;
  });
  if (inked < 200) await fail(`the x(t) canvas has ${inked} dark pixels: no CoM curve`);
  const footprints = await page.$$eval("#gait-plane .footprint", (nodes) => nodes.length);
  if (footprints !== 8) await fail(`the plane shows ${footprints} footprints, expected 8 (2 initial + 6 steps)`);
  const maxZmpError = (await page.textContent("#gait-diagnostics-table tbody tr:nth-child(2) td"))?.trim() ?? "";
  if (!/\d/.test(maxZmpError)) await fail(`the diagnostics show no max ZMP error: "${maxZmpError}"`);
  const seriesOne = Number(await page.getAttribute("#page-gait", "data-series"));
  if (seriesOne !== 4) await fail(`x(t) draws ${seriesOne} curves for one plan, expected 4`);
  const figure = await page.$$eval("#gait-side .leg, #gait-side .com-marker", (nodes) => nodes.length);
  if (figure < 3) await fail("the walking figure draws no legs or CoM");

  // Joint trajectories by CoM IK (the preset asks for Newton).
  const ikMethod = await page.inputValue("#gait-com-ik");
  if (ikMethod !== "newton") await fail(`the Şanlıtürk & Kocabaş 2024 preset set CoM IK "${ikMethod}", not newton`);
  const robotJoints = Number(/(\d+) joints/.exec((await page.textContent("#gait-robot-info")) ?? "")?.[1] ?? Number.NaN);
  const joints = Number(await page.getAttribute("#page-gait", "data-joint-series"));
  if (joints !== robotJoints) await fail(`the joint plot draws ${joints} curves, expected ${robotJoints} (one per joint of the ITU Biped)`);
  const jointCard = "#gait-time-plots .plot-card[data-plot='joints']";
  const jointInk = await page.$eval(`${jointCard}:not([hidden]) .uplot canvas`, (canvas) => {
    if (canvas.width === 0 || canvas.height === 0) return 0;
    const { data } = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height);
    let coloured = 0;
    for (let i = 0; i < data.length; i += 4) {
      const [r, g, b, a] = [data[i], data[i + 1], data[i + 2], data[i + 3]];
      if (a > 0 && Math.max(r, g, b) - Math.min(r, g, b) > 60) coloured += 1;
    }
    return coloured;
  });
  if (jointInk < 300) await fail(`the joint-angle canvas has ${jointInk} coloured pixels: no joint curves`);
  const jointEntries = await page.$$eval(`${jointCard} .plot-values .pv`, (nodes) => nodes.map((node) => node.title));
  if (jointEntries.length !== joints) await fail(`the joint plot's values row has ${jointEntries.length} entries for ${joints} joints`);
  await page.selectOption(`${jointCard} select[data-control="leg"]`, "left");
  const leftEntries = await page.$$eval(`${jointCard} .plot-values .pv`, (nodes) => nodes.map((node) => node.title));
  if (leftEntries.length !== joints / 2 || !leftEntries.every((name) => name.startsWith("l_"))) await fail(`the left leg shows ${leftEntries.join(", ")}`);
  await page.selectOption(`${jointCard} select[data-control="show"]`, "qd");
  const velocityAxis = await page.textContent(`${jointCard} .plot-values .pv-unit`);
  if (velocityAxis !== "[°/s]") await fail(`the joint velocities are shown in ${velocityAxis}`);
  await page.selectOption(`${jointCard} select[data-control="show"]`, "q");
  await page.selectOption(`${jointCard} select[data-control="leg"]`, "all");

  // The walking figure by forward kinematics: the robot's links, and they move with the slider.
  const fkDrawn = (k) =>
    page.waitForFunction(
      (k) => {
        const svg = document.querySelector("#gait-side");
        return svg?.dataset.legs === "fk" && svg.dataset.fkSample === svg.dataset.sample && (k === null || svg.dataset.sample === String(k));
      },
      k,
      { timeout: WAIT_MS },
    );
  const legGeometry = () =>
    page.$$eval("#gait-side .leg-bone", (lines) =>
      lines.filter((l) => l.dataset.side === "left" || l.dataset.side === "right").map((l) => ["x1", "y1", "x2", "y2"].map((a) => l.getAttribute(a)).join(",")),
    );
  try {
    await fkDrawn(null);
  } catch {
    await fail("the walking figure is not drawn by forward kinematics");
  }
  const legsBefore = await legGeometry();
  const figureSegments = legsBefore.length;
  if (figureSegments <= 4) await fail(`the side view draws ${figureSegments} leg segments: not the robot's links`);
  const target = await page.$eval("#gait-time", (slider) => {
    const k = Math.round(Number(slider.max) * 0.3);
    slider.value = String(k);
    slider.dispatchEvent(new Event("input", { bubbles: true }));
    return k;
  });
  try {
    await fkDrawn(target);
  } catch {
    await fail(`the figure was not redrawn by forward kinematics at sample ${target}`);
  }
  const legsAfter = await legGeometry();
  if (legsAfter.join(";") === legsBefore.join(";")) await fail("moving the time slider did not change the legs");

  // CCGD instead of Newton: the diagnostics show its mean iterations.
  const ikRow = (row) => page.$$eval(`#gait-diagnostics-table tr[data-row="${row}"] td`, (cells) => cells.map((cell) => cell.textContent?.trim() ?? ""));
  const [newtonIterations = ""] = await ikRow("ik-iterations");
  before = await plansOf(page);
  await page.selectOption("#gait-com-ik", "ccgd");
  await page.click("#gait-run");
  await waitForPlans(page, before, "Şanlıtürk & Kocabaş 2024 with CCGD");
  const [ccgdMethod = ""] = await ikRow("ik-method");
  const [ccgdIterations = ""] = await ikRow("ik-iterations");
  const [ccgdResidual = ""] = await ikRow("ik-residual");
  if (!ccgdMethod.startsWith("CCGD")) await fail(`the diagnostics name the CoM IK method "${ccgdMethod}"`);
  const ccgdMean = Number(/^(\d+(?:\.\d+)?)/.exec(ccgdIterations)?.[1] ?? Number.NaN);
  if (!(ccgdMean >= 1)) await fail(`the diagnostics show CCGD mean iterations "${ccgdIterations}"`);
  if (!/^\d/.test(ccgdResidual)) await fail(`the diagnostics show the CCGD residual "${ccgdResidual}"`);
  try {
    await fkDrawn(null);
  } catch {
    await fail("the CCGD plan's figure is not drawn by forward kinematics");
  }

  // An invalid input: the core's problem names it, the page highlights it.
  before = await plansOf(page);
  await page.fill('[data-pointer="/walk/steps"]', "0");
  await page.click("#gait-run");
  await page.waitForSelector("#error-box:not([hidden])");
  const errorText = await page.textContent("#error-box");
  if (!errorText.includes("/walk/steps")) await fail(`the error box does not name /walk/steps: ${errorText}`);
  const highlighted = await page.$eval('[data-pointer="/walk/steps"]', (input) => input.closest(".field")?.classList.contains("invalid") === true);
  if (!highlighted) await fail("the steps field is not highlighted");
  await page.fill('[data-pointer="/walk/steps"]', "6");
  await page.click("#gait-run");
  await page.waitForSelector("#error-box[hidden]", { state: "attached" });

  // A second generator, overlaid.
  before = await plansOf(page);
  await page.selectOption("#gait-compare", "preview_control");
  await page.click("#gait-run");
  await page.waitForFunction(() => document.querySelector("#page-gait")?.dataset.series === "8");
  await waitForPlans(page, before, "the comparison");
  const columns = await page.$$eval("#gait-diagnostics-table thead th", (nodes) => nodes.length);
  if (columns !== 3) await fail(`the diagnostics table has ${columns} columns, expected 3 (quantity, two plans)`);
  const values = await page.$$eval("#gait-time-plots .plot-card[data-plot='x'] .plot-values .pv-value", (nodes) => nodes.length);
  if (values !== 8) await fail(`the x(t) readout shows ${values} values, expected 8 (2 plans × 4 curves)`);
  const comparedError = (await page.textContent("#gait-diagnostics-table tbody tr:nth-child(2) td:nth-child(3)"))?.trim() ?? "";
  const comparedIterations = await ikRow("ik-iterations");
  if (comparedIterations.length !== 2 || !comparedIterations.every((text) => /^\d/.test(text))) {
    await fail(`the comparison's CoM IK iterations read ${JSON.stringify(comparedIterations)}`);
  }
  const comparedJoints = Number(await page.getAttribute("#page-gait", "data-joint-series"));
  if (comparedJoints !== 2 * joints) await fail(`the joint plot draws ${comparedJoints} curves for two plans, expected ${2 * joints}`);

  // The animation moves the figure.
  const sideBefore = await page.$eval("#gait-side", (svg) => svg.innerHTML.length + svg.querySelector(".com-marker")?.outerHTML);
  await page.$eval("#gait-time", (slider) => {
    slider.value = String(Math.round(Number(slider.max) * 0.4));
    slider.dispatchEvent(new Event("input", { bubbles: true }));
  });
  const sideAfter = await page.$eval("#gait-side", (svg) => svg.innerHTML.length + svg.querySelector(".com-marker")?.outerHTML);
  if (sideAfter === sideBefore) await fail("moving the time slider did not move the figure");

  // Downloads of the comparison plan (still offline: they are built in the page).
  const downloads = {};
  for (const kind of ["json", "csv"]) {
    const [download] = await Promise.all([page.waitForEvent("download"), page.click(`[data-export="${kind}"][data-plan="compare"]`)]);
    const file = await download.path();
    const text = await readFile(file, "utf8");
    const head = text.slice(0, 40);
    if (kind === "csv" && !text.slice(0, text.indexOf("\n")).includes(",q_r_knee_rad,")) await fail("the CSV has no joint columns (q_r_knee_rad)");
    if (kind === "json" && !text.includes('"joints"')) await fail("the JSON download has no joints");
    downloads[kind] = download.suggestedFilename();
    const expected = `gaitlab-gait-itu-biped-preview_control.${kind}`;
    if (downloads[kind] !== expected) await fail(`the ${kind} download is named ${downloads[kind]}, not ${expected}`);
    if (kind === "csv" ? !head.startsWith("t_s,") : !head.startsWith("{")) await fail(`the ${kind} download starts with ${JSON.stringify(head)}`);
  }

  await mkdir(path.dirname(path.resolve(screenshotPath)), { recursive: true });
  await page.screenshot({ path: screenshotPath, fullPage: true });

  const permalink = await page.inputValue("#gait-permalink");
  if (!permalink.includes("#/gait?s=")) await fail(`the permalink is "${permalink}"`);
  const stateOne = await formState(page);
  const plansOne = await plansOf(page);

  // The permalink, in a new page (online again: the page itself must load).
  await context.setOffline(false);
  const second = await context.newPage();
  watch(second);
  await second.goto(permalink, { waitUntil: "load", timeout: WAIT_MS });
  await waitForPlans(second, 0, "the permalink");
  await second.waitForFunction(() => document.querySelector("#page-gait")?.dataset.series === "8");
  const stateTwo = await formState(second);
  const differences = Object.keys({ ...stateOne, ...stateTwo }).filter((key) => stateOne[key] !== stateTwo[key]);
  if (differences.length > 0) {
    await fail(`the permalink did not restore: ${differences.map((k) => `${k}: "${stateOne[k]}" → "${stateTwo[k]}"`).join(", ")}`);
  }
  const restoredError = (await second.textContent("#gait-diagnostics-table tbody tr:nth-child(2) td"))?.trim() ?? "";
  if (restoredError !== maxZmpError) await fail(`the restored plan's max ZMP error is ${restoredError}, not ${maxZmpError}`);

  // A 100-step walk at 5 ms: about 20,000 samples per plan, two plans.
  let plansTwo = await plansOf(second);
  await second.fill('[data-pointer="/walk/steps"]', "100");
  const started = Date.now();
  await second.click("#gait-run");
  await waitForPlans(second, plansTwo, "the 100-step walk");
  const bigMs = Date.now() - started;
  const bigSamples = await second.$eval("#gait-readouts .readout-sub", (node) => node.textContent);
  if (!/20,3\d\d samples/.test(bigSamples ?? "")) await fail(`the 100-step walk shows "${bigSamples}"`);
  plansTwo = await plansOf(second);

  await finish(guards);

  process.stdout.write(
    `${JSON.stringify({
      ok: true,
      plans: plansOne + plansTwo,
      maxZmpError: { main: maxZmpError, compare: comparedError },
      canvases,
      joints,
      figureSegments,
      ik: { newtonIterations, ccgdIterations, ccgdResidualMm: ccgdResidual },
      footprints,
      series: { one: seriesOne, two: 8 },
      permalinkRestored: Object.keys(stateOne).length,
      downloads,
      bigPlan: { samples: bigSamples, plans: 2, ms: bigMs },
      offlineWhilePlanning: true,
      screenshot: screenshotPath,
      foreignRequests: guards.foreignRequests,
      consoleErrors: guards.consoleErrors,
    })}\n`,
  );
}

main(run);
