// The obstacle editor: the boxes of the site (environment.obstacles) listed with their extent,
// adding a box, deleting one and moving one by dragging it on the top view. Every edit sends the
// whole list with PUT /obstacles (admin only); a refused edit is reported and the map goes back
// to what the daemon holds.

import { ApiError, getJson, sendJson, showError, showMessage } from "./api.js";
import { metres } from "./density.js";

function cell(text, cls) {
  const td = document.createElement("td");
  td.textContent = text;
  if (cls) td.className = cls;
  return td;
}

function range(box, axis) {
  return metres(box.min[axis]) + " – " + metres(box.max[axis]);
}

const round = (v) => Math.round(v * 100) / 100;  // to the centimetre

export class ObstaclePanel {
  constructor({ view }) {
    this.view = view;
    this.list = [];
    this.busy = false;
    this.tbody = document.querySelector("#obstacle-table tbody");
    this.form = document.getElementById("obstacle-form");
    this.dragToggle = document.getElementById("obstacle-drag");
    this.form.addEventListener("submit", (e) => {
      e.preventDefault();
      this.add();
    });
    this.dragToggle.addEventListener("change", () => view.setObstacleEditing(this.dragToggle.checked));
    view.setObstacleEditing(this.dragToggle.checked);
  }

  // The form's centre from a click on the top view.
  setPosition(x, y) {
    this.form.elements.x.value = x.toFixed(2);
    this.form.elements.y.value = y.toFixed(2);
    this.form.elements.x.setAttribute("aria-invalid", "false");
    this.form.elements.y.setAttribute("aria-invalid", "false");
  }

  // The accepted list (GET /obstacles, the config's environment.obstacles, a stream message).
  set(list) {
    this.list = Array.isArray(list) ? list.map((b) => ({ min: [...b.min], max: [...b.max] })) : [];
    this.view.setObstacles(this.list);
    this.render();
  }

  render() {
    this.tbody.replaceChildren();
    this.list.forEach((b, k) => {
      const tr = document.createElement("tr");
      tr.dataset.index = String(k);
      const th = document.createElement("th");
      th.scope = "row";
      th.textContent = "#" + (k + 1);
      tr.append(th, cell(range(b, 0)), cell(range(b, 1)), cell(range(b, 2)));
      const td = document.createElement("td");
      const del = document.createElement("button");
      del.type = "button";
      del.className = "danger";
      del.textContent = "Delete";
      del.setAttribute("aria-label", "Delete obstacle " + (k + 1));
      del.addEventListener("click", () => this.remove(k));
      td.append(del);
      tr.append(td);
      this.tbody.append(tr);
    });
    if (!this.list.length) {
      const tr = document.createElement("tr");
      const td = cell("none: every line of sight is clear", "empty");
      td.colSpan = 5;
      tr.append(td);
      this.tbody.append(tr);
    }
  }

  // Sends `next` as the whole list; on a refusal the daemon's list is shown again.
  async put(next, done) {
    if (this.busy) return false;
    this.busy = true;
    try {
      const r = await sendJson("PUT", "/obstacles", { obstacles: next });
      this.set(r.obstacles);
      showMessage(done, "info");
      return true;
    } catch (e) {
      showError(e, "obstacles");
      try {
        this.set((await getJson("/obstacles")).obstacles);
      } catch {
        this.set(this.list);
      }
      if (e instanceof ApiError) this.markField(e.field);
      return false;
    } finally {
      this.busy = false;
    }
  }

  // "obstacles[3].max[2]" names the box being added when it is the last one.
  markField(field) {
    const m = /^obstacles\[(\d+)\](?:\.(min|max)\[(\d)\])?/.exec(field || "");
    if (!m || Number(m[1]) !== this.list.length) return;
    const names = m[2] === undefined ? ["x", "y"] : [["x", "width"], ["y", "depth"], ["z0", "z1"]][Number(m[3])];
    for (const n of names) this.form.elements[n].setAttribute("aria-invalid", "true");
  }

  async add() {
    const f = this.form.elements;
    const names = ["x", "y", "width", "depth", "z0", "z1"];
    const n = {};
    let ok = true;
    for (const name of names) {
      const v = f[name].value.trim() === "" ? NaN : Number(f[name].value);
      const valid = Number.isFinite(v) && (!["width", "depth"].includes(name) || v >= 0) &&
                    (name !== "z1" || v >= Number(f.z0.value));
      f[name].setAttribute("aria-invalid", valid ? "false" : "true");
      ok = ok && valid;
      n[name] = v;
    }
    if (!ok) return showMessage("Add a box: every field needs a number (width, depth >= 0, top >= bottom)", "error");
    const box = {
      min: [round(n.x - n.width / 2), round(n.y - n.depth / 2), round(n.z0)],
      max: [round(n.x + n.width / 2), round(n.y + n.depth / 2), round(n.z1)],
    };
    const button = this.form.querySelector("button[type=submit]");
    button.disabled = true;
    await this.put([...this.list, box], "obstacle " + (this.list.length + 1) + " added");
    button.disabled = false;
  }

  remove(k) {
    const next = this.list.filter((_, i) => i !== k);
    return this.put(next, "obstacle " + (k + 1) + " deleted");
  }

  // From the top view: box k dragged by (dx, dy) metres.
  move(k, dx, dy) {
    const next = this.list.map((b, i) => i !== k ? b : {
      min: [round(b.min[0] + dx), round(b.min[1] + dy), b.min[2]],
      max: [round(b.max[0] + dx), round(b.max[1] + dy), b.max[2]],
    });
    // Shown where it was dropped while the PUT is in flight.
    this.view.setObstacles(next);
    return this.put(next, "obstacle " + (k + 1) + " moved");
  }
}
