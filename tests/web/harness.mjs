// What the dashboard's browser tests share: where the binaries and the page are, child
// processes that are killed on every way out, free loopback ports, and polling with a deadline.
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

import { chromium } from "playwright-core";
import { scratchDir as baseScratchDir } from "../support/processes.mjs";

export const HERE = path.dirname(fileURLToPath(import.meta.url));
export const SOURCE = process.env.PTZCOV_SOURCE_DIR || path.resolve(HERE, "../..");
export const PTZCOV = process.env.PTZCOV_BIN || path.join(SOURCE, "build/tools/ptzcov/ptzcov");
export const PTZCOVD = process.env.PTZCOVD_BIN || path.join(SOURCE, "build/tools/ptzcovd/ptzcovd");
export const CHROMIUM = process.env.PTZCOV_CHROMIUM || "/usr/bin/chromium";
export const OUTPUT = process.env.PTZCOV_TEST_OUTPUT || os.tmpdir();
export const SCENE = path.join(SOURCE, "config/demo-scene.json");
export const WEB_ROOT = path.join(SOURCE, "web");

// The programs every browser test runs: a missing one is a clear failure, not a spawn error.
export function assertProgramsExist() {
  for (const [what, file] of [["PTZCOV_BIN", PTZCOV], ["PTZCOVD_BIN", PTZCOVD], ["chromium", CHROMIUM]]) {
    assert.ok(fs.existsSync(file), what + ": " + file + " does not exist");
  }
}

// A test's own directory under the system's temporary one, removed on the way out; the
// output directory (screenshots) is made too.
export function scratchDir(prefix) {
  fs.mkdirSync(OUTPUT, { recursive: true });
  return baseScratchDir(prefix);
}

// The daemon configuration camsim prints for the demo scene's cameras at `base`, parsed.
export function printedConfig(base, extra = []) {
  const printed = spawnSync(PTZCOV, ["camsim", SCENE, "--port-base", String(base), "--print-config", ...extra],
                            { encoding: "utf8", timeout: 20000 });
  assert.equal(printed.status, 0, "camsim --print-config: " + printed.stderr);
  return JSON.parse(printed.stdout);
}

// Headless Chromium whose pages may reach `origin` only (and data: URLs with allowData): the
// dashboard must work on a site network with no way out. `outside` lists what was refused.
export async function offlineBrowser(origin, { allowData = false } = {}) {
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    // As root (CI) Chromium refuses its sandbox; the page is our own, on loopback.
    args: ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking"],
  });
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  const outside = [];
  await context.route("**/*", (route) => {
    const url = route.request().url();
    if (url.startsWith(origin + "/") || (allowData && url.startsWith("data:"))) return route.continue();
    outside.push(url);
    return route.abort();
  });
  return { browser, context, outside };
}

// Child processes, ports and polling: tests/support/processes.mjs.
export { freePortBase, killAll, near, sleep, start, stop, tmpDirs, until } from "../support/processes.mjs";
