// Child processes for the Node test suites (tests/web, tests/docs): started until they print
// that they are ready, killed on every way out, with scratch directories removed, free loopback
// ports and polling with a deadline.
import assert from "node:assert/strict";
import { spawn } from "node:child_process";
import fs from "node:fs";
import net from "node:net";
import os from "node:os";
import path from "node:path";

const children = new Set();
export const tmpDirs = new Set();

// A directory under the system's temporary one, removed when the process exits.
export function scratchDir(prefix) {
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), prefix));
  tmpDirs.add(tmp);
  return tmp;
}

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
export function start(name, bin, args, ready, { timeoutMs = 20000, cwd } = {}) {
  return new Promise((resolve, reject) => {
    const child = spawn(bin, args, { stdio: ["ignore", "pipe", "pipe"], cwd });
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

// `count` consecutive free loopback ports in 20000..32000: below the kernel's ephemeral range
// (32768..), where client connections take their ports.
export async function freePortBase(count) {
  for (let attempt = 0; attempt < 100; ++attempt) {
    const base = 20000 + Math.floor(Math.random() * (12000 - count));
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
