#!/usr/bin/env node
// Drives Debian's chromium (never a downloaded browser) over the calculator
// page's Actuators view, the way a user would:
//
//   node tests/browser/actuators-page.mjs <baseUrl> <screenshotPath>
//
// It opens <baseUrl>/#/actuators and waits for the default sizing (FORREST
// walking the Zhu & Thomas 2023 (FORREST) walk, every joint on its Table 2 joint drive), then
// cuts the network off (every number is computed by the WASM core in a
// worker). It checks that the verdict table has a row per sized joint with a
// verdict and a numeric margin, that the FORREST knee fails its speed check
// (the walk asks 1.74 rad/s of Table 2's 1.65 rad/s), and that every joint
// has a torque–speed plane with its envelope and operating points. It
// switches the left knee to another catalogue entry (FORREST hip 3: it
// passes) and the right knee to a custom actuator with a faster top speed
// (it passes, so the whole robot does), flips the torque unit to kg·cm (a
// displayed torque changes by 1/0.0980665, within its rounding), opens the
// knee-drive curves (the lever-arm peak marked near −60.45°), downloads the
// CSV, and restores the first state from its permalink. It takes a
// full-page screenshot and prints one JSON line. It fails (exit 1, reason on
// stderr) on any request to another host, any request to the API, any
// console error or warning, any page error, a missing drawing, or a wait
// longer than 15 s.
import { mkdir, readFile } from "node:fs/promises";
import path from "node:path";
import { WAIT_MS, attr, fail, finish, launch, main, numberOf, start, text, waitFor as waitForStatus } from "./harness.mjs";

const { baseUrl, screenshotPath } = start("actuators-page", 150_000);
const NM_PER_KGCM = 0.0980665;

/** Waits until `fn(arg)` is true, or fails with `what` and the page's status lines. */
const waitFor = (page, fn, arg, what) => waitForStatus(page, fn, arg, what, ["#act-status", "#act-knee-status", "#error-box"]);


const runsOf = async (page) => Number(await attr(page, "#page-actuators", "data-runs"));

/** Waits for a sizing after `before` sizings, and for it to have ended well. */
async function waitForSizing(page, before, what) {
  await waitFor(
    page,
    (n) => {
      const state = document.querySelector("#act-status")?.dataset.state;
      return Number(document.querySelector("#page-actuators")?.dataset.runs ?? 0) > n && (state === "ready" || state === "failed");
    },
    before,
    what,
  );
  const state = await attr(page, "#act-status", "data-state");
  if (state !== "ready") await fail(`${what}: the sizing ended "${state}": ${await text(page, "#act-status")} / ${await text(page, "#error-box")}`);
}

/** The table's rows: joint, motor, verdicts, smallest margin and each check's verdict and margin. */
const tableRows = (page) =>
  page.$$eval("#act-table tr.act-row", (rows) =>
    rows.map((row) => ({
      joint: row.dataset.joint,
      motor: Number(row.dataset.motor),
      verdict: row.dataset.verdict,
      reportVerdict: row.querySelector(".act-margin-cell")?.dataset.verdict ?? "",
      margin: row.querySelector(".act-margin-cell")?.dataset.margin ?? "",
      marginText: row.querySelector(".act-margin-cell")?.textContent?.trim() ?? "",
      checks: Object.fromEntries([...row.querySelectorAll("td[data-check]")].map((c) => [c.dataset.check, { verdict: c.dataset.verdict, margin: c.dataset.margin ?? null, reason: c.title }])),
    })),
  );

const rowOf = (rows, joint) => rows.find((r) => r.joint === joint && r.motor === 0);

async function run() {
  const { context, page, guards } = await launch(baseUrl, { acceptDownloads: true });
  const loadStart = Date.now();
  await page.goto(new URL("#/actuators", baseUrl).href, { waitUntil: "load", timeout: WAIT_MS });
  await page.waitForSelector("#page-actuators:not([hidden])", { state: "attached" });
  const navCurrent = await attr(page, 'a[data-route="actuators"]', "aria-current");
  if (navCurrent !== "page") await fail("the Actuators navigation item is not current");
  // The first visit sizes the FORREST preset by itself: let that land.
  await waitForSizing(page, 0, "the default sizing");
  const firstSizing = { loadToVerdictMs: Date.now() - loadStart, sizingMs: Number(await attr(page, "#page-actuators", "data-sizing-ms")), status: await text(page, "#act-status") };

  // From here on the server is unreachable: nothing may need it.
  await context.setOffline(true);

  // A row per sized joint, each with a verdict and a numeric margin.
  const rows = await tableRows(page);
  const groups = rows.filter((r) => r.motor === 0);
  if (groups.length !== 12) await fail(`the table has ${groups.length} joint rows, expected FORREST's 12`);
  for (const row of rows) {
    if (!["pass", "fail"].includes(row.verdict) || !["pass", "fail"].includes(row.reportVerdict)) await fail(`the ${row.joint} row's verdict reads ${JSON.stringify(row)}`);
    if (row.margin === "" || !Number.isFinite(Number(row.margin)) || !/^×(\d+\.\d+|>100)$/.test(row.marginText)) await fail(`the ${row.joint} row's margin reads ${JSON.stringify(row)}`);
  }
  const verdicts = Object.fromEntries(groups.map((r) => [r.joint, `${r.verdict} ${r.marginText}`]));
  const overall = await attr(page, "#act-verdict", "data-verdict");
  if (overall !== "fail") await fail(`the overall verdict is "${overall}", expected fail (the knees)`);

  // The knee's failing speed check: 1.74 rad/s asked, 1.65 rad/s rated.
  const knee = rowOf(rows, "l_knee");
  const speed = knee?.checks.speed;
  if (knee?.verdict !== "fail" || speed?.verdict !== "fail" || !(Number(speed.margin) < 1 && Number(speed.margin) > 0.9)) await fail(`the l_knee row reads ${JSON.stringify(knee)}`);
  if (!speed.reason.includes("1.74") || !speed.reason.includes("1.654")) await fail(`the knee's speed check says "${speed.reason}"`);
  const kneeReason = await text(page, '#act-table tr.act-reason-row[data-joint="l_knee"]');
  if (!kneeReason.includes("fails")) await fail(`the knee's reason reads "${kneeReason}"`);

  // Every joint's torque–speed plane: the envelope and the operating points.
  const planes = await page.$$eval("#act-plots .act-card", (cards) => cards.map((c) => ({ joint: c.dataset.joint, points: Number(c.querySelector("svg.act-plane")?.dataset.points ?? 0), envelope: Number(c.querySelector("svg.act-plane")?.dataset.envelope ?? 0), derated: c.querySelectorAll(".act-envelope-derated").length, worst: c.querySelectorAll(".act-worst").length, canvases: c.querySelectorAll("canvas").length })));
  if (planes.length !== 12 || planes.some((p) => p.points < 1000 || p.envelope < 2 || p.derated !== 1 || p.canvases < 1)) await fail(`the planes read ${JSON.stringify(planes)}`);
  if (planes.find((p) => p.joint === "l_knee")?.worst !== 1) await fail("the knee's plane does not ring its worst sample");

  // Another catalogue entry on the left knee: FORREST hip 3 (315 N·m, 3.04 rad/s) passes.
  let before = await runsOf(page);
  await page.selectOption('#act-table tr.act-row[data-joint="l_knee"] select.act-actuator', "forrest_hip_3");
  await waitForSizing(page, before, "the left knee on FORREST hip 3");
  let after = await tableRows(page);
  const leftKnee = rowOf(after, "l_knee");
  if (leftKnee?.verdict !== "pass" || leftKnee.checks.speed?.verdict !== "pass" || leftKnee.margin === knee.margin) await fail(`with FORREST hip 3 the l_knee row reads ${JSON.stringify(leftKnee)}`);

  // A custom actuator on the right knee: Table 2's torque, a 2.2 rad/s top speed.
  before = await runsOf(page);
  await page.selectOption('#act-table tr.act-row[data-joint="r_knee"] select.act-actuator', "custom");
  await page.waitForSelector('#act-table tr.act-details-row[data-joint="r_knee"]:not([hidden]) .act-custom');
  await waitForSizing(page, before, "the right knee's custom actuator (as the catalogue's)");
  const customSpeed = '#act-table tr.act-details-row[data-joint="r_knee"] .act-custom input[data-pointer$="max_speed_radps"]';
  const prefilled = await page.inputValue(customSpeed);
  if (Math.abs(Number(prefilled) - 1.6546) > 0.001) await fail(`the custom form starts from ${prefilled} rad/s, not the FORREST knee's`);
  before = await runsOf(page);
  await page.fill(customSpeed, "2.2");
  await waitForSizing(page, before, "the right knee's custom actuator");
  after = await tableRows(page);
  const rightKnee = rowOf(after, "r_knee");
  if (rightKnee?.verdict !== "pass" || rightKnee.checks.speed?.verdict !== "pass") await fail(`with the custom actuator the r_knee row reads ${JSON.stringify(rightKnee)}`);
  const overallAfter = await attr(page, "#act-verdict", "data-verdict");
  if (overallAfter !== "pass") await fail(`with both knees changed the overall verdict is "${overallAfter}"`);

  // kg·cm: a displayed torque changes by 1 / 0.0980665, within its rounding.
  const torqueCell = '#act-table tr.act-row[data-joint="l_hip_roll"] .act-peak-effort';
  const nmText = await text(page, torqueCell);
  await page.selectOption("#act-torque-unit", "kgcm");
  const kgcmText = await text(page, torqueCell);
  const unitShown = await text(page, '#act-table tr.act-row[data-joint="l_hip_roll"] .act-effort');
  const nm = numberOf(nmText);
  const kgcm = numberOf(kgcmText);
  const halfUlp = (shown) => 0.5 * 10 ** -((shown.split(".")[1] ?? "").length);
  const tolerance = halfUlp(nmText) / NM_PER_KGCM + halfUlp(kgcmText);
  if (!(Math.abs(kgcm - nm / NM_PER_KGCM) <= tolerance) || !unitShown.endsWith("kg·cm")) await fail(`${nmText} N·m shows as "${unitShown}" in kg·cm (expected ${nm / NM_PER_KGCM} ± ${tolerance})`);
  const planeAxis = await page.$eval('#act-plots .act-card[data-joint="l_hip_roll"] svg.act-plane', (svg) => svg.textContent ?? "");
  if (!planeAxis.includes("kg·cm")) await fail("the torque–speed plane does not follow the unit toggle");
  const permalink = await page.inputValue("#act-permalink");
  if (!permalink.includes("#/actuators?s=")) await fail(`the permalink reads "${permalink}"`);

  // The knee-drive curves: the lever-arm peak near −60.45°.
  await page.click("#act-knee summary");
  await waitFor(page, () => Number(document.querySelector("#act-knee")?.dataset.runs ?? 0) > 0, null, "the knee-drive curves");
  const peakDeg = Number(await attr(page, "#act-knee-peak", "data-peak-deg"));
  if (!(Math.abs(peakDeg + 60.45) < 0.05)) await fail(`the lever-arm peak is marked at ${peakDeg}°`);
  const peakText = await text(page, "#act-knee-peak");
  if (!peakText.includes("−60.45°")) await fail(`the lever-arm peak reads "${peakText}"`);
  const kneePlots = await page.$$eval("#act-knee-plots .plot-card:not([hidden]) canvas", (nodes) => nodes.filter((c) => c.width > 0).length);
  if (kneePlots < 4) await fail(`${kneePlots} knee-drive plots drawn`);
  const kneeTorqueAxis = await attr(page, '#act-knee-plots .plot-card[data-plot="knee-torque"]', "data-series");
  if (kneeTorqueAxis !== "2") await fail(`the knee torque plot draws ${kneeTorqueAxis} curves`);

  // The CSV of the table: a header and a line per joint.
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#act-download-csv")]);
  const csv = await readFile(await download.path(), "utf8");
  const csvLines = csv.trim().split("\n");
  if (!csvLines[0]?.startsWith("joints,drive,actuator_id") || csvLines.length !== 13) await fail(`the CSV has ${csvLines.length} lines, starting "${csvLines[0]}"`);
  const kneeLine = csvLines.find((l) => l.startsWith("l_knee,"));
  if (kneeLine === undefined || !kneeLine.includes("forrest_hip_3")) await fail(`the CSV's knee line reads "${kneeLine}"`);

  // The permalink restores the sizing after another preset.
  before = await runsOf(page);
  await page.selectOption("#act-source", "hobby-servo");
  await waitForSizing(page, before, "the hobby servo preset");
  const hobby = await tableRows(page);
  const hobbyKnee = rowOf(hobby, "l_knee");
  const hobbyVerdict = await attr(page, "#act-verdict", "data-verdict");
  if (hobbyVerdict !== "fail" || hobbyKnee?.verdict !== "fail") await fail(`the hobby servo preset reads ${hobbyVerdict}, knee ${JSON.stringify(hobbyKnee)}`);
  const hobbyReason = await text(page, '#act-table tr.act-reason-row[data-joint="l_knee"]');
  before = await runsOf(page);
  await page.evaluate((hash) => {
    location.hash = hash;
  }, new URL(permalink).hash);
  await waitForSizing(page, before, "the permalink");
  const restored = await tableRows(page);
  const restoredActuators = await page.$$eval("#act-table tr.act-row select.act-actuator", (selects) => Object.fromEntries(selects.map((s) => [s.closest("tr")?.dataset.joint, s.value])));
  if (restoredActuators.l_knee !== "forrest_hip_3" || restoredActuators.r_knee !== "custom" || rowOf(restored, "r_knee")?.verdict !== "pass") await fail(`the permalink restored ${JSON.stringify(restoredActuators)}`);
  if ((await page.inputValue("#act-torque-unit")) !== "kgcm") await fail("the permalink did not restore the torque unit");
  const restoredVerdict = await attr(page, "#act-verdict", "data-verdict");

  await mkdir(path.dirname(path.resolve(screenshotPath)), { recursive: true });
  await page.screenshot({ path: screenshotPath, fullPage: true });

  await finish(guards);

  process.stdout.write(
    `${JSON.stringify({
      ok: true,
      firstSizing,
      joints: groups.length,
      verdicts,
      knee: { verdict: knee.verdict, speedMargin: Number(speed.margin), speedCheck: speed.reason, reason: kneeReason },
      planes: planes.length,
      switched: { l_knee: `forrest_hip_3: ${leftKnee.verdict} ${leftKnee.marginText}`, r_knee: `custom 2.2 rad/s: ${rightKnee.verdict} ${rightKnee.marginText}`, overall: overallAfter },
      units: { nm: `${nmText} N·m`, kgcm: `${kgcmText} kg·cm`, ratio: kgcm / nm, expected: 1 / NM_PER_KGCM },
      knee_drive: { peakDeg, text: peakText, plots: kneePlots },
      csv: { lines: csvLines.length, file: download.suggestedFilename() },
      hobby: { verdict: hobbyVerdict, knee: hobbyReason },
      permalink: { restored: restoredVerdict, l_knee: restoredActuators.l_knee, r_knee: restoredActuators.r_knee },
      offlineAfterLoad: true,
      screenshot: screenshotPath,
      foreignRequests: guards.foreignRequests,
      consoleErrors: guards.consoleErrors,
    })}\n`,
  );
}

main(run);
