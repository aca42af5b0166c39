// docs/configuration.md held to ptzcovd's parser, three ways:
// - every config block of the page (the first whole, each later one laid over it) passes
//   `ptzcovd --check-config`, and the daemon refuses an unknown member (so passing means something);
// - the members the blocks use are exactly the rows of the reference tables (a row no block uses,
//   or a member no row names, fails), and config/ptzcovd.example.json uses no other member;
// - every member name the parser's sources read is a row of the section it belongs to.
import { test } from "node:test";
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { DOCS, PTZCOVD, SOURCE, assertProgramsExist, blocks, scratchDir } from "./harness.mjs";

const PAGE = path.join(DOCS, "configuration.md");

// JSON with // and /* */ comments (outside strings), as ptzcovd reads it.
export function parseCommented(text) {
  let out = "";
  for (let i = 0; i < text.length; ++i) {
    const c = text[i];
    if (c === '"') {
      let j = i + 1;
      while (j < text.length && text[j] !== '"') j += text[j] === "\\" ? 2 : 1;
      out += text.slice(i, j + 1);
      i = j;
    } else if (c === "/" && text[i + 1] === "/") {
      while (i < text.length && text[i] !== "\n") ++i;
      out += "\n";
    } else if (c === "/" && text[i + 1] === "*") {
      i = text.indexOf("*/", i + 2) + 1;
    } else {
      out += c;
    }
  }
  return JSON.parse(out);
}

function merge(base, part) {
  if (typeof base !== "object" || base === null || Array.isArray(base) ||
      typeof part !== "object" || part === null || Array.isArray(part)) return structuredClone(part);
  const out = structuredClone(base);
  for (const [k, v] of Object.entries(part)) out[k] = k in out ? merge(out[k], v) : structuredClone(v);
  return out;
}

// Every member path of a document: "cameras[].calibration.pan.native" (arrays of objects as []).
function memberPaths(value, prefix = "", out = new Set()) {
  if (Array.isArray(value)) {
    for (const v of value) if (v && typeof v === "object" && !Array.isArray(v)) memberPaths(v, prefix + "[]", out);
  } else if (value && typeof value === "object") {
    for (const [k, v] of Object.entries(value)) {
      const p = prefix ? prefix + "." + k : k;
      out.add(p);
      memberPaths(v, p, out);
    }
  }
  return out;
}

function referenceRows() {
  const rows = [];
  let inTable = false;
  for (const line of fs.readFileSync(PAGE, "utf8").split("\n")) {
    if (/^\| field \| type \| default \| unit \| what it does \|$/.test(line)) inTable = true;
    else if (!line.startsWith("|")) inTable = false;
    const m = inTable && /^\| `([^`]+)` \|/.exec(line);
    if (m) rows.push(m[1]);
  }
  return rows;
}

function check(doc, files = []) {
  const dir = scratchDir("ptzcov-docs-config-");
  for (const f of files) {
    fs.mkdirSync(path.dirname(path.join(dir, f)), { recursive: true });
    fs.writeFileSync(path.join(dir, f), "placeholder\n");
  }
  fs.writeFileSync(path.join(dir, "ptzcovd.json"), JSON.stringify(doc, null, 2));
  const r = spawnSync(PTZCOVD, ["--check-config", "ptzcovd.json"], { cwd: dir, encoding: "utf8", timeout: 20000 });
  return { status: r.status, output: (r.stdout || "") + (r.stderr || "") };
}

// Whether this ptzcovd has log levels yet (the `log` section came with --log-level).
function hasLogLevels() {
  const r = spawnSync(PTZCOVD, ["--help"], { encoding: "utf8", timeout: 10000 });
  return /--log-level/.test((r.stdout || "") + (r.stderr || ""));
}

const rows = referenceRows();

test("the reference lists each member once", () => {
  assert.ok(rows.length > 100, "the reference tables were found (" + rows.length + " rows)");
  const dup = rows.filter((r, i) => rows.indexOf(r) !== i);
  assert.deepEqual(dup, []);
});

test("every config block of configuration.md passes ptzcovd --check-config", (t) => {
  assertProgramsExist();
  const list = blocks(PAGE).filter((b) => b.kind === "config" || b.kind === "config-part");
  assert.equal(list[0].kind, "config", "the first block is a whole file");
  const base = parseCommented(list[0].text);
  const logLevels = hasLogLevels();
  for (const b of list) {
    const part = parseCommented(b.text);
    const doc = b.kind === "config" ? part : merge(base, part);
    const files = (/files=(\S+)/.exec(b.args) || [null, ""])[1].split(",").filter(Boolean);
    const r = check(doc, files);
    if (!logLevels && "log" in part) {
      // Before log levels the section is refused as unknown; with them it must pass.
      assert.equal(r.status, 2, "line " + b.line + ": " + r.output);
      assert.match(r.output, /\blog\b/);
      t.diagnostic("configuration.md:" + b.line + ": this ptzcovd has no --log-level yet: the log block is refused");
      continue;
    }
    assert.equal(r.status, 0, "configuration.md:" + b.line + ": --check-config refused it:\n" + r.output);
  }
  const wrong = check(merge(base, { loop: { not_a_field: 1 } }));
  assert.equal(wrong.status, 2, wrong.output);
  assert.match(wrong.output, /loop\.not_a_field/);
});

test("the blocks use exactly the members the reference lists", () => {
  const list = blocks(PAGE).filter((b) => b.kind === "config" || b.kind === "config-part");
  const used = new Set();
  for (const b of list) for (const p of memberPaths(parseCommented(b.text))) used.add(p);
  const ref = new Set(rows);
  assert.deepEqual([...ref].filter((r) => !used.has(r)), [], "rows no block uses");
  assert.deepEqual([...used].filter((u) => !ref.has(u)), [], "members no row names");
});

test("config/ptzcovd.example.json passes and uses only members of the reference", () => {
  assertProgramsExist();
  const file = path.join(SOURCE, "config/ptzcovd.example.json");
  const r = spawnSync(PTZCOVD, ["--check-config", file], { encoding: "utf8", timeout: 20000 });
  assert.equal(r.status, 0, r.stdout + r.stderr);
  const ref = new Set(rows);
  const used = [...memberPaths(parseCommented(fs.readFileSync(file, "utf8")))];
  assert.deepEqual(used.filter((u) => !ref.has(u)), []);
});

// The parser's sources and the sections their member names belong to. A name read in one of
// them must be the last part of a row under one of its prefixes.
const SOURCES = [
  { file: "daemon/src/config.cpp", prefixes: [""] },
  { file: "daemon/src/tags_config.cpp", prefixes: ["tags."] },
  { file: "drivers/camera/src/calibration_json.cpp", prefixes: ["cameras[].calibration."],
    // calibration_to_json writes, it does not read
    until: "nlohmann::json calibration_to_json" },
  { file: "drivers/fake/src/fake_options.cpp", prefixes: ["cameras[].fake."] },
  { file: "scenario/src/scenario_json.cpp", prefixes: ["environment.", "model.", "density."],
    // what ptzcovd uses of the scenario reader: the environment, the model and the density
    from: "std::vector<coverage::Obstacle> parse_obstacles", until: "coverage::Camera parse_camera(" },
];
const READ = /\b(?:read_\w+|string|object|has|find|at|vec3|vector|number|positive|non_negative|integer|boolean|array)\("([A-Za-z_]+)"|std::pair\{"([A-Za-z_]+)"/g;

test("every member the parser reads is in the reference", () => {
  const missing = [];
  let names = 0;
  for (const s of SOURCES) {
    let text = fs.readFileSync(path.join(SOURCE, s.file), "utf8");
    if (s.from) text = text.slice(text.indexOf(s.from));
    if (s.until) text = text.slice(0, text.indexOf(s.until));
    for (const m of text.matchAll(READ)) {
      const name = m[1] || m[2];
      ++names;
      const ok = rows.some((r) => s.prefixes.some((p) => r.startsWith(p)) &&
                                  (r === name || r.endsWith("." + name)));
      if (!ok) missing.push(s.file + ": " + name);
    }
  }
  assert.ok(names > 80, "the sources were read (" + names + " names)");
  assert.deepEqual([...new Set(missing)], []);
});
