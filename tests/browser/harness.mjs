// What every page script shares: its two arguments, the failure exit and
// the overall deadline, Debian's chromium (never a downloaded browser) with
// the guards every script ends on — no request to another host, none to the
// server's API, no console error or warning, no page error, no failed
// response — and the small DOM helpers.
//
//   const { baseUrl, screenshotPath } = start("robot-page", 120_000);
//   const { context, page, watch, guards } = await launch(baseUrl);
//   …
//   await finish(guards);
import { chromium } from "playwright-core";

/** The longest any single wait may take (ms). */
export const WAIT_MS = 15_000;

let browser;
let deadline;
let name = "page";

/** Closes the browser and exits 1 with `reason` on stderr. */
export async function fail(reason) {
  process.stderr.write(`${name}: FAIL: ${reason}\n`);
  try {
    await browser?.close();
  } catch {
    // Closing is best effort once the test has failed.
  }
  process.exit(1);
}

/** Reads `<baseUrl> <screenshotPath>` and starts the `totalMs` deadline. */
export function start(scriptName, totalMs) {
  name = scriptName;
  const [baseUrlArg, screenshotPath] = process.argv.slice(2);
  if (baseUrlArg === undefined || screenshotPath === undefined) {
    process.stderr.write(`usage: node tests/browser/${scriptName}.mjs <baseUrl> <screenshotPath>\n`);
    process.exit(2);
  }
  deadline = setTimeout(() => void fail(`the run took longer than ${totalMs / 1000} s`), totalMs);
  return { baseUrl: new URL(baseUrlArg.endsWith("/") ? baseUrlArg : `${baseUrlArg}/`), screenshotPath };
}

/** Runs the script's `run`, turning any throw into a failure. */
export function main(run) {
  run().catch((error) => fail(error instanceof Error ? error.message.split("\n")[0] : String(error)));
}

/** The host a request goes to; `null` for URLs that are not network requests. */
function hostOf(url) {
  if (url.startsWith("data:")) return null;
  if (url.startsWith("blob:")) return new URL(url.slice(5)).host;
  return new URL(url).host;
}

/**
 * Launches chromium and opens one page on a context recording what the
 * guards check. `watch(page)` does the same for further pages.
 */
export async function launch(baseUrl, contextOptions = {}) {
  browser = await chromium.launch({
    executablePath: "/usr/bin/chromium",
    args: [
      "--headless",
      "--no-sandbox",
      "--disable-gpu",
      "--disable-quic",
      "--no-first-run",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
    ],
    timeout: WAIT_MS,
  });
  const context = await browser.newContext({ viewport: { width: 1600, height: 1000 }, ...contextOptions });
  const guards = { foreignRequests: [], apiRequests: [], consoleErrors: [], badResponses: [] };
  const seenMessages = new WeakSet();
  const onConsole = (message) => {
    if (seenMessages.has(message)) return;
    seenMessages.add(message);
    if (message.type() === "error" || message.type() === "warning") {
      guards.consoleErrors.push(`${message.type()}: ${message.text()}`);
    }
  };
  const watch = (page) => {
    page.setDefaultTimeout(WAIT_MS);
    page.on("console", onConsole);
    page.on("worker", (worker) => worker.on("console", onConsole));
    page.on("pageerror", (error) => guards.consoleErrors.push(`pageerror: ${error.message}`));
  };
  context.on("request", (request) => {
    const host = hostOf(request.url());
    if (host !== null && host !== baseUrl.host) guards.foreignRequests.push(request.url());
    const { pathname } = new URL(request.url());
    if (host === baseUrl.host && (pathname.startsWith("/v1/") || pathname === "/healthz")) guards.apiRequests.push(request.url());
  });
  context.on("response", (response) => {
    if (response.status() >= 400) guards.badResponses.push(`${response.status()} ${response.url()}`);
  });
  const page = await context.newPage();
  watch(page);
  return { context, page, watch, guards };
}

/** Closes the browser, stops the deadline and fails on any guard. */
export async function finish(guards) {
  await browser.close();
  clearTimeout(deadline);
  if (guards.foreignRequests.length > 0) await fail(`requests to other hosts: ${guards.foreignRequests.join(", ")}`);
  if (guards.apiRequests.length > 0) await fail(`the page called the server's API: ${guards.apiRequests.join(", ")}`);
  if (guards.consoleErrors.length > 0) await fail(`console errors or warnings: ${guards.consoleErrors.join(" | ")}`);
  if (guards.badResponses.length > 0) await fail(`failed responses: ${guards.badResponses.join(", ")}`);
}

/**
 * Waits until `fn(arg)` is true in the page, or fails with `what` and the
 * text of the page's `statusSelectors` (its status lines and error box).
 */
export async function waitFor(page, fn, arg, what, statusSelectors = ["#error-box"]) {
  try {
    await page.waitForFunction(fn, arg, { timeout: WAIT_MS });
  } catch {
    const status = await page.evaluate(
      (selectors) => selectors.map((s) => `${s}: ${document.querySelector(s)?.textContent?.replace(/\s+/g, " ").trim()}`).join(" | "),
      statusSelectors,
    );
    await fail(`${what}: not within ${WAIT_MS / 1000} s (${status})`);
  }
}

/** An attribute's value, `""` when absent. */
export const attr = async (page, selector, name) => (await page.getAttribute(selector, name)) ?? "";
/** An element's text with its white space collapsed. */
export const text = async (page, selector) => ((await page.textContent(selector)) ?? "").replace(/\s+/g, " ").trim();
/** A displayed number: a true minus sign, no thousands separators, any unit after it dropped. */
export const numberOf = (shown) => Number(shown.replace("\u2212", "-").replace(/,/g, "").replace(/[^0-9.eE+-].*$/, ""));
