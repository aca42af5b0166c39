// The density editor: the Gaussians (with the found tags' components, read-only) and live
// events, deleting Gaussians, adding a Gaussian and posting an event (a click on the top view
// fills in the position).

import { ApiError, getJson, sendJson, showError, showMessage } from "./api.js";

// Metres to the centimetre; a z of -0.001 is shown as 0.00, not -0.00.
export function metres(x) {
  const s = Number(x).toFixed(2);
  return /^-0\.0+$/.test(s) ? s.slice(1) : s;
}

function vec(v) {
  return v ? "(" + v.map(metres).join(", ") + ")" : "–";
}

function cell(text, cls) {
  const td = document.createElement("td");
  td.textContent = text;
  if (cls) td.className = cls;
  return td;
}

function emptyRow(tbody, columns, text) {
  const tr = document.createElement("tr");
  const td = cell(text, "empty");
  td.colSpan = columns;
  tr.append(td);
  tbody.append(tr);
}

// Reads a form's numeric fields; marks the ones that are not numbers and returns null then.
function readNumbers(form, names) {
  const out = {};
  let ok = true;
  for (const name of names) {
    const input = form.elements[name];
    const value = input.value.trim() === "" ? NaN : Number(input.value);
    const valid = Number.isFinite(value);
    input.setAttribute("aria-invalid", valid ? "false" : "true");
    ok = ok && valid;
    out[name] = value;
  }
  return ok ? out : null;
}

// The API names a field ("mean", "position[1]", "sigma", ...): mark the matching input.
function markField(form, field) {
  if (!field) return;
  const base = field.replace(/\[.*$/, "").split(".").pop();
  const index = /\[(\d)\]/.exec(field);
  let name = base;
  if (base === "mean" || base === "position") name = index ? ["x", "y", "z"][Number(index[1])] : "x";
  const input = form.elements[name];
  if (input) input.setAttribute("aria-invalid", "true");
}

export class DensityPanel {
  constructor({ onChange }) {
    this.onChange = onChange;
    this.density = null;
    this.baseEl = document.getElementById("density-base");
    this.gaussians = document.querySelector("#gaussian-table tbody");
    this.events = document.querySelector("#event-table tbody");
    this.gaussianForm = document.getElementById("gaussian-form");
    this.eventForm = document.getElementById("event-form");
    this.gaussianForm.addEventListener("submit", (e) => {
      e.preventDefault();
      this.addGaussian();
    });
    this.eventForm.addEventListener("submit", (e) => {
      e.preventDefault();
      this.postEvent();
    });
    setInterval(() => this.tick(), 1000);
  }

  // Pre-fills both forms' position (a click on the top view).
  setPosition(x, y) {
    for (const form of [this.gaussianForm, this.eventForm]) {
      form.elements.x.value = x.toFixed(2);
      form.elements.y.value = y.toFixed(2);
      form.elements.x.setAttribute("aria-invalid", "false");
      form.elements.y.setAttribute("aria-invalid", "false");
    }
  }

  set(density) {
    this.density = density;
    this.render();
    this.onChange(density);
  }

  async refresh() {
    this.set(await getJson("/density"));
  }

  render() {
    const d = this.density;
    if (!d) return;
    this.baseEl.textContent = String(d.base);
    this.gaussians.replaceChildren();
    for (const g of d.gaussians || []) {
      const tr = document.createElement("tr");
      tr.dataset.id = g.id;
      tr.append(cell(g.id), cell(vec(g.mean)), cell(Number(g.sigma).toFixed(2)), cell(String(g.weight)));
      const td = document.createElement("td");
      const del = document.createElement("button");
      del.type = "button";
      del.className = "danger";
      del.textContent = "Delete";
      del.setAttribute("aria-label", "Delete Gaussian " + g.id);
      del.addEventListener("click", () => this.deleteGaussian(g.id, del));
      td.append(del);
      tr.append(td);
      this.gaussians.append(tr);
    }
    // A tag's component follows the tag and goes with it: the API has no way to delete it, so
    // the row says where it comes from instead of offering a button.
    for (const t of d.tags || []) {
      const tr = document.createElement("tr");
      tr.dataset.id = t.id;
      tr.dataset.source = t.source || "tag";
      tr.className = "from-tag";
      tr.append(cell(t.id), cell(vec(t.mean)), cell(Number(t.sigma).toFixed(2)), cell(String(t.weight)));
      const td = document.createElement("td");
      const badge = document.createElement("span");
      badge.className = "source-tag";
      badge.textContent = "found by the cameras";
      badge.title = "This tag's component follows the tag: it moves when the tag is seen elsewhere and goes when it is forgotten";
      td.append(badge);
      tr.append(td);
      this.gaussians.append(tr);
    }
    if (!(d.gaussians || []).length && !(d.tags || []).length) emptyRow(this.gaussians, 5, "none");
    this.events.replaceChildren();
    for (const e of d.events || []) {
      const tr = document.createElement("tr");
      tr.dataset.id = e.id;
      tr.dataset.expires = String(e.expires_at_ms);
      tr.append(cell(e.id), cell(vec(e.position)), cell(Number(e.sigma).toFixed(2)), cell(String(e.weight)),
                cell("", "countdown"));
      this.events.append(tr);
    }
    if (!(d.events || []).length) emptyRow(this.events, 5, "none (events expire by themselves)");
    this.tick();
  }

  // Counts the events down; the daemon drops them when they end and publishes the new density.
  tick() {
    const now = Date.now();
    for (const tr of this.events.querySelectorAll("tr[data-expires]")) {
      const left = (Number(tr.dataset.expires) - now) / 1000;
      tr.querySelector(".countdown").textContent = left > 0 ? formatDuration(left) : "expiring…";
    }
  }

  async deleteGaussian(id, button) {
    button.disabled = true;
    try {
      await sendJson("DELETE", "/density/gaussians/" + encodeURIComponent(id));
      showMessage("Gaussian " + id + " deleted", "info");
      await this.refresh();
    } catch (e) {
      button.disabled = false;
      showError(e, "delete " + id);
    }
  }

  async addGaussian() {
    const form = this.gaussianForm;
    const n = readNumbers(form, ["x", "y", "z", "sigma", "weight"]);
    if (!n) return showMessage("Add a Gaussian: every field needs a number", "error");
    await this.submit(form, "/density/gaussians", {
      mean: [n.x, n.y, n.z], sigma: n.sigma, weight: n.weight,
    }, (r) => "Gaussian " + (r && r.id ? r.id : "") + " added");
  }

  async postEvent() {
    const form = this.eventForm;
    const n = readNumbers(form, ["x", "y", "z", "sigma", "weight", "ttl_s"]);
    if (!n) return showMessage("Post an event: every field needs a number", "error");
    await this.submit(form, "/events", {
      position: [n.x, n.y, n.z], sigma: n.sigma, weight: n.weight, ttl_s: n.ttl_s,
    }, (r) => "event " + (r && r.id ? r.id : "") + " posted");
  }

  async submit(form, path, body, done) {
    const button = form.querySelector("button[type=submit]");
    button.disabled = true;
    try {
      const r = await sendJson("POST", path, body);
      showMessage(done(r), "info");
      await this.refresh();
    } catch (e) {
      if (e instanceof ApiError) markField(form, e.field);
      showError(e, form.querySelector("legend").textContent);
    } finally {
      button.disabled = false;
    }
  }
}

function formatDuration(seconds) {
  const s = Math.ceil(seconds);
  if (s < 60) return s + " s";
  const m = Math.floor(s / 60);
  if (m < 60) return m + " min " + String(s % 60).padStart(2, "0") + " s";
  return Math.floor(m / 60) + " h " + String(m % 60).padStart(2, "0") + " min";
}
