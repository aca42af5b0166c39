// The dashboard: loads config, density and state over REST, then follows the stream; renders
// the loop summary, the camera table and the controls, and wires the views, the editor, the
// tags panel and the cameras' snapshots.

import {
  ApiError, clearMessage, getBlob, getJson, getToken, initBanner, initToken, sendJson,
  setToken, showError, showMessage,
} from "./api.js";
import { DensityPanel } from "./density.js";
import { ObstaclePanel } from "./obstacles.js";
import { ScanPanel } from "./scan.js";
import { SnapshotPanel } from "./snapshots.js";
import { Stream } from "./stream.js";
import { HChart, TopView, cameraColour, fmt, formatH } from "./view.js";

const COVERAGE_EVERY = 5;  // iterations between refreshes of the coverage picture

const $ = (id) => document.getElementById(id);

let state = null;
let coverageIteration = -Infinity;
let coverageDensityRevision = -1;
// The obstacles the loop ran on (the state's) when the picture was drawn: it shows their cells
// and shadows, so it is stale once they change.
let coverageObstacles = "";
let coverageLoading = false;

const view = new TopView($("topview"), {
  onPick: (x, y) => {
    density.setPosition(x, y);
    obstacles.setPosition(x, y);
    view.setMarker(x, y);
    $("cursor-pos").textContent = "Position set to x " + x.toFixed(2) + " m, y " + y.toFixed(2) + " m.";
  },
  onObstacleMoved: (k, dx, dy) => obstacles.move(k, dx, dy),
  onHover: (w) => {
    if (w) $("cursor-pos").textContent = "x " + w[0].toFixed(2) + " m, y " + w[1].toFixed(2) + " m";
  },
});
const chart = new HChart($("hchart"), 200);
const density = new DensityPanel({ onChange: (d) => view.setDensity(d) });
const obstacles = new ObstaclePanel({ view });
const scan = new ScanPanel();
const snapshots = new SnapshotPanel($("snapshots"), $("snapshots-note"));
const stream = new Stream({
  indicator: $("connection"),
  indicatorText: $("connection-text"),
  onMessage: handleMessage,
  onOpen: () => {
    // Whatever changed while disconnected: the stream's first message is the state; config and
    // density are fetched again.
    loadConfigAndDensity();
  },
});

// ---- state ----------------------------------------------------------------------------------

function applyState(s) {
  if (!s || !Array.isArray(s.cameras)) return;
  state = s;
  const it = $("iteration");
  it.textContent = String(s.iteration);
  it.dataset.value = String(s.iteration);
  $("h-value").textContent = s.H === null ? "–" : formatH(s.H);
  $("loop-state").textContent = s.loop_error ? "failing" : s.paused ? "paused"
    : s.converged ? "converged (at rest)" : "running";
  // The loop goes on after a failed iteration, showing the last good one: say so, loudly.
  const failure = $("loop-error");
  failure.hidden = !s.loop_error;
  failure.textContent = s.loop_error
    ? "Iterations are failing (" + s.loop_error.failures + " in a row since " +
      new Date(s.loop_error.since).toLocaleTimeString() + "): " + s.loop_error.message +
      ". The view shows the last iteration that succeeded."
    : "";
  const online = s.cameras.filter((c) => c.status === "online").length;
  $("cameras-online").textContent = online + " of " + s.cameras.length;
  $("cameras-online").dataset.value = String(online);
  $("iteration-seconds").textContent = s.iteration ? fmt(s.iteration_seconds, 2) + " s" : "–";
  $("updated-at").textContent = s.updated_at ? new Date(s.updated_at).toLocaleTimeString() : "–";
  document.body.dataset.paused = String(!!s.paused);
  $("btn-pause").disabled = !!s.paused;
  $("btn-resume").disabled = !s.paused;
  $("btn-step").disabled = !s.paused;
  if (s.H !== null && s.iteration > 0) chart.add(s.iteration, s.H);
  renderCameras(s.cameras);
  renderLegend(s.cameras);
  view.setState(s);
  if (Array.isArray(s.tags)) applyTags(s.tags);
  if (s.scan) applyScan(s.scan);
  snapshots.setCameras(s.cameras);
  maybeRefreshCoverage();
}

// The found tags changed (found, moved, forgotten): so did some camera's annotated look, and
// the density's tag components.
let tagsKey = "";
function applyTags(tags) {
  if (state) state.tags = tags;
  view.setTags(tags);
  scan.setTags(tags);
  // The state repeats the list every iteration (last_seen_ms moving on): only a change of which
  // tags there are, or where, calls for new pictures.
  const key = JSON.stringify(tags.map((t) => [t.family, t.id, t.position, t.seen_by]));
  if (key !== tagsKey) {
    tagsKey = key;
    snapshots.invalidate();
    // The density's tag components follow the tags, and the stream's "density" message is only
    // for the operators' changes: fetch it again.
    density.refresh().catch((e) => showError(e, "loading the density"));
  }
}

// Every view a scan visits is a new look of one camera; the end of a scan too.
let scanKey = "";
function applyScan(s) {
  if (state) state.scan = s;
  scan.setScan(s);
  const key = [s.state, s.views_done, s.requested_ms, s.finished_ms].join();
  if (key !== scanKey) {
    scanKey = key;
    snapshots.invalidate();
  }
}

// The stream delivers states in order, but a GET /state answer can arrive after a newer stream
// message (a step that ends while the answer is in flight): keep whichever was published last.
// The stream's own messages always apply, so a restarted daemon (revisions from 1 again) is shown
// as soon as the stream reconnects.
function applyFetchedState(s) {
  const stale = state && s && Number(s.state_revision) <= Number(state.state_revision);
  applyState(stale ? state : s);  // either way the controls are re-enabled from a state
}

function native(n) {
  return n ? [fmt(n.pan, 3), fmt(n.tilt, 3), fmt(n.zoom, 3)] : ["–", "–", "–"];
}

function td(text, cls) {
  const el = document.createElement("td");
  el.textContent = text;
  if (cls) el.className = cls;
  return el;
}

function renderCameras(cameras) {
  const tbody = document.querySelector("#camera-table tbody");
  tbody.replaceChildren();
  cameras.forEach((c, i) => {
    const tr = document.createElement("tr");
    tr.dataset.id = c.id;
    tr.dataset.status = c.status;
    const id = document.createElement("th");
    id.scope = "row";
    const sw = document.createElement("span");
    sw.className = "swatch";
    sw.style.background = cameraColour(i);
    id.append(sw, document.createTextNode(c.id));
    const st = document.createElement("td");
    const badge = document.createElement("span");
    badge.className = "status status-" + (["online", "offline"].includes(c.status) ? c.status : "unknown");
    badge.textContent = c.status;
    st.append(badge);
    const [pan, tilt, zoom] = native(c.native);
    let target = "–";
    if (c.target) {
      const [tp, tt, tz] = native(c.target.native);
      target = tp + " / " + tt + " / " + tz + ", " + fmt(c.target.half_angle_deg, 2) + "°";
    }
    tr.append(id, st, td(pan), td(tilt), td(zoom),
              td(c.half_angle_deg === null ? "–" : fmt(c.half_angle_deg, 2) + "°"), td(target),
              td(fmt(c.cell_mass, 3)), td(String(c.io_errors)),
              td(c.last_error || "", !c.last_error ? "" : c.status === "online" ? "warn-text" : "error-text"));
    tbody.append(tr);
  });
}

let legendKey = "";
function renderLegend(cameras) {
  const key = cameras.map((c) => c.id).join("\n");
  if (key === legendKey) return;
  legendKey = key;
  const ul = $("legend");
  ul.replaceChildren();
  cameras.forEach((c, i) => {
    const li = document.createElement("li");
    const sw = document.createElement("span");
    sw.className = "swatch";
    sw.style.background = cameraColour(i);
    li.append(sw, document.createTextNode(c.id));
    ul.append(li);
  });
  const note = document.createElement("li");
  note.textContent = "dot: camera; arrow: view axis; small ring: its target; grey circles: Gaussians (1 σ); dashed red: events; " +
    "black squares: tags the cameras found (teal circle: position uncertainty, dotted teal: the tag's density, 1 σ); " +
    "slate boxes: obstacles (#, height)";
  ul.append(note);
}

// A camera went online or offline between iterations: show it at once.
function applyCameraStatus(msg) {
  if (!state) return;
  const c = state.cameras.find((x) => x.id === msg.id);
  if (!c) return;
  c.status = msg.status;
  if (msg.error !== undefined) c.last_error = msg.error || "";
  applyState(state);
}

function handleMessage(msg) {
  switch (msg.type) {
    case "state":
    case "iteration":
    case "control":
    case "loop_error":
      applyState(msg.state);
      break;
    case "camera":
      applyCameraStatus(msg);
      break;
    case "density":
      density.set(msg.density);
      coverageDensityRevision = -1;  // the picture shows the old density
      maybeRefreshCoverage();
      break;
    case "config":
      applyConfig(msg.config);
      break;
    case "obstacles":
      obstacles.set(msg.obstacles);
      break;
    case "tags":
      if (Array.isArray(msg.tags)) applyTags(msg.tags);
      break;
    case "scan":
      if (msg.scan) applyScan(msg.scan);
      break;
    default:
      break;
  }
}

// ---- coverage picture -----------------------------------------------------------------------

async function maybeRefreshCoverage() {
  if (!$("coverage-toggle").checked || !state || coverageLoading) return;
  const stale = state.iteration - coverageIteration >= COVERAGE_EVERY ||
                state.iteration < coverageIteration ||
                state.density_revision !== coverageDensityRevision ||
                JSON.stringify(state.obstacles || []) !== coverageObstacles;
  if (!stale) return;
  coverageLoading = true;
  const it = state.iteration;
  const rev = state.density_revision;
  const boxes = JSON.stringify(state.obstacles || []);
  try {
    const px = Math.round($("topview").clientWidth * (window.devicePixelRatio || 1));
    const width = Math.max(100, Math.min(1600, px));
    const blob = await getBlob("/coverage?format=png&width=" + width);
    if ($("coverage-toggle").checked) {
      view.setCoverage(await createImageBitmap(blob), width);
      $("topview").dataset.coverageObstacles = boxes;  // for tests: what the picture shows
    }
    coverageIteration = it;
    coverageDensityRevision = rev;
    coverageObstacles = boxes;
  } catch (e) {
    // 503 before the first iteration: try again on the next one.
    if (!(e instanceof ApiError && e.status === 503)) showError(e, "coverage picture");
    coverageIteration = it;
  } finally {
    coverageLoading = false;
  }
}

$("coverage-toggle").addEventListener("change", (e) => {
  if (e.target.checked) {
    coverageIteration = -Infinity;
    maybeRefreshCoverage();
  } else {
    view.setCoverage(null);
  }
});

// ---- controls -------------------------------------------------------------------------------

async function control(action) {
  const buttons = ["btn-pause", "btn-resume", "btn-step"].map($);
  buttons.forEach((b) => (b.disabled = true));
  try {
    await sendJson("POST", "/control/" + action);
    applyFetchedState(await getJson("/state"));
  } catch (e) {
    showError(e, action);
    if (state) applyState(state);
  }
}

$("btn-pause").addEventListener("click", () => control("pause"));
$("btn-resume").addEventListener("click", () => control("resume"));
$("btn-step").addEventListener("click", () => control("step"));

// ---- token and start-up ---------------------------------------------------------------------

function applyConfig(config) {
  view.setConfig(config);
  obstacles.set(config && config.environment ? config.environment.obstacles || [] : []);
  scan.setConfig(config);
  snapshots.setConfig(config);
}

async function loadConfigAndDensity() {
  try {
    const [config, d] = await Promise.all([getJson("/config"), getJson("/density")]);
    applyConfig(config);
    density.set(d);
  } catch (e) {
    showError(e, "loading");
  }
}

async function load() {
  if (!getToken()) {
    showMessage("Enter an API token (viewer to watch, operator to steer) to connect.", "error");
    stream.stop();
    return;
  }
  try {
    const [config, d, s] = await Promise.all([getJson("/config"), getJson("/density"), getJson("/state")]);
    clearMessage();
    applyConfig(config);
    density.set(d);
    applyFetchedState(s);
  } catch (e) {
    showError(e, "loading");
    if (e instanceof ApiError && (e.status === 401 || e.status === 403)) {
      stream.stop();
      stream.show("unauthorized", "not authorized (" + e.status + ")");
      return;
    }
  }
  stream.restart();
}

initBanner();
$("token-input").value = initToken();
$("token-form").addEventListener("submit", (e) => {
  e.preventDefault();
  setToken($("token-input").value);
  load();
});
$("token-forget").addEventListener("click", () => {
  setToken("");
  $("token-input").value = "";
  load();
});
load();
