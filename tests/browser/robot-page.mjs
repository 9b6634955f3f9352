#!/usr/bin/env node
// Drives Debian's chromium (never a downloaded browser) over the calculator
// page's Robot view, the way a user would:
//
//   node tests/browser/robot-page.mjs <baseUrl> <screenshotPath>
//
// It loads <baseUrl>/, picks the FORREST preset, then cuts the network off
// (the page must keep working with the server gone: all computation is WASM
// in a worker), moves the left knee to −60°, and checks that the CoM readout
// and the side view change. It then imports a URDF (first with a wrong foot,
// which must show a problem in the error box, then correctly), takes a
// full-page screenshot of the FORREST state, and plans the imported model
// on the Gait page: its permalink must be compressed (`z1.`), carry the
// model, be under half the old encoding's length (base64url JSON;
// both lengths are reported), and restore the same state in a new page —
// as must the same state in the old encoding. It prints one JSON line.
// It fails (exit 1, reason on stderr) on any request to another host, any
// request to the API, any console error or warning, any page error, an
// unchanged readout or figure, or a wait longer than 15 s.
import { mkdir, readFile } from "node:fs/promises";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { WAIT_MS, fail, finish, launch, main, start } from "./harness.mjs";

const { baseUrl, screenshotPath } = start("robot-page", 120_000);
const here = path.dirname(fileURLToPath(import.meta.url));

/** Every `d` and `points` attribute inside a view: the figure as drawn. */
function figureOf(page, selector) {
  return page.$eval(selector, (svg) =>
    Array.from(svg.querySelectorAll("[d], [points]"))
      .map((node) => node.getAttribute("d") ?? node.getAttribute("points"))
      .join("|"),
  );
}

/** Waits until the Gait page is idle (its status ready or failed). */
async function gaitIdle(page, what) {
  try {
    await page.waitForFunction(() => ["ready", "failed"].includes(document.querySelector("#gait-status")?.dataset.state ?? ""), null, { timeout: WAIT_MS });
  } catch {
    await fail(`${what}: the Gait page is still busy (${await page.textContent("#gait-status")})`);
  }
}

/** A compressed permalink state (`z1.` + base64url deflate-raw JSON), decoded in the page. */
function linkState(page, param) {
  return page.evaluate(async (p) => {
    const base64 = p.slice(3).replaceAll("-", "+").replaceAll("_", "/");
    const bytes = Uint8Array.from(atob(base64 + "=".repeat((4 - (base64.length % 4)) % 4)), (c) => c.charCodeAt(0));
    const json = await new Response(new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate-raw"))).text();
    return JSON.parse(json);
  }, param);
}

async function run() {
  const { context, page, watch, guards } = await launch(baseUrl);
  await page.goto(baseUrl.href, { waitUntil: "load", timeout: WAIT_MS });
  await page.waitForSelector('#robot-select option[value="forrest"]', { state: "attached" });
  await page.selectOption("#robot-select", "forrest");
  await page.waitForSelector('input[data-joint="l_knee"]', { state: "attached" });
  await page.waitForFunction(() => /^x \S+ mm, y \S+ mm, z \S+ mm$/.test(document.querySelector("#com-readout")?.textContent ?? ""));
  // Let the evaluation that the selection started land before reading.
  await page.waitForTimeout(300);
  const comBefore = await page.textContent("#com-readout");
  const sideBefore = await figureOf(page, "#side-view");
  if (sideBefore === "") await fail("the side view draws nothing");

  // From here on the server is unreachable: the page must not need it.
  await context.setOffline(true);

  await page.$eval('input[data-joint="l_knee"]', (slider) => {
    slider.value = "-60";
    slider.dispatchEvent(new Event("input", { bubbles: true }));
  });
  const kneeValue = await page.$eval('input[data-joint="l_knee"]', (slider) => slider.value);
  if (Number(kneeValue) !== -60) await fail(`the l_knee slider holds ${kneeValue}, not -60`);
  try {
    await page.waitForFunction((before) => document.querySelector("#com-readout")?.textContent !== before, comBefore);
  } catch {
    await fail(`the CoM readout stayed "${comBefore}" after moving l_knee`);
  }
  const comAfter = await page.textContent("#com-readout");
  const sideAfter = await figureOf(page, "#side-view");
  if (sideAfter === sideBefore) await fail("the side view did not change after moving l_knee");
  const linkRows = await page.$$eval("#link-table tbody tr", (rows) => rows.length);
  if (linkRows === 0) await fail("the link table is empty");

  await mkdir(path.dirname(path.resolve(screenshotPath)), { recursive: true });
  await page.screenshot({ path: screenshotPath, fullPage: true });

  // URDF import, still offline: the example from the API spec.
  const spec = JSON.parse(await readFile(path.join(here, "../../openapi/openapi.json"), "utf8"));
  const urdf = spec.components.schemas.UrdfImportRequest.example.urdf;
  await page.evaluate(() => {
    document.querySelector("#urdf-panel").open = true;
  });
  await page.setInputFiles("#urdf-file", { name: "mini.urdf", mimeType: "application/xml", buffer: Buffer.from(urdf) });
  await page.waitForFunction(() => !document.querySelector("#urdf-import").disabled);
  const guessed = await page.$eval("#urdf-left-foot", (s) => s.value);
  const guessedRight = await page.$eval("#urdf-right-foot", (s) => s.value);
  if (guessed !== "l_foot" || guessedRight !== "r_foot") await fail(`foot links guessed as ${guessed}, ${guessedRight}`);
  // A foot without a collision box is a problem the error box must show.
  await page.selectOption("#urdf-left-foot", "pelvis");
  await page.click("#urdf-import");
  await page.waitForSelector("#error-box:not([hidden])");
  const errorText = await page.textContent("#error-box");
  if (!errorText.includes("/feet/0/")) await fail(`the error box does not name the field: ${errorText}`);
  await page.selectOption("#urdf-left-foot", "l_foot");
  await page.click("#urdf-import");
  await page.waitForSelector('#robot-select option[value^="urdf:"]', { state: "attached" });
  await page.waitForSelector('input[data-joint="l_hip"]', { state: "attached" });
  await page.waitForSelector("#error-box[hidden]", { state: "attached" });
  const importWarnings = await page.$$eval("#urdf-warnings li", (items) => items.length);
  await page.waitForFunction((before) => document.querySelector("#com-readout")?.textContent !== before, comAfter);
  const comUrdf = await page.textContent("#com-readout");

  // A pelvis inertia no rigid body has (Ixx > Iyy + Izz): refused when the
  // user asks for strict, imported with a warning naming it by default.
  const unphysical = urdf.replace('ixx="0.01" iyy="0.01" izz="0.01"', 'ixx="0.05" iyy="0.01" izz="0.01"');
  if (unphysical === urdf) await fail("the spec's URDF example has no pelvis inertia to spoil");
  await page.setInputFiles("#urdf-file", { name: "unphysical.urdf", mimeType: "application/xml", buffer: Buffer.from(unphysical) });
  await page.waitForFunction(() => !document.querySelector("#urdf-import").disabled);
  await page.selectOption("#urdf-inertia", "strict");
  await page.click("#urdf-import");
  await page.waitForSelector("#error-box:not([hidden])");
  const strictText = await page.textContent("#error-box");
  if (!strictText.includes("triangle")) await fail(`a strict import of an unphysical inertia does not say why: ${strictText}`);
  await page.selectOption("#urdf-inertia", "keep");
  await page.click("#urdf-import");
  await page.waitForSelector("#error-box[hidden]", { state: "attached" });
  await page.waitForFunction(() => [...document.querySelectorAll("#urdf-warnings li")].some((li) => li.textContent.includes("pelvis") && li.textContent.includes("triangle")));

  // The imported model on the Gait page, and its permalink: compressed, it
  // carries the whole model, restores it, and is much shorter than the old
  // encoding (base64url JSON), which still opens.
  await page.evaluate(() => {
    location.hash = "#/gait";
  });
  await page.waitForSelector('#gait-robot option[value^="model:"]', { state: "attached" });
  await gaitIdle(page, "the first Gait plan");
  const firstLink = await page.inputValue("#gait-permalink");
  await page.selectOption("#gait-robot", { index: await page.$$eval("#gait-robot option", (options) => options.findIndex((o) => o.value.startsWith("model:"))) });
  // The small model's legs reach 0.29 m and have fewer than 6 joints: walk
  // it at a 0.25 m CoM height, without CoM IK.
  await page.fill('[data-pointer="/com_height_m"]', "250");
  await page.selectOption("#gait-com-ik", "");
  await page.click("#gait-run");
  await page.waitForFunction((before) => document.querySelector("#gait-permalink")?.value !== before, firstLink);
  await gaitIdle(page, "the imported model's plan");
  const link = await page.inputValue("#gait-permalink");
  const param = new URL(link).hash.split("?s=")[1] ?? "";
  if (!param.startsWith("z1.")) await fail(`the permalink's state is not compressed: ${param.slice(0, 20)}…`);
  const state = await linkState(page, param);
  if (state.request?.robot?.model?.links === undefined) await fail("the permalink does not carry the imported model");
  const oldParam = Buffer.from(JSON.stringify(state)).toString("base64url");
  const lengths = { compressed: param.length, old: oldParam.length };
  process.stderr.write(`robot-page: the URDF state's permalink: ${lengths.compressed} characters compressed, ${lengths.old} in the old encoding\n`);
  if (!(lengths.compressed * 2 < lengths.old)) await fail(`the compressed permalink (${lengths.compressed}) is not much shorter than the old one (${lengths.old})`);
  await context.setOffline(false);
  const restored = {};
  for (const [format, p] of [["compressed", param], ["old", oldParam]]) {
    const other = await context.newPage();
    watch(other);
    await other.goto(new URL(`#/gait?s=${p}`, baseUrl).href, { waitUntil: "load", timeout: WAIT_MS });
    await other.waitForFunction(() => document.querySelector("#gait-permalink")?.value.includes("?s=z1."));
    await gaitIdle(other, `the ${format} link's plan`);
    const again = await linkState(other, new URL(await other.inputValue("#gait-permalink")).hash.split("?s=")[1] ?? "");
    if (JSON.stringify(again) !== JSON.stringify(state)) await fail(`the ${format} link did not restore the state: ${JSON.stringify(again).slice(0, 200)}`);
    if (!(await other.$eval("#error-box", (box) => box.hidden))) await fail(`the ${format} link shows a problem: ${await other.textContent("#error-box")}`);
    restored[format] = true;
    await other.close();
  }

  await finish(guards);
  if (comAfter === comBefore) await fail("the CoM readout did not change");

  process.stdout.write(
    `${JSON.stringify({
      ok: true,
      comBefore,
      comAfter,
      offlineAfterLoad: true,
      urdfImport: { com: comUrdf, warnings: importWarnings },
      urdfPermalink: { lengths, restored },
      screenshot: screenshotPath,
      foreignRequests: guards.foreignRequests,
      consoleErrors: guards.consoleErrors,
    })}\n`,
  );
}

main(run);
