#!/usr/bin/env node
// Drives Debian's chromium (never a downloaded browser) over the calculator
// page's Stability view, the way a user would:
//
//   node tests/browser/stability-page.mjs <baseUrl> <screenshotPath>
//
// It opens <baseUrl>/#/stability, lets the first check land, cuts the network
// off (every number is computed by the WASM core in a worker), picks the
// Zhu & Thomas 2023 (FORREST) preset for the plan check and checks that the top view draws the
// implied-ZMP, capture-point and multibody-ZMP traces with a worst-instant
// marker each, that the verdict shows numbers (worst margins, the
// multibody-vs-plan distance), and that moving the scrubber moves the
// instant (top view, close-up, readout). It loads the example F/T CSV (CoP
// paths drawn), then puts a valid CSV and one with an unknown column through
// the file input (in-memory buffers): the first is read, the second's
// problem shows in the error box. It moves the slope slider past the
// tip-over limit the gauge marks (the verdict turns to "tips"), pushes the
// checked plan a little (recovered) and hard (fell), and finds the largest
// push (a number). It takes a full-page screenshot and prints one JSON line.
// It fails (exit 1, reason on stderr) on any request to another host, any
// request to the API, any console error or warning, any page error, a
// missing drawing, or a wait longer than 15 s.
import { mkdir } from "node:fs/promises";
import path from "node:path";
import { WAIT_MS, attr, fail, finish, launch, main, start, text, waitFor as waitForStatus } from "./harness.mjs";

const { baseUrl, screenshotPath } = start("stability-page", 150_000);

/** Waits until `fn(arg)` is true, or fails with `what` and the page's status lines. */
const waitFor = (page, fn, arg, what) => waitForStatus(page, fn, arg, what, ["#stab-plan-status", "#ft-status", "#push-status", "#error-box"]);

const count = (page, selector) => page.$$eval(selector, (nodes) => nodes.length);

/** Waits for the plan check to finish a check after `before` checks (its multibody part included). */
async function waitForCheck(page, before, what) {
  await waitFor(
    page,
    (n) => {
      const section = document.querySelector("#stab-plan");
      const state = document.querySelector("#stab-plan-status")?.dataset.state;
      return Number(section?.dataset.checks ?? 0) > n && (state === "ready" || state === "failed");
    },
    before,
    what,
  );
  const state = await attr(page, "#stab-plan-status", "data-state");
  if (state !== "ready") await fail(`${what}: the check ended "${state}": ${await text(page, "#stab-plan-status")}`);
}

async function waitForRuns(page, section, before, what) {
  await waitFor(page, ([id, n]) => Number(document.querySelector(id)?.dataset.runs ?? 0) > n, [section, before], what);
}

const runsOf = async (page, section) => Number(await attr(page, section, "data-runs"));

/** A small CSV of F/T readings: both feet loaded, no t_s column (dt from the query's default). */
const VALID_CSV = [
  "left_fx_n,left_fy_n,left_fz_n,left_mx_nm,left_my_nm,left_mz_nm,right_fx_n,right_fy_n,right_fz_n,right_mx_nm,right_my_nm,right_mz_nm",
  "2,0,150,1.5,-1.5,0,1,0,150,-1.5,-3,0",
  "3,0,180,1.8,-3.6,0,1,0,120,-1.2,-1.2,0",
  "4,0,210,2.1,-6.3,0,1,0,90,-0.9,0,0",
  "5,0,240,2.4,-9.6,0,1,0,60,-0.6,1.2,0",
  "",
].join("\n");
const BAD_CSV = "t_s,left_fx_n,left_fy_n,left_fz_n,left_mx_nm,left_my_nm,left_mz_nm,left_pressure_kpa\n0,0,0,100,0,0,0,3\n";

async function run() {
  const { context, page, guards } = await launch(baseUrl);
  await page.goto(new URL("#/stability", baseUrl).href, { waitUntil: "load", timeout: WAIT_MS });
  await page.waitForSelector("#page-stability:not([hidden])", { state: "attached" });
  const navCurrent = await attr(page, 'a[data-route="stability"]', "aria-current");
  if (navCurrent !== "page") await fail("the Stability navigation item is not current");
  // The first visit checks the first preset by itself: let that land.
  await waitForCheck(page, 0, "the first plan check");

  // From here on the server is unreachable: nothing may need it.
  await context.setOffline(true);

  // The plan check on a paper's preset.
  let before = Number(await attr(page, "#stab-plan", "data-checks"));
  await page.selectOption("#stab-plan-source", "zhu-thomas-2023");
  if ((await page.inputValue("#stab-plan-generator")) !== "extended_capture_point") await fail("the Zhu & Thomas 2023 (FORREST) preset did not select the extended capture point");
  await page.click("#stab-plan-run");
  await waitForCheck(page, before, "the Zhu & Thomas 2023 (FORREST) plan check");
  await waitFor(page, () => document.querySelector("#stab-top")?.dataset.traces === "3", null, "the multibody trace");
  const traces = await page.$$eval("#stab-top .margin-trace", (groups) => groups.map((g) => ({ trace: g.dataset.trace, paths: g.querySelectorAll("path").length })));
  if (traces.length !== 3 || traces.some((t) => t.paths < 1)) await fail(`the top view draws traces ${JSON.stringify(traces)}`);
  const worstMarkers = await count(page, "#stab-top .worst-marker");
  if (worstMarkers !== 3) await fail(`${worstMarkers} worst-instant markers, expected 3 (ZMP, CP, multibody)`);
  const worstEdges = await count(page, "#stab-top .worst-marker .worst-edge");
  if (worstEdges !== 3) await fail(`${worstEdges} worst edges drawn`);
  const footprints = await count(page, "#stab-top .footprint");
  if (footprints !== 4) await fail(`the top view shows ${footprints} footprints, expected 4 (2 initial + 2 steps)`);
  const polygons = await count(page, "#stab-top .support-faint");
  if (polygons < 3) await fail(`the top view shows ${polygons} phase polygons`);
  const verdict = await page.$$eval("#stab-verdict .verdict-card[data-trace]", (cards) =>
    Object.fromEntries(cards.map((c) => [c.dataset.trace, { verdict: c.dataset.verdict ?? "", value: c.querySelector("output")?.textContent ?? "", sub: c.querySelector(".readout-sub")?.textContent ?? "" }])),
  );
  for (const key of ["zmp", "cp", "mb"]) {
    const card = verdict[key];
    if (card === undefined || !/−?\d+\.\d+ mm/.test(card.value) || !/\d\.\d{3} s/.test(card.sub) || !["pass", "fail"].includes(card.verdict)) {
      await fail(`the ${key} verdict reads ${JSON.stringify(card)}`);
    }
  }
  const distance = `${await text(page, "#stab-distance output")} · ${await text(page, "#stab-distance .readout-sub")}`;
  if (!/max \d+\.\d mm · RMS \d+\.\d mm/.test(distance) || !/off by up to \d+\.\d cm/.test(distance)) await fail(`the multibody distance reads "${distance}"`);
  const marginPlots = await page.$$eval("#stab-margin-plots .plot-card:not([hidden]) canvas", (nodes) => nodes.filter((c) => c.width > 0).length);
  if (marginPlots < 2) await fail(`${marginPlots} margin plots drawn`);

  // The scrubber moves the instant.
  const sampleBefore = await attr(page, "#stab-top", "data-sample");
  const target = await page.$eval("#stab-time", (slider) => {
    const k = Math.round(Number(slider.max) * 0.4);
    slider.value = String(k);
    slider.dispatchEvent(new Event("input", { bubbles: true }));
    return k;
  });
  const sampleAfter = await attr(page, "#stab-top", "data-sample");
  const zoomSample = await attr(page, "#stab-zoom", "data-sample");
  if (sampleAfter !== String(target) || sampleAfter === sampleBefore || zoomSample !== String(target)) {
    await fail(`the scrubber moved to ${target}, the top view shows ${sampleAfter} (was ${sampleBefore}), the close-up ${zoomSample}`);
  }
  const instant = await text(page, "#stab-time-readout");
  if (!/t = \d+\.\d{3} s/.test(instant) || !/−?\d+\.\d{2} mm/.test(instant) || !instant.includes("edge")) await fail(`the instant readout reads "${instant}"`);
  const zoomLabels = await count(page, "#stab-zoom .margin-label");
  if (zoomLabels < 2) await fail(`the close-up labels ${zoomLabels} margins`);

  // F/T sensors: the example, then files through the input.
  let ftRuns = await runsOf(page, "#stab-ft");
  await page.click("#ft-example");
  await waitForRuns(page, "#stab-ft", ftRuns, "the example F/T CSV");
  const copPaths = await page.$$eval("#ft-top .cop-path", (paths) => paths.map((p) => p.dataset.path));
  if (!copPaths.includes("left") || !copPaths.includes("right") || !copPaths.includes("zmp")) await fail(`the F/T top view draws ${copPaths.join(", ")}`);
  const exampleSamples = await text(page, "#ft-readouts .readout:first-child output");
  const frictionSeries = Number(await attr(page, '#ft-plots .plot-card[data-plot="ft-friction"]', "data-series"));
  if (frictionSeries !== 2) await fail(`the friction plot draws ${frictionSeries} curves`);

  ftRuns = await runsOf(page, "#stab-ft");
  await page.setInputFiles("#ft-file", { name: "walk.csv", mimeType: "text/csv", buffer: Buffer.from(VALID_CSV) });
  await waitForRuns(page, "#stab-ft", ftRuns, "the valid CSV");
  const validStatus = await text(page, "#ft-status");
  if (!validStatus.includes("walk.csv") || !validStatus.includes("4 samples")) await fail(`the valid CSV's status reads "${validStatus}"`);
  const validPaths = await count(page, "#ft-top .cop-path");
  if (validPaths !== 3) await fail(`the valid CSV draws ${validPaths} paths`);

  await page.setInputFiles("#ft-file", { name: "bad.csv", mimeType: "text/csv", buffer: Buffer.from(BAD_CSV) });
  await page.waitForSelector("#error-box:not([hidden])");
  const errorText = await text(page, "#error-box");
  if (!errorText.includes("unknown column") || !errorText.includes("left_pressure_kpa") || !errorText.includes("bad.csv")) await fail(`the error box reads "${errorText}"`);
  await waitFor(page, () => document.querySelector("#stab-ft")?.dataset.state === "failed", null, "the rejected CSV's state");
  await page.click("#error-dismiss");

  // The static check: past the backward tip-over limit the verdict turns to "tips".
  await page.locator("#stab-static").scrollIntoViewIfNeeded();
  await waitFor(page, () => Number(document.querySelector("#stab-static")?.dataset.checks ?? 0) > 0, null, "the first static check");
  const standing = await attr(page, "#stab-static", "data-verdict");
  if (standing !== "stands") await fail(`on the level the verdict is "${standing}"`);
  const tipBackward = Number(await attr(page, "#static-gauge", "data-tip-backward-deg"));
  const tipForward = Number(await attr(page, "#static-gauge", "data-tip-forward-deg"));
  if (!(tipBackward > 0 && tipBackward < 30)) await fail(`the gauge marks the backward tip-over at ${tipBackward}°`);
  const gaugeLimits = await count(page, "#static-gauge .gauge-limit");
  const past = Math.min(30, Math.ceil(tipBackward + 1));
  await page.$eval(
    "#static-slope",
    (slider, value) => {
      slider.value = String(value);
      slider.dispatchEvent(new Event("input", { bubbles: true }));
    },
    past,
  );
  await waitFor(page, () => (document.querySelector("#stab-static")?.dataset.verdict ?? "").startsWith("tips"), null, "the tip-over verdict");
  const tipsText = await text(page, "#static-verdict");
  if (!tipsText.startsWith("tips")) await fail(`past the limit the verdict reads "${tipsText}"`);
  const tipsMargin = await text(page, "#static-margin");
  if (!tipsMargin.startsWith("−")) await fail(`past the limit the margin reads "${tipsMargin}"`);

  // Pushes on the plan checked above.
  await page.locator("#stab-push").scrollIntoViewIfNeeded();
  await page.check("#push-at-cursor");
  const cursorTime = await page.inputValue("#push-time");
  const scrubTime = /t = (\d+\.\d{3}) s/.exec(await text(page, "#stab-time-readout"))?.[1];
  if (cursorTime !== scrubTime || !(await page.isDisabled("#push-time"))) await fail(`"at the cursor" put ${cursorTime} s, the scrubber is at ${scrubTime} s`);
  await page.uncheck("#push-at-cursor");
  await page.fill("#push-time", "2.4");
  const outcomes = {};
  for (const [impulse, expected] of [
    ["2", "recovered"],
    ["200", "fell"],
  ]) {
    const runs = await runsOf(page, "#stab-push");
    await page.fill("#push-impulse", impulse);
    await page.click("#push-run");
    await waitForRuns(page, "#stab-push", runs, `the ${impulse} N·s push`);
    const outcome = await attr(page, "#stab-push", "data-outcome");
    outcomes[`${impulse} N·s`] = outcome;
    if (outcome !== expected) await fail(`a ${impulse} N·s push ${outcome}, expected ${expected}`);
    const shown = await text(page, "#push-outcome");
    if (shown !== expected) await fail(`the outcome reads "${shown}"`);
  }
  const pushPaths = await count(page, "#push-top .pushed-com, #push-top .pushed-cp, #push-top .planned-com");
  if (pushPaths !== 3) await fail(`the push view draws ${pushPaths} paths`);
  const runs = await runsOf(page, "#stab-push");
  await page.fill("#push-impulse", "2");
  await page.click("#push-limit");
  await waitForRuns(page, "#stab-push", runs, "the largest push");
  const limit = await text(page, "#push-limit-value");
  if (!/^\d+\.\d{2} N·s$/.test(limit)) await fail(`the largest push reads "${limit}"`);
  const limitSub = await text(page, "#push-limit-value-sub");
  const saturation = await text(page, "#push-saturation");

  await mkdir(path.dirname(path.resolve(screenshotPath)), { recursive: true });
  await page.screenshot({ path: screenshotPath, fullPage: true });

  await finish(guards);

  process.stdout.write(
    `${JSON.stringify({
      ok: true,
      planCheck: {
        traces: traces.length,
        tracePaths: traces.reduce((n, t) => n + t.paths, 0),
        worstMarkers,
        footprints,
        polygons,
        verdict: Object.fromEntries(Object.entries(verdict).map(([k, v]) => [k, `${v.verdict} ${v.value.replace(/^(pass|fail)\s*/, "")}`])),
        distance,
        marginPlots,
        scrubbedTo: Number(sampleAfter),
        closeUpLabels: zoomLabels,
      },
      ft: { example: exampleSamples, paths: copPaths.length, validFile: validStatus, rejected: "unknown column 'left_pressure_kpa'" },
      static: { tipForwardDeg: tipForward, tipBackwardDeg: tipBackward, gaugeLimits, verdicts: { "0°": standing, [`${past}°`]: tipsText }, marginPastLimit: tipsMargin },
      push: { outcomes, atCursor: cursorTime, limit, limitDetail: limitSub, saturation },
      offlineAfterLoad: true,
      screenshot: screenshotPath,
      foreignRequests: guards.foreignRequests,
      consoleErrors: guards.consoleErrors,
    })}\n`,
  );
}

main(run);
