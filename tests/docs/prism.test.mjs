// api/openapi.json against the real daemon through a validating proxy: every operation of the
// document is sent through `prism proxy --errors` in front of ptzcovd (+ camsim), and neither a
// request the daemon takes (refused by the document: prism answers 422 itself) nor a response it
// gives (not what the document says: an sl-violations header) may show a violation. The proxy is
// first shown to catch both on a document made wrong on purpose, so that silence means something.
import { test } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { BIN, OPENAPI, TOKENS, api, scratchDir, start, startSite, stop, stopSite, until } from "./harness.mjs";

const METHODS = ["get", "put", "post", "delete", "patch"];

function operations(doc) {
  const out = [];
  for (const [p, ops] of Object.entries(doc.paths))
    for (const m of METHODS) if (ops[m]) out.push(m.toUpperCase() + " " + p);
  return out.sort();
}

// The document's path template a concrete route matches ("/cameras/cam1" -> "/cameras/{id}").
function template(doc, route) {
  const p = route.split("?")[0];
  for (const t of Object.keys(doc.paths)) {
    const re = new RegExp("^" + t.replace(/\{[^}]+\}/g, "[^/]+").replace(/\./g, "\\.") + "$");
    if (re.test(p)) return t;
  }
  return null;
}

async function startPrism(documentFile, upstream, port) {
  const { child } = await start(
      "prism", path.join(BIN, "prism"),
      ["proxy", documentFile, upstream, "--errors", "-h", "127.0.0.1", "-p", String(port)],
      /Prism is listening on/, { timeoutMs: 60000 });
  return child;
}

test("every operation of api/openapi.json passes prism proxy --errors both ways", { timeout: 150000 }, async () => {
  const doc = JSON.parse(fs.readFileSync(OPENAPI, "utf8"));
  let site = null;
  let prism = null;
  try {
    site = await startSite("ptzcov-docs-prism-");
    const upstream = site.origin + "/api/v1";

    // 1. The proxy catches both directions on a wrong document.
    const wrong = structuredClone(doc);
    wrong.components.schemas.State.required = [...(wrong.components.schemas.State.required || []),
                                                "not_a_field"];
    const wrongFile = path.join(scratchDir("ptzcov-docs-wrong-"), "openapi.json");
    fs.writeFileSync(wrongFile, JSON.stringify(wrong));
    prism = await startPrism(wrongFile, upstream, site.freePort);
    const wrongVia = "http://127.0.0.1:" + site.freePort;
    const auth = { Authorization: "Bearer " + TOKENS.admin };
    const r1 = await fetch(wrongVia + "/state", { headers: auth, signal: AbortSignal.timeout(10000) });
    assert.equal(r1.status, 500, "a response against the document is an error");
    assert.match(r1.headers.get("sl-violations") || "", /not_a_field/);
    const r2 = await fetch(wrongVia + "/events", {
      method: "POST", headers: { ...auth, "Content-Type": "application/json" },
      body: JSON.stringify({ mean: [1, 1, 0], sigma: 1, weight: 1, ttl_s: 5 }), signal: AbortSignal.timeout(10000) });
    assert.equal(r2.status, 422, "a request against the document is refused");
    assert.match(await r2.text(), /additional properties; found 'mean'/);
    await stop(prism);
    prism = null;

    prism = await startPrism(OPENAPI, upstream, site.freePort2);
    const via = "http://127.0.0.1:" + site.freePort2;
    const seen = new Set();
    const failures = [];
    // invalid: a request the document refuses (prism answers 422), which the daemon must refuse
    // too (sent to it directly: 400), or the document is narrower than the server.
    const call = async (method, route, body, { token, expect, invalid = false } = {}) => {
      const r = await fetch(via + route, {
        method,
        headers: { Authorization: "Bearer " + (token || TOKENS.admin),
                   ...(body !== undefined ? { "Content-Type": "application/json" } : {}) },
        body: body !== undefined ? JSON.stringify(body) : undefined,
        signal: AbortSignal.timeout(15000),
      });
      const text = await r.text();
      const where = method + " " + route + " -> " + r.status;
      const t = template(doc, route);
      assert.ok(t, "no path of the document matches " + route);
      seen.add(method + " " + t);
      const violations = r.headers.get("sl-violations");
      if (violations) failures.push(where + ": response violates the document: " + violations);
      const prismSaid = (r.headers.get("content-type") || "").includes("application/problem+json");
      if (invalid) {
        if (r.status !== 422 || !prismSaid) failures.push(where + ": the document took an invalid request");
        const direct = await api(site, method, route, body, { token });
        if (direct.status !== 400) failures.push(method + " " + route + " -> " + direct.status +
                                                 " from ptzcovd, which the document refuses: " + direct.text);
        return { status: r.status, body: null };
      }
      if (prismSaid) failures.push(where + ": prism refused or failed: " + text);
      if (expect !== undefined && r.status !== expect) failures.push(where + ": expected " + expect + ": " + text);
      let parsed = null;
      try {
        parsed = JSON.parse(text);
      } catch {
        parsed = null;
      }
      return { status: r.status, body: parsed, type: r.headers.get("content-type") };
    };

    await call("GET", "/health", undefined, { expect: 200 });
    await call("GET", "/state", undefined, { expect: 200 });
    await call("GET", "/state", undefined, { token: "wrong", expect: 401 });
    await call("GET", "/openapi.json", undefined, { expect: 200 });
    await call("GET", "/metrics", undefined, { expect: 200 });
    await call("GET", "/stream", undefined, { expect: 426 });
    const config = await call("GET", "/config", undefined, { expect: 200 });
    await call("PUT", "/config", config.body, { expect: 200 });
    await call("GET", "/cameras", undefined, { expect: 200 });
    const cam1 = await call("GET", "/cameras/cam1", undefined, { expect: 200 });
    await call("GET", "/cameras/none", undefined, { expect: 404 });
    await call("PUT", "/cameras/cam1", cam1.body, { expect: 200 });
    const fake = { ...structuredClone(config.body.cameras[0]), id: "fake1", driver: "fake" };
    for (const k of ["url", "user", "password", "password_set"]) delete fake[k];
    await call("POST", "/cameras", fake, { expect: 201 });
    await call("POST", "/cameras", fake, { expect: 409 });
    await call("PUT", "/cameras/fake1", { ...fake, R: 3.5 }, { expect: 200 });
    await call("DELETE", "/cameras/fake1", undefined, { expect: 204 });
    await call("POST", "/events", { position: [2, 2, 0], sigma: 0.5, weight: 3, ttl_s: 60 }, { expect: 201 });
    const g = await call("POST", "/density/gaussians", { mean: [1, 1, 0], sigma: 0.5, weight: 2 }, { expect: 201 });
    const density = await call("GET", "/density", undefined, { expect: 200 });
    assert.ok(density.body.events.length >= 1, "the event posted is in GET /density");
    // What GET /density returns, events and tags included, goes back as it is.
    await call("PUT", "/density", density.body, { expect: 200 });
    await call("DELETE", "/density/gaussians/" + (g.body && g.body.id), undefined, { expect: 204 });
    await call("PUT", "/density", { base: 1, gaussians: [{ mean: [1, 1, 0], sigma: -1, weight: 1 }] },
               { invalid: true });
    await call("POST", "/events", { mean: [2, 2, 0], sigma: 0.5, weight: 3, ttl_s: 60 }, { invalid: true });
    const obstacles = await call("GET", "/obstacles", undefined, { expect: 200 });
    await call("PUT", "/obstacles", { obstacles: [{ min: [1, 3, 0], max: [3.5, 3.5, 2] }] }, { expect: 200 });
    await call("PUT", "/obstacles", obstacles.body, { expect: 200 });
    await call("POST", "/control/pause", undefined, { expect: 200 });
    await call("POST", "/control/step", undefined, { expect: 200 });
    await call("POST", "/control/resume", undefined, { expect: 200 });
    await call("GET", "/coverage", undefined, { expect: 200 });
    // (prism passes a binary body on as text: the bytes it forwards are not the daemon's)
    const png = await call("GET", "/coverage?format=png&width=200", undefined, { expect: 200 });
    assert.equal(png.type, "image/png");
    await call("GET", "/coverage?max_cells=100", undefined, { expect: 200 });
    await call("GET", "/coverage?format=gif", undefined, { invalid: true });
    await call("GET", "/tags", undefined, { expect: 200 });
    await call("GET", "/scan", undefined, { expect: 200 });
    await call("POST", "/scan", undefined, { expect: 202 });
    // A snapshot exists once the scan's first view of cam1 is taken.
    await until("a snapshot of cam1", async () =>
      (await api(site, "GET", "/cameras/cam1/snapshot")).status === 200, 40000);
    await call("DELETE", "/scan", undefined, { expect: 200 });
    await until("the scan cancelled", async () => (await api(site, "GET", "/scan")).body.state !== "running");
    await call("GET", "/scan", undefined, { expect: 200 });
    await call("GET", "/cameras/cam1/snapshot", undefined, { expect: 200 });
    await call("GET", "/cameras/cam1/snapshot?annotate=1", undefined, { expect: 200 });
    await call("GET", "/state", undefined, { token: TOKENS.viewer, expect: 200 });
    await call("POST", "/control/pause", undefined, { token: TOKENS.viewer, expect: 403 });

    assert.deepEqual(failures, []);
    assert.deepEqual([...seen].sort(), operations(doc), "every operation of the document was sent");
  } finally {
    await stop(prism);
    await stopSite(site);
  }
});
