// What the dashboard's browser tests share: where the binaries and the page are, child
// processes that are killed on every way out, free loopback ports, and polling with a deadline.
import assert from "node:assert/strict";
import { spawn, spawnSync } from "node:child_process";
import fs from "node:fs";
import net from "node:net";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

import { chromium } from "playwright-core";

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
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), prefix));
  tmpDirs.add(tmp);
  fs.mkdirSync(OUTPUT, { recursive: true });
  return tmp;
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

// ---- child processes: every one is killed on every way out -------------------------------

const children = new Set();
export const tmpDirs = new Set();

export function killAll(signal = "SIGKILL") {
  for (const child of children) {
    if (child.exitCode === null && child.signalCode === null) {
      try {
        child.kill(signal);
      } catch {
        // already gone
      }
    }
  }
}
process.on("exit", () => {
  killAll();
  for (const dir of tmpDirs) fs.rmSync(dir, { recursive: true, force: true });
});
for (const sig of ["SIGINT", "SIGTERM", "SIGHUP"]) {
  process.on(sig, () => {
    killAll();
    process.exit(1);
  });
}

// Starts a process and resolves once `ready` matches its output (stdout or stderr).
export function start(name, bin, args, ready, timeoutMs = 20000) {
  return new Promise((resolve, reject) => {
    const child = spawn(bin, args, { stdio: ["ignore", "pipe", "pipe"] });
    children.add(child);
    child.log = "";
    let done = false;
    const timer = setTimeout(() => {
      if (done) return;
      done = true;
      reject(new Error(name + " did not get ready in " + timeoutMs + " ms:\n" + child.log));
    }, timeoutMs);
    const onData = (chunk) => {
      child.log += chunk;
      if (child.log.length > 200000) child.log = child.log.slice(-100000);
      const m = ready.exec(child.log);
      if (m && !done) {
        done = true;
        clearTimeout(timer);
        resolve({ child, match: m });
      }
    };
    child.stdout.on("data", onData);
    child.stderr.on("data", onData);
    child.on("error", (e) => {
      if (done) return;
      done = true;
      clearTimeout(timer);
      reject(new Error(name + ": " + e.message));
    });
    child.on("exit", (code, signal) => {
      children.delete(child);
      if (done) return;
      done = true;
      clearTimeout(timer);
      reject(new Error(name + " exited early (" + (code ?? signal) + "):\n" + child.log));
    });
  });
}

export async function stop(child) {
  if (!child || child.exitCode !== null || child.signalCode !== null) return;
  const exited = new Promise((resolve) => child.once("exit", resolve));
  child.kill("SIGTERM");
  const timer = setTimeout(() => child.kill("SIGKILL"), 5000);
  await exited;
  clearTimeout(timer);
}

function portFree(port) {
  return new Promise((resolve) => {
    const srv = net.createServer();
    srv.once("error", () => resolve(false));
    srv.listen(port, "127.0.0.1", () => srv.close(() => resolve(true)));
  });
}

export async function freePortBase(count) {
  for (let attempt = 0; attempt < 100; ++attempt) {
    // Below the kernel's ephemeral range (32768..), where client connections take their ports.
    const base = 20000 + Math.floor(Math.random() * 12000);
    let ok = true;
    for (let i = 0; i < count && ok; ++i) ok = await portFree(base + i);
    if (ok) return base;
  }
  throw new Error("no free loopback port range");
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Polls `fn` until it returns a truthy value; fails with `what` and the last value otherwise.
export async function until(what, fn, timeoutMs = 20000) {
  const end = Date.now() + timeoutMs;
  let last;
  for (;;) {
    try {
      last = await fn();
      if (last) return last;
    } catch (e) {
      last = e;
    }
    if (Date.now() > end) assert.fail("timed out waiting for " + what + " (last: " + String(last) + ")");
    await sleep(200);
  }
}

export const near = (a, b, tol) => Math.abs(a - b) <= tol;
