// The dashboard in a real browser: headless Chromium (playwright-core) opens ptzcovd's
// dashboard while ptzcovd drives three camsim cameras, and every check is made against the
// daemon's own API. Everything runs on 127.0.0.1; the page may load nothing else.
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
  OUTPUT, PTZCOV, PTZCOVD, SCENE, WEB_ROOT, freePortBase, killAll, near, sleep, start, stop, tmpDirs,
  until,
} from "./harness.mjs";

// ---- the test ------------------------------------------------------------------------------

test("the dashboard shows the live loop and steers it", { timeout: 110000 }, async () => {
  assertProgramsExist();
  const tmp = scratchDir("ptzcov-web-");
  const token = randomBytes(18).toString("hex");
  let browser = null;
  try {
    const base = await freePortBase(3);
    const printed = printedConfig(base, ["--no-tags"]);
    const configFile = path.join(tmp, "ptzcovd.json");
    fs.writeFileSync(configFile, JSON.stringify(printed, null, 2));
    const tokenFile = path.join(tmp, "tokens");
    fs.writeFileSync(tokenFile, "admin " + token + "\n", { mode: 0o600 });

    await start("camsim", PTZCOV, ["camsim", SCENE, "--port-base", String(base), "--bind", "127.0.0.1"],
                /camsim: ready/);
    const daemonArgs = (listen) =>
      ["--config", configFile, "--state-dir", path.join(tmp, "state"), "--listen", listen,
       "--token-file", tokenFile, "--web-root", WEB_ROOT];
    const ready = /listening on http:\/\/127\.0\.0\.1:(\d+)\//;
    let { child: daemon, match } = await start("ptzcovd", PTZCOVD, daemonArgs("127.0.0.1:0"), ready);
    const origin = "http://127.0.0.1:" + match[1];

    const api = async (method, route, body) => {
      const r = await fetch(origin + "/api/v1" + route, {
        method,
        headers: { Authorization: "Bearer " + token, ...(body ? { "Content-Type": "application/json" } : {}) },
        body: body ? JSON.stringify(body) : undefined,
        signal: AbortSignal.timeout(5000),
      });
      const text = await r.text();
      assert.ok(r.ok, method + " " + route + ": " + r.status + " " + text);
      return text ? JSON.parse(text) : null;
    };

    const session = await offlineBrowser(origin, { allowData: true });
    browser = session.browser;
    const { context, outside } = session;
    const page = await context.newPage();
    const consoleErrors = [];
    let daemonDown = false;  // while it restarts, the browser may log the refused connections
    let expectedStatus = 0;  // a refusal the test asks for, which the browser logs
    page.on("console", (m) => {
      if (m.type() !== "error") return;
      if (daemonDown && /WebSocket connection to .* failed|ERR_CONNECTION_REFUSED/.test(m.text())) return;
      if (expectedStatus && m.text().includes("status of " + expectedStatus + " ")) return;
      consoleErrors.push(m.text());
    });
    page.on("pageerror", (e) => consoleErrors.push("uncaught: " + e.message));
    const wsUrls = [];
    page.on("websocket", (ws) => wsUrls.push(ws.url()));
    // The stream's handshakes as the browser saw them (Playwright does not show the 101 itself).
    const handshakes = [];
    const cdp = await context.newCDPSession(page);
    await cdp.send("Network.enable");
    cdp.on("Network.webSocketWillSendHandshakeRequest", (e) =>
      handshakes.push({ id: e.requestId, request: e.request.headers, response: null }));
    cdp.on("Network.webSocketHandshakeResponseReceived", (e) => {
      const h = handshakes.find((x) => x.id === e.requestId && !x.response);
      if (h) h.response = { status: e.response.status, headers: e.response.headers };
    });
    // Anything the Content-Security-Policy blocks is recorded by the page itself.
    await page.addInitScript(() => {
      window.__cspViolations = [];
      document.addEventListener("securitypolicyviolation", (e) =>
        window.__cspViolations.push(e.violatedDirective + " " + e.blockedURI));
    });

    const documentResponse = await page.goto(origin + "/#token=" + token);
    // The page that holds the token in localStorage cannot be framed and runs only its own code.
    const docHeaders = documentResponse.headers();
    const csp = docHeaders["content-security-policy"] || "";
    assert.match(csp, /(^|;\s*)default-src 'self'(;|$)/, "CSP: " + csp);
    assert.match(csp, /(^|;\s*)frame-ancestors 'none'(;|$)/, "CSP: " + csp);
    assert.doesNotMatch(csp, /unsafe/, "CSP: " + csp);
    assert.equal(docHeaders["x-frame-options"], "DENY");
    assert.equal(docHeaders["x-content-type-options"], "nosniff");
    assert.equal(docHeaders["referrer-policy"], "no-referrer");
    // The token moved from the address bar into storage.
    assert.equal(new URL(page.url()).hash, "");
    assert.equal(await page.evaluate(() => localStorage.getItem("ptzcov.token")), token);

    await until("the stream to connect",
                async () => (await page.getAttribute("#connection", "data-state")) === "open");
    assert.ok(wsUrls.some((u) => u.startsWith("ws://127.0.0.1:" + match[1] + "/api/v1/stream")),
              "WebSocket URLs: " + wsUrls.join(", "));
    // The token travels in Sec-WebSocket-Protocol, not in the URL (which servers log).
    assert.ok(wsUrls.every((u) => !u.includes(token)), "token in a WebSocket URL");
    // The handshake offers ptzcov.v1 first and the 101 selects it: the token is never echoed.
    const answered = await until("the stream's 101 seen", async () =>
      handshakes.find((h) => h.response && h.response.status === 101));
    const header = (headers, name) =>
      Object.entries(headers).find(([k]) => k.toLowerCase() === name)?.[1] ?? "";
    assert.match(header(answered.request, "sec-websocket-protocol"), /^ptzcov\.v1,\s*bearer\./,
                 "offered: " + header(answered.request, "sec-websocket-protocol").replace(token, "TOKEN"));
    assert.equal(header(answered.response.headers, "sec-websocket-protocol"), "ptzcov.v1");
    for (const [name, value] of Object.entries(answered.response.headers)) {
      assert.ok(!String(value).includes(token), "the token echoed in the 101's " + name);
    }

    // Three cameras, online, in the table; their ids are the config's.
    const config = await api("GET", "/config");
    const ids = config.cameras.map((c) => c.id);
    assert.deepEqual(ids, ["cam1", "cam2", "cam3"]);
    await until("3 cameras online in the table", async () => {
      const rows = await page.$$eval("#camera-table tbody tr",
                                     (trs) => trs.map((tr) => [tr.dataset.id, tr.dataset.status]));
      return rows.length === 3 && rows.every(([, s]) => s === "online") &&
             rows.map(([id]) => id).join() === ids.join();
    });
    assert.equal(await page.getAttribute("#cameras-online", "data-value"), "3");

    // The iteration counter moves, the chart gets points, and H is the API's.
    const iterationShown = async () => Number(await page.getAttribute("#iteration", "data-value"));
    const first = await until("a first iteration", async () => (await iterationShown()) >= 1 && iterationShown(), 30000);
    await until("the iteration counter to increase", async () => (await iterationShown()) > first, 30000);
    const points = await until("two points on the H chart", async () => {
      const n = Number(await page.getAttribute("#hchart", "data-points"));
      return n >= 2 && n;
    });
    assert.ok(points >= 2);

    // Pause: the daemon says paused, the page shows it.
    await page.click("#btn-pause");
    await until("state.paused true", async () => (await api("GET", "/state")).paused === true, 10000);
    await until("the page to show paused", async () => (await page.textContent("#loop-state")) === "paused");
    assert.equal(await page.isDisabled("#btn-pause"), true);
    assert.equal(await page.isEnabled("#btn-resume"), true);
    // Paused, the page shows exactly the daemon's iteration and H.
    const paused = await api("GET", "/state");
    await until("the page to settle on the paused iteration",
                async () => (await iterationShown()) === paused.iteration);
    const shownH = Number(await page.textContent("#h-value"));
    assert.ok(near(shownH, paused.H, Math.abs(paused.H) * 1e-5), "H shown " + shownH + " vs API " + paused.H);
    const table = await page.$$eval("#camera-table tbody tr", (trs) => trs.map((tr) =>
      [...tr.children].map((td) => td.textContent)));
    paused.cameras.forEach((c, i) => {
      assert.ok(near(Number(table[i][2]), c.native.pan, 1e-3), "pan of " + c.id);
      assert.ok(near(Number(table[i][3]), c.native.tilt, 1e-3), "tilt of " + c.id);
      assert.ok(near(Number(table[i][4]), c.native.zoom, 1e-3), "zoom of " + c.id);
      assert.ok(near(Number(table[i][7]), c.cell_mass, 1e-3 + Math.abs(c.cell_mass) * 1e-3), "cell mass of " + c.id);
    });

    // Step: one more iteration while paused.
    assert.equal(await page.isEnabled("#btn-step"), true);
    await page.click("#btn-step");
    await until("a stepped iteration", async () => (await api("GET", "/state")).iteration === paused.iteration + 1);
    await until("the page to show it", async () => (await iterationShown()) === paused.iteration + 1);
    assert.equal((await api("GET", "/state")).paused, true);

    await page.click("#btn-resume");
    await until("state.paused false", async () => (await api("GET", "/state")).paused === false, 10000);
    await until("the page to show running", async () => (await page.textContent("#loop-state")) !== "paused");

    // A click on the top view sets the forms' position: 30 % across, 40 % up.
    const plot = JSON.parse(await page.getAttribute("#topview", "data-plot"));
    const env = config.environment;
    const wantX = env.min[0] + 0.3 * (env.max[0] - env.min[0]);
    const wantY = env.min[1] + 0.4 * (env.max[1] - env.min[1]);
    await page.click("#topview", { position: { x: plot.ox + 0.3 * plot.w, y: plot.oy + 0.6 * plot.h } });
    const formX = Number(await page.inputValue("#gaussian-form input[name=x]"));
    const formY = Number(await page.inputValue("#gaussian-form input[name=y]"));
    assert.ok(near(formX, wantX, 0.02) && near(formY, wantY, 0.02), "clicked at " + formX + ", " + formY);
    assert.equal(Number(await page.inputValue("#event-form input[name=x]")), formX);

    // Add a Gaussian through the form: the daemon has it, the list shows it.
    const before = await api("GET", "/density");
    await page.fill("#gaussian-form input[name=sigma]", "0.45");
    await page.fill("#gaussian-form input[name=weight]", "7.5");
    await page.click("#gaussian-form button[type=submit]");
    const added = await until("the new Gaussian in GET /density", async () => {
      const d = await api("GET", "/density");
      return d.gaussians.find((g) => !before.gaussians.some((b) => b.id === g.id) &&
                                     near(g.mean[0], formX, 1e-9) && near(g.mean[1], formY, 1e-9) &&
                                     g.mean[2] === 0 && g.sigma === 0.45 && g.weight === 7.5);
    });
    await page.waitForSelector(`#gaussian-table tr[data-id="${added.id}"]`, { timeout: 10000 });

    // Post an event: it is in GET /density with its time to live and counts down on the page.
    await page.fill("#event-form input[name=ttl_s]", "90");
    await page.click("#event-form button[type=submit]");
    const event = await until("the event in GET /density", async () =>
      (await api("GET", "/density")).events.find((e) => e.ttl_s === 90 && near(e.position[0], formX, 1e-9)));
    const countdown = await until("its countdown", async () => {
      const t = await page.textContent(`#event-table tr[data-id="${event.id}"] .countdown`).catch(() => "");
      const m = /^(\d+) min (\d+) s$|^(\d+) s$/.exec(t || "");
      return m && (m[3] !== undefined ? Number(m[3]) : Number(m[1]) * 60 + Number(m[2]));
    });
    assert.ok(countdown > 60 && countdown <= 90, "countdown " + countdown);

    // The coverage picture comes from the daemon.
    const png = page.waitForResponse((r) => r.url().includes("/api/v1/coverage?format=png") && r.status() === 200,
                                     { timeout: 20000 });
    await page.check("#coverage-toggle");
    await png;
    await sleep(500);
    await page.screenshot({ path: path.join(OUTPUT, "dashboard.png"), fullPage: true });
    await page.uncheck("#coverage-toggle");

    // Delete the Gaussian from its row.
    await page.click(`#gaussian-table tr[data-id="${added.id}"] button`);
    await until("the Gaussian gone from GET /density",
                async () => !(await api("GET", "/density")).gaussians.some((g) => g.id === added.id));
    await page.waitForSelector(`#gaussian-table tr[data-id="${added.id}"]`, { state: "detached", timeout: 10000 });
    await sleep(300);
    await page.screenshot({ path: path.join(OUTPUT, "dashboard-density.png"), fullPage: true });

    // No tags section: the tags panel and the snapshots say so, and Scan's 409 is explained.
    assert.match(await page.textContent("#scan-note"), /no tags configured/i);
    assert.equal(await page.isVisible("#scan-note"), true);
    assert.equal(await page.isVisible("#snapshots-note"), true);
    assert.equal(await page.isVisible("#snapshots"), false);
    const refused = page.waitForResponse((r) => r.url().endsWith("/api/v1/scan") && r.request().method() === "POST",
                                         { timeout: 10000 });
    expectedStatus = 409;
    await page.click("#btn-scan");
    assert.equal((await refused).status(), 409);
    await until("the banner to explain the 409", async () =>
      /no tags configured/.test(await page.textContent("#banner-text")) && await page.isVisible("#banner"));
    await sleep(200);
    expectedStatus = 0;
    assert.equal((await api("GET", "/scan")).state, "idle");
    assert.equal(await page.getAttribute("#scan-state", "data-state"), "idle");

    // A phone-sized window still shows the whole dashboard in one column.
    await page.setViewportSize({ width: 420, height: 900 });
    await sleep(300);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, "horizontal overflow of " + overflow + " px at 420 px");
    await page.screenshot({ path: path.join(OUTPUT, "dashboard-narrow.png"), fullPage: true });

    // The daemon restarts: the indicator shows the outage, the page reconnects by itself and
    // follows the new process (the accepted event is still there: persisted).
    await page.setViewportSize({ width: 1400, height: 1000 });
    const beforeRestart = await iterationShown();
    daemonDown = true;
    await stop(daemon);
    await until("the indicator to show the outage",
                async () => (await page.getAttribute("#connection", "data-state")) !== "open", 10000);
    ({ child: daemon } = await start("ptzcovd", PTZCOVD, daemonArgs("127.0.0.1:" + match[1]), ready));
    await until("the stream to reconnect",
                async () => (await page.getAttribute("#connection", "data-state")) === "open", 30000);
    daemonDown = false;
    // The new process counts from the start again, and the page follows it.
    await until("the page to show the new process's iteration", async () => {
      const shown = await iterationShown();
      const s = await api("GET", "/state");
      return shown < beforeRestart && Math.abs(shown - s.iteration) <= 1;
    }, 30000);
    assert.ok((await api("GET", "/density")).events.some((e) => e.id === event.id), "event kept over the restart");
    await until("the new process's cameras online in the table", async () =>
      (await page.$$eval("#camera-table tbody tr[data-status=online]", (trs) => trs.length)) === 3, 30000);

    // A bad token is reported as such, and nothing is shown as live.
    const other = await context.newPage();
    await other.goto(origin + "/#token=not-a-token");
    await other.waitForSelector("#banner:not([hidden])", { timeout: 10000 });
    const banner = await other.textContent("#banner-text");
    assert.match(banner, /401/);
    await until("the indicator to say unauthorized",
                async () => (await other.getAttribute("#connection", "data-state")) === "unauthorized");
    await other.close();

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
