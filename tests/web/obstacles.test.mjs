// The obstacle editor in a real browser: headless Chromium (playwright-core) on ptzcovd's
// dashboard while ptzcovd drives three camsim cameras, its config with a shelf in front of cam3.
// The map shows the shelf; a box is added through the form (its centre from a click on the map),
// dragged on the map and deleted, each checked with GET /obstacles over HTTP, and a second
// (operator's) page follows every edit live while its own edit is refused and changes nothing.
// Everything on 127.0.0.1.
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
  OUTPUT, PTZCOV, PTZCOVD, SCENE, WEB_ROOT, freePortBase, killAll, near, sleep, start, tmpDirs,
  until,
} from "./harness.mjs";

const round = (v) => Math.round(v * 100) / 100;
// Lists of boxes compared by value (the daemon's JSON has its keys in its own order).
const boxes = (list) => JSON.stringify((list || []).map((b) => [b.min, b.max]));

test("an admin adds, drags and deletes an obstacle on the map", { timeout: 110000 }, async () => {
  assertProgramsExist();
  const tmp = scratchDir("ptzcov-web-obstacles-");
  const admin = randomBytes(18).toString("hex");
  const operator = randomBytes(18).toString("hex");
  let browser = null;
  try {
    const base = await freePortBase(3);
    const configFile = path.join(tmp, "ptzcovd.json");
    const printed = printedConfig(base, ["--no-tags"]);
    // A shelf 1.2 m long and 2.2 m high between cam3 (x 0.15, y 5.42) and the room's middle.
    const shelf = { min: [1.2, 4.6, 0], max: [2.4, 4.9, 2.2] };
    printed.environment.obstacles = [shelf];
    fs.writeFileSync(configFile, JSON.stringify(printed, null, 2));
    const tokenFile = path.join(tmp, "tokens");
    fs.writeFileSync(tokenFile, "admin " + admin + "\noperator " + operator + "\n", { mode: 0o600 });
    await start("camsim", PTZCOV, ["camsim", SCENE, "--port-base", String(base), "--bind", "127.0.0.1"],
                /camsim: ready/);
    const { match } = await start("ptzcovd", PTZCOVD,
                                  ["--config", configFile, "--state-dir", path.join(tmp, "state"), "--listen",
                                   "127.0.0.1:0", "--token-file", tokenFile, "--web-root", WEB_ROOT],
                                  /listening on http:\/\/127\.0\.0\.1:(\d+)\//);
    const origin = "http://127.0.0.1:" + match[1];
    const api = async (method, route, body) => {
      const r = await fetch(origin + "/api/v1" + route, {
        method,
        headers: { Authorization: "Bearer " + admin, ...(body ? { "Content-Type": "application/json" } : {}) },
        body: body ? JSON.stringify(body) : undefined,
        signal: AbortSignal.timeout(5000),
      });
      const text = await r.text();
      assert.ok(r.ok, method + " " + route + ": " + r.status + " " + text);
      return text ? JSON.parse(text) : null;
    };
    assert.equal(boxes((await api("GET", "/obstacles")).obstacles), boxes([shelf]));

    const session = await offlineBrowser(origin, { allowData: true });
    browser = session.browser;
    const { context, outside } = session;
    const consoleErrors = [];
    let expectedStatus = 0;  // a refusal the test asks for, which the browser logs
    const watch = (p) => {
      p.on("console", (m) => {
        if (m.type() !== "error") return;
        if (expectedStatus && m.text().includes("status of " + expectedStatus + " ")) return;
        consoleErrors.push(m.text());
      });
      p.on("pageerror", (e) => consoleErrors.push("uncaught: " + e.message));
    };
    const page = await context.newPage();
    watch(page);
    await page.goto(origin + "/#token=" + admin);
    await until("the stream to connect",
                async () => (await page.getAttribute("#connection", "data-state")) === "open");
    await until("3 cameras online in the table", async () =>
      (await page.$$eval("#camera-table tbody tr[data-status=online]", (trs) => trs.length)) === 3, 30000);
    // The configured shelf: in the table and on the map, where it is.
    await page.waitForSelector('#obstacle-table tr[data-index="0"]', { timeout: 10000 });
    assert.match(await page.textContent('#obstacle-table tr[data-index="0"]'), /1\.20 – 2\.40.*4\.60 – 4\.90.*0\.00 – 2\.20/);
    const drawnAt = async (p = page) => JSON.parse((await p.getAttribute("#topview", "data-obstacles")) || "[]");

    // A click on the map sets the form's centre (55 % across, 50 % up); the box goes from there.
    const config = await api("GET", "/config");
    const env = config.environment;
    const plot = JSON.parse(await page.getAttribute("#topview", "data-plot"));
    await page.click("#topview", { position: { x: plot.ox + 0.55 * plot.w, y: plot.oy + 0.5 * plot.h } });
    const cx = Number(await page.inputValue("#obstacle-form input[name=x]"));
    const cy = Number(await page.inputValue("#obstacle-form input[name=y]"));
    assert.ok(near(cx, env.min[0] + 0.55 * (env.max[0] - env.min[0]), 0.02), "centre x " + cx);
    assert.ok(near(cy, env.min[1] + 0.5 * (env.max[1] - env.min[1]), 0.02), "centre y " + cy);
    await page.fill("#obstacle-form input[name=width]", "0.6");
    await page.fill("#obstacle-form input[name=depth]", "2");
    await page.fill("#obstacle-form input[name=z0]", "0");
    await page.fill("#obstacle-form input[name=z1]", "1.8");
    await page.click("#obstacle-form button[type=submit]");
    const want = { min: [round(cx - 0.3), round(cy - 1), 0], max: [round(cx + 0.3), round(cy + 1), 1.8] };
    const sameBox = (a, b, tol) => [0, 1, 2].every((k) => near(a.min[k], b.min[k], tol) && near(a.max[k], b.max[k], tol));
    const added = await until("the box in GET /obstacles", async () => {
      const list = (await api("GET", "/obstacles")).obstacles;
      return list.length === 2 && sameBox(list[0], shelf, 0) && sameBox(list[1], want, 1e-9) && list[1];
    });
    await page.waitForSelector('#obstacle-table tr[data-index="1"]', { timeout: 10000 });
    assert.match(await page.textContent('#obstacle-table tr[data-index="1"]'), /0\.00 – 1\.80/);
    // The config and the loop have it too, and the map draws both where they are.
    assert.equal(boxes((await api("GET", "/config")).environment.obstacles), boxes([shelf, added]));
    await until("the loop to run on it", async () =>
      boxes((await api("GET", "/state")).obstacles) === boxes([shelf, added]));
    const scale = plot.w / (env.max[0] - env.min[0]);
    const both = await until("both boxes on the map", async () => {
      const d = await drawnAt();
      return d.length === 2 && d;
    });
    assert.ok(near(both[0].x, plot.ox + (shelf.min[0] - env.min[0]) * scale, 1), "shelf drawn at x " + both[0].x);
    assert.ok(near(both[0].y, plot.oy + (env.max[1] - shelf.max[1]) * scale, 1), "shelf drawn at y " + both[0].y);
    assert.ok(near(both[0].w, (shelf.max[0] - shelf.min[0]) * scale, 1), "shelf drawn width " + both[0].w);
    const drawn = both[1];
    assert.ok(near(drawn.x, plot.ox + (added.min[0] - env.min[0]) * scale, 1), "drawn at x " + drawn.x);
    assert.ok(near(drawn.w, (added.max[0] - added.min[0]) * scale, 1), "drawn width " + drawn.w);
    assert.ok(near(drawn.h, (added.max[1] - added.min[1]) * scale, 1), "drawn height " + drawn.h);

    // The coverage map under it, for the record.
    const png = page.waitForResponse((r) => r.url().includes("/api/v1/coverage?format=png") && r.status() === 200,
                                     { timeout: 20000 });
    await page.check("#coverage-toggle");
    await png;
    await sleep(500);
    await page.screenshot({ path: path.join(OUTPUT, "dashboard-obstacles.png"), fullPage: true });

    // An operator's page, open while the admin edits: it follows the edits over the stream.
    const other = await context.newPage();
    watch(other);
    await other.goto(origin + "/#token=" + operator);
    await other.waitForSelector('#obstacle-table tr[data-index="1"]', { timeout: 10000 });
    await until("the operator's page to connect",
                async () => (await other.getAttribute("#connection", "data-state")) === "open");

    // Drag it 1 m along +x and 0.5 m along -y with "drag boxes on the map" ticked.
    await page.check("#obstacle-drag");
    // Ticking it scrolled the page down to the panel: back to the map. The "added" banner would
    // fade mid-drag and move the map up under the mouse: dismissed first.
    // (Clicked from the page: a click through Playwright would wait for a banner that just faded.)
    await page.evaluate(() => document.getElementById("banner-close").click());
    await page.evaluate(() => window.scrollTo(0, 0));
    await sleep(100);
    const box = await page.locator("#topview").boundingBox();
    const from = { x: box.x + drawn.x + drawn.w / 2, y: box.y + drawn.y + drawn.h / 2 };
    await page.mouse.move(from.x, from.y);
    await page.mouse.down();
    await page.mouse.move(from.x + 1.0 * scale, from.y + 0.5 * scale, { steps: 12 });
    await page.mouse.up();
    const moved = await until("the moved box in GET /obstacles", async () => {
      const list = (await api("GET", "/obstacles")).obstacles;
      return list.length === 2 && !near(list[1].min[0], added.min[0], 1e-9) && list[1];
    });
    const px = 1 / scale + 0.011;  // a pixel, and the centimetre the move is rounded to
    assert.ok(near(moved.min[0] - added.min[0], 1.0, px), "moved by x " + (moved.min[0] - added.min[0]));
    assert.ok(near(moved.min[1] - added.min[1], -0.5, px), "moved by y " + (moved.min[1] - added.min[1]));
    assert.ok(near(moved.max[0] - moved.min[0], added.max[0] - added.min[0], 0.011), "width kept");
    assert.ok(near(moved.max[1] - moved.min[1], added.max[1] - added.min[1], 0.011), "depth kept");
    assert.deepEqual([moved.min[2], moved.max[2]], [0, 1.8], "z kept");
    // The drop did not also set the forms' position.
    assert.equal(Number(await page.inputValue("#obstacle-form input[name=x]")), cx);
    await until("the map to show it moved", async () => {
      const d = await drawnAt();
      return d.length === 2 && near(d[1].x, plot.ox + (moved.min[0] - env.min[0]) * scale, 1);
    });
    // The coverage picture is fetched again once the loop has run on the moved box.
    await until("the coverage picture of the moved box", async () =>
      boxes(JSON.parse((await page.getAttribute("#topview", "data-coverage-obstacles")) || "[]")) ===
      boxes([shelf, moved]), 30000);
    await sleep(300);
    await page.screenshot({ path: path.join(OUTPUT, "dashboard-obstacles-moved.png"), fullPage: true });

    // The operator's page has the move, live; deleting the box from it is refused (403) and
    // nothing changes.
    await until("the operator's map to show the move", async () => {
      const d = await drawnAt(other);
      return d.length === 2 && near(d[1].x, plot.ox + (moved.min[0] - env.min[0]) * scale, 1);
    });
    expectedStatus = 403;
    const refused = other.waitForResponse((r) => r.url().endsWith("/api/v1/obstacles") && r.request().method() === "PUT",
                                          { timeout: 10000 });
    await other.click('#obstacle-table tr[data-index="1"] button');
    assert.equal((await refused).status(), 403);
    await until("the banner to explain the 403", async () =>
      /403/.test(await other.textContent("#banner-text")) && /obstacles need admin/.test(await other.textContent("#banner-text")));
    await sleep(200);
    expectedStatus = 0;
    assert.equal(boxes((await api("GET", "/obstacles")).obstacles), boxes([shelf, moved]));
    await other.waitForSelector('#obstacle-table tr[data-index="1"]', { timeout: 10000 });

    // The admin deletes it from its row; the shelf stays, on both pages.
    await page.click('#obstacle-table tr[data-index="1"] button');
    await until("only the shelf in GET /obstacles", async () =>
      boxes((await api("GET", "/obstacles")).obstacles) === boxes([shelf]));
    await page.waitForSelector('#obstacle-table tr[data-index="1"]', { state: "detached", timeout: 10000 });
    await until("the map without it", async () => (await drawnAt()).length === 1);
    await until("the operator's map without it", async () => (await drawnAt(other)).length === 1);
    await other.close();

    assert.deepEqual(consoleErrors, [], "console errors");
    assert.deepEqual(outside, [], "requests that left the origin");
  } finally {
    if (browser) await browser.close().catch(() => {});
    killAll("SIGTERM");
    await sleep(200);
    killAll("SIGKILL");
    fs.rmSync(tmp, { recursive: true, force: true });
  }
});
