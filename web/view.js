// Drawing: the top view of the environment (density, tags, cameras, fields of view) and the
// chart of H over the iterations, both on <canvas>, redrawn at most once per animation frame.

// The same colours, in the same order, as the coverage picture (render/), so both agree.
const PALETTE = ["#dc2828", "#1e64c8", "#28a028", "#ff8c00", "#a03caa", "#00a0a0", "#8c5028", "#e628c8"];

export function cameraColour(index) {
  return PALETTE[index % PALETTE.length];
}

// Found tags: AprilTag-black squares, their density teal (neither grey nor red, the editor's).
const TAG_INK = "#111827";
const TAG_DENSITY = "rgba(15,118,110,0.9)";
const TAG_MIN_PX = 10;  // a tag smaller than this on screen is drawn this size
// Obstacles: slate boxes (no camera's colour, not the density's grey), darker while dragged.
const OBSTACLE_FILL = "rgba(51,65,85,0.62)";
const OBSTACLE_DRAG_FILL = "rgba(30,41,59,0.8)";
const OBSTACLE_EDGE = "#0f172a";

// Fits a canvas's backing store to its CSS width (times the device pixel ratio) at the given
// height/width ratio; returns the CSS size drawn in.
function fitCanvas(canvas, aspect) {
  const dpr = window.devicePixelRatio || 1;
  const cssWidth = Math.max(200, canvas.parentElement.clientWidth);
  const cssHeight = Math.round(cssWidth * aspect);
  const w = Math.round(cssWidth * dpr);
  const h = Math.round(cssHeight * dpr);
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return { ctx, width: cssWidth, height: cssHeight };
}

function fmt(v, digits = 2) {
  return Number.isFinite(v) ? v.toFixed(digits) : "–";
}

// Where the ray p + t*d (t > 0) meets the plane z = floor, at most `limit` away; null when it
// points away from the floor. A ray that runs nearly parallel is cut at `limit`.
function floorHit(p, d, floor, limit) {
  const len = Math.hypot(d[0], d[1], d[2]);
  if (len === 0) return null;
  const u = [d[0] / len, d[1] / len, d[2] / len];
  let t = limit;
  if (u[2] < -1e-9) t = Math.min(limit, (floor - p[2]) / u[2]);
  else if (p[2] > floor) return [p[0] + u[0] * limit, p[1] + u[1] * limit, true];
  if (t < 0) return null;
  return [p[0] + u[0] * t, p[1] + u[1] * t, t >= limit];
}

// The boundary of the view cone (apex p, axis d, half-angle a) cut by the floor, as x-y points.
function footprint(p, d, halfAngleDeg, floor, limit) {
  const len = Math.hypot(d[0], d[1], d[2]);
  if (!len) return [];
  const axis = d.map((v) => v / len);
  // Two unit vectors orthogonal to the axis.
  const helper = Math.abs(axis[2]) < 0.9 ? [0, 0, 1] : [1, 0, 0];
  const e1 = cross(axis, helper);
  const n1 = Math.hypot(...e1);
  const u = e1.map((v) => v / n1);
  const v = cross(axis, u);
  const a = (halfAngleDeg * Math.PI) / 180;
  const ca = Math.cos(a);
  const sa = Math.sin(a);
  const points = [];
  for (let i = 0; i < 72; i++) {
    const th = (2 * Math.PI * i) / 72;
    const ray = [0, 1, 2].map((k) => ca * axis[k] + sa * (Math.cos(th) * u[k] + Math.sin(th) * v[k]));
    const hit = floorHit(p, ray, floor, limit);
    if (hit) points.push(hit);
  }
  return points;
}

function cross(a, b) {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}

// "0–2 m": a box's z extent for its label and tooltip.
function zRange(box) {
  return trim(box.min[2]) + "–" + trim(box.max[2]) + " m";
}

export class TopView {
  // onObstacleMoved(index, dx, dy): a box was dragged by (dx, dy) metres (only while
  // setObstacleEditing(true)).
  constructor(canvas, { onPick, onHover, onObstacleMoved }) {
    this.canvas = canvas;
    this.env = { min: [0, 0, 0], max: [1, 1, 1] };
    this.model = {};
    this.state = null;
    this.density = null;
    this.tags = [];
    this.obstacles = [];
    this.editObstacles = false;
    this.drag = null;  // {index, start: [x, y], dx, dy} while a box is dragged
    this.suppressClick = false;
    this.coverage = null;  // ImageBitmap of /coverage?format=png, or null
    this.marker = null;
    this.field = null;     // offscreen canvas with the shaded density
    this.pending = false;
    this.margin = { left: 34, right: 10, top: 10, bottom: 26 };
    this.layout = null;
    canvas.addEventListener("click", (e) => {
      // The click that ends a drag does not also pick a position.
      if (this.suppressClick) {
        this.suppressClick = false;
        return;
      }
      const w = this.toWorld(e);
      if (w) onPick(w[0], w[1]);
    });
    canvas.addEventListener("mousedown", (e) => {
      if (!this.editObstacles || e.button !== 0) return;
      const w = this.toWorld(e);
      const index = w ? this.obstacleAt(w) : -1;
      if (index < 0) return;
      e.preventDefault();
      this.drag = { index, start: w, dx: 0, dy: 0 };
      this.redraw();
    });
    canvas.addEventListener("mousemove", (e) => {
      const w = this.toWorld(e, true);
      if (this.drag && w) {
        [this.drag.dx, this.drag.dy] = this.clampMove(this.drag.index, w[0] - this.drag.start[0],
                                                      w[1] - this.drag.start[1]);
        this.redraw();
      }
      const inside = this.toWorld(e);
      onHover(inside);
      const index = inside ? this.obstacleAt(inside) : -1;
      canvas.title = index < 0 ? "" : this.obstacleText(index);
      canvas.style.cursor = this.drag ? "grabbing" : this.editObstacles && index >= 0 ? "grab" : "";
    });
    window.addEventListener("mouseup", () => {
      if (!this.drag) return;
      const { index, dx, dy } = this.drag;
      this.drag = null;
      const moved = Math.abs(dx) >= 0.01 || Math.abs(dy) >= 0.01;
      this.suppressClick = moved;
      // A click on the canvas follows the mouseup only when it ended there: never leave it armed.
      setTimeout(() => (this.suppressClick = false), 0);
      if (moved && onObstacleMoved) onObstacleMoved(index, dx, dy);
      else this.redraw();
    });
    canvas.addEventListener("mouseleave", () => onHover(null));
    new ResizeObserver(() => this.redraw()).observe(canvas.parentElement);
  }

  setConfig(config) {
    if (config && config.environment) this.env = config.environment;
    this.model = (config && config.model) || {};
    this.field = null;
    this.redraw();
  }
  setState(state) {
    this.state = state;
    this.redraw();
  }
  setDensity(density) {
    this.density = density;
    this.field = null;
    this.redraw();
  }
  // GET /tags's list (or the state's, or a stream "tags" message's).
  setTags(tags) {
    this.tags = Array.isArray(tags) ? tags : [];
    this.redraw();
  }
  // `bitmap` is /coverage?format=png at `width` pixels across the environment: the picture
  // frames that rectangle with an equal margin left and right (and a caption below), so the
  // environment is cut out of it by that margin and the environment's aspect.
  setCoverage(bitmap, width) {
    if (this.coverage && this.coverage.bitmap.close) this.coverage.bitmap.close();
    this.coverage = null;
    if (bitmap) {
      const margin = Math.max(0, (bitmap.width - width) / 2);
      const spanX = this.env.max[0] - this.env.min[0] || 1;
      const height = Math.round(((this.env.max[1] - this.env.min[1]) * width) / spanX);
      this.coverage = { bitmap, sx: margin, sy: margin, sw: width, sh: Math.min(height, bitmap.height - margin) };
    }
    this.redraw();
  }
  // GET /obstacles's list: [{min: [x, y, z], max: [x, y, z]}, ...].
  setObstacles(list) {
    this.obstacles = Array.isArray(list) ? list : [];
    this.drag = null;
    this.redraw();
  }
  setObstacleEditing(on) {
    this.editObstacles = !!on;
    this.drag = null;
    this.redraw();
  }
  // The topmost box under the x-y point (drawn last, so picked first); -1 if none.
  obstacleAt([x, y]) {
    for (let k = this.obstacles.length - 1; k >= 0; k--) {
      const b = this.obstacles[k];
      if (x >= b.min[0] && x <= b.max[0] && y >= b.min[1] && y <= b.max[1]) return k;
    }
    return -1;
  }
  obstacleText(k) {
    const b = this.obstacles[k];
    return "obstacle " + (k + 1) + ": x " + trim(b.min[0]) + "–" + trim(b.max[0]) + " m, y " +
      trim(b.min[1]) + "–" + trim(b.max[1]) + " m, z " + zRange(b) +
      (this.editObstacles ? " (drag to move)" : "");
  }
  // A move that keeps the box's footprint inside the environment (when it fits), to the cm.
  clampMove(k, dx, dy) {
    const b = this.obstacles[k];
    const out = [dx, dy];
    for (const a of [0, 1]) {
      const lo = this.env.min[a] - b.min[a];
      const hi = this.env.max[a] - b.max[a];
      if (lo <= hi) out[a] = Math.min(hi, Math.max(lo, out[a]));
      out[a] = Math.round(out[a] * 100) / 100;
    }
    return out;
  }
  setMarker(x, y) {
    this.marker = [x, y];
    this.redraw();
  }

  redraw() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.draw();
    });
  }

  // The x-y under the mouse; null outside the plot unless `anywhere` (a drag may leave it).
  toWorld(event, anywhere = false) {
    if (!this.layout) return null;
    const r = this.canvas.getBoundingClientRect();
    const { ox, oy, scale, w, h } = this.layout;
    const px = event.clientX - r.left;
    const py = event.clientY - r.top;
    if (!anywhere && (px < ox || px > ox + w || py < oy || py > oy + h)) return null;
    return [this.env.min[0] + (px - ox) / scale, this.env.max[1] - (py - oy) / scale];
  }

  // The density at the floor's x-y, each component taken over its column (so an event in the
  // air shows where it is), shaded darker where it is more concentrated.
  densityField(w, h) {
    const d = this.density;
    const cw = Math.max(1, Math.round(w / 3));
    const ch = Math.max(1, Math.round(h / 3));
    const off = document.createElement("canvas");
    off.width = cw;
    off.height = ch;
    if (!d) return off;
    const comps = [...(d.gaussians || []).map((g) => [g.mean, g.sigma, g.weight]),
                   ...(d.events || []).map((e) => [e.position, e.sigma, e.weight]),
                   ...(d.tags || []).map((t) => [t.mean, t.sigma, t.weight])];
    const [x0, y0] = this.env.min;
    const [x1, y1] = this.env.max;
    const values = new Float64Array(cw * ch);
    let hi = 0;
    for (let j = 0; j < ch; j++) {
      const y = y1 - ((j + 0.5) / ch) * (y1 - y0);
      for (let i = 0; i < cw; i++) {
        const x = x0 + ((i + 0.5) / cw) * (x1 - x0);
        let v = 0;
        for (const [m, s, wt] of comps) {
          const dx = x - m[0];
          const dy = y - m[1];
          v += wt * Math.exp(-(dx * dx + dy * dy) / (2 * s * s));
        }
        values[j * cw + i] = v;
        if (v > hi) hi = v;
      }
    }
    const ctx = off.getContext("2d");
    const img = ctx.createImageData(cw, ch);
    for (let k = 0; k < values.length; k++) {
      const t = hi > 0 ? values[k] / hi : 0;
      img.data[4 * k] = 60;
      img.data[4 * k + 1] = 60;
      img.data[4 * k + 2] = 70;
      img.data[4 * k + 3] = Math.round(170 * t);
    }
    ctx.putImageData(img, 0, 0);
    return off;
  }

  draw() {
    const [x0, y0] = this.env.min;
    const [x1, y1] = this.env.max;
    const spanX = x1 - x0 || 1;
    const spanY = y1 - y0 || 1;
    const m = this.margin;
    // Height follows the environment's aspect, but never taller than most of the window.
    const cssW = Math.max(200, this.canvas.parentElement.clientWidth);
    const maxH = Math.max(240, window.innerHeight * 0.8);
    let plotW = cssW - m.left - m.right;
    let plotH = (plotW * spanY) / spanX;
    if (plotH > maxH) {
      plotH = maxH;
      plotW = (plotH * spanX) / spanY;
    }
    const { ctx, width, height } = fitCanvas(this.canvas, (plotH + m.top + m.bottom) / cssW);
    const scale = plotW / spanX;
    const ox = m.left + (width - m.left - m.right - plotW) / 2;
    const oy = m.top;
    this.layout = { ox, oy, scale, w: plotW, h: plotH };
    // The plot's CSS-pixel rectangle, for tests that click a known position.
    this.canvas.dataset.plot = JSON.stringify({ ox, oy, w: plotW, h: plotH });
    const X = (x) => ox + (x - x0) * scale;
    const Y = (y) => oy + (y1 - y) * scale;

    ctx.clearRect(0, 0, width, height);
    ctx.fillStyle = "#ffffff";
    ctx.fillRect(ox, oy, plotW, plotH);

    if (this.coverage) {
      ctx.globalAlpha = 0.85;
      const c = this.coverage;
      ctx.drawImage(c.bitmap, c.sx, c.sy, c.sw, c.sh, ox, oy, plotW, plotH);
      ctx.globalAlpha = 1;
    } else {
      if (!this.field) this.field = this.densityField(plotW, plotH);
      ctx.imageSmoothingEnabled = true;
      ctx.drawImage(this.field, ox, oy, plotW, plotH);
    }

    ctx.save();
    ctx.beginPath();
    ctx.rect(ox, oy, plotW, plotH);
    ctx.clip();
    this.drawComponents(ctx, X, Y, scale);
    this.drawObstacles(ctx, X, Y);
    this.drawCameras(ctx, X, Y, Math.hypot(spanX, spanY, this.env.max[2] - this.env.min[2]) * 2);
    // Above the cameras' footprints and arrows, which would hide a tag that a camera looks at.
    this.drawTags(ctx, X, Y, scale);
    if (this.marker) {
      const [mx, my] = this.marker;
      ctx.strokeStyle = "#111827";
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo(X(mx) - 8, Y(my));
      ctx.lineTo(X(mx) + 8, Y(my));
      ctx.moveTo(X(mx), Y(my) - 8);
      ctx.lineTo(X(mx), Y(my) + 8);
      ctx.stroke();
    }
    ctx.restore();

    ctx.strokeStyle = "#374151";
    ctx.lineWidth = 1;
    ctx.strokeRect(ox, oy, plotW, plotH);
    this.drawAxes(ctx, X, Y, ox, oy, plotW, plotH);
  }

  drawAxes(ctx, X, Y, ox, oy, w, h) {
    const [x0, y0] = this.env.min;
    const [x1, y1] = this.env.max;
    ctx.fillStyle = "#374151";
    ctx.font = "11px system-ui, sans-serif";
    const step = niceStep(Math.max(x1 - x0, y1 - y0) / 6);
    ctx.textAlign = "center";
    ctx.textBaseline = "top";
    for (let x = Math.ceil(x0 / step) * step; x <= x1 + 1e-9; x += step) {
      ctx.fillRect(X(x), oy + h, 1, 4);
      ctx.fillText(trim(x), X(x), oy + h + 5);
    }
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    for (let y = Math.ceil(y0 / step) * step; y <= y1 + 1e-9; y += step) {
      ctx.fillRect(ox - 4, Y(y), 4, 1);
      ctx.fillText(trim(y), ox - 6, Y(y));
    }
    ctx.textAlign = "left";
    ctx.textBaseline = "bottom";
    ctx.fillText("x (m) →", ox + w - 44, oy + h + 24);
    ctx.save();
    ctx.translate(ox - 24, oy + 40);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    ctx.fillText("y (m) →", 0, 0);
    ctx.restore();
  }

  drawComponents(ctx, X, Y, scale) {
    const d = this.density;
    if (!d) return;
    ctx.lineWidth = 1.5;
    ctx.font = "11px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    const ring = (c, colour, dash) => {
      const p = c.mean || c.position;
      ctx.strokeStyle = colour;
      ctx.setLineDash(dash);
      ctx.beginPath();
      ctx.arc(X(p[0]), Y(p[1]), c.sigma * scale, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.fillStyle = colour;
      ctx.fillText(c.id, X(p[0]), Y(p[1]));
    };
    for (const g of d.gaussians || []) ring(g, "rgba(55,65,81,0.8)", []);
    for (const e of d.events || []) ring(e, "rgba(185,28,28,0.9)", [5, 4]);
    // A tag's component: its ring only; the tag's own marker carries the name.
    ctx.strokeStyle = TAG_DENSITY;
    ctx.setLineDash([2, 3]);
    for (const t of d.tags || []) {
      ctx.beginPath();
      ctx.arc(X(t.mean[0]), Y(t.mean[1]), t.sigma * scale, 0, 2 * Math.PI);
      ctx.stroke();
    }
    ctx.setLineDash([]);
  }

  // Each box's x-y footprint, filled, with its number and z extent when it has room; where each
  // went is left in data-obstacles (CSS pixels) for tests and tools.
  drawObstacles(ctx, X, Y) {
    const drawn = [];
    this.obstacles.forEach((b, k) => {
      const dragged = this.drag && this.drag.index === k;
      const dx = dragged ? this.drag.dx : 0;
      const dy = dragged ? this.drag.dy : 0;
      const left = X(b.min[0] + dx);
      const top = Y(b.max[1] + dy);
      const w = Math.max(2, X(b.max[0] + dx) - left);
      const h = Math.max(2, Y(b.min[1] + dy) - top);
      ctx.fillStyle = dragged ? OBSTACLE_DRAG_FILL : OBSTACLE_FILL;
      ctx.fillRect(left, top, w, h);
      ctx.strokeStyle = OBSTACLE_EDGE;
      ctx.lineWidth = 1.5;
      ctx.setLineDash(dragged ? [4, 3] : []);
      ctx.strokeRect(left, top, w, h);
      ctx.setLineDash([]);
      const label = "#" + (k + 1) + " z " + zRange(b);
      ctx.font = "bold 11px system-ui, sans-serif";
      const fits = ctx.measureText(label).width + 6 <= w && h >= 16;
      const text = fits ? label : "#" + (k + 1);
      ctx.textAlign = "left";
      ctx.textBaseline = "top";
      // Inside: white on the slate; beside it: dark with a white halo, like the cameras' names.
      const tx = fits ? left + 3 : left + w + 3;
      if (!fits) {
        ctx.lineWidth = 3;
        ctx.strokeStyle = "#ffffff";
        ctx.strokeText(text, tx, top + 3);
      }
      ctx.fillStyle = fits ? "#ffffff" : "#0f172a";
      ctx.fillText(text, tx, top + 3);
      drawn.push({ index: k, x: left, y: top, w, h });
    });
    this.canvas.dataset.obstacles = JSON.stringify(drawn);
  }

  // Each found tag: a square of its edge (at least TAG_MIN_PX), its 1-sigma position uncertainty
  // as a circle to scale, and "<family>:<id>". Where each went is left in data-tags (CSS pixels)
  // for tests and tools.
  drawTags(ctx, X, Y, scale) {
    const drawn = [];
    for (const t of this.tags) {
      if (!Array.isArray(t.position)) continue;
      const x = X(t.position[0]);
      const y = Y(t.position[1]);
      const edge = Math.max(TAG_MIN_PX, (Number(t.size_m) || 0) * scale);
      const r = (Number(t.uncertainty_m) || 0) * scale;
      const h = edge / 2;
      ctx.fillStyle = TAG_INK;
      ctx.fillRect(x - h, y - h, edge, edge);
      // The white quiet zone inside the border, as on the printed tag.
      ctx.strokeStyle = "#ffffff";
      ctx.lineWidth = 1;
      ctx.strokeRect(x - h / 2, y - h / 2, h, h);
      ctx.strokeStyle = "#ffffff";
      ctx.lineWidth = 1.5;
      ctx.strokeRect(x - h - 0.75, y - h - 0.75, edge + 1.5, edge + 1.5);
      if (r >= 0.5) {
        ctx.strokeStyle = TAG_DENSITY;
        ctx.lineWidth = 1.5;
        ctx.beginPath();
        ctx.arc(x, y, r, 0, 2 * Math.PI);
        ctx.stroke();
      }
      const label = t.family + ":" + t.id;
      ctx.font = "bold 11px system-ui, sans-serif";
      ctx.textAlign = "center";
      ctx.textBaseline = "top";
      const ly = y + Math.max(h, r) + 3;
      ctx.lineWidth = 3;
      ctx.strokeStyle = "#ffffff";
      ctx.strokeText(label, x, ly);
      ctx.fillStyle = TAG_INK;
      ctx.fillText(label, x, ly);
      drawn.push({ id: label, x, y, edge, r });
    }
    this.canvas.dataset.tags = JSON.stringify(drawn);
  }

  drawCameras(ctx, X, Y, farLimit) {
    const s = this.state;
    if (!s) return;
    const floor = this.env.min[2];
    const limit = this.model.sensing === "limited" && this.model.R > 0 ? this.model.R : farLimit;
    s.cameras.forEach((c, i) => {
      const colour = cameraColour(i);
      const p = c.position;
      const online = c.status === "online";
      if (c.direction && c.half_angle_deg) {
        const poly = footprint(p, c.direction, c.half_angle_deg, floor, limit);
        if (poly.length > 2) {
          ctx.beginPath();
          poly.forEach(([x, y], k) => (k ? ctx.lineTo(X(x), Y(y)) : ctx.moveTo(X(x), Y(y))));
          ctx.closePath();
          // Over the coverage picture its owner shading already fills the footprints.
          if (!this.coverage) {
            ctx.fillStyle = colour + (online ? "33" : "14");
            ctx.fill();
          }
          ctx.strokeStyle = colour;
          ctx.lineWidth = 2;
          ctx.setLineDash(online ? [] : [4, 4]);
          ctx.stroke();
          ctx.setLineDash([]);
        }
        const hit = floorHit(p, c.direction, floor, limit);
        if (hit) arrow(ctx, X(p[0]), Y(p[1]), X(hit[0]), Y(hit[1]), colour);
      }
      if (c.target && c.target.direction) {
        const t = floorHit(p, c.target.direction, floor, limit);
        if (t) {
          ctx.strokeStyle = colour;
          ctx.lineWidth = 2;
          ctx.beginPath();
          ctx.arc(X(t[0]), Y(t[1]), 5, 0, 2 * Math.PI);
          ctx.stroke();
        }
      }
      ctx.beginPath();
      ctx.arc(X(p[0]), Y(p[1]), 7, 0, 2 * Math.PI);
      ctx.fillStyle = online ? colour : "#ffffff";
      ctx.fill();
      ctx.strokeStyle = online ? "#111827" : colour;
      ctx.lineWidth = 2;
      ctx.stroke();
      ctx.font = "bold 12px system-ui, sans-serif";
      ctx.textAlign = "left";
      ctx.textBaseline = "middle";
      const label = c.id + (online ? "" : " (" + c.status + ")");
      ctx.lineWidth = 3;
      ctx.strokeStyle = "#ffffff";
      ctx.strokeText(label, X(p[0]) + 11, Y(p[1]));
      ctx.fillStyle = "#111827";
      ctx.fillText(label, X(p[0]) + 11, Y(p[1]));
    });
  }
}

function arrow(ctx, ax, ay, bx, by, colour) {
  const len = Math.hypot(bx - ax, by - ay);
  if (len < 2) return;
  ctx.strokeStyle = colour;
  ctx.fillStyle = colour;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(ax, ay);
  ctx.lineTo(bx, by);
  ctx.stroke();
  const ux = (bx - ax) / len;
  const uy = (by - ay) / len;
  ctx.beginPath();
  ctx.moveTo(bx, by);
  ctx.lineTo(bx - 10 * ux - 5 * uy, by - 10 * uy + 5 * ux);
  ctx.lineTo(bx - 10 * ux + 5 * uy, by - 10 * uy - 5 * ux);
  ctx.closePath();
  ctx.fill();
}

function niceStep(raw) {
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const k of [1, 2, 5, 10]) if (k * p >= raw) return k * p;
  return 10 * p;
}

function trim(v) {
  return String(Math.round(v * 1000) / 1000);
}

// H over the last iterations.
export class HChart {
  constructor(canvas, capacity = 200) {
    this.canvas = canvas;
    this.capacity = capacity;
    this.points = [];  // [iteration, H]
    this.pending = false;
    new ResizeObserver(() => this.redraw()).observe(canvas.parentElement);
  }

  // Adds one iteration's H; an iteration number that goes backwards means the daemon restarted.
  add(iteration, H) {
    if (!Number.isFinite(H)) return;
    const last = this.points[this.points.length - 1];
    if (last && iteration <= last[0]) {
      if (iteration === last[0]) return;
      this.points = [];
    }
    this.points.push([iteration, H]);
    if (this.points.length > this.capacity) this.points.splice(0, this.points.length - this.capacity);
    this.canvas.dataset.points = String(this.points.length);
    this.redraw();
  }

  redraw() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.draw();
    });
  }

  draw() {
    const { ctx, width, height } = fitCanvas(this.canvas, 0.4);
    const m = { left: 64, right: 12, top: 12, bottom: 28 };
    const w = width - m.left - m.right;
    const h = height - m.top - m.bottom;
    ctx.clearRect(0, 0, width, height);
    ctx.strokeStyle = "#374151";
    ctx.lineWidth = 1;
    ctx.strokeRect(m.left, m.top, w, h);
    ctx.fillStyle = "#374151";
    ctx.font = "11px system-ui, sans-serif";
    const pts = this.points;
    if (!pts.length) {
      ctx.textAlign = "center";
      ctx.textBaseline = "middle";
      ctx.fillText("waiting for iterations…", m.left + w / 2, m.top + h / 2);
      return;
    }
    let lo = Math.min(...pts.map((p) => p[1]));
    let hi = Math.max(...pts.map((p) => p[1]));
    if (hi - lo < 1e-12 * Math.max(1, Math.abs(hi))) {
      const pad = Math.max(Math.abs(hi) * 0.01, 1e-9);
      lo -= pad;
      hi += pad;
    } else {
      const pad = (hi - lo) * 0.08;
      lo -= pad;
      hi += pad;
    }
    const i0 = pts[0][0];
    const i1 = Math.max(pts[pts.length - 1][0], i0 + 1);
    const X = (i) => m.left + ((i - i0) / (i1 - i0)) * w;
    const Y = (v) => m.top + (1 - (v - lo) / (hi - lo)) * h;

    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    for (let k = 0; k <= 4; k++) {
      const v = lo + ((hi - lo) * k) / 4;
      ctx.fillStyle = "#e5e7eb";
      ctx.fillRect(m.left + 1, Y(v), w - 2, 1);
      ctx.fillStyle = "#374151";
      ctx.fillText(formatH(v), m.left - 6, Y(v));
    }
    ctx.textAlign = "center";
    ctx.textBaseline = "top";
    ctx.fillText(String(i0), m.left, m.top + h + 6);
    ctx.fillText(String(pts[pts.length - 1][0]), m.left + w, m.top + h + 6);
    ctx.fillText("iteration", m.left + w / 2, m.top + h + 6);

    ctx.strokeStyle = "#1d4ed8";
    ctx.lineWidth = 2;
    ctx.beginPath();
    pts.forEach(([i, v], k) => (k ? ctx.lineTo(X(i), Y(v)) : ctx.moveTo(X(i), Y(v))));
    ctx.stroke();
    const [li, lv] = pts[pts.length - 1];
    ctx.fillStyle = "#1d4ed8";
    ctx.beginPath();
    ctx.arc(X(li), Y(lv), 3.5, 0, 2 * Math.PI);
    ctx.fill();
  }
}

export function formatH(v) {
  if (!Number.isFinite(v)) return "–";
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e6)) return v.toExponential(4);
  return v.toPrecision(6);
}

export { fmt };
