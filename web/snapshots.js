// Each camera's latest look for tags (GET /cameras/{id}/snapshot?annotate=1: the tags it found
// outlined in its colour), refetched when the look may have changed, at most every few seconds.
//
// The picture is drawn on a <canvas>, not an <img>: the request needs the Authorization header,
// so it is fetched as a blob, and the Content-Security-Policy (img-src 'self') refuses blob: and
// data: URLs for an <img>. A canvas takes the decoded ImageBitmap instead.

import { ApiError, describe, getBlob } from "./api.js";
import { cameraColour } from "./view.js";

const MIN_GAP_MS = 3000;  // between two fetches of one camera's picture

export class SnapshotPanel {
  constructor(root, note) {
    this.root = root;
    this.note = note;
    this.items = new Map();  // camera id -> item
    this.configured = true;
    this.periodMs = 0;
    setInterval(() => this.periodic(), 1000);
  }

  // Without a tags section there are no snapshots; with one, cameras at rest look again every
  // recheck_period_s, so the pictures are refetched that often too.
  setConfig(config) {
    const tags = config && config.tags;
    this.configured = !!tags;
    const period = tags && Number.isFinite(tags.recheck_period_s) ? tags.recheck_period_s : 10;
    this.periodMs = tags && period > 0 ? Math.max(MIN_GAP_MS, 1000 * period) : 0;
    this.root.hidden = !this.configured;
    this.note.hidden = this.configured;
    for (const item of this.items.values()) {
      if (!this.configured) this.showNote(item, "no tags configured", "none");
      else this.invalidate(item.id);
    }
  }

  // The state's cameras, in the config's order (which sets their colours).
  setCameras(cameras) {
    const ids = new Set(cameras.map((c) => c.id));
    for (const [id, item] of this.items) {
      if (ids.has(id)) continue;
      clearTimeout(item.timer);
      if (item.bitmap && item.bitmap.close) item.bitmap.close();
      item.figure.remove();
      this.items.delete(id);
    }
    cameras.forEach((c, i) => {
      let item = this.items.get(c.id);
      const created = !item;
      if (created) item = this.create(c.id);
      // Keep the order of the state's list.
      if (this.root.children[i] !== item.figure) this.root.insertBefore(item.figure, this.root.children[i] || null);
      const colour = cameraColour(i);
      item.canvas.style.borderColor = colour;
      item.swatch.style.background = colour;
      const error = c.snapshot_error || "";
      item.error.textContent = error;
      item.error.hidden = !error;
      item.figure.dataset.snapshotError = error;
      const changed = created || error !== item.lastError || (c.status === "online" && item.lastStatus !== "online");
      item.lastError = error;
      item.lastStatus = c.status;
      if (changed) this.invalidate(c.id);
    });
  }

  create(id) {
    const figure = document.createElement("figure");
    figure.className = "snapshot";
    figure.dataset.id = id;
    figure.dataset.loaded = "false";
    const canvas = document.createElement("canvas");
    canvas.width = 640;
    canvas.height = 360;
    canvas.hidden = true;
    canvas.setAttribute("role", "img");
    canvas.setAttribute("aria-label", id + "'s latest snapshot, the tags it found outlined in its colour");
    const placeholder = document.createElement("div");
    placeholder.className = "snapshot-placeholder";
    placeholder.textContent = this.configured ? "loading…" : "no tags configured";
    const caption = document.createElement("figcaption");
    const swatch = document.createElement("span");
    swatch.className = "swatch";
    const name = document.createElement("strong");
    name.textContent = id;
    const when = document.createElement("span");
    when.className = "snapshot-when";
    const error = document.createElement("span");
    error.className = "snapshot-error";
    error.hidden = true;
    caption.append(swatch, name, when, error);
    figure.append(canvas, placeholder, caption);
    this.root.append(figure);
    const item = { id, figure, canvas, placeholder, swatch, when, error, bitmap: null, last: -Infinity,
                   dirty: false, loading: false, timer: 0, lastError: "", lastStatus: "" };
    this.items.set(id, item);
    return item;
  }

  // The camera's look may have changed (no id: every camera's).
  invalidate(id) {
    const items = id === undefined ? [...this.items.values()] : [this.items.get(id)].filter(Boolean);
    for (const item of items) {
      item.dirty = true;
      this.pump(item);
    }
  }

  periodic() {
    if (!this.periodMs || document.hidden) return;
    const now = Date.now();
    for (const item of this.items.values()) if (now - item.last >= this.periodMs) this.invalidate(item.id);
  }

  pump(item) {
    if (!this.configured || item.loading || !item.dirty || !this.items.has(item.id)) return;
    const wait = item.last + MIN_GAP_MS - Date.now();
    if (wait > 0) {
      if (!item.timer) item.timer = setTimeout(() => {
        item.timer = 0;
        this.pump(item);
      }, wait);
      return;
    }
    item.dirty = false;
    this.fetch(item);
  }

  async fetch(item) {
    item.loading = true;
    item.last = Date.now();
    try {
      const blob = await getBlob("/cameras/" + encodeURIComponent(item.id) + "/snapshot?annotate=1", "image/jpeg");
      const bitmap = await createImageBitmap(blob);
      if (!this.items.has(item.id)) {
        if (bitmap.close) bitmap.close();
        return;
      }
      this.show(item, bitmap);
    } catch (e) {
      if (e instanceof ApiError && e.status === 503 && e.code === "busy") {
        item.dirty = true;  // the render queue is full: try again after the gap
      } else if (e instanceof ApiError && e.status === 503) {
        // Before its first look, or the look was not an image (snapshot_error says why).
        this.showNote(item, /no tags are configured/.test(e.message) ? "no tags configured" : "no snapshot yet", "none");
        item.placeholder.title = e.message;
      } else if (!(e instanceof ApiError && e.status === 404)) {  // 404: the camera just went
        this.showNote(item, describe(e), "error");
      }
    } finally {
      item.loading = false;
      this.pump(item);
    }
  }

  show(item, bitmap) {
    const canvas = item.canvas;
    if (canvas.width !== bitmap.width || canvas.height !== bitmap.height) {
      canvas.width = bitmap.width;
      canvas.height = bitmap.height;
    }
    canvas.getContext("2d").drawImage(bitmap, 0, 0);
    if (item.bitmap && item.bitmap.close) item.bitmap.close();
    item.bitmap = bitmap;
    canvas.hidden = false;
    item.placeholder.hidden = true;
    item.placeholder.title = "";
    item.figure.dataset.loaded = "true";
    item.figure.dataset.width = String(bitmap.width);
    item.figure.dataset.height = String(bitmap.height);
    item.when.textContent = new Date().toLocaleTimeString();
  }

  // No picture to show (503, or an error): say why in its place.
  showNote(item, text, kind) {
    if (item.bitmap && item.bitmap.close) item.bitmap.close();
    item.bitmap = null;
    item.canvas.hidden = true;
    item.placeholder.hidden = false;
    item.placeholder.textContent = text;
    item.placeholder.dataset.kind = kind;
    item.figure.dataset.loaded = "false";
    item.when.textContent = "";
  }
}
