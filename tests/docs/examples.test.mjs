// Every example of docs/ is run: the shell, Python and JavaScript blocks, in the order of their
// page, against one ptzcovd driving camsim's three cameras on 127.0.0.1 (PTZCOV and TOKEN set as
// the pages say), each must exit 0, and an `output` block after one must match what it printed
// (JSON: the same members; text: line by line, any number standing for a number). `log` blocks
// quote log lines: each literal part must be in the sources that write it. A fenced block that
// is not marked with a kind some test runs fails here.
import { test } from "node:test";
import assert from "node:assert/strict";
import { spawn } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { DOCS, HERE, KINDS, PYTHON, SOURCE, TOKENS, allBlocks, api, blocks, scratchDir, startSite, stopSite, until } from "./harness.mjs";

// Developer notes, not user documentation: their commands are CI's own (scripts/test.sh).
const EXEMPT = new Set(["DEVELOPING.md"]);
const RUN = new Set(["shell", "python", "javascript"]);

test("every fenced block of docs/ is marked with a kind a test runs", () => {
  const bad = allBlocks().filter((b) => !EXEMPT.has(b.file) && !(b.kind in KINDS))
      .map((b) => b.file + ":" + b.line + " (" + (b.kind || "unmarked") + ")");
  assert.deepEqual(bad, [], "mark each block with <!-- example: KIND --> (kinds: " + Object.keys(KINDS).join(", ") + ")");
  for (const b of allBlocks()) {
    if ((b.kind === "config" || b.kind === "config-part") && b.file !== "configuration.md")
      assert.fail(b.file + ":" + b.line + ": config blocks are checked in configuration.md only");
    if (b.kind === "output") {
      const list = blocks(path.join(DOCS, b.file));
      const before = list[list.indexOf(list.find((x) => x.line === b.line)) - 1];
      assert.ok(before && RUN.has(before.kind), b.file + ":" + b.line + ": an output block follows a block that runs");
    }
  }
});

// The string literals of the sources that write the log (drivers, daemon, api, tools).
function sourceLiterals() {
  const out = [];
  const walk = (dir) => {
    for (const e of fs.readdirSync(dir, { withFileTypes: true })) {
      const p = path.join(dir, e.name);
      if (e.isDirectory()) walk(p);
      else if (/\.(cpp|hpp)$/.test(e.name)) {
        for (const m of fs.readFileSync(p, "utf8").matchAll(/"((?:[^"\\\n]|\\.)*)"/g))
          out.push(m[1].replace(/\\(.)/g, "$1"));
      }
    }
  };
  for (const d of ["drivers", "daemon", "api", "tools"]) walk(path.join(SOURCE, d));
  return out;
}

// Whether `text` is what the code can write: the literals it joins (the first piece may be a
// literal's end, the last a literal's start, those between whole literals), or a piece of one.
function written(text, literals) {
  if (literals.some((l) => l.includes(text))) return true;
  const reach = new Array(text.length + 1).fill(false);
  reach[0] = true;
  for (let i = 0; i < text.length; ++i) {
    if (!reach[i]) continue;
    for (const l of literals) {
      if (!l) continue;
      if (i === 0) {
        for (let k = 1; k < l.length; ++k) if (text.startsWith(l.slice(k))) reach[l.length - k] = true;
      }
      if (text.startsWith(l, i)) reach[i + l.length] = true;
      if (i > 0 && l.startsWith(text.slice(i))) reach[text.length] = true;
    }
    if (reach[text.length]) return true;
  }
  return reach[text.length];
}

test("every quoted log line is written by the code", () => {
  const literals = sourceLiterals();
  const missing = [];
  let parts = 0;
  for (const b of allBlocks().filter((x) => x.kind === "log")) {
    for (const line of b.text.split("\n").filter((l) => l.trim())) {
      // "LEVEL: " is the daemon's log (log.cpp); <...> stands for what varies (a camera id, a
      // number, the camera's own words)
      const body = line.replace(/^(error|warning|info|debug): /, "");
      for (const part of body.split(/<[^>]*>/).map((x) => x.trim()).filter((x) => x.length >= 3)) {
        ++parts;
        if (!written(part, literals)) missing.push(b.file + ":" + b.line + ": " + JSON.stringify(part));
      }
    }
  }
  assert.ok(parts > 0 || !allBlocks().some((b) => b.kind === "log"));
  assert.deepEqual(missing, []);
});

function run(bin, args, { cwd, env, onFirstLine, timeoutMs = 60000 }) {
  return new Promise((resolve) => {
    const child = spawn(bin, args, { cwd, env, stdio: ["ignore", "pipe", "pipe"] });
    let stdout = "";
    let stderr = "";
    let first = false;
    const timer = setTimeout(() => child.kill("SIGKILL"), timeoutMs);
    child.stdout.on("data", (c) => {
      stdout += c;
      if (!first && stdout.includes("\n")) {
        first = true;
        if (onFirstLine) onFirstLine();
      }
    });
    child.stderr.on("data", (c) => (stderr += c));
    child.on("exit", (code, signal) => {
      clearTimeout(timer);
      resolve({ code: code ?? signal, stdout, stderr });
    });
  });
}

function matchOutput(expected, actual) {
  if (expected.lang === "json") {
    const want = JSON.parse(expected.text);
    let got;
    try {
      got = JSON.parse(actual);
    } catch {
      return "not JSON: " + actual;
    }
    const a = Object.keys(want).sort().join(",");
    const b = Object.keys(got).sort().join(",");
    return a === b ? null : "members " + b + ", the page shows " + a;
  }
  const want = expected.text.trimEnd().split("\n");
  const got = actual.trimEnd().split("\n");
  if (want.length !== got.length) return want.length + " lines on the page, " + got.length + " printed:\n" + actual;
  for (let i = 0; i < want.length; ++i) {
    const re = new RegExp("^" + want[i].split(/-?\d+(?:\.\d+)?/).map((s) => s.replace(/[.*+?^${}()|[\]\\]/g, "\\$&"))
        .join("-?\\d+(?:\\.\\d+)?") + "$");
    if (!re.test(got[i])) return "line " + (i + 1) + ": " + JSON.stringify(got[i]) + ", the page shows " + JSON.stringify(want[i]);
  }
  return null;
}

test("every shell, Python and JavaScript example runs against ptzcovd and camsim", { timeout: 140000 }, async () => {
  let site = null;
  try {
    site = await startSite("ptzcov-docs-examples-");
    const work = scratchDir("ptzcov-docs-work-");
    const env = { ...process.env, PTZCOV: site.origin, TOKEN: TOKENS.admin };
    let ran = 0;
    const failures = [];
    let previous = null;
    for (const b of allBlocks().filter((x) => !EXEMPT.has(x.file))) {
      if (b.kind === "output") {
        const why = previous ? matchOutput(b, previous.stdout) : "no block ran before it";
        if (why) failures.push(b.file + ":" + b.line + ": output differs: " + why);
        previous = null;
        continue;
      }
      previous = null;
      if (!RUN.has(b.kind)) continue;
      // trigger=event: once the example printed its first line, an event is posted (a density
      // change the stream clients wait for)
      const onFirstLine = /trigger=event/.test(b.args)
        ? () => api(site, "POST", "/events", { position: [1, 1, 0], sigma: 0.5, weight: 2, ttl_s: 30 })
        : undefined;
      let r;
      if (b.kind === "shell") {
        r = await run("/bin/sh", ["-euc", b.text], { cwd: work, env });
      } else if (b.kind === "python") {
        const file = path.join(work, "example.py");
        fs.writeFileSync(file, b.text);
        r = await run(PYTHON, [file], { cwd: work, env, onFirstLine });
      } else {
        // beside this test's node_modules, where `ws` resolves
        const file = path.join(HERE, ".example-" + process.pid + ".mjs");
        fs.writeFileSync(file, b.text);
        try {
          // global-websocket: Node 20's WebSocket is behind a flag (Node 22 has it on)
          const flags = /global-websocket/.test(b.args) && /^v20\./.test(process.version) ? ["--experimental-websocket"] : [];
          r = await run(process.execPath, [...flags, file], { cwd: work, env, onFirstLine });
        } finally {
          fs.rmSync(file, { force: true });
        }
      }
      ++ran;
      if (r.code !== 0) failures.push(b.file + ":" + b.line + " (" + b.kind + ") exited " + r.code + ":\n" + r.stdout + r.stderr);
      previous = r;
    }
    assert.ok(ran >= 10, "the examples were found (" + ran + ")");
    assert.deepEqual(failures, []);
    // What the examples did is in the daemon: the camera they added and removed is gone, the
    // obstacle and the density they put are there.
    const obstacles = await api(site, "GET", "/obstacles");
    assert.deepEqual(obstacles.body.obstacles, [{ min: [1.0, 3.0, 0.0], max: [3.5, 3.5, 2.0] }]);
    const density = await api(site, "GET", "/density");
    assert.equal(density.body.gaussians.length, 1);
    assert.deepEqual(density.body.gaussians[0].mean, [2.5, 3.2, 0.0]);
    assert.equal((await api(site, "GET", "/cameras/ptz4")).status, 404);
    const config = await api(site, "GET", "/config");
    assert.equal(config.body.loop.settle_timeout_s, 10);
    await until("the loop running", async () => (await api(site, "GET", "/state")).body.paused === false);
    // The log lines the pages say ptzcovd writes against camsim's cameras ("seen") are in its log.
    const logged = site.daemon.log.split("\n");
    const unseen = [];
    for (const b of allBlocks().filter((x) => x.kind === "log" && /\bseen\b/.test(x.args))) {
      for (const line of b.text.split("\n").filter((l) => l.trim())) {
        const re = new RegExp("^" + line.split(/<[^>]*>/).map((p) => p.replace(/[.*+?^${}()|[\]\\]/g, "\\$&")).join(".+?") + "$");
        if (!logged.some((l) => re.test(l))) unseen.push(b.file + ":" + b.line + ": " + line);
      }
    }
    assert.deepEqual(unseen, [], "log lines the page shows that ptzcovd did not write:\n" + site.daemon.log.slice(-3000));
  } finally {
    await stopSite(site);
  }
});
