// What the docs tests share: where the binaries and documents are, child processes killed on
// every way out, free loopback ports, a camsim + ptzcovd pair, and the marked blocks of docs/.
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

export const HERE = path.dirname(fileURLToPath(import.meta.url));
export const SOURCE = process.env.PTZCOV_SOURCE_DIR || path.resolve(HERE, "../..");
export const PTZCOV = process.env.PTZCOV_BIN || path.join(SOURCE, "build/tools/ptzcov/ptzcov");
export const PTZCOVD = process.env.PTZCOVD_BIN || path.join(SOURCE, "build/tools/ptzcovd/ptzcovd");
export const PYTHON = process.env.PTZCOV_PYTHON || "/usr/bin/python3";
export const SCENE = path.join(SOURCE, "config/demo-scene.json");
export const DOCS = path.join(SOURCE, "docs");
export const OPENAPI = path.join(SOURCE, "api/openapi.json");
export const BIN = path.join(HERE, "node_modules/.bin");

export function assertProgramsExist() {
  for (const [what, file] of [["PTZCOV_BIN", PTZCOV], ["PTZCOVD_BIN", PTZCOVD]]) {
    assert.ok(fs.existsSync(file), what + ": " + file + " does not exist");
  }
}

// Child processes, scratch directories, ports and polling: tests/support/processes.mjs.
export { freePortBase, scratchDir, sleep, start, stop, until } from "../support/processes.mjs";
import { scratchDir, start, stop, until, freePortBase, sleep } from "../support/processes.mjs";

// ---- a site: camsim's three demo cameras and a ptzcovd driving them ----------------------

export const TOKENS = {
  admin: "docs-admin-token-0123456789",
  operator: "docs-operator-token-012345",
  viewer: "docs-viewer-token-01234567",
};

// camsim on `base`..`base+2`, ptzcovd on `base+3` with the config camsim prints (tags found by
// a scan on request only, so that nothing moves the cameras before the test asks), tokens of
// every role. Resolves once every camera is online.
export async function startSite(prefix) {
  assertProgramsExist();
  const dir = scratchDir(prefix);
  const base = await freePortBase(6);
  const printed = spawnSync(PTZCOV, ["camsim", SCENE, "--port-base", String(base), "--print-config"],
                            { encoding: "utf8", timeout: 20000 });
  assert.equal(printed.status, 0, "camsim --print-config: " + printed.stderr);
  const config = JSON.parse(printed.stdout);
  config.tags.scan = { ...(config.tags.scan || {}), on_start: false };
  const configFile = path.join(dir, "ptzcovd.json");
  fs.writeFileSync(configFile, JSON.stringify(config, null, 2), { mode: 0o600 });
  const tokenFile = path.join(dir, "tokens");
  fs.writeFileSync(tokenFile, Object.entries(TOKENS).map(([r, t]) => r + " " + t + "\n").join(""),
                   { mode: 0o600 });
  const { child: camsim } = await start(
      "camsim", PTZCOV, ["camsim", SCENE, "--port-base", String(base), "--bind", "127.0.0.1"], /camsim: ready/);
  const port = base + 3;
  const { child: daemon } = await start(
      "ptzcovd", PTZCOVD,
      ["--config", configFile, "--state-dir", path.join(dir, "state"), "--listen", "127.0.0.1:" + port,
       "--token-file", tokenFile],
      /listening on http:\/\/127\.0\.0\.1:\d+\//);
  const origin = "http://127.0.0.1:" + port;
  const site = { dir, base, port, origin, config, configFile, camsim, daemon, freePort: base + 4,
                 freePort2: base + 5 };
  await until("every camera online", async () => {
    const s = await api(site, "GET", "/state");
    return s.body.cameras.length === 3 && s.body.cameras.every((c) => c.status === "online");
  }, 30000);
  return site;
}

export async function stopSite(site) {
  if (!site) return;
  await stop(site.daemon);
  await stop(site.camsim);
}

// One request to `origin` + /api/v1 + route; resolves {status, headers, body, text}.
export async function api(site, method, route, body, { token = TOKENS.admin, origin } = {}) {
  const r = await fetch((origin || site.origin) + "/api/v1" + route, {
    method,
    headers: { Authorization: "Bearer " + token, ...(body !== undefined ? { "Content-Type": "application/json" } : {}) },
    body: body !== undefined ? JSON.stringify(body) : undefined,
    signal: AbortSignal.timeout(10000),
  });
  const text = await r.text();
  let parsed = null;
  try {
    parsed = text ? JSON.parse(text) : null;
  } catch {
    parsed = null;
  }
  return { status: r.status, headers: r.headers, body: parsed, text };
}

// ---- the marked blocks of docs/*.md ------------------------------------------------------

// Every fenced block of a Markdown file, with the `<!-- example: KIND [NAME] -->` comment on the
// line before its fence (kind null when unmarked).
export function blocks(file) {
  const lines = fs.readFileSync(file, "utf8").split("\n");
  const out = [];
  for (let i = 0; i < lines.length; ++i) {
    const fence = /^(\s*)(```+|~~~+)\s*([\w-]*)\s*$/.exec(lines[i]);
    if (!fence) continue;
    const marker = i > 0 ? /^<!--\s*example:\s*([\w-]+)(?:\s+([^>]*?))?\s*-->\s*$/.exec(lines[i - 1]) : null;
    const body = [];
    let j = i + 1;
    for (; j < lines.length && !lines[j].startsWith(fence[1] + fence[2]); ++j) body.push(lines[j]);
    out.push({ file: path.basename(file), line: i + 1, lang: fence[3], kind: marker ? marker[1] : null,
               args: marker && marker[2] ? marker[2].trim() : "", text: body.join("\n") + "\n" });
    i = j;
  }
  return out;
}

export function allBlocks() {
  return fs.readdirSync(DOCS).filter((f) => f.endsWith(".md")).sort()
      .flatMap((f) => blocks(path.join(DOCS, f)));
}

// The kinds of marked block and the test that runs each: a block of any other kind, or none,
// fails examples.test.mjs.
export const KINDS = {
  config: "configuration.test.mjs: a whole config, ptzcovd --check-config",
  "config-part": "configuration.test.mjs: merged into the doc's first config, --check-config",
  shell: "examples.test.mjs: run by sh against camsim + ptzcovd",
  python: "examples.test.mjs: run by /usr/bin/python3 against camsim + ptzcovd",
  javascript: "examples.test.mjs: run by node against camsim + ptzcovd",
  output: "examples.test.mjs: what the block before it printed (compared by shape)",
  diagram: "not an example: a picture in text, not executed",
  log: "examples.test.mjs: log lines quoted; each literal part must be in the sources",
  calibrate: "tests/calibrate (CalibrateDocs): ptzcov calibrate's commands, run against camsim",
  "calibrate-marks": "tests/calibrate (CalibrateDocs): the marks file those commands read",
  "calibrate-output": "tests/calibrate (CalibrateDocs): what the first command printed, by shape",
  calibration: "tests/calibrate (CalibrateDocs): a calibration block, in a config, --check-config",
};
