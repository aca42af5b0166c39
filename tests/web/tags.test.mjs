// The dashboard's tags, scan and snapshots in headless Chromium: ptzcovd starts on camsim's
// printed configuration with its tags section (nothing handed over: the cameras find the demo
// room's two tags themselves), and the page is checked against the daemon's own API. The scan is
// started from the page's Scan button once the page is loaded, so that everything it shows of
// the tags (markers, the scan's progress, the density's tag components) arrives live.
import { test } from "node:test";
import assert from "node:assert/strict";
import { randomBytes } from "node:crypto";
import fs from "node:fs";
import path from "node:path";
import {
  assertProgramsExist,
  offlineBrowser,
  printedConfig,
  scratchDir,
  OUTPUT, PTZCOV, PTZCOVD, SCENE, WEB_ROOT, freePortBase, killAll, near, sleep, start, stop,
  tmpDirs, until,
} from "./harness.mjs";

// web/view.js's PALETTE, which the daemon's annotation uses too, as the browser computes it.
const COLOURS = ["rgb(220, 40, 40)", "rgb(30, 100, 200)", "rgb(40, 160, 40)"];

test("the dashboard draws the found tags, follows the scan and shows the snapshots", { timeout: 170000 }, async () => {
  assertProgramsExist();
  const tmp = scratchDir("ptzcov-web-tags-");
  const token = randomBytes(18).toString("hex");
  let browser = null;
  try {
    const base = await freePortBase(3);
    const config = printedConfig(base);
    assert.ok(config.tags && config.tags.scan && config.tags.scan.on_start, "printed config without a scan on start");
    assert.deepEqual(config.density.gaussians, [], "the printed density must not hand over the tags");
    // Cameras at rest look again every 2 s: the snapshots keep changing after the scan.
    config.tags.recheck_period_s = 2;
    config.tags.scan.on_start = false;
    const configFile = path.join(tmp, "ptzcovd.json");
    fs.writeFileSync(configFile, JSON.stringify(config));
    const tokenFile = path.join(tmp, "tokens");
    fs.writeFileSync(tokenFile, "admin " + token + "\n", { mode: 0o600 });

    await start("camsim", PTZCOV, ["camsim", SCENE, "--port-base", String(base), "--bind", "127.0.0.1"],
                /camsim: ready/);
    const { child: daemon, match } = await start(
      "ptzcovd", PTZCOVD,
      ["--config", configFile, "--state-dir", path.join(tmp, "state"), "--listen", "127.0.0.1:0",
       "--token-file", tokenFile, "--web-root", WEB_ROOT],
      /listening on http:\/\/127\.0\.0\.1:(\d+)\//);
    const origin = "http://127.0.0.1:" + match[1];
    const api = async (method, route) => {
      const r = await fetch(origin + "/api/v1" + route, {
        method, headers: { Authorization: "Bearer " + token }, signal: AbortSignal.timeout(5000),
      });
      const text = await r.text();
      assert.ok(r.ok, method + " " + route + ": " + r.status + " " + text);
      return text ? JSON.parse(text) : null;
    };

    const session = await offlineBrowser(origin);
    browser = session.browser;
    const { context, outside } = session;
    const page = await context.newPage();
    const consoleErrors = [];
    page.on("console", (m) => {
      if (m.type() !== "error") return;
      // Before a camera's first look its snapshot is 503 (shown as "no snapshot yet"); the
      // browser logs every refused fetch.
      if (/status of 503/.test(m.text()) && /\/snapshot\?/.test(m.location().url || "")) return;
      consoleErrors.push(m.text());
    });
    page.on("pageerror", (e) => consoleErrors.push("uncaught: " + e.message));
    // Every snapshot the page asks for: which camera, when, with what.
    const snapshotRequests = [];
    page.on("request", (r) => {
      const m = /\/api\/v1\/cameras\/([^/]+)\/snapshot(\?.*)?$/.exec(r.url());
      if (m) snapshotRequests.push({ id: m[1], query: m[2] || "", at: Date.now(), auth: r.headers().authorization || "" });
    });
    await page.addInitScript(() => {
      window.__cspViolations = [];
      document.addEventListener("securitypolicyviolation", (e) =>
        window.__cspViolations.push(e.violatedDirective + " " + e.blockedURI));
      // The scan panel as it changes, to tell that the progress came live and not only at the end.
      window.__scanSeen = [];
      document.addEventListener("DOMContentLoaded", () => {
        const progress = document.getElementById("scan-progress");
        const record = () => window.__scanSeen.push([document.getElementById("scan-state").dataset.state,
                                                     Number(progress.dataset.done), Number(progress.dataset.planned)]);
        new MutationObserver(record).observe(progress, { attributes: true, attributeFilter: ["data-done"] });
        new MutationObserver(record).observe(document.getElementById("scan-state"), { attributes: true });
      });
    });

    await page.goto(origin + "/#token=" + token);
    await until("the stream to connect",
                async () => (await page.getAttribute("#connection", "data-state")) === "open");

    // No tag yet: the density list has no tag component. Then the Scan button, as an operator.
    assert.equal((await api("GET", "/tags")).tags.length, 0);
    assert.equal(await page.$$eval("#gaussian-table tbody tr[data-source=tag]", (trs) => trs.length), 0);
    await until("the Scan button", async () => page.isVisible("#btn-scan"));
    await page.click("#btn-scan");
    const scan = await until("the scan to finish", async () => {
      const s = await api("GET", "/scan");
      return s.state === "done" && s;
    }, 90000);  // about 20 s; the ceiling is for sanitizer builds
    assert.equal(scan.tags_found, 2);
    assert.ok(scan.views_planned > 0 && scan.views_done === scan.views_planned, JSON.stringify(scan));
    await until("the panel to show it done", async () =>
      (await page.getAttribute("#scan-state", "data-state")) === "done");
    assert.equal(await page.textContent("#scan-state"), "done");
    assert.equal(await page.getAttribute("#scan-tags", "data-value"), "2");
    assert.equal(await page.getAttribute("#scan-progress", "data-done"), String(scan.views_planned));
    assert.equal(await page.getAttribute("#scan-progress", "data-planned"), String(scan.views_planned));
    assert.equal(await page.textContent("#scan-progress-text"), scan.views_planned + " / " + scan.views_planned + " views");
    // The panel followed the scan while it ran, one view after another.
    const seen = await page.evaluate(() => window.__scanSeen);
    const midway = seen.filter(([st, done, planned]) => st === "scanning" && done > 0 && done < planned);
    assert.ok(midway.length >= 2, "scan progress seen: " + JSON.stringify(seen));
    for (let k = 1; k < midway.length; k++) assert.ok(midway[k][1] >= midway[k - 1][1], "progress went back");
    assert.ok(await page.isHidden("#scan-problems"), "problems listed for a clean scan");

    // Two tag markers on the top view, where the API puts the tags, black at their centre.
    const tags = (await api("GET", "/tags")).tags;
    assert.equal(tags.length, 2);
    const env = config.environment;
    const drawn = await until("two tags drawn", async () => {
      const d = JSON.parse((await page.getAttribute("#topview", "data-tags")) || "[]");
      return d.length === 2 && d;
    });
    const plot = JSON.parse(await page.getAttribute("#topview", "data-plot"));
    const scale = plot.w / (env.max[0] - env.min[0]);
    for (const t of tags) {
      const name = t.family + ":" + t.id;
      const mark = drawn.find((d) => d.id === name);
      assert.ok(mark, name + " not drawn: " + JSON.stringify(drawn));
      // Rechecks move a tag by a few millimetres between the two reads.
      const tol = 0.05 * scale;
      assert.ok(near(mark.x, plot.ox + (t.position[0] - env.min[0]) * scale, tol), name + " x " + mark.x);
      assert.ok(near(mark.y, plot.oy + (env.max[1] - t.position[1]) * scale, tol), name + " y " + mark.y);
      assert.ok(near(mark.edge, Math.max(10, t.size_m * scale), 1e-6), name + " edge " + mark.edge);
      // The black band of the square, between its white inner square and its edge, on four sides
      // (its centre has the uncertainty circle): no Gaussian, event or footprint is drawn so.
      const d = 0.375 * mark.edge;
      const pixels = await page.evaluate((points) => {
        const c = document.getElementById("topview");
        const dpr = window.devicePixelRatio || 1;
        const ctx = c.getContext("2d");
        return points.map(([x, y]) => [...ctx.getImageData(Math.round(x * dpr), Math.round(y * dpr), 1, 1).data]);
      }, [[mark.x - d, mark.y], [mark.x + d, mark.y], [mark.x, mark.y - d], [mark.x, mark.y + d]]);
      for (const rgba of pixels) {
        assert.ok(rgba[0] < 50 && rgba[1] < 50 && rgba[2] < 50 && rgba[3] === 255,
                  name + " marker pixels " + JSON.stringify(pixels));
      }
    }
    // The scan panel lists them; the density list has their components, found, not deletable.
    const tagRows = await page.$$eval("#tag-table tbody tr", (trs) => trs.map((tr) => tr.dataset.id));
    assert.deepEqual(tagRows.sort(), ["tag36h11:0", "tag36h11:1"]);
    const density = await api("GET", "/density");
    assert.deepEqual(density.tags.map((t) => t.id).sort(), ["tag36h11:0", "tag36h11:1"]);
    const componentRows = await until("the tags' components in the density list", async () => {
      const rows = await page.$$eval("#gaussian-table tbody tr[data-source=tag]", (trs) => trs.map((tr) =>
        ({ id: tr.dataset.id, buttons: tr.querySelectorAll("button").length, text: tr.textContent })));
      return rows.length === 2 && rows;
    });
    for (const row of componentRows) {
      assert.equal(row.buttons, 0, row.id + " offers a button");
      assert.match(row.text, /found by the cameras/);
    }

    // A snapshot per camera, annotated, 640 px wide, framed in the camera's colour.
    const ids = config.cameras.map((c) => c.id);
    await until("a snapshot loaded for every camera", async () => {
      const figures = await page.$$eval("#snapshots .snapshot", (fs) => fs.map((f) =>
        [f.dataset.id, f.dataset.loaded, f.dataset.width, f.dataset.height]));
      return figures.length === ids.length &&
             figures.every(([id, loaded, w, h], i) => id === ids[i] && loaded === "true" && w === "640" && h === "360");
    }, 20000);
    const looks = await page.$$eval("#snapshots .snapshot canvas", (cs) => cs.map((c) => {
      const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      let lo = 255;
      let hi = 0;
      for (let k = 0; k < d.length; k += 4 * 97) {
        lo = Math.min(lo, d[k]);
        hi = Math.max(hi, d[k]);
      }
      return { width: c.width, shown: c.getBoundingClientRect().width, border: getComputedStyle(c).borderTopColor, lo, hi };
    }));
    looks.forEach((l, i) => {
      assert.equal(l.width, 640);
      assert.ok(l.shown > 200, ids[i] + " shown " + l.shown + " px wide");
      assert.equal(l.border, COLOURS[i], ids[i] + " border");
      assert.ok(l.hi - l.lo > 60, ids[i] + " snapshot looks blank (" + l.lo + ".." + l.hi + ")");
    });
    assert.deepEqual(await page.$$eval("#snapshots .snapshot-error", (es) => es.filter((e) => !e.hidden).length), 0);
    assert.ok((await api("GET", "/state")).cameras.every((c) => c.snapshot_error === null));
    // Fetched annotated, with the token, again as the scan went on, never more than every ~3 s.
    assert.ok(snapshotRequests.every((r) => r.query === "?annotate=1" && r.auth === "Bearer " + token),
              JSON.stringify(snapshotRequests.slice(0, 3)));
    for (const id of ids) {
      const times = snapshotRequests.filter((r) => r.id === id).map((r) => r.at);
      assert.ok(times.length >= 2, id + " fetched " + times.length + " times");
      for (let k = 1; k < times.length; k++) {
        assert.ok(times[k] - times[k - 1] >= 2500, id + " fetched twice within " + (times[k] - times[k - 1]) + " ms");
      }
    }
    // Once the loop has put the cameras on the tags, their looks at rest show them outlined in
    // the camera's colour, which is the page's frame colour: the same palette by index.
    const settledFrom = Date.now();
    await until("every snapshot to show a tag outlined in its camera's colour", async () => {
      const counts = await page.$$eval("#snapshots .snapshot canvas", (cs, colours) => cs.map((c, i) => {
        const [r, g, b] = colours[i].match(/\d+/g).map(Number);
        const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
        let n = 0;
        for (let k = 0; k < d.length; k += 4) {
          if (Math.hypot(d[k] - r, d[k + 1] - g, d[k + 2] - b) < 50) n++;
        }
        return n;
      }), COLOURS);
      return counts.length === ids.length && counts.every((n) => n > 40) && counts;
    }, 40000);
    console.log("snapshots showed the outlined tags " + (Date.now() - settledFrom) + " ms after the scan's end was seen");
    await sleep(300);
    await page.screenshot({ path: path.join(OUTPUT, "dashboard-tags.png"), fullPage: true });

    // Scan again from the page, then cancel it.
    assert.ok(await page.isVisible("#btn-scan"));
    assert.ok(await page.isHidden("#btn-scan-cancel"));
    await page.click("#btn-scan");
    await until("the panel to show the new scan", async () =>
      ["pending", "scanning"].includes(await page.getAttribute("#scan-state", "data-state")));
    assert.ok(["pending", "scanning"].includes((await api("GET", "/scan")).state));
    await until("Cancel to replace Scan", async () =>
      (await page.isVisible("#btn-scan-cancel")) && (await page.isHidden("#btn-scan")));
    await page.screenshot({ path: path.join(OUTPUT, "dashboard-scanning.png"), fullPage: true });
    await page.click("#btn-scan-cancel");
    await until("the scan cancelled", async () => (await api("GET", "/scan")).state === "cancelled", 20000);
    await until("the panel to show it cancelled", async () =>
      (await page.getAttribute("#scan-state", "data-state")) === "cancelled");
    assert.ok(await page.isVisible("#btn-scan"));
    assert.ok(await page.isHidden("#btn-scan-cancel"));
    // The tags found before stay.
    assert.equal((await api("GET", "/tags")).tags.length, 2);

    // A phone-sized window: the panels stack, nothing sticks out sideways.
    await page.setViewportSize({ width: 420, height: 900 });
    await sleep(300);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, "horizontal overflow of " + overflow + " px at 420 px");
    await page.screenshot({ path: path.join(OUTPUT, "dashboard-tags-narrow.png"), fullPage: true });

    assert.deepEqual(consoleErrors, [], "console errors");
    assert.deepEqual(await page.evaluate(() => window.__cspViolations), [], "CSP violations");
    assert.deepEqual(outside, [], "requests that left the origin");
    await stop(daemon);
  } finally {
    if (browser) await browser.close().catch(() => {});
    killAll("SIGTERM");
    await sleep(200);
    killAll("SIGKILL");
    fs.rmSync(tmp, { recursive: true, force: true });
  }
});
