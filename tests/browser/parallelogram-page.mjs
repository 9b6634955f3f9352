#!/usr/bin/env node
// Drives Debian's chromium (never a downloaded browser) over the calculator
// page's Parallelogram view, the way a user would:
//
//   node tests/browser/parallelogram-page.mjs <baseUrl> <screenshotPath>
//
// It opens <baseUrl>/#/parallelogram, waits for the preset and the first
// configuration, then cuts the network off (every number is computed by the
// WASM core in a worker). It moves the slope slider to 8° and checks that
// the α read-out changes and stays finite, that the drawing follows the
// slope, and that the two-pass method's CoG miss after pass 2 is below
// 0.1 mm (the paper's claim). It types an infeasible x_P (150 mm with the
// CoG target at the left foot) and checks that the problem shown names x_P
// and that the page keeps working (a feasible x_P solves again). It runs the
// static gait and checks the animation (the robot's SVG paths, a frame that
// moves with the scrubber, the phase legend), the plots (uPlot canvases),
// a positive minimum margin, the peak loads beside the paper's, and a
// sizing table of four actuators. It runs the turn and checks that a peak
// pad torque is shown, downloads the gait CSV and restores the inputs from
// the permalink. It takes a full-page screenshot and prints one JSON line.
// It fails (exit 1, reason on stderr) on any request to another host, any
// request to the API, any console error or warning, any page error, a
// missing drawing, or a wait longer than 15 s.
import { mkdir, readFile } from "node:fs/promises";
import path from "node:path";
import { WAIT_MS, attr, fail, finish, launch, main, numberOf, start, text, waitFor as waitForStatus } from "./harness.mjs";

const { baseUrl, screenshotPath } = start("parallelogram-page", 150_000);

/** Waits until `fn(arg)` is true, or fails with `what` and the page's status lines. */
const waitFor = (page, fn, arg, what) => waitForStatus(page, fn, arg, what, ["#pg-config-problem", "#pg-gait-status", "#pg-turn-status", "#error-box"]);


const runsOf = async (page, section) => Number(await attr(page, section, "data-runs"));

/** Waits for a section's run after `before` runs. */
async function waitForRun(page, section, before, what) {
  await waitFor(page, ([id, n]) => Number(document.querySelector(id)?.dataset.runs ?? 0) > n, [section, before], what);
}

/** Waits for a gait or turn run after `before` runs, and for it to have ended well. */
async function waitForGood(page, section, status, before, what) {
  await waitFor(
    page,
    ([id, st, n]) => {
      const state = document.querySelector(st)?.dataset.state;
      return Number(document.querySelector(id)?.dataset.runs ?? 0) > n && state === "ready";
    },
    [section, status, before],
    what,
  );
}

/** Sets a number input the way typing does (fill fires `input`). */
async function setNumber(page, selector, value) {
  await page.fill(selector, String(value));
}

/** Moves a range input the way dragging does: its value, then an `input` event. */
async function slide(page, selector, value) {
  await page.$eval(
    selector,
    (slider, v) => {
      slider.value = String(v);
      slider.dispatchEvent(new Event("input", { bubbles: true }));
    },
    value,
  );
}

async function run() {
  const { context, page, guards } = await launch(baseUrl, { acceptDownloads: true });
  await page.goto(new URL("#/parallelogram", baseUrl).href, { waitUntil: "load", timeout: WAIT_MS });
  await page.waitForSelector("#page-parallelogram:not([hidden])", { state: "attached" });
  const navCurrent = await attr(page, 'a[data-route="parallelogram"]', "aria-current");
  if (navCurrent !== "page") await fail("the Parallelogram navigation item is not current");
  if ((await page.$$eval(".site-nav .planned", (nodes) => nodes.filter((n) => n.textContent?.includes("Parallelogram")).length)) !== 0) await fail("the navigation still lists the Parallelogram page as planned");
  // The preset, then the explorer's first configuration.
  await waitFor(page, () => document.querySelector("#page-parallelogram")?.dataset.ready === "1", null, "the preset");
  await waitForRun(page, "#pg-config", 0, "the first configuration");
  if ((await attr(page, "#pg-config", "data-state")) !== "ok") await fail(`the first configuration is ${await attr(page, "#pg-config", "data-state")}: ${await text(page, "#pg-config-problem")}`);
  const preset = await text(page, "#pg-preset-info");
  if (!preset.includes("mm")) await fail(`the preset line reads "${preset}"`);

  // From here on the server is unreachable: nothing may need it.
  await context.setOffline(true);

  // The slope to 8°: α changes and stays finite; the two-pass miss after pass 2 is below 0.1 mm.
  const alphaFlat = Number(await attr(page, "#pg-alpha", "data-rad"));
  const alphaFlatText = await text(page, "#pg-alpha");
  let before = await runsOf(page, "#pg-config");
  await slide(page, "#pg-slope_rad", 8);
  await waitForRun(page, "#pg-config", before, "the configuration at 8°");
  if ((await attr(page, "#pg-config", "data-state")) !== "ok") await fail(`at 8° the configuration is infeasible: ${await text(page, "#pg-config-problem")}`);
  const alphaSlope = Number(await attr(page, "#pg-alpha", "data-rad"));
  const alphaSlopeText = await text(page, "#pg-alpha");
  if (!Number.isFinite(alphaSlope) || !Number.isFinite(numberOf(alphaSlopeText)) || alphaSlope === alphaFlat || alphaSlopeText === alphaFlatText) await fail(`α reads ${alphaFlatText} flat and ${alphaSlopeText} at 8°`);
  if ((await page.inputValue("#pg-slope_rad-number")) !== "8") await fail("the slope's number box does not follow its slider");
  const drawnSlope = Number(await attr(page, "#pg-config-svg", "data-slope-deg"));
  if (Math.abs(drawnSlope - 8) > 1e-6) await fail(`the drawing's slope is ${drawnSlope}°`);
  const pass1 = Number(await attr(page, "#pg-dev1", "data-m"));
  const pass2 = Number(await attr(page, "#pg-dev2", "data-m"));
  const pass2Text = await text(page, "#pg-dev2");
  if (!(Math.abs(pass2) < 1e-4) || !pass2Text.endsWith("µm") || !(Math.abs(numberOf(pass2Text)) < 100)) await fail(`the pass-2 miss reads ${pass2Text} (${pass2} m)`);
  if (!(Math.abs(pass1) > Math.abs(pass2))) await fail(`pass 1 (${pass1} m) is not worse than pass 2 (${pass2} m)`);
  const figure = await page.$$eval("#pg-config-svg", ([svg]) => ({
    levers: svg.querySelectorAll("path.pg-lever").length,
    feet: svg.querySelectorAll("path.pg-foot").length,
    rods: svg.querySelectorAll("path.pg-rod").length,
    cogs: svg.querySelectorAll("circle.pg-part-cog").length,
    labels: [...svg.querySelectorAll("text.pg-part-label")].map((t) => t.textContent),
    com: svg.querySelectorAll(".com-marker").length,
    plumb: svg.querySelectorAll("line.pg-plumb").length,
    target: svg.querySelectorAll(".pg-target").length,
  }));
  if (figure.levers !== 4 || figure.feet !== 2 || figure.rods !== 2 || figure.cogs !== 8 || figure.com !== 1 || figure.plumb !== 1 || figure.target !== 1 || !figure.labels.includes("CHL")) await fail(`the configuration drawing has ${JSON.stringify(figure)}`);
  const loads = await text(page, "#pg-load-ankle");
  if (!loads.includes("N·mm")) await fail(`the static loads read "${loads}"`);

  // An infeasible x_P: the problem names the coordinate; the page goes on.
  await setNumber(page, "#pg-x_t_m-number", 0);
  await waitFor(page, () => document.querySelector("#pg-config")?.dataset.state !== "", null, "x_T = 0");
  before = await runsOf(page, "#pg-config");
  await setNumber(page, "#pg-x_p_m-number", 150);
  await waitForRun(page, "#pg-config", before, "the infeasible x_P");
  await waitFor(page, () => document.querySelector("#pg-config")?.dataset.state === "infeasible", null, "the infeasible state");
  const problem = await text(page, "#pg-config-problem");
  if (!problem.includes("x_P") || !/cannot be reached|outside/.test(problem)) await fail(`the infeasible x_P shows "${problem}"`);
  const errorBox = await text(page, "#error-box");
  if (!errorBox.includes("x_P")) await fail(`the error box reads "${errorBox}"`);
  const marked = await attr(page, "#pg-x_p_m-number", "aria-invalid");
  if (marked === "") await fail("the x_P input is not marked invalid");
  before = await runsOf(page, "#pg-config");
  await setNumber(page, "#pg-x_p_m-number", 40);
  await setNumber(page, "#pg-x_t_m-number", 20);
  await waitFor(page, () => document.querySelector("#pg-config")?.dataset.state === "ok", null, "a feasible x_P again");
  if (!(await page.isHidden("#pg-config-problem"))) await fail("the problem stays after a feasible input");

  // The static gait: run it, see the animation, the plots, the summary and the sizing.
  await page.click('[data-scroll="pg-gait"]');
  await waitForGood(page, "#pg-gait", "#pg-gait-status", 0, "the first gait");
  before = await runsOf(page, "#pg-gait");
  await page.click("#pg-gait-run");
  await waitForGood(page, "#pg-gait", "#pg-gait-status", before, "the gait run by the button");
  const anim = await page.$$eval("#pg-gait-svg", ([svg]) => ({ paths: svg.querySelectorAll("path").length, levers: svg.querySelectorAll("path.pg-lever").length, trail: svg.querySelectorAll("path.pg-trail").length, frame: Number(svg.dataset.frame) }));
  if (anim.paths < 10 || anim.levers !== 4 || anim.trail !== 1) await fail(`the animation draws ${JSON.stringify(anim)}`);
  const maxFrame = Number(await attr(page, "#pg-time", "max"));
  if (!(maxFrame > 100)) await fail(`the scrubber spans ${maxFrame} samples`);
  const mid = Math.round(maxFrame * 0.3);
  await slide(page, "#pg-time", mid);
  await waitFor(page, (k) => Number(document.querySelector("#pg-gait-svg")?.dataset.frame) === k, mid, "the scrubbed frame");
  const phase = Number(await attr(page, "#pg-phase-readout", "data-phase"));
  const phaseText = await text(page, "#pg-phase-readout");
  if (!(phase >= 1 && phase <= 6) || !phaseText.startsWith(`Phase ${phase}`) || phaseText.split("—")[1]?.trim().length < 10) await fail(`the phase readout reads "${phaseText}"`);
  await page.click("#pg-play");
  await waitFor(page, (k) => Number(document.querySelector("#pg-gait-svg")?.dataset.frame) > k, mid, "the animation playing");
  await page.click("#pg-play");
  if ((await attr(page, "#pg-play", "aria-pressed")) !== "false") await fail("the animation does not pause");
  const plots = await page.$$eval("#pg-gait-plots .plot-card:not([hidden])", (cards) => cards.map((c) => ({ id: c.dataset.plot, series: Number(c.dataset.series), canvases: [...c.querySelectorAll("canvas")].filter((x) => x.width > 0).length })));
  if (plots.length < 8 || plots.some((p) => p.canvases < 1 || p.series < 1)) await fail(`the gait plots are ${JSON.stringify(plots)}`);
  const minMargin = Number(await attr(page, "#pg-min-margin", "data-m"));
  const minMarginText = await text(page, "#pg-min-margin");
  if (!(minMargin > 0) || !(numberOf(minMarginText) > 0) || !minMarginText.endsWith("mm")) await fail(`the min margin reads ${minMarginText} (${minMargin} m)`);
  const compare = await text(page, "#pg-compare");
  if (!compare.includes("585 N·mm") || !compare.includes("12 N") || !compare.includes("Virgala et al. 2022 §7, SolidWorks Motion")) await fail(`the paper comparison reads "${compare}"`);
  const ankle = Number(await attr(page, "#pg-peak-ankle", "data-peak"));
  if (!(ankle > 0 && Number.isFinite(ankle))) await fail(`the peak ankle torque is ${ankle}`);
  const sizing = await page.$$eval("#pg-sizing-table tbody tr.pg-sizing-row", (rows) => rows.map((r) => ({ joint: r.dataset.joint, verdict: r.dataset.verdict, checks: r.querySelectorAll("td[data-check]").length, tightest: r.querySelector(".pg-tightest")?.textContent?.trim() ?? "" })));
  if (sizing.length !== 4 || sizing.some((r) => !["pass", "fail"].includes(r.verdict) || r.checks < 3 || r.tightest === "")) await fail(`the sizing table is ${JSON.stringify(sizing)}`);
  const gaitVerdict = await attr(page, "#pg-gait", "data-verdict");

  // +8°: the gait re-runs on the slope.
  before = await runsOf(page, "#pg-gait");
  await page.click('#pg-gait [data-slope-deg="8"]');
  await waitForGood(page, "#pg-gait", "#pg-gait-status", before, "the gait at +8°");
  const slopeMargin = Number(await attr(page, "#pg-min-margin", "data-m"));
  if (!(slopeMargin > 0)) await fail(`at +8° the min margin is ${slopeMargin} m`);

  // The turn: a peak pad torque, beside the paper's 28.5 N·mm.
  await page.click('[data-scroll="pg-turn"]');
  await waitForGood(page, "#pg-turn", "#pg-turn-status", 0, "the first turn");
  before = await runsOf(page, "#pg-turn");
  await page.selectOption("#pg-turn-profile", "trapezoid");
  await setNumber(page, "#pg-turn-angle_rad", 45);
  await page.click("#pg-turn-run");
  await waitForGood(page, "#pg-turn", "#pg-turn-status", before, "the trapezoid turn");
  const peakTorque = Number(await attr(page, "#pg-turn-peak", "data-nm"));
  const peakText = await text(page, "#pg-turn-peak");
  const turnSub = await page.$eval("#pg-turn-peak", (n) => n.parentElement?.textContent ?? "");
  if (!(peakTorque > 0) || !peakText.endsWith("N·mm") || !turnSub.includes("28.5 N·mm")) await fail(`the peak pad torque reads "${peakText}" (${peakTorque} N·m): ${turnSub}`);
  const turnPlots = await page.$$eval("#pg-turn-plots .plot-card:not([hidden]) canvas", (nodes) => nodes.filter((c) => c.width > 0).length);
  if (turnPlots < 2) await fail(`${turnPlots} turn plots drawn`);
  const turnRows = await page.$$eval("#pg-turn-table tbody tr.pg-sizing-row", (rows) => rows.map((r) => r.dataset.verdict));
  if (turnRows.length !== 1) await fail(`the pad servo's table has ${turnRows.length} rows`);

  // The gait CSV: a header and a line per sample.
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#pg-download-csv")]);
  const csv = await readFile(await download.path(), "utf8");
  const csvLines = csv.trim().split("\n");
  if (!csvLines[0]?.startsWith("t_s,step,phase,contact,alpha_rad") || csvLines.length !== maxFrame + 2) await fail(`the CSV has ${csvLines.length} lines (expected ${maxFrame + 2}), starting "${csvLines[0]}"`);

  // The permalink restores the inputs.
  // The link of the inputs last run, once it is encoded (asynchronously: the box is marked pending until then).
  await page.waitForSelector("#pg-permalink:not([data-pending])", { state: "attached", timeout: 15000 });
  const permalink = await page.inputValue("#pg-permalink");
  if (!permalink.includes("#/parallelogram?s=")) await fail(`the permalink reads "${permalink}"`);
  before = await runsOf(page, "#pg-gait");
  await page.click('#pg-gait [data-slope-deg="-8"]');
  await waitForGood(page, "#pg-gait", "#pg-gait-status", before, "the gait at −8°");
  // Its link is encoded after the run (asynchronously); until then the address still holds the
  // permalink's, and setting the same hash again would change nothing.
  await page.waitForSelector("#pg-permalink:not([data-pending])", { state: "attached", timeout: 15000 });
  before = await runsOf(page, "#pg-gait");
  await page.evaluate((hash) => {
    location.hash = hash;
  }, new URL(permalink).hash);
  await waitForGood(page, "#pg-gait", "#pg-gait-status", before, "the permalink's gait");
  const restoredSlope = await page.inputValue("#pg-gait-slope_rad");
  const restoredProfile = await page.inputValue("#pg-turn-profile");
  if (restoredSlope !== "8" || restoredProfile !== "trapezoid") await fail(`the permalink restored slope "${restoredSlope}", profile "${restoredProfile}"`);

  await mkdir(path.dirname(path.resolve(screenshotPath)), { recursive: true });
  await page.screenshot({ path: screenshotPath, fullPage: true });

  await finish(guards);

  process.stdout.write(
    `${JSON.stringify({
      ok: true,
      configuration: { alphaFlat: alphaFlatText, alphaSlope: alphaSlopeText, pass1M: pass1, pass2M: pass2, pass2: pass2Text, figure },
      infeasible: problem,
      gait: { samples: maxFrame + 1, minMarginM: minMargin, minMargin: minMarginText, slopeMinMarginM: slopeMargin, verdict: gaitVerdict, sizing, plots: plots.length, phase: phaseText, peakAnkleNm: ankle },
      turn: { peakTorqueNm: peakTorque, peak: peakText, plots: turnPlots, verdict: turnRows[0] },
      csv: { lines: csvLines.length, file: download.suggestedFilename() },
      permalink: { slope: restoredSlope, profile: restoredProfile },
      offlineAfterLoad: true,
      screenshot: screenshotPath,
      foreignRequests: guards.foreignRequests,
      consoleErrors: guards.consoleErrors,
    })}\n`,
  );
}

main(run);
