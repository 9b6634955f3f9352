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
// full-page screenshot of the FORREST state, and prints one JSON line.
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

async function run() {
  const { context, page, guards } = await launch(baseUrl);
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

  await finish(guards);
  if (comAfter === comBefore) await fail("the CoM readout did not change");

  process.stdout.write(
    `${JSON.stringify({
      ok: true,
      comBefore,
      comAfter,
      offlineAfterLoad: true,
      urdfImport: { com: comUrdf, warnings: importWarnings },
      screenshot: screenshotPath,
      foreignRequests: guards.foreignRequests,
      consoleErrors: guards.consoleErrors,
    })}\n`,
  );
}

main(run);
