// The tags panel: the scan's state and progress, Scan / Cancel, what the scan could not do, and
// the tags the cameras found.

import { ApiError, sendJson, showError, showMessage } from "./api.js";
import { metres } from "./density.js";
import { fmt } from "./view.js";

const STATE_TEXT = {
  idle: "not scanned yet",
  pending: "requested, waiting for the loop",
  scanning: "scanning",
  done: "done",
  cancelled: "cancelled",
};

const $ = (id) => document.getElementById(id);

function clock(ms) {
  return ms ? new Date(ms).toLocaleTimeString() : "";
}

function ago(ms, now) {
  if (!ms) return "–";
  const s = Math.max(0, Math.round((now - ms) / 1000));
  if (s < 60) return s + " s ago";
  if (s < 3600) return Math.floor(s / 60) + " min ago";
  return clock(ms);
}

export class ScanPanel {
  constructor() {
    this.scan = null;
    this.tags = [];
    this.configured = true;  // the config has a tags section (until it says otherwise)
    this.revision = 0;       // counts the scans applied, so that a late POST answer is dropped
    this.stateEl = $("scan-state");
    this.progress = $("scan-progress");
    this.progressRow = $("scan-progress-row");
    this.progressText = $("scan-progress-text");
    this.found = $("scan-tags");
    this.when = $("scan-when");
    this.note = $("scan-note");
    this.problems = $("scan-problems");
    this.tagRows = document.querySelector("#tag-table tbody");
    this.startButton = $("btn-scan");
    this.cancelButton = $("btn-scan-cancel");
    this.startButton.addEventListener("click", () => this.start());
    this.cancelButton.addEventListener("click", () => this.cancel());
    setInterval(() => this.renderTags(), 5000);  // keeps "last seen" current
  }

  setConfig(config) {
    this.configured = !!(config && config.tags);
    this.render();
  }

  // The state's "scan" or a stream "scan" message.
  setScan(scan) {
    if (!scan || typeof scan.state !== "string") return;
    this.scan = scan;
    this.revision++;
    this.render();
  }

  setTags(tags) {
    this.tags = Array.isArray(tags) ? tags : [];
    this.renderTags();
  }

  render() {
    const s = this.scan || { state: "idle", views_planned: 0, views_done: 0, tags_found: 0, problems: [] };
    const running = s.state === "pending" || s.state === "scanning";
    this.stateEl.dataset.state = s.state;
    this.stateEl.textContent = (STATE_TEXT[s.state] || s.state) + (s.cancelling ? " (cancelling…)" : "");
    const planned = Number(s.views_planned) || 0;
    // A pending scan still carries the last one's counts: it has done nothing yet.
    const done = s.state === "pending" ? 0 : Math.min(Number(s.views_done) || 0, planned);
    this.progress.max = Math.max(1, planned);
    this.progress.value = done;
    this.progress.dataset.done = String(done);
    this.progress.dataset.planned = String(planned);
    this.progressText.textContent = s.state === "pending" ? "waiting" : planned ? done + " / " + planned + " views" : "–";
    this.found.dataset.value = String(s.tags_found ?? 0);
    this.found.textContent = String(s.tags_found ?? 0);
    let when = "";
    if (s.state === "scanning" && s.started_ms) when = "since " + clock(s.started_ms);
    else if (s.state === "pending" && s.requested_ms) when = "requested " + clock(s.requested_ms);
    else if ((s.state === "done" || s.state === "cancelled") && s.finished_ms) {
      when = clock(s.finished_ms);
      if (s.started_ms && s.finished_ms >= s.started_ms) when += " (" + fmt((s.finished_ms - s.started_ms) / 1000, 1) + " s)";
    }
    this.when.textContent = when || "–";
    this.startButton.hidden = running;
    this.cancelButton.hidden = !running;
    this.cancelButton.disabled = !!s.cancelling;
    this.note.hidden = this.configured;
    this.progressRow.hidden = !this.configured;
    this.note.textContent = this.configured ? ""
      : "No tags configured: the configuration has no \"tags\" section, so the cameras do not look for tags.";
    this.problems.replaceChildren();
    for (const p of s.problems || []) {
      const li = document.createElement("li");
      const who = document.createElement("strong");
      who.textContent = p.camera || "scan";
      li.append(who, document.createTextNode(": " + (p.reason || "")));
      this.problems.append(li);
    }
    this.problems.hidden = !(s.problems || []).length;
  }

  renderTags() {
    const now = Date.now();
    this.tagRows.replaceChildren();
    for (const t of this.tags) {
      const tr = document.createElement("tr");
      const name = t.family + ":" + t.id;
      tr.dataset.id = name;
      const p = t.position || [];
      const cells = [name, "(" + p.map(metres).join(", ") + ")",
                     fmt(100 * Number(t.uncertainty_m), 1) + " cm", (t.seen_by || []).join(", ") || "–",
                     ago(t.last_seen_ms, now)];
      for (const text of cells) {
        const td = document.createElement("td");
        td.textContent = text;
        tr.append(td);
      }
      tr.lastChild.title = t.last_seen_ms ? new Date(t.last_seen_ms).toLocaleString() : "";
      this.tagRows.append(tr);
    }
    if (!this.tags.length) {
      const tr = document.createElement("tr");
      const td = document.createElement("td");
      td.colSpan = 5;
      td.className = "empty";
      td.textContent = this.configured ? "none found" : "no tags configured";
      tr.append(td);
      this.tagRows.append(tr);
    }
  }

  async start() {
    this.startButton.disabled = true;
    const seen = this.revision;
    try {
      const scan = await sendJson("POST", "/scan");
      // The stream may have told a newer state of the scan while the answer was on its way.
      if (this.revision === seen) this.setScan(scan);
      showMessage("Scan requested", "info");
    } catch (e) {
      if (e instanceof ApiError && e.status === 409 && (e.field === "tags" || !e.field)) {
        this.configured = false;
        this.render();
        showMessage("Scan: no tags configured (the configuration has no \"tags\" section)", "error");
      } else {
        showError(e, "scan");
      }
    } finally {
      this.startButton.disabled = false;
    }
  }

  async cancel() {
    this.cancelButton.disabled = true;
    const seen = this.revision;
    try {
      const scan = await sendJson("DELETE", "/scan");
      if (this.revision === seen) this.setScan(scan);
    } catch (e) {
      showError(e, "cancel the scan");
    } finally {
      this.render();
    }
  }
}
