// jawopt web CAD page: draw a part, set COM and friction, pick poses, design jaws, animate.
// Plain JS + SVG, no build step. World units are the instance's (mm); z is up (the SVG
// group #world flips y; #overlay holds the texts, unflipped, at (x, −z)). Every drawn
// element carries data-* attributes for the tests.
//
// One edge numbering everywhere: the outline keeps the numbering it was drawn or loaded
// with (its "base" numbering, counter-clockwise). The drawing shows it placed on its
// current support edge (state.vertices, index i = base vertex (i + labelOffset) mod n);
// the instance sent to the server lists the vertices in the base numbering with
// initial_edge = the support edge, so the engine's diagnoses and designs, the edge labels
// on the drawing and the pose read-out all speak of the same e_k.
"use strict";

const SVGNS = "http://www.w3.org/2000/svg";
const $ = (id) => document.getElementById(id);
const DEFAULT_VIEW = { x: -100, y: -110, w: 200, h: 130 };  // viewBox, y = −z
const ANIM_MS = 350;

const state = {
  mode: "draw",          // "draw" (placing vertices) or "closed"
  loading: null,         // the instance load in flight (a promise), if any
  placing: null,         // the /api/part placement in flight (a promise), if any
  vertices: [],          // draw mode: the clicked points; closed: the outline placed on its support edge
  labelOffset: 0,        // base label of placed vertex 0 (= the support edge's label)
  com: null,             // null = centroid; else in the frame of state.vertices
  poses: [],             // from /api/part for the current outline and COM
  poseIndex: 0,
  info: null,            // the current pose (null: the outline is not placed / not valid)
  rotation: 0,           // desired rotation, degrees, CCW positive
  snapped: null,         // "ccw" | "cw": the rotation lands the neighbouring edge (sent as target_edge)
  undo: [],
  result: null,          // last /api/design answer
  shown: [],             // indices of the designs shown (near-duplicates merged)
  designIndex: 0,        // into state.shown
  frame: -1,             // animation frame shown (-1: the final grasp)
  playing: false,
  hull: null,
  view: { ...DEFAULT_VIEW },
  units: "mm",
  anim: null,            // {from, t0}: a settle animation in progress (drawing only)
  hoverModule: null,
  converted: null,       // the friction values as typed before the last unit switch
  mapDir: "ccw",         // the direction whose θ_d ranges are shown at rotation 0 (the last dragged)
};

// ---------- geometry helpers ----------
function cross(o, a, b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }
function area(p) { let s = 0; for (let i = 0; i < p.length; i++) { const a = p[i], b = p[(i + 1) % p.length]; s += a[0] * b[1] - b[0] * a[1]; } return s / 2; }
function mean(p) { return p.length ? [p.reduce((s, q) => s + q[0], 0) / p.length, p.reduce((s, q) => s + q[1], 0) / p.length] : [0, 0]; }
function centroid(p) {
  let a = 0, cx = 0, cz = 0;
  for (let i = 0; i < p.length; i++) {
    const u = p[i], v = p[(i + 1) % p.length], w = u[0] * v[1] - v[0] * u[1];
    a += w; cx += (u[0] + v[0]) * w; cz += (u[1] + v[1]) * w;
  }
  // a crossing outline (a bow-tie) can have no signed area: fall back to the corners' mean
  if (!(Math.abs(a) > 1e-12)) return mean(p);
  return [cx / (3 * a), cz / (3 * a)];
}
function segmentsCross(a, b, c, d) {
  const d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}
function selfIntersects(p) {
  const n = p.length;
  for (let i = 0; i < n; i++) for (let j = i + 1; j < n; j++) {
    if (Math.abs(i - j) <= 1 || (i === 0 && j === n - 1)) continue;
    if (segmentsCross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return true;
  }
  return false;
}
function isConvex(p) {
  const s = Math.sign(area(p));
  if (!s) return false;
  for (let i = 0; i < p.length; i++) {
    const c = cross(p[i], p[(i + 1) % p.length], p[(i + 2) % p.length]);
    if (c * s < -1e-9) return false;
  }
  return true;
}
function convexHull(points) {
  const p = points.map((q) => q.slice()).sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  if (p.length < 3) return p;
  const lower = [], upper = [];
  for (const q of p) { while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], q) <= 0) lower.pop(); lower.push(q); }
  for (const q of p.slice().reverse()) { while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], q) <= 0) upper.pop(); upper.push(q); }
  return lower.slice(0, -1).concat(upper.slice(0, -1));
}
function inside(p, q) {
  let c = false;
  for (let i = 0, j = p.length - 1; i < p.length; j = i++) {
    const a = p[i], b = p[j];
    if ((a[1] > q[1]) !== (b[1] > q[1]) && q[0] < ((b[0] - a[0]) * (q[1] - a[1])) / (b[1] - a[1]) + a[0]) c = !c;
  }
  return c;
}
function rotate(p, deg, pivot) {
  const t = (deg * Math.PI) / 180, c = Math.cos(t), s = Math.sin(t);
  const x = p[0] - pivot[0], z = p[1] - pivot[1];
  return [pivot[0] + c * x - s * z, pivot[1] + s * x + c * z];
}
function extent(p) {
  if (!p.length) return 0;
  const xs = p.map((q) => q[0]), zs = p.map((q) => q[1]);
  return Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...zs) - Math.min(...zs));
}
const finite = (p) => Number.isFinite(p[0]) && Number.isFinite(p[1]);
const fmt = (x, d = 3) => {
  const v = Number(x);
  if (!Number.isFinite(v)) return String(x);
  if (v !== 0 && (Math.abs(v) >= 1e6 || Math.abs(v) < 1e-4)) return v.toExponential(Math.max(0, d - 1));
  return v.toPrecision(d).replace(/\.?0+$/, (m) => (m.includes(".") ? "" : m));
};
function round(x, d = 6) { return Math.round(x * 10 ** d) / 10 ** d; }
const mod = (a, n) => ((a % n) + n) % n;
const label = (i) => mod(i + state.labelOffset, state.vertices.length);

// ---------- SVG helpers ----------
function el(name, attrs, parent) {
  const e = document.createElementNS(SVGNS, name);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}
const ptsAttr = (pts) => pts.map((q) => `${q[0]},${q[1]}`).join(" ");
function clear(id) { const g = $(id); while (g.firstChild) g.removeChild(g.firstChild); return g; }
function toWorld(evt) {
  const pt = $("canvas").createSVGPoint();
  pt.x = evt.clientX; pt.y = evt.clientY;
  const w = pt.matrixTransform($("world").getScreenCTM().inverse());
  return [w.x, w.y];
}
// view units per screen pixel, and the visible rectangle (viewBox coordinates, y = −z)
function pixel() {
  const r = $("canvas").getBoundingClientRect(), v = state.view;
  if (!r.width || !r.height) return Math.max(v.w, v.h) / 800;
  return Math.max(v.w / r.width, v.h / r.height);
}
function visible() {
  const r = $("canvas").getBoundingClientRect(), v = state.view, px = pixel();
  const w = (r.width || 800) * px, h = (r.height || 520) * px;
  return { x: v.x + v.w / 2 - w / 2, y: v.y + v.h / 2 - h / 2, w, h };
}
function unit() { return pixel() * 4.5; }
function setView(v) {
  state.view = { x: v.x, y: v.y, w: v.w, h: v.h };
  $("canvas").setAttribute("viewBox", `${v.x} ${v.y} ${v.w} ${v.h}`);
  $("canvas").dataset.zoom = fmt(DEFAULT_VIEW.w / v.w, 4);
  redraw();
}
function fitPoints(points) {
  // the view that shows these world points and the table under them, with a margin
  const pts = points.filter(finite);
  if (!pts.length) { setView(DEFAULT_VIEW); return; }
  let x0 = Math.min(...pts.map((p) => p[0])), x1 = Math.max(...pts.map((p) => p[0]));
  let z0 = Math.min(0, ...pts.map((p) => p[1])), z1 = Math.max(...pts.map((p) => p[1]));
  const size = Math.max(x1 - x0, z1 - z0, 10), m = size * 0.12;
  x0 -= m; x1 += m; z0 -= m * 1.4; z1 += m;  // room under the table for the axis labels
  // fill the drawing's shape: widen about the middle, or give the extra height to the top
  const r = $("canvas").getBoundingClientRect(), aspect = r.width && r.height ? r.width / r.height : 1.6;
  let w = x1 - x0, h = z1 - z0;
  if (w / h < aspect) { const w2 = h * aspect; x0 -= (w2 - w) / 2; w = w2; }
  else { const h2 = w / aspect; z0 -= (h2 - h) * 0.3; h = h2; z1 = z0 + h; }  // a tall drawing: the part mid-way
  setView({ x: x0, y: -z1, w, h });
}
function fitPart() {
  if (state.result && state.result.scenes.length) { fitPoints(designPoints()); return; }
  const v = state.vertices;
  if (!v.length) { setView(DEFAULT_VIEW); return; }
  const pts = v.slice();
  if (state.info) {  // the part over the whole range it can be turned through
    const L = state.info.support_length;
    for (let a = 0; a <= 1.0001; a += 0.25) {
      for (const p of v) { pts.push(rotate(p, a * state.info.ccw_limit_deg, [0, 0])); pts.push(rotate(p, -a * state.info.cw_limit_deg, [L, 0])); }
    }
    pts.push(...gaugeFitPoints());  // and the drag arcs with their θ_d ranges
  }
  fitPoints(pts);
}
function zoomBy(factor, about) {
  const v = state.view, c = about || [v.x + v.w / 2, v.y + v.h / 2];
  setView({ x: c[0] + (v.x - c[0]) * factor, y: c[1] + (v.y - c[1]) * factor, w: v.w * factor, h: v.h * factor });
}

// ---------- messages ----------
// An error names its field as data (the server's {error: {field, path, message}}, or a
// check on this page): a dotted field of the instance or request ("friction",
// "friction.jaw_max_deg", "epsilon", "options.tip_margin", "top"). Its message goes to the
// .msg whose data-field lists the field's first name; the inputs it is about are outlined.
const FIELD_INPUTS = {
  friction: ["mu-s-min", "mu-s", "mu-t-min", "mu-t-max"],
  "friction.table_min": ["mu-s-min"], "friction.table_min_deg": ["mu-s-min"],
  "friction.table_max": ["mu-s"], "friction.table_max_deg": ["mu-s"],
  "friction.jaw_min": ["mu-t-min"], "friction.jaw_min_deg": ["mu-t-min"],
  "friction.jaw_max": ["mu-t-max"], "friction.jaw_max_deg": ["mu-t-max"],
  "friction.jaw": ["mu-t-min", "mu-t-max"], "friction.jaw_deg": ["mu-t-min", "mu-t-max"],
  "friction.table": ["mu-s-min", "mu-s"], "friction.table_deg": ["mu-s-min", "mu-s"],
  epsilon: ["epsilon"], top: ["top"], closure: ["closure"],
  options: ["min-height", "min-gap", "max-modules", "tip-margin"],
  "options.min_module_height": ["min-height"], "options.min_gap": ["min-gap"],
  "options.max_modules": ["max-modules"], "options.tip_margin": ["tip-margin"],
  com: ["com-x", "com-z"], "vertices.text": ["vertex-text"],
};
function msgFor(field) {
  const name = String(field || "").split(".")[0];
  return (name && document.querySelector(`.msg[data-field~="${CSS.escape(name)}"]`)) || null;
}
function inputsFor(field) {
  // the most specific entry: "friction.jaw_max_deg", else "friction"
  for (let f = String(field || ""); f; f = f.slice(0, Math.max(0, f.lastIndexOf(".")))) {
    if (Object.hasOwn(FIELD_INPUTS, f)) return FIELD_INPUTS[f];
  }
  return [];
}
function showError(field, message) {
  const target = msgFor(field) || $("design-msg");
  target.classList.remove("ok");
  target.textContent = message;
  const folded = target.closest("details");
  if (folded) folded.open = true;
  for (const id of inputsFor(field)) if ($(id)) $(id).classList.add("invalid");
}
function showApiError(e, fallback) { showError(e.path || e.field || fallback, e.message || String(e)); }
function clearErrors() {
  if ($("offer")) hideOffer();
  for (const m of document.querySelectorAll(".msg")) { m.textContent = ""; m.classList.remove("ok"); }
  for (const i of document.querySelectorAll(".invalid")) i.classList.remove("invalid");
}
function clearMsg(...fields) { for (const f of fields) { const m = msgFor(f); if (m) { m.textContent = ""; m.classList.remove("ok"); } } }
function note(field, message) {
  const target = msgFor(field) || $("design-msg");
  target.textContent = message; target.classList.add("ok");
}
document.addEventListener("input", (e) => { if (e.target.classList) e.target.classList.remove("invalid"); });

// ---------- the instance the page describes ----------
const FRICTION = [["mu-s-min", "table_min", "table, min"], ["mu-s", "table_max", "table, max"], ["mu-t-min", "jaw_min", "jaw, min"], ["mu-t-max", "jaw_max", "jaw, max"]];
function unitsDeg() { return document.querySelector('input[name="units"]:checked').value === "deg"; }
function numberField(id, field, what, expected) {
  const raw = $(id).value.trim();
  const v = Number(raw);
  if (raw === "" || !Number.isFinite(v)) {
    throw { field, message: `${what}: expected ${expected}, got ${raw === "" ? "nothing" : `"${raw}"`}; enter a number` };
  }
  return v;
}
function frictionDoc() {
  const deg = unitsDeg();
  const out = {};
  for (const [id, key, what] of FRICTION) {
    const field = `friction.${key}${deg ? "_deg" : ""}`;
    out[key + (deg ? "_deg" : "")] = numberField(id, field, `friction (${what})`, deg ? "a cone half-angle in degrees" : "a friction coefficient");
  }
  return out;
}
function docVertices() {
  // the outline in its base numbering (the frame of the placed drawing)
  const v = state.vertices, n = v.length;
  return v.map((_, j) => v[mod(j - state.labelOffset, n)]).map((p) => [round(p[0]), round(p[1])]);
}
function instanceDoc() {
  const n = state.vertices.length;
  const doc = {
    format: "jawopt-instance", version: 2, name: state.name || "web", units: state.units,
    vertices: docVertices(),
    initial_edge: state.labelOffset,
    epsilon: numberField("epsilon", "epsilon", "epsilon (clearance ε)", "a length ≥ 0"),
    friction: frictionDoc(),
  };
  if (state.description) doc.description = state.description;
  if (state.snapped === "ccw") { doc.target_edge = mod(state.labelOffset - 1, n); doc.target_direction = "ccw"; }
  else if (state.snapped === "cw") { doc.target_edge = mod(state.labelOffset + 1, n); doc.target_direction = "cw"; }
  else doc.rotation_deg = round(state.rotation, 6) || 0;
  if (state.com) doc.com = [round(state.com[0]), round(state.com[1])];
  return doc;
}

async function api(path, body) {
  const res = await fetch(path, body === undefined ? {} : {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
  });
  const data = await res.json().catch(() => ({ error: { field: "design", message: `server answered ${res.status}` } }));
  if (!res.ok) throw data.error || { field: "design", message: `server answered ${res.status}` };
  return data;
}

// ---------- drawing: grid, axes, scale ----------
function niceStep(span) {
  const raw = span / 8, p = 10 ** Math.floor(Math.log10(raw)), f = raw / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}
function drawGrid() {
  const g = clear("grid-layer"), t = clear("axis-layer"), px = pixel(), vis = visible();
  const step = niceStep(Math.max(vis.w, vis.h) / 1.3);
  const xa = Math.floor(vis.x / step) * step, xb = vis.x + vis.w;
  const za = Math.floor(-(vis.y + vis.h) / step) * step, zb = -vis.y;
  const fs = 11 * px;
  for (let x = xa; x <= xb; x += step) {
    el("line", { x1: x, y1: za, x2: x, y2: zb, class: Math.abs(x) < step / 2 ? "axis" : "grid", "stroke-width": px, "data-role": "grid" }, g);
    const lab = el("text", { x: x + 2 * px, y: vis.y + vis.h - 4 * px, "font-size": fs, class: "tick" }, t);
    lab.textContent = fmt(round(x, 9), 4);
  }
  for (let z = za; z <= zb; z += step) {
    if (z < 0) el("line", { x1: vis.x, y1: z, x2: xb, y2: z, class: "grid below", "stroke-width": px }, g);
    else el("line", { x1: vis.x, y1: z, x2: xb, y2: z, class: "grid", "stroke-width": px, "data-role": "grid" }, g);
    // (none under the axis label at the top)
    if (z > 0 && -z - vis.y > 22 * px) { const lab = el("text", { x: vis.x + 4 * px, y: -z - 2 * px, "font-size": fs, class: "tick" }, t); lab.textContent = fmt(round(z, 9), 4); }
  }
  // the table: a line, shaded below
  if (za < 0) el("rect", { x: vis.x, y: za, width: vis.w, height: -za, class: "table-fill" }, g);
  el("line", { x1: vis.x, y1: 0, x2: xb, y2: 0, class: "table", "stroke-width": unit() * 0.6, "data-role": "table" }, g);
  const xl = el("text", { x: xb - 6 * px, y: 14 * px, "font-size": fs, class: "axis-label", "text-anchor": "end", "data-role": "axis-label" }, t);
  xl.textContent = `x (${state.units}) — the table`;
  const zl = el("text", { x: vis.x + 4 * px, y: vis.y + 14 * px, "font-size": fs, class: "axis-label", "data-role": "axis-label" }, t);
  zl.textContent = `z (${state.units}) ↑`;
  // scale bar, bottom right
  const s = clear("scale-layer"), len = niceStep(vis.w / 1.6);
  const sx = xb - 12 * px - len, sy = vis.y + vis.h - 22 * px;
  const bar = el("g", { "data-role": "scale-bar", "data-length": len }, s);
  el("path", { d: `M${sx},${sy - 4 * px} v${4 * px} h${len} v${-4 * px}`, class: "scale", "stroke-width": 1.5 * px }, bar);
  const sl = el("text", { x: sx + len / 2, y: sy - 6 * px, "font-size": fs, "text-anchor": "middle", class: "scale-text" }, bar);
  sl.textContent = `${fmt(len, 3)} ${state.units}`;
  // what to do, on an empty page
  const hint = clear("empty-layer");
  if (state.mode === "draw" && !state.vertices.length) {
    const c = [vis.x + vis.w / 2, vis.y + vis.h * 0.38];
    const lines = vis.w / px < 640
      ? ["Click above the table line", "to place the part's corners;", "click the first corner to close it —", "or load an example, or drop a file."]
      : ["Click above the table line to place the part's corners;", "click the first corner to close it — or load an example, or drop an instance file."];
    lines.forEach((line, k) => {
      const t = el("text", { x: c[0], y: c[1] + k * 20 * px, "font-size": 15 * px, "text-anchor": "middle", class: "empty-hint", "data-role": k ? "empty-hint-more" : "empty-hint" }, hint);
      t.textContent = line;
    });
  }
}

// ---------- drawing: the part ----------
function redraw() { drawGrid(); if (state.result && state.result.scenes.length) drawDesign(); else drawPart(); }
function shownVertices() {
  // during the settle animation: blend from the old outline to the new one
  const a = state.anim;
  if (!a) return state.vertices;
  const t = Math.min(1, (performance.now() - a.t0) / ANIM_MS);
  return state.vertices.map((p, i) => { const q = a.from[i]; return [q[0] + (p[0] - q[0]) * t, q[1] + (p[1] - q[1]) * t]; });
}
function edgeLabels(pts, labelOf, layer) {
  const n = pts.length, u = unit(), px = pixel(), c = centroid(pts);
  for (let i = 0; i < n; i++) {
    const a = pts[i], b = pts[(i + 1) % n], m = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
    let nx = b[1] - a[1], nz = -(b[0] - a[0]);
    const len = Math.hypot(nx, nz) || 1; nx /= len; nz /= len;
    if ((m[0] - c[0]) * nx + (m[1] - c[1]) * nz < 0) { nx = -nx; nz = -nz; }  // outward
    const p = [m[0] + nx * u * 3.2, m[1] + nz * u * 3.2];
    if (!finite(p)) continue;
    const k = labelOf(i);
    const t = el("text", { x: p[0], y: -p[1] + 4 * px, "font-size": 12 * px, "text-anchor": "middle", class: "edge-label", "data-role": "edge-label", "data-edge": k, "data-placed": i }, layer);
    t.textContent = `e${k}`;
  }
}
function drawPart() {
  const g = clear("part-layer"), h = clear("handle-layer"), ghost = clear("ghost-layer"), labels = clear("label-layer");
  clear("thales-layer"); clear("jaw-layer");
  if (!drag) { $("hover").textContent = ""; state.hoverModule = null; }
  const u = unit();
  refreshMaps();
  if (state.result && state.result.scenes.length) { drawDesign(); return; }
  if (state.result && !state.result.scenes.length) drawThales();
  const v = shownVertices();
  if (state.mode === "draw") {
    if (v.length) el("polyline", { points: ptsAttr(v), fill: "none", stroke: "#1f6feb", "stroke-width": u * 0.6, "data-role": "outline-open" }, g);
  } else {
    const ok = isConvex(v) && !selfIntersects(v);
    if (state.rotation !== 0) {
      el("polygon", { points: ptsAttr(v), fill: "#e9ecef", stroke: "#adb5bd", "stroke-width": u * 0.4, "stroke-dasharray": `${u * 2} ${u}`, "data-role": "ghost" }, ghost);
    }
    const shown = v.map(rotatePt);
    el("polygon", { points: ptsAttr(shown), fill: ok ? "#dbe9ff" : "#fde2e1", stroke: ok ? "#1f6feb" : "#b42318", "stroke-width": u * 0.6, "data-role": "part", "data-rotation": fmt(state.rotation, 6) }, g);
    if (ok) edgeLabels(shown, label, labels);
    const com = state.com || centroid(v);
    if (ok && finite(com)) {  // no centre of mass for an outline that is not a part
      const c0 = rotatePt(com);
      const c = el("g", { "data-role": "com", "data-x": c0[0], "data-z": c0[1] }, h);
      el("circle", { cx: c0[0], cy: c0[1], r: u * 2.2, fill: "#fff", stroke: "#1d2733", "stroke-width": u * 0.5 }, c);
      el("path", { d: `M${c0[0] - u * 2.2},${c0[1]} h${u * 4.4} M${c0[0]},${c0[1] - u * 2.2} v${u * 4.4}`, stroke: "#1d2733", "stroke-width": u * 0.4 }, c);
      c.addEventListener("pointerdown", startComDrag);
    }
  }
  drawGauge(v);
  // vertex handles on the resting outline (the ghost when the part is turned)
  v.forEach((p, k) => {
    if (!finite(p)) return;
    const name = state.mode === "closed" ? label(k) : k;
    const m = el("circle", { cx: p[0], cy: p[1], r: u * 1.6, fill: k === 0 && state.mode === "draw" ? "#1f6feb" : "#fff", stroke: "#1f6feb", "stroke-width": u * 0.5, "data-role": "vertex", "data-index": k, "data-label": name }, h);
    m.addEventListener("pointerdown", (e) => startVertexDrag(e, k));
    m.addEventListener("pointerenter", () => { $("hover").textContent = `vertex ${name}: (${fmt(p[0], 4)}, ${fmt(p[1], 4)}) ${state.units}`; });
    m.addEventListener("pointerleave", () => { $("hover").textContent = ""; });
  });
  $("rotation").textContent = rotationText();
}
function rotationText() {
  const n = state.vertices.length;
  if (state.snapped === "ccw") return `${fmt(state.rotation, 5)}° (lands on e${mod(state.labelOffset - 1, n)})`;
  if (state.snapped === "cw") return `${fmt(state.rotation, 5)}° (lands on e${mod(state.labelOffset + 1, n)})`;
  return `${fmt(state.rotation, 4)}°`;
}

function pivot() {
  // counter-clockwise tipping turns about the support edge's left end, clockwise about its right end
  if (state.rotation >= 0 || !state.info) return [0, 0];
  return [state.info.support_length, 0];
}
function rotatePt(p) { return rotate(p, state.rotation, pivot()); }
function rotatedOutline() { return state.vertices.map(rotatePt); }

function drawThales() {
  const r = state.result, g = clear("thales-layer"), u = unit(), px = pixel();
  if (!r.part.thales || !r.part.thales.apex_inside) return;
  const t = r.part.thales, X = canonToUser(r.part);
  const c = [X(t.center[0]), t.center[1]];
  el("circle", { cx: c[0], cy: c[1], r: t.radius, fill: "none", stroke: "#b42318", "stroke-width": u * 0.5, "stroke-dasharray": `${u * 2} ${u * 1.5}`, "data-role": "thales" }, g);
  const lab = el("text", { x: c[0] - t.radius, y: -(t.radius + 6 * px), "font-size": 12 * px, fill: "#b42318" }, $("label-layer"));
  lab.textContent = "Thales circle: apex inside → no design";
}

function canonToUser(part) {
  // the engine's canonical frame flips x for a clockwise rotation: x_user = L − x
  const L = part.vertices[1][0];
  return part.mirrored ? (x) => L - x : (x) => x;
}
function userTurn(part, th) {
  // the placed outline (user frame) turned by the canonical θ
  const L = part.vertices[1][0];
  return part.mirrored ? (p) => rotate(p, -th, [L, 0]) : (p) => rotate(p, th, [0, 0]);
}
function currentScene() { return state.result.scenes[state.shown[state.designIndex]]; }
function designPoints() {
  const r = state.result, sc = currentScene(), X = canonToUser(r.part), pts = state.vertices.slice();
  const turn = userTurn(r.part, r.part.theta_d_deg);
  pts.push(...state.vertices.map(turn));
  const f0 = sc.frames.length ? sc.frames[0] : { left: sc.left.final, right: sc.right.final };
  for (const [jaw, at] of [[sc.left, f0.left], [sc.right, f0.right], [sc.left, sc.left.final], [sc.right, sc.right.final]]) {
    pts.push([X(at + jaw.plate), 0], [X(at + jaw.plate), sc.top]);
  }
  return pts;
}
function drawDesign() {
  const r = state.result, sc = currentScene(), part = r.part, u = unit(), px = pixel();
  const X = canonToUser(part);
  const frame = state.frame >= 0 ? sc.frames[state.frame] : { theta_deg: part.theta_d_deg, left: sc.left.final, right: sc.right.final, phase: "final grasp" };
  const th = frame.theta_deg, turn = userTurn(part, th);
  const g = clear("part-layer"), jaws = clear("jaw-layer"), ghost = clear("ghost-layer"), labels = clear("label-layer");
  clear("handle-layer"); clear("thales-layer"); clear("gauge-layer"); clear("gauge-labels");
  rangesReadout();
  if (!drag && !state.hoverModule) $("hover").textContent = "";
  const user = (p) => [X(p[0]), p[1]];
  el("polygon", { points: ptsAttr(state.vertices), fill: "#e9ecef", stroke: "#adb5bd", "stroke-width": u * 0.4, "stroke-dasharray": `${u * 2} ${u}`, "data-role": "ghost" }, ghost);
  const turned = state.vertices.map(turn);
  el("polygon", { points: ptsAttr(turned), fill: "#dbe9ff", stroke: "#1f6feb", "stroke-width": u * 0.6, "data-role": "part", "data-theta": fmt(th, 6) }, g);
  edgeLabels(turned, label, labels);
  const com = turn(state.com || centroid(state.vertices));
  el("circle", { cx: com[0], cy: com[1], r: u * 1.6, fill: "#1d2733" }, g);
  for (const [side, jaw, at] of [["L", sc.left, frame.left], ["R", sc.right, frame.right]]) {
    const grp = el("g", { "data-role": "jaw", "data-side": side }, jaws);
    // the plate's thickness: jawopt.design.scene.PLATE_THICKNESS of the part's size (the
    // scene's wire format does not carry it; tests/design/test_schedule.py pins the two)
    const sign = side === "L" ? -1 : 1, thick = part.scale * 0.12;
    const px0 = at + jaw.plate;
    const plate = [[px0, 0], [px0 + sign * thick, 0], [px0 + sign * thick, sc.top], [px0, sc.top]].map(user);
    el("polygon", { points: ptsAttr(plate), fill: "#cfd6de", stroke: "#6b7785", "stroke-width": u * 0.4, "data-role": "plate" }, grp);
    jaw.modules.forEach((m, k) => {
      const poly = m.polygon.map((q) => user([q[0] + at, q[1]]));
      const name = `${side}${k + 1}`;
      const e = el("polygon", { points: ptsAttr(poly), fill: m.kind === "tip" ? "#ffd8a8" : "#8fb8ff", stroke: m.kind === "tip" ? "#d9480f" : "#1c4fa8", "stroke-width": u * 0.4, "data-role": "module", "data-kind": m.kind, "data-side": side, "data-index": k, "data-name": name }, grp);
      e.addEventListener("pointerenter", (evt) => { state.hoverModule = { name, m, at, X }; moduleHover(toWorld(evt)); });
      e.addEventListener("pointerleave", () => { state.hoverModule = null; $("hover").textContent = ""; });
      // the label beside the plate, as in the exported drawing (L1…, R1… from the bottom)
      const mid = user([jaw.plate + at, (m.z[0] + m.z[1]) / 2]);
      const t = el("text", { x: mid[0] + (X(1) > X(0) ? sign : -sign) * (thick + 3 * px), y: -mid[1] + 4 * px, "font-size": 11 * px, "text-anchor": (X(1) > X(0)) === (sign > 0) ? "start" : "end", class: "module-label", "data-role": "module-label" }, labels);
      t.textContent = name;
    });
    const tip = user([at + jaw.tip[0], jaw.tip[1]]);
    const dir = (side === "L") !== part.mirrored ? 1 : -1;
    el("path", { d: `M${tip[0] - dir * u * 7},${tip[1]} L${tip[0] - dir * u * 1.5},${tip[1]} M${tip[0] - dir * u * 3.5},${tip[1] + u * 1.5} L${tip[0] - dir * u * 1.5},${tip[1]} L${tip[0] - dir * u * 3.5},${tip[1] - u * 1.5}`, fill: "none", stroke: "#d9480f", "stroke-width": u * 0.7, "data-role": "tip-arrow", "data-side": side }, grp);
  }
  $("rotation").textContent = `${fmt(th, 4)}°`;
  $("phase").textContent = `θ = ${fmt(th, 4)}° — ${frame.phase}`;
}
function moduleHover(p) {
  const hm = state.hoverModule; if (!hm) return;
  const m = hm.m, jawX = hm.X(p[0]) - hm.at;  // the jaw's own frame: its tip at x = 0
  $("hover").textContent = `${hm.name} (${m.kind === "tip" ? "toppling tip" : `flush on e${m.edge}`}, z ${fmt(m.z[0], 4)}–${fmt(m.z[1], 4)}): ` +
    `world (${fmt(p[0], 4)}, ${fmt(p[1], 4)}), jaw frame (${fmt(jawX, 4)}, ${fmt(p[1], 4)}) ${state.units}`;
}

// ---------- the rotation map: which θ_d have a design ----------
// POST /api/rotations, once per direction for the placed pose (the instance with
// target_edge for the direction, so the rotation itself is not part of the key), off the
// event loop on the server, cached here by the request and there with the instance. A new
// part, pose, friction or option aborts the request still running (the server then stops
// its work) and asks again; the page stays usable while a map is computed.
const MAP_DELAY_MS = 250;   // a pose that changes again within this is not asked for
const MAP_KEEP = 24;        // maps kept on the page
const rmap = { cache: new Map(), errors: {}, keys: {}, sig: "", controller: null, timer: null };
const DEG_TOL = 1e-6;       // the map's JSON has its angles to 1e-6°

function activeDir() { return state.rotation < 0 ? "cw" : state.rotation > 0 ? "ccw" : (state.mapDir || "ccw"); }
function mapBody(dir) {
  // the request for this direction's map, or null while there is no placed part (or a field
  // the request needs cannot be read)
  if (state.mode !== "closed" || !state.info) return null;
  let doc, options;
  try { doc = instanceDoc(); options = optionsDoc(); } catch (_) { return null; }
  if (mapInputsProblem(doc, options)) return null;  // Design jaws says what is wrong
  const n = state.vertices.length;
  delete doc.rotation_deg;
  doc.target_edge = dir === "ccw" ? mod(state.labelOffset - 1, n) : mod(state.labelOffset + 1, n);
  doc.target_direction = dir;
  return { instance: doc, closure: $("closure").value, options };
}
function mapInputsProblem(doc, options) {
  // inputs the server refuses (an empty friction range, a length the part cannot take: see
  // _check_sizes in app.py): no map is asked for, so no refusal is logged while typing
  const f = doc.friction, get = (k) => f[k] ?? f[k + "_deg"];
  const mu = [get("table_min") ?? 0, get("table_max"), get("jaw_min"), get("jaw_max")];
  if (mu.some((x) => !(x >= 0)) || mu[0] > mu[1] || mu[2] > mu[3]) return true;
  if (unitsDeg() && mu.some((x) => x >= 90)) return true;
  const v = doc.vertices, half = Math.max(...v.map((p, k) => { const q = v[(k + 1) % v.length]; return Math.hypot(q[0] - p[0], q[1] - p[1]); })) / 2;
  const size = extent(v);
  if (!(doc.epsilon >= 0 && doc.epsilon < half)) return true;
  if ("tip_margin" in options && !(options.tip_margin >= 0 && options.tip_margin < half)) return true;
  for (const k of ["min_module_height", "min_gap"]) if (k in options && !(options[k] >= 0 && options[k] <= size)) return true;
  if ("max_modules" in options && !(Number.isInteger(options.max_modules) && options.max_modules >= 1)) return true;
  return false;
}
function cancelMaps() {
  clearTimeout(rmap.timer); rmap.timer = null;
  if (rmap.controller) rmap.controller.abort();
  rmap.controller = null; rmap.errors = {};
}
function refreshMaps() {
  // called whenever the drawing is redrawn: a new request only when the part changed
  const dirs = activeDir() === "cw" ? ["cw", "ccw"] : ["ccw", "cw"];
  const bodies = dirs.map(mapBody);
  const keys = bodies.map((b) => (b ? JSON.stringify(b) : null));
  const sig = keys.every(Boolean) ? [...keys].sort().join("\n") : "";
  if (sig === rmap.sig) return;
  rmap.sig = sig;
  cancelMaps();
  rmap.keys = sig ? Object.fromEntries(dirs.map((d, k) => [d, keys[k]])) : {};
  if (!sig) return;
  const todo = dirs.map((dir, k) => ({ dir, key: keys[k], body: bodies[k] })).filter((r) => !rmap.cache.has(r.key));
  if (!todo.length) return;
  const controller = new AbortController();
  rmap.controller = controller;
  rmap.timer = setTimeout(() => runMaps(todo, controller), MAP_DELAY_MS);
}
async function runMaps(todo, controller) {
  // the directions one after the other (the one being dragged first)
  for (const r of todo) {
    if (controller.signal.aborted) return;
    if (rmap.cache.has(r.key)) continue;
    $("canvas").dataset.mapRequests = String(Number($("canvas").dataset.mapRequests || 0) + 1);
    try {
      const res = await fetch("/api/rotations", {
        method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(r.body), signal: controller.signal,
      });
      const data = await res.json().catch(() => null);
      if (controller.signal.aborted) return;
      if (!res.ok || !data) {
        rmap.errors[r.key] = (data && data.error && data.error.message) || `server answered ${res.status}`;
      } else {
        rmap.cache.set(r.key, data);
        while (rmap.cache.size > MAP_KEEP) rmap.cache.delete(rmap.cache.keys().next().value);
      }
    } catch (e) {
      if (controller.signal.aborted || (e && e.name === "AbortError")) return;
      rmap.errors[r.key] = `the request failed (${e && e.message ? e.message : e})`;
    }
    mapChanged();
  }
  if (rmap.controller === controller) rmap.controller = null;
}
function mapOf(dir) {
  // {state: "none" | "computing" | "ready" | "error", data, message}
  const key = rmap.keys[dir];
  if (!key) return { state: "none" };
  if (rmap.cache.has(key)) return { state: "ready", data: rmap.cache.get(key) };
  if (key in rmap.errors) return { state: "error", message: rmap.errors[key] };
  return { state: "computing" };
}
function mapChanged() {
  // a map arrived: redraw the arc and the read-out (never the part under a drag)
  if (state.result && state.result.scenes.length) { rangesReadout(); return; }
  drawPart();
}
function inRange(data, th) { return data.intervals.find((i) => i.lo_deg - DEG_TOL <= th && th <= i.hi_deg + DEG_TOL) || null; }
function nearestFeasible(data, th, whole = false) {
  // the θ_d (degrees, magnitude) with a design nearest to th (RotationMap.nearest); with
  // whole, the nearest whole degree inside a range (else the exact nearest); null: none
  let best = null;
  const better = (t) => { if (best === null || Math.abs(t - th) < Math.abs(best - th) - 1e-12) best = t; };
  if (whole) {
    for (const i of data.intervals) {
      const a = Math.ceil(i.lo_deg - DEG_TOL), b = Math.floor(i.hi_deg + DEG_TOL);
      if (a <= b) better(Math.min(Math.max(Math.round(th), a), b));
    }
    if (best !== null) return best;
  }
  for (const i of data.intervals) better(Math.min(Math.max(th, i.lo_deg), i.hi_deg));
  return best;
}
function gapCause(data, th) {
  // the map's words for why th has no design: the cause whose run holds th, else the nearest
  let best = null, bd = Infinity;
  for (const g of data.gaps) for (const c of g.causes) {
    const d = th < c.lo_deg ? c.lo_deg - th : th > c.hi_deg ? th - c.hi_deg : 0;
    if (d < bd) { bd = d; best = c; }
  }
  if (!best) return "";
  const pair = best.pair ? `e${best.pair[0]}/e${best.pair[1]} ` : "";
  const words = best.reason || best.diagnosis || "";
  return `${best.phase ? best.phase + ": " : ""}${pair}${words}`;
}
const degText = (x) => `${fmt(x, x >= 10 ? 4 : 3)}°`;
function rangeText(i) { return Math.abs(i.hi_deg - i.lo_deg) < 0.05 ? degText(i.lo_deg) : `${fmt(i.lo_deg, 4)}–${degText(i.hi_deg)}`; }
function limitsOf(dir) {
  // θ_t and θ_max of a direction (degrees): the map's, or from the pose until it comes
  const info = state.info, m = mapOf(dir);
  if (m.state === "ready") return { t: m.data.theta_t_deg, max: m.data.theta_max_deg };
  if (!info) return null;
  if (dir === "ccw") return { t: info.theta_t_deg, max: info.ccw_limit_deg };
  const c = state.com || centroid(state.vertices);
  return { t: (Math.atan2(c[1], c[0] - info.support_length) * 180) / Math.PI - 90, max: info.cw_limit_deg };
}
function rangesReadout() {
  const out = $("ranges"), dir = activeDir(), m = mapOf(dir), lim = limitsOf(dir);
  out.dataset.state = m.state; out.dataset.direction = dir;
  while (out.firstChild) out.removeChild(out.firstChild);
  if (m.state === "none" || !lim) { out.title = ""; return; }
  const way = dir === "ccw" ? "counter-clockwise" : "clockwise";
  const tail = ` · θ_t ${degText(lim.t)} · θ_max ${degText(lim.max)}`;
  let head;
  if (m.state === "computing") head = `θ_d with a design (${way}): computing…`;
  else if (m.state === "error") head = `θ_d ranges (${way}): not available — ${m.message}`;
  else if (!m.data.intervals.length) head = `no θ_d has a design (${way})`;
  else {
    out.append(`θ_d with a design (${way}): `);
    const b = document.createElement("b");
    b.textContent = m.data.intervals.map(rangeText).join(", ");
    out.append(b, tail);
    out.title = out.textContent;
    return;
  }
  out.textContent = head + tail;
  out.title = out.textContent;
}
function gaugeGeometry(dir, v) {
  // the drag arc of a direction: about the pivot, outside the part at every rotation; the
  // rotation θ sits where the centre of mass points (θ_t: straight up)
  const info = state.info, P = dir === "ccw" ? [0, 0] : [info.support_length, 0], sgn = dir === "ccw" ? 1 : -1;
  const c = state.com || centroid(v);
  const reach = Math.max(...v.map((p) => Math.hypot(p[0] - P[0], p[1] - P[1])));
  const phi0 = Math.atan2(c[1] - P[1], c[0] - P[0]);
  const R = reach * 1.12;
  const at = (th, r = R) => { const a = phi0 + (sgn * th * Math.PI) / 180; return [P[0] + r * Math.cos(a), P[1] + r * Math.sin(a)]; };
  return { P, R, at, max: dir === "ccw" ? info.ccw_limit_deg : info.cw_limit_deg };
}
function arcPoints(at, a, b, r) {
  const n = Math.max(2, Math.ceil(Math.abs(b - a)) + 1), pts = [];
  for (let k = 0; k < n; k++) pts.push(at(a + ((b - a) * k) / (n - 1), r));
  return pts;
}
function drawGauge(v) {
  const g = clear("gauge-layer"), labels = clear("gauge-labels");
  rangesReadout();
  if (state.mode !== "closed" || !state.info || state.anim || !isConvex(v) || selfIntersects(v)) { g.dataset.state = "none"; return; }
  const dir = activeDir(), m = mapOf(dir), lim = limitsOf(dir), px = pixel();
  const { P, R, at, max } = gaugeGeometry(dir, v);
  g.dataset.state = m.state; g.dataset.direction = dir;
  const band = 7 * px;
  el("polyline", { points: ptsAttr(arcPoints(at, 0, max, R)), class: "gauge-track", "stroke-width": band, "data-role": "gauge", "data-direction": dir }, g);
  const label = (th, r, text, cls, anchorOut = true) => {
    const q = at(th, r);
    const anchor = !anchorOut ? "middle" : q[0] < P[0] - 1e-9 ? "end" : q[0] > P[0] + 1e-9 ? "start" : "middle";
    const t = el("text", { x: q[0], y: -q[1] + 4 * px, "font-size": 11 * px, "text-anchor": anchor, class: `gauge-label ${cls}`, "data-role": "gauge-label" }, labels);
    t.textContent = text;
    return t;
  };
  if (m.state === "ready") {
    for (const gap of m.data.gaps) {
      const e = el("polyline", { points: ptsAttr(arcPoints(at, gap.lo_deg, gap.hi_deg, R)), class: "gauge-gap", "stroke-width": band, "data-role": "gap-range", "data-lo": gap.lo_deg, "data-hi": gap.hi_deg }, g);
      el("title", {}, e).textContent = `no design for θ_d ${fmt(gap.lo_deg, 4)}–${degText(gap.hi_deg)}`;
    }
    for (const i of m.data.intervals) {
      // a range of one sample is drawn as wide as 3 px, so that it can be seen
      const w = Math.abs(i.hi_deg - i.lo_deg), mid = (i.lo_deg + i.hi_deg) / 2, half = Math.max(w / 2, ((1.5 * px) / R) * (180 / Math.PI));
      const e = el("polyline", { points: ptsAttr(arcPoints(at, mid - half, mid + half, R)), class: "gauge-range", "stroke-width": band * 1.3, "data-role": "feasible-range", "data-lo": i.lo_deg, "data-hi": i.hi_deg, "data-direction": dir }, g);
      el("title", {}, e).textContent = `θ_d ${rangeText(i)} has a design: best contact length ${fmt(i.best_objective, 4)} ${state.units} at ${degText(i.best_at_deg)}`;
      if ((w * Math.PI / 180) * R / px > 70) label(mid, R - 20 * px, rangeText(i), "range", false);
    }
  }
  // ticks: 0, θ_t and θ_max
  for (const [what, th, text] of [["zero", 0, "0°"], ["theta_t", lim.t, `θ_t ${degText(lim.t)}`], ["theta_max", max, `θ_max ${degText(max)}`]]) {
    if (!(th >= 0 && th <= max + 1e-9)) continue;
    const a = at(th, R - band), b = at(th, R + band);
    el("line", { x1: a[0], y1: a[1], x2: b[0], y2: b[1], class: "gauge-tick", "stroke-width": 1.5 * px, "data-role": "gauge-tick", "data-what": what, "data-theta": fmt(th, 6) }, g);
    label(th, R + band + 5 * px, text, what);
  }
  // the needle: from the pivot through the centre of mass to the rotation on the arc
  const rot = (dir === "ccw") === (state.rotation >= 0) ? Math.abs(state.rotation) : 0;
  const tip = at(rot, R - band / 2);
  el("line", { x1: P[0], y1: P[1], x2: tip[0], y2: tip[1], class: "gauge-needle", "stroke-width": px, "stroke-dasharray": `${4 * px} ${3 * px}`, "data-role": "gauge-needle" }, g);
  const known = m.state === "ready";
  const ok = known && rot > 0 && !!inRange(m.data, rot);
  const q = at(rot, R);
  el("circle", { cx: q[0], cy: q[1], r: 5 * px, fill: !known || rot === 0 ? "#fff" : ok ? "#2f9e44" : "#b42318", stroke: "#1d2733", "stroke-width": 1.2 * px, "data-role": "rotation-marker", "data-feasible": known && rot > 0 ? (ok ? "1" : "0") : "" }, g);
}
function gaugeFitPoints() {
  // the arcs of both directions (and room for their labels), for Fit
  if (state.mode !== "closed" || !state.info || !isConvex(state.vertices)) return [];
  const pts = [];
  for (const dir of ["ccw", "cw"]) {
    const { R, at, max } = gaugeGeometry(dir, state.vertices);
    pts.push(...arcPoints(at, 0, max, R * 1.08));
  }
  return pts;
}
function snapToRange(whole) {
  // on release: a rotation outside every range with a design moves into the nearest one
  if (!state.rotation) return;
  const dir = state.rotation < 0 ? "cw" : "ccw", m = mapOf(dir), th = Math.abs(state.rotation);
  if (m.state !== "ready" || inRange(m.data, th)) return;
  const to = nearestFeasible(m.data, th, whole);
  if (to === null) { note("rotation_deg", `no θ_d ${dir === "ccw" ? "counter-clockwise" : "clockwise"} has a design for this part, pose and friction`); return; }
  setRotationMagnitude(dir, to);
  note("rotation_deg", `no design at ${degText(th)}; moved to ${degText(to)}, the nearest θ_d with a design${whole && Number.isInteger(to) ? " (whole degrees)" : ""}`);
  $("canvas").dataset.snappedFrom = fmt(th, 6);
}
function setRotationMagnitude(dir, th) {
  const info = state.info, max = dir === "ccw" ? info.ccw_limit_deg : info.cw_limit_deg;
  state.rotation = dir === "ccw" ? th : -th;
  state.snapped = Math.abs(th - max) < 1e-6 ? dir : null;  // the neighbouring edge lands: target_edge
  if (state.snapped) state.rotation = dir === "ccw" ? max : -max;
}
function hideOffer() { $("offer").hidden = true; }
function offRange() {
  // the rotation lies outside every range of a known map: what to say and offer (else null)
  const dir = state.rotation < 0 ? "cw" : "ccw", m = mapOf(dir), th = Math.abs(state.rotation);
  if (!state.rotation || m.state !== "ready" || inRange(m.data, th)) return null;
  return { dir, th, to: nearestFeasible(m.data, th), cause: gapCause(m.data, th), ranges: m.data.intervals.map(rangeText) };
}
function showOffer(off) {
  const cut = (t, n) => (t.length > n ? t.slice(0, n - 1) + "…" : t);
  const way = off.dir === "ccw" ? "counter-clockwise" : "clockwise";
  const why = off.cause ? ` (${cut(off.cause, 220)})` : "";
  $("offer-text").textContent = off.to === null
    ? `θ_d = ${degText(off.th)} lies outside every range with a design: no θ_d ${way} has one for this part, pose and friction${why}.`
    : `θ_d = ${degText(off.th)} lies outside every range with a design${why}. Ranges ${way}: ${off.ranges.join(", ")}; the nearest θ_d with a design is ${degText(off.to)}.`;
  $("offer-go").hidden = off.to === null;
  if (off.to !== null) {
    $("offer-go").textContent = `Go to ${degText(off.to)} and design`;
    $("offer-go").dataset.theta = String(off.to); $("offer-go").dataset.direction = off.dir;
  }
  $("offer").hidden = false;
}
async function goToOffer() {
  const th = Number($("offer-go").dataset.theta), dir = $("offer-go").dataset.direction;
  if (!Number.isFinite(th) || !state.info) return;
  hideOffer(); pushUndo();
  setRotationMagnitude(dir, th);
  drawPart(); updatePermalink();
  await design({ force: true });
}
// for tests: the request the page sends for a direction's map
window.jawoptRotationRequest = (dir) => mapBody(dir);

// ---------- undo ----------
const SNAP_KEYS = ["mode", "vertices", "labelOffset", "com", "poses", "poseIndex", "info", "rotation", "snapped", "hull"];
function pushUndo() {
  const snap = {}; for (const k of SNAP_KEYS) snap[k] = state[k];
  state.undo.push(JSON.stringify(snap)); if (state.undo.length > 200) state.undo.shift();
}
function undo() {
  const prev = state.undo.pop();
  if (!prev) { if (state.result) { invalidateDesign(); drawPart(); } else note("vertices", "nothing to undo"); return; }
  const s = JSON.parse(prev);
  Object.assign(state, s); state.anim = null;
  $("canvas").dataset.mode = state.mode;
  invalidateDesign(); clearErrors();
  if (state.mode === "closed" && !state.info) { checkOutline(); checkCom(); }
  $("use-hull").hidden = !state.hull;
  poseReadout(); drawPart(); comReadout(); updatePermalink();
}

// ---------- the drawing interaction ----------
function invalidateDesign() {
  state.result = null; state.frame = -1; stopPlay();
  $("results").hidden = true; $("diagnosis").hidden = true; $("dl-design").disabled = true;
  for (const id of ["dl-dxf", "dl-stl", "dl-png"]) $(id).disabled = true;
  $("play").disabled = true; $("theta-slider").disabled = true; $("phase").textContent = "";
  $("canvas").dataset.view = "edit";
  clear("jaw-layer");
}
function leaveDesign() { if (state.result) { invalidateDesign(); drawPart(); updatePermalink(); } }

let suppressClick = false;
function onCanvasClick(evt) {
  if (suppressClick) { suppressClick = false; return; }
  if (state.mode !== "draw" || evt.button !== 0) return;
  const p = toWorld(evt);
  if (p[1] <= 0) { showError("vertices", `vertices: expected a point above the table line (z > 0), got z = ${fmt(p[1], 3)}; click higher`); return; }
  clearErrors();
  const v = state.vertices;
  if (v.length >= 3) {
    const d = Math.hypot(p[0] - v[0][0], p[1] - v[0][1]);
    if (d < unit() * 3) { closeOutline(); return; }
  }
  pushUndo();
  v.push([round(p[0], 3), round(p[1], 3)]);
  invalidateDesign();
  drawGrid(); drawPart(); updatePermalink();
  // live feedback while drawing: the open outline must not cross itself
  const n = v.length;
  for (let i = 0; i + 1 < n - 2; i++) {
    if (segmentsCross(v[i], v[i + 1], v[n - 2], v[n - 1])) {
      showError("vertices", "vertices: the last side crosses the outline; Undo it, or close and use the convex hull");
      break;
    }
  }
}

function outlineProblem() {
  const v = state.vertices;
  if (v.length < 3) return `vertices: a part needs at least 3 vertices, got ${v.length}; place more`;
  if (selfIntersects(v)) return "vertices: the outline crosses itself; jawopt needs a convex outline.";
  if (!isConvex(v)) return "vertices: the outline is not convex; jawopt needs a convex outline.";
  return null;
}
function checkOutline() {
  const problem = outlineProblem();
  $("use-hull").hidden = true; state.hull = null;
  if (!problem) return true;
  if (state.vertices.length < 3) { showError("vertices", problem); return false; }
  showError("vertices", problem + " Use its convex hull, or drag the vertices.");
  state.hull = convexHull(state.vertices);
  $("use-hull").hidden = false;
  return false;
}
function checkCom() {
  if (state.com && !inside(state.vertices, state.com)) {
    showError("com", `com: the centre of mass (${fmt(state.com[0], 4)}, ${fmt(state.com[1], 4)}) lies outside the part; drag it inside, enter it below, or Reset to centroid`);
    return false;
  }
  return true;
}

async function closeOutline() {
  if (state.vertices.length < 3) { showError("vertices", `vertices: a part needs at least 3 vertices, got ${state.vertices.length}; place more`); return; }
  pushUndo();
  $("hover").textContent = "";
  // counter-clockwise, keeping the first corner: the edges are numbered from it
  if (area(state.vertices) < 0) state.vertices = [state.vertices[0], ...state.vertices.slice(1).reverse()];
  state.mode = "closed"; state.labelOffset = 0;
  $("canvas").dataset.mode = "closed";
  $("hint").textContent = "Drag vertices to edit, drag the centre of mass, drag the part to rotate it; drag the background to pan, wheel to zoom.";
  await placePart(lowestEdge(), { fit: true });
}
function lowestEdge() {
  const v = state.vertices; let best = 0, bz = Infinity;
  for (let k = 0; k < v.length; k++) { const z = (v[k][1] + v[(k + 1) % v.length][1]) / 2; if (z < bz) { bz = z; best = k; } }
  return label(best);
}

async function placePart(edge, options = {}) {
  // the placement in flight, so that Design jaws pressed meanwhile waits for it
  const p = placePartNow(edge, options);
  const mine = p.catch(() => {});
  state.placing = mine;
  try { return await p; } finally { if (state.placing === mine) state.placing = null; }
}
async function placePartNow(edge, { fit = false, keepRotation = false, comMessage = null } = {}) {
  // ask the server for the part's stable poses (for this outline and COM); show the pose
  // resting on base edge `edge` (or the first stable one)
  clearErrors();
  if (comMessage) showError("com", comMessage);
  state.info = null; state.poses = [];
  poseReadout(); drawPart();
  if (!checkOutline()) { drawPart(); return false; }
  if (!checkCom()) { drawPart(); return false; }
  const rotation = state.rotation, snapped = state.snapped;
  const com = state.com ? [round(state.com[0]), round(state.com[1])] : null;
  let info;
  try { info = await api("/api/part", { vertices: docVertices(), com }); }
  catch (e) { state.placeError = e; showApiError(e, "vertices"); return false; }
  state.placeError = null;
  if (info.n !== state.vertices.length) {
    // corners on a straight side were dropped: renumber from the support edge
    const pose = info.poses[0];
    state.vertices = pose.placed.map((p) => p.slice()); state.labelOffset = 0;
    state.com = state.com ? pose.com.slice() : null;
    const ok = await placePart(0, { fit });
    note("vertices", `${info.n_input - info.n} corner(s) on a straight side were dropped; the edges are numbered e0…e${info.n - 1} from the support edge`);
    return ok;
  }
  state.poses = info.poses;
  let k = info.poses.findIndex((p) => p.edge === edge);
  const found = k >= 0;
  if (!found) k = 0;
  setPose(k, false, { fit });
  if (!found && info.poses.length) note("rotation_deg", `e${edge} is not a stable pose for this part; showing it resting on e${info.poses[0].edge}`);
  const pose = state.poses[k];
  if (keepRotation && found && pose && rotation && rotation <= pose.ccw_limit_deg + 1e-9 && -rotation <= pose.cw_limit_deg + 1e-9) {
    state.rotation = snapped === "ccw" ? pose.ccw_limit_deg : snapped === "cw" ? -pose.cw_limit_deg : rotation;
    state.snapped = snapped;
    drawPart(); updatePermalink();
  }
  return true;
}

function poseReadout() {
  const pose = state.info;
  if (!pose) {
    $("pose-readout").textContent = state.mode === "closed" ? "not placed: fix the outline first" : "";
    delete $("canvas").dataset.poseEdge;
    return;
  }
  $("pose-readout").textContent = `resting on e${pose.edge} (${state.poseIndex + 1} of ${state.poses.length} stable poses)`;
  $("canvas").dataset.poseEdge = String(pose.edge);
}
function setPose(k, animate, { fit = true } = {}) {
  const pose = state.poses[k];
  if (!pose) return;
  const n = pose.placed.length;
  // the old outline, index-aligned with the new one by the base numbering
  const from = state.vertices.length === n ? pose.placed.map((_, i) => state.vertices[mod(i + pose.edge - state.labelOffset, n)]) : null;
  state.poseIndex = k; state.info = pose;
  state.rotation = 0; state.snapped = null;
  state.vertices = pose.placed.map((p) => p.slice());
  state.labelOffset = pose.edge;
  state.com = state.com ? pose.com.slice() : null;
  invalidateDesign();
  poseReadout(); comReadout();
  if (fit) fitPart(); else drawGrid();
  updatePermalink();
  state.anim = animate && from ? { from, t0: performance.now() } : null;
  const step = () => {
    if (!state.anim) { drawPart(); return; }
    drawPart();
    if (performance.now() - state.anim.t0 < ANIM_MS) requestAnimationFrame(step); else { state.anim = null; drawPart(); }
  };
  step();
}

let drag = null;
const COM_STOPPED = "com: the centre of mass cannot leave the part; it stays at the last position inside";
function startVertexDrag(evt, k) {
  evt.stopPropagation();
  if (state.mode === "draw" && k === 0 && state.vertices.length >= 3) { closeOutline(); return; }
  leaveDesign();
  pushUndo();
  drag = { kind: "vertex", k, moved: false };
  $("canvas").setPointerCapture(evt.pointerId);
}
function startComDrag(evt) {
  evt.stopPropagation();
  if (state.rotation !== 0) { showError("com", "com: the centre of mass is set on the resting part; turn it back to 0° (Next stable pose, or drag it back) to move it"); return; }
  pushUndo();
  drag = { kind: "com", moved: false };
  $("canvas").setPointerCapture(evt.pointerId);
}
function onPointerDown(evt) {
  if (drag || evt.button !== 0) return;
  const p = toWorld(evt);
  const designed = state.result && state.result.scenes.length;
  const th = designed ? (state.frame >= 0 ? currentScene().frames[state.frame].theta_deg : state.result.part.theta_d_deg) : 0;
  const drawn = designed ? state.vertices.map(userTurn(state.result.part, th)) : rotatedOutline();
  if (state.mode === "closed" && state.info && inside(drawn, p)) {
    // the grabbed point as it lies on the resting part: the rotation follows it
    const back = designed ? userTurn(state.result.part, -th) : (q) => rotate(q, -state.rotation, pivot());
    pushUndo();
    drag = { kind: "rotate", start: back(p), base: state.rotation, moved: false };
  } else {
    const m = $("canvas").getScreenCTM();
    drag = { kind: "pan", cx: evt.clientX, cy: evt.clientY, view: { ...state.view }, scale: m ? m.a : 1, moved: false };
  }
  $("canvas").setPointerCapture(evt.pointerId);
}
function onPointerMove(evt) {
  const p = toWorld(evt);
  $("cursor").textContent = `(${fmt(p[0], 4)}, ${fmt(p[1], 4)}) ${state.units}`;
  if (state.hoverModule && !drag) moduleHover(p);
  if (!drag) return;
  if (drag.kind === "pan") {
    const dx = evt.clientX - drag.cx, dy = evt.clientY - drag.cy;
    if (!drag.moved && Math.hypot(dx, dy) < 4) return;
    drag.moved = true;
    setView({ ...drag.view, x: drag.view.x - dx / drag.scale, y: drag.view.y - dy / drag.scale });
    return;
  }
  drag.moved = true;
  if (drag.kind === "vertex") {
    if (p[1] < 0) p[1] = 0;
    state.vertices[drag.k] = [round(p[0], 3), round(p[1], 3)];
    invalidateDesign(); state.info = null;
    if (state.mode === "closed") { clearErrors(); checkOutline(); }
    drawPart();
  } else if (drag.kind === "com") {
    if (!inside(state.vertices, p)) { drag.stopped = true; showError("com", COM_STOPPED); return; }
    drag.stopped = false;
    clearMsg("com");
    state.com = [round(p[0], 3), round(p[1], 3)];
    invalidateDesign(); drawPart(); comReadout();
  } else if (drag.kind === "rotate") {
    leaveDesign();  // dragging the part goes back to editing
    clearMsg("rotation_deg", "design"); hideOffer();
    delete $("canvas").dataset.snappedFrom;
    const [deg, snapped] = rotationFromDrag(drag.start, p, evt.shiftKey);
    state.rotation = deg; state.snapped = snapped;
    if (deg) state.mapDir = deg < 0 ? "cw" : "ccw";
    invalidateDesign(); drawPart();
  }
}
function rotationFromDrag(start, p, whole) {
  // → [degrees, "ccw" | "cw" | null]: within 1.5° of the angle at which the neighbouring
  // edge lands, the part snaps onto that pose (sent as target_edge, never as a rounded angle)
  const info = state.info; if (!info) return [0, null];
  const ang = (c) => Math.atan2(p[1] - c[1], p[0] - c[0]) - Math.atan2(start[1] - c[1], start[0] - c[0]);
  const norm = (a) => Math.atan2(Math.sin(a), Math.cos(a)) * 180 / Math.PI;
  let deg = norm(ang([0, 0]));
  if (deg < 0) deg = norm(ang([info.support_length, 0]));
  if (deg >= info.ccw_limit_deg - 1.5) return [info.ccw_limit_deg, "ccw"];
  if (deg <= -info.cw_limit_deg + 1.5) return [-info.cw_limit_deg, "cw"];
  if (whole) deg = Math.round(deg);
  return [deg, null];
}
async function onPointerUp(evt) {
  if (!drag) return;
  const d = drag; drag = null;
  try { $("canvas").releasePointerCapture(evt.pointerId); } catch (_) { /* already released */ }
  if (d.kind === "pan") { if (d.moved) suppressClick = true; return; }
  if (!d.moved) { state.undo.pop(); return; }
  if (d.kind === "rotate") { snapToRange(evt.shiftKey); drawPart(); }
  if (state.mode === "closed" && (d.kind === "vertex" || d.kind === "com")) {
    // the stable poses depend on the outline and the centre of mass: ask again
    await placePart(state.labelOffset, { keepRotation: true, comMessage: d.stopped ? COM_STOPPED : null });
  }
  updatePermalink();
}
function comReadout() {
  const v = state.vertices;
  if (state.com) $("com-readout").textContent = `(${fmt(state.com[0], 4)}, ${fmt(state.com[1], 4)}) ${state.units}`;
  else if (state.mode === "closed" && isConvex(v)) { const c = centroid(v); $("com-readout").textContent = `centroid (${fmt(c[0], 4)}, ${fmt(c[1], 4)})`; }
  else $("com-readout").textContent = "centroid";
}

// ---------- numeric entry ----------
function parsePoints(text) {
  const pts = [];
  const lines = text.split(/\n/);
  for (let k = 0; k < lines.length; k++) {
    const line = lines[k].trim();
    if (!line || line.startsWith("#")) continue;
    const parts = line.split(/[\s,;]+/).filter(Boolean);
    const nums = parts.map(Number);
    if (parts.length !== 2 || !nums.every(Number.isFinite)) {
      throw { field: "vertices.text", message: `vertices: line ${k + 1}: expected two numbers "x, z", got "${line}"; correct that line (nothing was changed)` };
    }
    pts.push(nums);
  }
  if (pts.length < 3) throw { field: "vertices.text", message: `vertices: expected at least 3 corners, one "x, z" per line, got ${pts.length}; add corners (nothing was changed)` };
  return pts;
}
async function applyVertices() {
  clearErrors();
  let pts;
  try { pts = parsePoints($("vertex-text").value); } catch (e) { showError(e.field, e.message); return; }
  const hadCom = !!state.com;
  if (await loadDoc({ vertices: pts, initial_edge: null, rotation_deg: 0, units: state.units }, { keepSettings: true, source: "vertices" })) {
    note("vertices", `outline set from ${pts.length} corners${hadCom ? "; the centre of mass is the centroid again (set it below)" : ""}`);
  }
}
async function applyCom() {
  clearErrors();
  if (state.mode !== "closed" || !state.info) { showError("com", "com: close and place the outline first, then set its centre of mass"); return; }
  let x, z;
  try {
    x = numberField("com-x", "com", "com (x)", "a number");
    z = numberField("com-z", "com", "com (z)", "a number");
  } catch (e) { showError(e.field, e.message); return; }
  if (!inside(state.vertices, [x, z])) {
    showError("com", `com: expected a point inside the part (as drawn, resting on e${state.info.edge}), got (${fmt(x, 4)}, ${fmt(z, 4)}); enter a point inside (nothing was changed)`);
    return;
  }
  pushUndo();
  state.com = [x, z];
  const rotation = state.rotation;
  state.rotation = 0; state.snapped = null;
  if (await placePart(state.labelOffset)) note("com", `centre of mass set to (${fmt(x, 4)}, ${fmt(z, 4)})${rotation ? "; the rotation was reset, drag the part again" : ""}`);
  comReadout();
}
function fillNumeric() {
  const v = state.mode === "closed" ? docVertices() : state.vertices;
  $("vertex-text").value = v.map((p) => `${fmt(p[0], 6)}, ${fmt(p[1], 6)}`).join("\n");
  const c = state.com || (v.length >= 3 ? centroid(state.vertices) : null);
  if (c) { $("com-x").value = fmt(c[0], 6); $("com-z").value = fmt(c[1], 6); }
}

// ---------- designing ----------
function optionsDoc() {
  const out = {};
  for (const [id, key, what, expected] of [["min-height", "min_module_height", "min module height", "a length ≥ 0"], ["min-gap", "min_gap", "min gap", "a length ≥ 0"], ["tip-margin", "tip_margin", "tip margin", "a length ≥ 0"], ["max-modules", "max_modules", "max modules / jaw", "a whole number ≥ 1"]]) {
    if ($(id).value.trim() === "") continue;
    out[key] = numberField(id, `options.${key}`, `options.${key} (${what})`, expected);
  }
  return out;
}
function topValue() {
  const raw = $("top").value.trim(), v = Number(raw || 5);
  if (!Number.isInteger(v) || v < 1 || v > 20) throw { field: "top", message: `designs to keep: expected a whole number from 1 to 20, got "${raw}"; enter how many ranked designs to show` };
  return v;
}
function designRequest() { return { instance: instanceDoc(), top: topValue(), closure: $("closure").value, options: optionsDoc() }; }
function readyToDesign() {
  if (state.mode !== "closed") { showError("vertices", "vertices: the outline is open; close it (Close, or click its first vertex) first"); return false; }
  if (!state.info) {
    clearMsg("vertices", "com");
    if (checkOutline() && checkCom()) {
      if (state.placeError) showApiError(state.placeError, "vertices");
      else showError("vertices", "vertices: the part is still being placed; try again");
    }
    return false;
  }
  return true;
}
async function design({ select = 0, force = false } = {}) {
  // a part still loading or being placed: design what it becomes, not what it was
  while (state.loading || state.placing) await (state.loading || state.placing);
  clearErrors();
  if (!readyToDesign()) return;
  if (state.rotation === 0) { showError("rotation_deg", "rotation_deg: expected a desired pose, got a rotation of 0°; drag the part to the pose it should be turned to first"); return; }
  // outside every range of a known rotation map: say so and offer the nearest θ_d
  const off = force ? null : offRange();
  if (off) { showOffer(off); return; }
  let req;
  try { req = designRequest(); } catch (e) { showError(e.field, e.message); return; }
  // a rotation map still computing holds the solver processes: the design goes first (the
  // map is asked for again when the part is drawn next)
  if (rmap.controller) { cancelMaps(); rmap.sig = ""; }
  $("busy").hidden = false; $("design").disabled = true;
  try {
    const res = await api("/api/design", req);
    state.result = res; state.frame = -1;
    state.shown = groupDesigns();
    state.designIndex = Math.max(0, state.shown.indexOf(select > 0 ? select - 1 : 0));
    showResult(); fitPart();
    updatePermalink();
  } catch (e) {
    showApiError(e, "design");
  } finally {
    $("busy").hidden = true; $("design").disabled = false;
  }
}
function certifiedText(d) {
  if (d.certified) return "the instance's whole friction ranges";
  if (d.table_range) return `table friction μ_s ${fmt(d.table_range[0], 3)} – ${fmt(d.table_range[1], 3)} only (see the notes)`;
  return `no table friction in the instance's range: it needs μ_s ≥ ${fmt(d.table_friction_needed, 3)}`;
}

// near-duplicate designs: the same tips (edges and heights), profiles differing by at most
// one short module (or not at all); each is merged into the better-ranked one
function sameModule(a, b, tol) {
  return a.kind === b.kind && (a.edge ?? null) === (b.edge ?? null) && Math.abs(a.z_lo - b.z_lo) <= tol && Math.abs(a.z_hi - b.z_hi) <= tol;
}
function jawDiff(A, B, tol, short) {
  // the number of modules to drop (short ones only) to make the two lists match; Infinity if no
  const [big, small] = A.length >= B.length ? [A, B] : [B, A];
  if (big.length - small.length > 1) return Infinity;
  if (big.length === small.length) return big.every((m, k) => sameModule(m, small[k], tol)) ? 0 : Infinity;
  for (let k = 0; k < big.length; k++) {
    if (big[k].z_hi - big[k].z_lo > short) continue;
    const rest = big.filter((_, j) => j !== k);
    if (rest.every((m, j) => sameModule(m, small[j], tol))) return 1;
  }
  return Infinity;
}
function nearDuplicate(a, b, scale) {
  const tol = 0.01 * scale, short = 0.1 * scale;
  if (a.tips.pushing_edge !== b.tips.pushing_edge || a.tips.toppling_edge !== b.tips.toppling_edge) return false;
  if (Math.abs(a.tips.z_pushing - b.tips.z_pushing) > tol || Math.abs(a.tips.z_toppling - b.tips.z_toppling) > tol) return false;
  return jawDiff(a.left_jaw, b.left_jaw, tol, short) + jawDiff(a.right_jaw, b.right_jaw, tol, short) <= 1;
}
function nearDuplicates(designs, scale) {
  // → [{keep: index, merged: [indices]}], best first
  const groups = [];
  designs.forEach((d, i) => {
    const g = groups.find((x) => nearDuplicate(designs[x.keep], d, scale));
    if (g) g.merged.push(i); else groups.push({ keep: i, merged: [] });
  });
  return groups;
}
function groupDesigns() {
  const r = state.result, designs = r.result.designs || [];
  state.groups = nearDuplicates(designs, r.part.scale);
  if ($("show-all").checked) return designs.map((_, i) => i);
  return state.groups.map((g) => g.keep);
}
function diagnosisView(r) {
  const s = r.summary || {};
  const headline = s.headline || `No design: ${String(r.result.diagnosis || "").slice(0, 300)}`;
  $("diag-headline").textContent = headline;
  const pairs = r.result.pairs_without_design || [];
  $("diag-count").textContent = `Why each tip pair fails (${pairs.length} pair${pairs.length === 1 ? "" : "s"})`;
  const list = clear("diag-list");
  const cut = (t, n) => (t.length > n ? t.slice(0, n - 1) + "…" : t);
  if (r.result.diagnosis) { const li = document.createElement("li"); li.textContent = cut(r.result.diagnosis, 600); list.appendChild(li); }
  for (const p of (s.phases || [])) { const li = document.createElement("li"); li.textContent = `${p.phase}: ${p.pairs} pair${p.pairs === 1 ? "" : "s"} — ${p.words}`; list.appendChild(li); }
  for (const p of pairs.slice(0, 30)) { const li = document.createElement("li"); li.textContent = cut(`e${p.pushing_edge}/e${p.toppling_edge}: ${p.reason}`, 400); li.dataset.role = "pair-reason"; list.appendChild(li); }
  if (pairs.length > 30) { const li = document.createElement("li"); li.textContent = `… and ${pairs.length - 30} more (all of them are in the design JSON)`; list.appendChild(li); }
  $("diag-details").open = false;
  $("suggest-msg").textContent = ""; clear("suggest-list").hidden = true;
}
// ---------- what would give a design (a part without one) ----------
async function suggestChanges() {
  // the engine asked again with one friction changed at a time (POST /api/suggest); the
  // nearest θ_d with a design is the map's to offer (the ranges on the drag arc)
  let req;
  try { req = designRequest(); } catch (e) { showError(e.field, e.message); return; }
  const btn = $("suggest"), msg = $("suggest-msg"), list = clear("suggest-list");
  list.hidden = true; btn.disabled = true;
  msg.textContent = "asking the engine with more table friction and with other jaw friction…";
  try {
    const data = await api("/api/suggest", { instance: req.instance, closure: req.closure, options: req.options });
    if (data.found) { msg.textContent = "this part has a design as it is now: press Design jaws"; return; }
    const closest = data.closest ? `The closest tip pair, e${data.closest.pushing_edge}/e${data.closest.toppling_edge}, got as far as the ${data.closest.phase} phase: ${data.closest.words}. ` : "";
    if (data.inside_thales) { msg.textContent = "The apex of this triangle lies inside the Thales circle over its base: no rotation and no friction lets jaws topple it."; return; }
    if (!data.suggestions.length) { msg.textContent = `${closest}No change of the friction alone gives a design; another θ_d may (the green ranges on the drag arc), or another pose.`; return; }
    msg.textContent = `${closest}With one change, the engine finds a design:`;
    for (const sgn of data.suggestions) {
      const li = document.createElement("li"); li.dataset.role = "suggestion"; li.dataset.what = sgn.what;
      const text = document.createElement("span"); text.textContent = sgn.words + " ";
      const use = document.createElement("button"); use.type = "button"; use.textContent = "Use this friction";
      use.title = "set the friction fields to it and design";
      use.addEventListener("click", () => useFriction(sgn.friction_deg));
      li.append(text, use); list.appendChild(li);
    }
    list.hidden = false;
  } catch (e) {
    msg.textContent = "";
    showApiError(e, "design");
  } finally {
    btn.disabled = false;
  }
}
function useFriction(deg) {
  // the suggested friction, in the units the page shows, then a design at the same θ_d
  const inDeg = unitsDeg(), show = (d) => fmt(inDeg ? d : Math.tan((d * Math.PI) / 180), 6);
  $("mu-s-min").value = show(deg.table_min); $("mu-s").value = show(deg.table_max);
  $("mu-t-min").value = show(deg.jaw_min); $("mu-t-max").value = show(deg.jaw_max);
  state.converted = null;
  design({ force: true });  // the engine has just found a design at this θ_d with it
}
function showResult() {
  const r = state.result;
  const n = state.shown.length;
  $("canvas").dataset.view = n ? "design" : "diagnosis";
  $("results").hidden = n === 0; $("diagnosis").hidden = n !== 0;
  $("dl-design").disabled = false;
  for (const id of ["dl-dxf", "dl-stl", "dl-png"]) $(id).disabled = n === 0;
  $("play").disabled = n === 0; $("theta-slider").disabled = n === 0;
  if (n === 0) { diagnosisView(r); drawPart(); return; }
  const idx = state.shown[state.designIndex];
  const d = r.result.designs[idx], sc = r.scenes[idx];
  const all = r.result.designs.length;
  const certified = r.result.designs.filter((x) => x.certified).length;
  const least = r.result.least_table_friction;
  const merged = all - n;
  const group = (state.groups || []).find((g) => g.keep === idx);
  $("design-index").textContent = `design ${state.designIndex + 1} of ${n}` + (n !== all || idx !== state.designIndex ? ` (rank ${idx + 1})` : "") +
    (certified === all ? "" : certified > 0 ? ` (${certified} certified for the whole friction ranges)` :
      (r.result.designs.some((x) => x.table_range)
        ? ` (none certified for the whole friction ranges; certified from table friction μ_s ≥ ${fmt(least, 3)})`
        : ` (none certified in the instance's friction ranges: they need table friction μ_s ≥ ${fmt(least, 3)})`));
  $("merged").textContent = $("show-all").checked
    ? (state.groups.length < all ? `showing all ${all} ranks (${all - state.groups.length} near-duplicates)` : "")
    : merged ? `${merged} near-duplicate${merged === 1 ? "" : "s"} merged (same tips, profiles differing by one short module)${group && group.merged.length ? `; this one stands for rank${group.merged.length === 1 ? "" : "s"} ${group.merged.map((i) => i + 1).join(", ")}` : ""}` : "";
  $("prev").disabled = state.designIndex === 0; $("next").disabled = state.designIndex === n - 1;
  const jaw = (side, mods) => mods.map((m, k) => `${side}${k + 1} ${m.kind === "tip" ? "tip" : `e${m.edge}`} ${fmt(m.z_lo, 4)}–${fmt(m.z_hi, 4)}`).join(", ");
  const rows = [
    ["contact length", `${fmt(d.objective, 5)} ${state.units}`],
    ["closure margin", `${fmt(d.closure.margin, 3)} (${d.closure.method})`],
    ["tips", `A′ on e${d.tips.pushing_edge} at z = ${fmt(d.tips.z_pushing, 4)}; A on e${d.tips.toppling_edge} at z = ${fmt(d.tips.z_toppling, 4)}`],
    ["A tolerance", `± ${fmt(sc.tolerance, 3)} (feasible ${fmt(d.tips.z_toppling_tolerance[0], 4)} – ${fmt(d.tips.z_toppling_tolerance[1], 4)})`],
    ["toppling module", d.tips.toppling_module],
    ["left jaw", jaw("L", d.left_jaw)],
    ["right jaw", jaw("R", d.right_jaw)],
    ["θ_f / θ_d", `${fmt(d.theta_f_deg, 4)}° / ${fmt(r.result.theta_d_deg, 4)}°`],
    ["certified for", certifiedText(d)],
    ["margins", `the rear support can keep up to ${fmt(100 * d.push_rear_share, 3)} % of the weight in the push; modules ${fmt(r.result.module_clearance, 3)} clear of the part`],
    ...(d.notes || []).map((x) => ["note", x]),
  ];
  const body = $("design-table").tBodies[0];
  while (body.firstChild) body.removeChild(body.firstChild);
  for (const [k, v] of rows) { const tr = body.insertRow(); tr.insertCell().textContent = k; tr.insertCell().textContent = v; }
  const slider = $("theta-slider");
  slider.max = String(sc.frames.length - 1); slider.value = slider.max;
  state.frame = -1;
  drawPart();
}

// ---------- animation ----------
const ICONS = { play: "M4 2 L14 8 L4 14 Z", pause: "M3 2 H7 V14 H3 Z M9 2 H13 V14 H9 Z" };
function setPlayButton(playing) {
  $("play-icon").setAttribute("d", playing ? ICONS.pause : ICONS.play);
  $("play-label").textContent = playing ? "Pause" : "Play";
}
function stopPlay() { state.playing = false; setPlayButton(false); }
function play() {
  if (!state.result || !state.result.scenes.length) return;
  if (state.playing) { stopPlay(); return; }
  state.playing = true; setPlayButton(true);
  const frames = currentScene().frames;
  if (state.frame < 0 || state.frame >= frames.length - 1) state.frame = 0;
  let last = performance.now();
  const tick = (t) => {
    if (!state.playing || !state.result) return;
    if (t - last > 30) {
      last = t;
      state.frame = Math.min(frames.length - 1, state.frame + 1);
      $("theta-slider").value = String(state.frame);
      drawDesign();
      if (state.frame >= frames.length - 1) { stopPlay(); return; }
    }
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}

// ---------- permalink ----------
// #i=<instance>&s=<settings>, each base64url JSON; the settings are the page's options as
// typed, the friction units and the design shown (its rank; the page designs again)
function b64encode(text) { return btoa(String.fromCharCode(...new TextEncoder().encode(text))).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, ""); }
function b64decode(s) {
  const bin = atob(s.replace(/-/g, "+").replace(/_/g, "/"));
  return new TextDecoder("utf-8", { fatal: true }).decode(Uint8Array.from(bin, (c) => c.charCodeAt(0)));
}
const SETTINGS = ["top", "closure", "min-height", "min-gap", "max-modules", "tip-margin"];
function settingsDoc() {
  const s = { units: unitsDeg() ? "deg" : "coef" };
  for (const id of SETTINGS) s[id] = $(id).value;
  if (state.result && state.shown.length) s.design = state.shown[state.designIndex] + 1;
  if ($("show-all").checked) s.all = true;
  return s;
}
function updatePermalink() {
  if (state.mode !== "closed") return;
  let doc; try { doc = instanceDoc(); } catch (_) { return; }
  const hash = "#i=" + b64encode(JSON.stringify(doc)) + "&s=" + b64encode(JSON.stringify(settingsDoc()));
  $("permalink").href = hash;
  history.replaceState(null, "", hash);
}
function applySettings(s) {
  if (!s || typeof s !== "object") return;
  for (const id of SETTINGS) if (typeof s[id] === "string" || typeof s[id] === "number") $(id).value = String(s[id]);
  $("show-all").checked = !!s.all;
  const defaults = { top: "5", closure: "lp", "min-height": "", "min-gap": "0", "max-modules": "6", "tip-margin": "" };
  if (SETTINGS.some((id) => $(id).value !== defaults[id])) $("options-fold").open = true;
}
function readHash(hash) {
  // → {doc, settings}; throws {field: "permalink", message} on a link that cannot be read
  const m = hash.match(/^#i=([^&]*)(?:&s=([^&]*))?$/);
  if (!m) throw { field: "permalink", message: `permalink: expected "#i=" and the instance (base64url JSON), then optionally "&s=" and the settings, got "${hash.slice(0, 60)}"; copy the whole link again` };
  const part = (text, what) => {
    try { return JSON.parse(b64decode(text)); } catch (e) {
      throw { field: "permalink", message: `permalink: the ${what} in the link is not base64url-encoded JSON (${e.message || e}); the link may be cut short: copy the whole link again` };
    }
  };
  return { doc: part(m[1], "instance"), settings: m[2] ? part(m[2], "settings") : null };
}

// ---------- loading an instance document (example, permalink, file, numbers) ----------
function structureProblem(doc) {
  if (!doc || typeof doc !== "object" || Array.isArray(doc)) return `expected a jawopt-instance document (a JSON object with "vertices"), got ${Array.isArray(doc) ? "a list" : typeof doc}`;
  const v = doc.vertices;
  if (!Array.isArray(v)) return `expected "vertices": a list of [x, z] corners, got ${v === undefined ? "no vertices" : JSON.stringify(v).slice(0, 40)}`;
  if (v.length < 3) return `expected at least 3 vertices, got ${v.length}`;
  const bad = v.findIndex((p) => !Array.isArray(p) || p.length !== 2 || !p.every((c) => typeof c === "number" && Number.isFinite(c)));
  if (bad >= 0) return `expected vertex ${bad} to be a pair of numbers [x, z], got ${JSON.stringify(v[bad]).slice(0, 40)}`;
  return null;
}
async function loadDoc(doc, options = {}) {
  // the load in flight (its pose and rotation come after the placement), so that Design
  // jaws pressed meanwhile waits for it instead of finding the part half loaded
  const p = loadDocNow(doc, options);
  const mine = p.catch(() => {});
  state.loading = mine;
  try { return await p; } finally { if (state.loading === mine) state.loading = null; }
}
async function loadDocNow(doc, { source = "instance", keepSettings = false, settings = null } = {}) {
  // show an instance document: outline, COM, friction, pose and rotation. A document that
  // cannot be loaded changes nothing on the page: the reason is shown next to its field.
  const problem = structureProblem(doc);
  if (problem) { showError(source === "permalink" ? "permalink" : source === "vertices" ? "vertices.text" : "vertices", `${source}: ${problem}; nothing was changed`); return false; }
  let check = null;
  if (!keepSettings) {
    try { check = await api("/api/instance", { instance: doc }); } catch (e) {
      showError(source === "permalink" ? "permalink" : (e.path || e.field || "vertices"), `${source}: ${e.message}; nothing was changed`);
      return false;
    }
  }
  pushUndo();
  invalidateDesign(); clearErrors();
  if (!keepSettings) {
    const f = doc.friction || {};
    const deg = !("table_max" in f || "jaw_min" in f || "jaw_max" in f);
    document.querySelector(`input[name="units"][value="${deg ? "deg" : "coef"}"]`).checked = true;
    state.converted = null;
    const get = (key, dflt) => (deg ? f[key + "_deg"] : f[key]) ?? dflt;
    $("mu-s-min").value = get("table_min", 0);
    $("mu-s").value = get("table_max", deg ? 10 : Math.tan(Math.PI / 18));
    $("mu-t-min").value = get("jaw_min", get("jaw", deg ? 10 : Math.tan(Math.PI / 18)));
    $("mu-t-max").value = get("jaw_max", get("jaw", deg ? 10 : Math.tan(Math.PI / 18)));
    $("epsilon").value = doc.epsilon ?? 0;
    state.units = doc.units || "mm"; state.name = doc.name || "web"; state.description = doc.description || "";
    if (settings) applySettings(settings);
  }
  let v = doc.vertices.map((p) => p.slice());
  const n = v.length;
  let edgeOf = (e) => e;
  if (area(v) < 0) {  // counter-clockwise: the reversed list, its edges renamed
    v = [v[0], ...v.slice(1).reverse()];
    edgeOf = (e) => mod(n - 1 - e, n);
  }
  const clockwise = edgeOf(0) !== 0;
  state.vertices = v; state.labelOffset = 0; state.com = doc.com ? doc.com.slice() : null;
  state.rotation = 0; state.snapped = null; state.hull = null;
  state.mode = "closed"; $("canvas").dataset.mode = "closed";
  $("hint").textContent = "Drag vertices to edit, drag the centre of mass, drag the part to rotate it; drag the background to pan, wheel to zoom.";
  const initial = Number.isInteger(doc.initial_edge) ? edgeOf(doc.initial_edge) : null;
  const ok = await placePart(initial ?? lowestEdge(), { fit: true });
  if (!ok) { comReadout(); return true; }
  const pose = state.info;
  if (check && check.rotation_error) {
    showError(check.rotation_error.path || check.rotation_error.field, `${source}: ${check.rotation_error.message}; drag the part to the desired pose`);
  } else if (Number.isInteger(doc.target_edge)) {
    const dir = doc.target_direction === "cw" ? "cw" : "ccw";
    state.snapped = dir; state.rotation = dir === "ccw" ? pose.ccw_limit_deg : -pose.cw_limit_deg;
  } else if (typeof doc.rotation_deg === "number" && doc.rotation_deg) {
    state.rotation = doc.rotation_deg;
    if (Math.abs(state.rotation - pose.ccw_limit_deg) < 1e-6) state.snapped = "ccw";
    if (Math.abs(state.rotation + pose.cw_limit_deg) < 1e-6) state.snapped = "cw";
  }
  comReadout(); drawPart(); updatePermalink(); fillNumeric();
  if (clockwise) note("vertices", `${source}: the outline is listed clockwise; it is numbered counter-clockwise here (e_k → e_${n - 1}−k)`);
  return true;
}

// ---------- downloads ----------
function download(name, type, text) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name; document.body.appendChild(a); a.click(); a.remove();
}
async function exportFile(fmtName) {
  // the server's exports of the selected design (the same files as `jawopt export`)
  clearErrors();
  let body;
  const rank = state.shown[state.designIndex] + 1;
  try { body = { ...designRequest(), design: rank, format: fmtName }; } catch (e) { showError(e.field, e.message); return; }
  const res = await fetch("/api/export", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  if (!res.ok) {
    const data = await res.json().catch(() => ({}));
    showError("export", (data.error && data.error.message) || `server answered ${res.status}`);
    return;
  }
  const a = document.createElement("a");
  a.href = URL.createObjectURL(await res.blob());
  a.download = `jawopt-design-${rank}.${fmtName}`;
  document.body.appendChild(a); a.click(); a.remove();
}
function svgText() {
  const svg = $("canvas").cloneNode(true);
  svg.setAttribute("xmlns", SVGNS);
  return new XMLSerializer().serializeToString(svg);
}

// ---------- friction units ----------
function convertFriction(toDeg) {
  // switching between cone half-angles and coefficients converts the values (μ = tan α);
  // switching back without editing restores exactly what was typed
  const old = state.converted;
  const typed = {};
  for (const [id] of FRICTION) typed[id] = $(id).value;
  const shown = [];
  for (const [id, , what] of FRICTION) {
    const raw = $(id).value.trim(), v = Number(raw);
    if (old && old.toDeg !== toDeg && old.result[id] === raw) { $(id).value = old.typed[id]; continue; }
    if (raw === "" || !Number.isFinite(v)) continue;  // left as typed; reported on Design
    const out = toDeg ? (Math.atan(v) * 180) / Math.PI : Math.tan((v * Math.PI) / 180);
    $(id).value = fmt(out, 6);
    shown.push(`${what} ${raw}${toDeg ? "" : "°"} → ${fmt(out, 6)}${toDeg ? "°" : ""}`);
  }
  const result = {}; for (const [id] of FRICTION) result[id] = $(id).value;
  state.converted = { toDeg, typed, result };
  note("friction", toDeg ? `converted to cone half-angles (α = atan μ)${shown.length ? ": " + shown.join(", ") : ""}` : `converted to coefficients (μ = tan α)${shown.length ? ": " + shown.join(", ") : ""}`);
}

// ---------- files ----------
// each file opened or dropped gets a number: a file still loading when the next one comes
// (its text or its part still on the way) does not write over what the next one says
let fileSeq = 0;
async function loadFile(file) {
  const mine = ++fileSeq;
  clearErrors();
  if (!file) return;
  if (file.size > 64 * 1024) { showError("file", `${file.name}: expected an instance file of at most 64 KiB, got ${Math.round(file.size / 1024)} KiB; choose a jawopt instance (.json)`); return; }
  const text = await file.text();
  if (mine !== fileSeq) return;
  let doc;
  try { doc = JSON.parse(text); } catch (e) { showError("file", `${file.name}: expected a JSON instance document, got text that is not JSON (${e.message}); choose a jawopt instance (.json)`); return; }
  if (await loadDoc(doc, { source: file.name }) && mine === fileSeq) note("file", `loaded ${file.name}`);
}

// ---------- wiring ----------
function wire() {
  const svg = $("canvas");
  svg.addEventListener("click", onCanvasClick);
  svg.addEventListener("pointerdown", onPointerDown);
  svg.addEventListener("pointermove", onPointerMove);
  svg.addEventListener("pointerup", onPointerUp);
  svg.addEventListener("pointerleave", () => { $("cursor").textContent = "–"; });
  svg.addEventListener("wheel", (e) => {
    e.preventDefault();
    const pt = svg.createSVGPoint(); pt.x = e.clientX; pt.y = e.clientY;
    const c = pt.matrixTransform(svg.getScreenCTM().inverse());
    zoomBy(e.deltaY > 0 ? 1.2 : 1 / 1.2, [c.x, c.y]);
  }, { passive: false });
  $("zoom-in").addEventListener("click", () => zoomBy(1 / 1.25));
  $("zoom-out").addEventListener("click", () => zoomBy(1.25));
  $("zoom-fit").addEventListener("click", fitPart);
  window.addEventListener("resize", () => redraw());
  document.addEventListener("keydown", (e) => {
    if (e.target && ["INPUT", "TEXTAREA", "SELECT"].includes(e.target.tagName)) return;
    if (e.key === "Escape") { if (drag) return; leaveDesign(); }
    else if ((e.ctrlKey || e.metaKey) && e.key === "z") { e.preventDefault(); undo(); }
  });
  $("close").addEventListener("click", () => { if (state.mode === "draw") closeOutline(); });
  $("undo").addEventListener("click", undo);
  $("clear").addEventListener("click", () => {
    pushUndo();
    Object.assign(state, { mode: "draw", vertices: [], labelOffset: 0, com: null, poses: [], poseIndex: 0, rotation: 0, snapped: null, info: null, hull: null, anim: null });
    $("canvas").dataset.mode = "draw"; $("use-hull").hidden = true;
    $("hint").textContent = "Click above the table to place vertices; click the first vertex (or Close) to close the outline.";
    invalidateDesign(); clearErrors(); poseReadout(); comReadout();
    $("hover").textContent = ""; $("cursor").textContent = "–";
    setView(DEFAULT_VIEW); history.replaceState(null, "", "#"); $("permalink").href = "#";
  });
  $("use-hull").addEventListener("click", async () => {
    if (!state.hull) return;
    pushUndo(); state.vertices = state.hull; state.labelOffset = 0; state.hull = null; $("use-hull").hidden = true;
    if (state.mode === "closed") await placePart(lowestEdge(), { fit: true }); else drawPart();
  });
  $("reset-com").addEventListener("click", async () => {
    if (!state.com) return;
    pushUndo(); state.com = null; invalidateDesign(); comReadout();
    if (state.mode === "closed") await placePart(state.labelOffset, { keepRotation: true }); else drawPart();
    comReadout(); updatePermalink();
  });
  $("next-pose").addEventListener("click", () => {
    clearMsg("rotation_deg", "design");
    if (state.mode !== "closed") { showError("vertices", "Next stable pose: the outline is open; close it first (Close, or click its first vertex)"); return; }
    if (!state.info) { clearMsg("vertices", "com"); checkOutline() && checkCom(); return; }
    pushUndo();
    setPose((state.poseIndex + 1) % state.poses.length, true);
  });
  $("design").addEventListener("click", () => design());
  $("offer-go").addEventListener("click", goToOffer);
  $("offer-anyway").addEventListener("click", () => { hideOffer(); design({ force: true }); });
  $("edit-part").addEventListener("click", leaveDesign);
  $("edit-part-2").addEventListener("click", leaveDesign);
  $("suggest").addEventListener("click", suggestChanges);
  $("prev").addEventListener("click", () => { if (state.designIndex > 0) { state.designIndex--; showResult(); updatePermalink(); } });
  $("next").addEventListener("click", () => { if (state.result && state.designIndex < state.shown.length - 1) { state.designIndex++; showResult(); updatePermalink(); } });
  $("show-all").addEventListener("change", () => {
    if (!state.result) return;
    const idx = state.shown[state.designIndex];
    state.shown = groupDesigns();
    state.designIndex = Math.max(0, state.shown.indexOf(idx));
    showResult(); updatePermalink();
  });
  $("play").addEventListener("click", play);
  $("theta-slider").addEventListener("input", (e) => { stopPlay(); state.frame = Number(e.target.value); drawDesign(); });
  for (const id of ["mu-s-min", "mu-s", "mu-t-min", "mu-t-max", "epsilon"]) $(id).addEventListener("change", () => { state.converted = null; invalidateDesign(); clearMsg("friction"); try { frictionDoc(); } catch (e) { showError(e.field, e.message); } drawPart(); updatePermalink(); });
  for (const r of document.querySelectorAll('input[name="units"]')) r.addEventListener("change", () => { invalidateDesign(); convertFriction(unitsDeg()); drawPart(); updatePermalink(); });
  // the design shown and its downloads are those of the options it was designed with
  for (const id of SETTINGS) $(id).addEventListener("change", () => { invalidateDesign(); clearMsg("options"); drawPart(); updatePermalink(); });
  $("dl-instance").addEventListener("click", () => { try { download("instance.json", "application/json", JSON.stringify(instanceDoc(), null, 2)); } catch (e) { showError(e.field, e.message); } });
  $("dl-design").addEventListener("click", () => { if (state.result) download("design.json", "application/json", JSON.stringify(state.result.result, null, 2)); });
  $("dl-svg").addEventListener("click", () => {
    // with a design: the dimensioned drawing from the server; otherwise this page's picture
    if (state.result && state.result.scenes.length) exportFile("svg");
    else download("jawopt.svg", "image/svg+xml", svgText());
  });
  for (const id of ["dl-dxf", "dl-stl", "dl-png"]) $(id).addEventListener("click", () => exportFile($(id).dataset.format));
  $("examples").addEventListener("change", () => {
    const o = $("examples").selectedOptions[0];
    $("example-desc").textContent = o && o.value ? o.title : "";
  });
  $("load-example").addEventListener("click", async () => {
    const name = $("examples").value;
    if (!name) { showError("file", "example: choose one from the list first"); return; }
    clearErrors();
    try { await loadDoc(await api(`/api/examples/${encodeURIComponent(name)}`), { source: name }); } catch (e) { showApiError(e, "file"); }
  });
  $("file").addEventListener("change", async (e) => { await loadFile(e.target.files[0]); e.target.value = ""; });
  document.addEventListener("dragover", (e) => { e.preventDefault(); document.body.classList.add("dropping"); });
  document.addEventListener("dragleave", (e) => { if (!e.relatedTarget) document.body.classList.remove("dropping"); });
  document.addEventListener("drop", async (e) => {
    e.preventDefault(); document.body.classList.remove("dropping");
    const file = e.dataTransfer && e.dataTransfer.files && e.dataTransfer.files[0];
    if (file) await loadFile(file); else showError("file", "drop: expected a file (a jawopt instance .json), got none");
  });
  $("numeric-toggle").addEventListener("click", () => { const p = $("numeric"); p.hidden = !p.hidden; if (!p.hidden) fillNumeric(); });
  $("apply-vertices").addEventListener("click", applyVertices);
  $("apply-com").addEventListener("click", applyCom);
}

// for tests and tools: the client (screen) position of a world point; the duplicate rule
window.jawoptWorldToClient = (x, z) => {
  const pt = $("canvas").createSVGPoint(); pt.x = x; pt.y = z;
  const c = pt.matrixTransform($("world").getScreenCTM());
  return [c.x, c.y];
};
window.jawoptNearDuplicates = nearDuplicates;

async function start() {
  wire(); setView(DEFAULT_VIEW); poseReadout(); setPlayButton(false);
  try {
    const list = await api("/api/examples");
    for (const ex of list) {
      const o = document.createElement("option");
      o.value = ex.name;
      const d = ex.description || "";
      o.textContent = `${ex.name} (n = ${ex.n})${d ? " — " + (d.length > 60 ? d.slice(0, 59) + "…" : d) : ""}`;
      o.title = d;
      $("examples").appendChild(o);
    }
  } catch (e) { showApiError(e, "file"); }
  const hash = location.hash;
  if (hash.startsWith("#i=")) {
    let link = null;
    try { link = readHash(hash); } catch (e) { showError(e.field, e.message + " — the page starts empty."); }
    if (link && await loadDoc(link.doc, { source: "permalink", settings: link.settings })) {
      note("permalink", "state restored from the link");
      if (link.settings && Number.isInteger(link.settings.design) && link.settings.design > 0 && state.rotation !== 0) {
        await design({ select: link.settings.design });
      }
    }
  } else if (hash && hash !== "#") {
    showError("permalink", `permalink: expected a link ending in "#i=" and the instance, got "${hash.slice(0, 60)}"; the page starts empty`);
  }
  document.body.dataset.ready = "1";
}
start();
