// jawopt web CAD page: draw a part, set COM and friction, pick poses, design jaws, animate.
// Plain JS + SVG, no build step. World units are the instance's (mm); z is up (the SVG
// group #world flips y). Every drawn element carries data-* attributes for the tests.
"use strict";

const SVGNS = "http://www.w3.org/2000/svg";
const $ = (id) => document.getElementById(id);

const state = {
  mode: "draw",          // "draw" (placing vertices) or "closed"
  vertices: [],          // user's outline; after closing: the current pose's placed frame
  com: null,             // null = centroid
  poses: [],             // from /api/part: [{edge, placed, com, ccw_limit_deg, ...}]
  poseIndex: 0,
  rotation: 0,           // desired rotation, degrees, CCW positive
  undo: [],
  result: null,          // last /api/design answer
  designIndex: 0,
  frame: -1,             // animation frame shown (-1: the final grasp)
  playing: false,
  hull: null,
  info: null,            // the current pose's part info
};

// ---------- geometry helpers ----------
function cross(o, a, b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }
function area(p) { let s = 0; for (let i = 0; i < p.length; i++) { const a = p[i], b = p[(i + 1) % p.length]; s += a[0] * b[1] - b[0] * a[1]; } return s / 2; }
function centroid(p) {
  let a = 0, cx = 0, cz = 0;
  for (let i = 0; i < p.length; i++) {
    const u = p[i], v = p[(i + 1) % p.length], w = u[0] * v[1] - v[0] * u[1];
    a += w; cx += (u[0] + v[0]) * w; cz += (u[1] + v[1]) * w;
  }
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
const fmt = (x, d = 3) => Number(x).toPrecision(d).replace(/\.?0+$/, (m) => (m.includes(".") ? "" : m));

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
  const svg = $("canvas");
  const pt = svg.createSVGPoint();
  pt.x = evt.clientX; pt.y = evt.clientY;
  const w = pt.matrixTransform($("world").getScreenCTM().inverse());
  return [w.x, w.y];
}
function unit() { return Math.max(0.5, viewSize() / 200); }
function viewSize() { const vb = $("canvas").viewBox.baseVal; return Math.max(vb.width, vb.height); }
function fitView(points) {
  if (!points.length) return;
  let x0 = Math.min(...points.map((p) => p[0])), x1 = Math.max(...points.map((p) => p[0]));
  let z1 = Math.max(...points.map((p) => p[1]));
  const size = Math.max(x1 - x0, z1, 10);
  const w = size * 2.1, h = size * 1.3, cx = (x0 + x1) / 2;
  $("canvas").setAttribute("viewBox", `${cx - w / 2} ${-(z1 + size * 0.45)} ${w} ${h}`);
}

// ---------- messages ----------
// An error names its field as data (the server's {error: {field, message}}, or a check on
// this page): a dotted field of the instance or request ("friction", "friction.jaw_max_deg",
// "epsilon", "options.tip_margin", "top"). Its message goes to the .msg whose data-field
// lists the field's first name; the inputs it is about are outlined (.invalid).
const FIELD_INPUTS = {
  friction: ["mu-s-min", "mu-s", "mu-t-min", "mu-t-max"],
  "friction.table_min": ["mu-s-min"], "friction.table_min_deg": ["mu-s-min"],
  "friction.table_max": ["mu-s"], "friction.table_max_deg": ["mu-s"],
  "friction.jaw_min": ["mu-t-min"], "friction.jaw_min_deg": ["mu-t-min"],
  "friction.jaw_max": ["mu-t-max"], "friction.jaw_max_deg": ["mu-t-max"],
  "friction.jaw": ["mu-t-min", "mu-t-max"], "friction.jaw_deg": ["mu-t-min", "mu-t-max"],
  epsilon: ["epsilon"], top: ["top"], closure: ["closure"],
  options: ["min-height", "min-gap", "max-modules", "tip-margin"],
  "options.min_module_height": ["min-height"], "options.min_gap": ["min-gap"],
  "options.max_modules": ["max-modules"], "options.tip_margin": ["tip-margin"],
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
  for (const id of inputsFor(field)) $(id).classList.add("invalid");
}
function clearErrors() {
  for (const m of document.querySelectorAll(".msg")) { m.textContent = ""; m.classList.remove("ok"); }
  for (const i of document.querySelectorAll(".invalid")) i.classList.remove("invalid");
}
function note(field, message) {
  const target = msgFor(field) || $("design-msg");
  target.textContent = message; target.classList.add("ok");
}
document.addEventListener("input", (e) => { if (e.target.classList) e.target.classList.remove("invalid"); });

// ---------- the instance the page describes ----------
function frictionDoc() {
  const deg = document.querySelector('input[name="units"]:checked').value === "deg";
  const ids = ["mu-s-min", "mu-s", "mu-t-min", "mu-t-max"];
  const vals = ids.map((id) => $(id).value);
  const bad = [];
  ["table_min", "table_max", "jaw_min", "jaw_max"].forEach((key, k) => {
    const ok = vals[k] !== "" && Number.isFinite(Number(vals[k]));
    $(ids[k]).classList.toggle("invalid", !ok);
    if (!ok) bad.push(`friction.${key}${deg ? "_deg" : ""}`);
  });
  if (bad.length) throw { field: bad[0], message: "friction: every value must be a number" };
  const [s0, s, tmin, tmax] = vals.map(Number);
  return deg ? { table_min_deg: s0, table_max_deg: s, jaw_min_deg: tmin, jaw_max_deg: tmax }
    : { table_min: s0, table_max: s, jaw_min: tmin, jaw_max: tmax };
}
function instanceDoc() {
  const doc = {
    format: "jawopt-instance", version: 2, name: "web", units: "mm",
    vertices: state.vertices.map((p) => [round(p[0]), round(p[1])]),
    initial_edge: 0,  // once placed, the outline is renumbered from its support edge
    rotation_deg: round(state.rotation, 6) || 0,
    epsilon: Number($("epsilon").value || 0),
    friction: frictionDoc(),
  };
  if (state.com) doc.com = [round(state.com[0]), round(state.com[1])];
  return doc;
}
function round(x, d = 6) { return Math.round(x * 10 ** d) / 10 ** d; }

async function api(path, body) {
  const res = await fetch(path, body === undefined ? {} : {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
  });
  const data = await res.json().catch(() => ({ error: { field: "design", message: `server answered ${res.status}` } }));
  if (!res.ok) throw data.error || { field: "design", message: `server answered ${res.status}` };
  return data;
}

// ---------- drawing ----------
function drawGrid() {
  const g = clear("grid-layer");
  el("line", { x1: -1e4, y1: 0, x2: 1e4, y2: 0, stroke: "#4a5563", "stroke-width": unit() * 0.6, "data-role": "table" }, g);
  for (let x = -1000; x <= 1000; x += 10) el("line", { x1: x, y1: 0, x2: x - 3, y2: -3, stroke: "#c0c7cf", "stroke-width": unit() * 0.3 }, g);
}

function drawPart() {
  const g = clear("part-layer"), h = clear("handle-layer"), ghost = clear("ghost-layer");
  clear("thales-layer");
  const u = unit();
  if (state.result && state.result.scenes.length) return drawDesign();
  if (state.result && !state.result.scenes.length) drawThales();
  const v = state.vertices;
  if (state.mode === "draw") {
    if (v.length) el("polyline", { points: ptsAttr(v), fill: "none", stroke: "#1f6feb", "stroke-width": u * 0.6, "data-role": "outline-open" }, g);
  } else {
    const ok = isConvex(v) && !selfIntersects(v);
    if (state.rotation !== 0) {
      el("polygon", { points: ptsAttr(v), fill: "#e9ecef", stroke: "#adb5bd", "stroke-width": u * 0.4, "stroke-dasharray": `${u * 2} ${u}`, "data-role": "ghost" }, ghost);
    }
    const shown = rotatedOutline();
    el("polygon", { points: ptsAttr(shown), fill: ok ? "#dbe9ff" : "#fde2e1", stroke: ok ? "#1f6feb" : "#b42318", "stroke-width": u * 0.6, "data-role": "part", "data-rotation": fmt(state.rotation, 6) }, g);
    const com = rotatePt(state.com || centroid(v));
    const c = el("g", { "data-role": "com", "data-x": com[0], "data-z": com[1] }, h);
    el("circle", { cx: com[0], cy: com[1], r: u * 2.2, fill: "#fff", stroke: "#1d2733", "stroke-width": u * 0.5 }, c);
    el("path", { d: `M${com[0] - u * 2.2},${com[1]} h${u * 4.4} M${com[0]},${com[1] - u * 2.2} v${u * 4.4}`, stroke: "#1d2733", "stroke-width": u * 0.4 }, c);
    c.addEventListener("pointerdown", startComDrag);
  }
  {  // vertex handles on the resting outline (the ghost when the part is turned)
    v.forEach((p, k) => {
      const m = el("circle", { cx: p[0], cy: p[1], r: u * 1.6, fill: k === 0 && state.mode === "draw" ? "#1f6feb" : "#fff", stroke: "#1f6feb", "stroke-width": u * 0.5, "data-role": "vertex", "data-index": k }, h);
      m.addEventListener("pointerdown", (e) => startVertexDrag(e, k));
      m.addEventListener("pointerenter", () => { $("hover").textContent = `vertex ${k}: (${fmt(p[0], 4)}, ${fmt(p[1], 4)})`; });
      m.addEventListener("pointerleave", () => { $("hover").textContent = ""; });
    });
  }
  $("rotation").textContent = `${fmt(state.rotation, 4)}°`;
}

function pivot() {
  // counter-clockwise tipping turns about the support edge's left end, clockwise about its right end
  if (state.rotation >= 0 || !state.info) return [0, 0];
  return state.info.placed[1] ? [supportLength(), 0] : [0, 0];
}
function supportLength() { return state.info ? state.info.support_length : 0; }
function rotatePt(p) { return rotate(p, state.rotation, pivot()); }
function rotatedOutline() { return state.vertices.map(rotatePt); }

function drawThales() {
  const r = state.result, g = clear("thales-layer"), u = unit();
  if (!r.part.thales || !r.part.thales.apex_inside) return;
  const t = r.part.thales, X = canonToUser(r.part);
  const c = [X(t.center[0]), t.center[1]];
  el("circle", { cx: c[0], cy: c[1], r: t.radius, fill: "none", stroke: "#b42318", "stroke-width": u * 0.5, "stroke-dasharray": `${u * 2} ${u * 1.5}`, "data-role": "thales" }, g);
  const label = el("text", { x: c[0] - t.radius, y: -(t.radius + u * 3), "font-size": u * 4, fill: "#b42318", transform: "scale(1,-1)" }, g);
  label.textContent = "Thales circle: apex inside → no design";
}

function canonToUser(part) {
  // the engine's canonical frame flips x for a clockwise rotation: x_user = L − x
  const L = part.vertices[1][0];
  return part.mirrored ? (x) => L - x : (x) => x;
}

function drawDesign() {
  const r = state.result, sc = r.scenes[state.designIndex], part = r.part, u = unit();
  const X = canonToUser(part);
  const frame = state.frame >= 0 ? sc.frames[state.frame] : { theta_deg: part.theta_d_deg, left: sc.left.final, right: sc.right.final, phase: "final grasp" };
  const th = frame.theta_deg;
  const g = clear("part-layer"), jaws = clear("jaw-layer"), ghost = clear("ghost-layer");
  clear("handle-layer");
  const user = (p) => [X(p[0]), p[1]];
  el("polygon", { points: ptsAttr(part.vertices.map(user)), fill: "#e9ecef", stroke: "#adb5bd", "stroke-width": u * 0.4, "stroke-dasharray": `${u * 2} ${u}`, "data-role": "ghost" }, ghost);
  const turned = part.vertices.map((p) => user(rotate(p, th, [0, 0])));
  el("polygon", { points: ptsAttr(turned), fill: "#dbe9ff", stroke: "#1f6feb", "stroke-width": u * 0.6, "data-role": "part", "data-theta": fmt(th, 6) }, g);
  const com = user(rotate(part.com, th, [0, 0]));
  el("circle", { cx: com[0], cy: com[1], r: u * 1.6, fill: "#1d2733" }, g);
  for (const [side, jaw, at] of [["L", sc.left, frame.left], ["R", sc.right, frame.right]]) {
    const grp = el("g", { "data-role": "jaw", "data-side": side }, jaws);
    // the plate's thickness: jawopt.design.scene.PLATE_THICKNESS of the part's size (the
    // scene's wire format does not carry it; tests/design/test_schedule.py pins the two)
    const sign = side === "L" ? -1 : 1, thick = part.scale * 0.12;
    const px = at + jaw.plate;
    const plate = [[px, 0], [px + sign * thick, 0], [px + sign * thick, sc.top], [px, sc.top]].map(user);
    el("polygon", { points: ptsAttr(plate), fill: "#cfd6de", stroke: "#6b7785", "stroke-width": u * 0.4, "data-role": "plate" }, grp);
    jaw.modules.forEach((m, k) => {
      const poly = m.polygon.map((q) => user([q[0] + at, q[1]]));
      const e = el("polygon", { points: ptsAttr(poly), fill: m.kind === "tip" ? "#ffd8a8" : "#8fb8ff", stroke: m.kind === "tip" ? "#d9480f" : "#1c4fa8", "stroke-width": u * 0.4, "data-role": "module", "data-kind": m.kind, "data-side": side, "data-index": k }, grp);
      e.addEventListener("pointerenter", () => {
        $("hover").textContent = `${side} module ${k + 1} (${m.kind}${m.edge !== null ? ` on e_${m.edge}` : ""}): ` + poly.map((q) => `(${fmt(q[0], 4)}, ${fmt(q[1], 4)})`).join(" ");
      });
      e.addEventListener("pointerleave", () => { $("hover").textContent = ""; });
    });
    const tip = user([at + jaw.tip[0], jaw.tip[1]]);
    const dir = (side === "L") !== part.mirrored ? 1 : -1;
    el("path", { d: `M${tip[0] - dir * u * 7},${tip[1]} L${tip[0] - dir * u * 1.5},${tip[1]} M${tip[0] - dir * u * 3.5},${tip[1] + u * 1.5} L${tip[0] - dir * u * 1.5},${tip[1]} L${tip[0] - dir * u * 3.5},${tip[1] - u * 1.5}`, fill: "none", stroke: "#d9480f", "stroke-width": u * 0.7, "data-role": "tip-arrow", "data-side": side }, grp);
  }
  $("rotation").textContent = `${fmt(th, 4)}°`;
  $("phase").textContent = `θ = ${fmt(th, 4)}° — ${frame.phase}`;
}

// ---------- the drawing interaction ----------
function pushUndo() { state.undo.push(JSON.stringify({ v: state.vertices, c: state.com, m: state.mode, r: state.rotation })); if (state.undo.length > 200) state.undo.shift(); }
function invalidateDesign() {
  state.result = null; state.frame = -1; stopPlay();
  $("results").hidden = true; $("diagnosis").hidden = true; $("dl-design").disabled = true;
  for (const id of ["dl-dxf", "dl-stl", "dl-png"]) $(id).disabled = true;
  $("play").disabled = true; $("theta-slider").disabled = true; $("phase").textContent = "";
  clear("jaw-layer");
}

function onCanvasClick(evt) {
  if (state.mode !== "draw" || evt.button !== 0) return;
  const p = toWorld(evt);
  if (p[1] <= 0) { showError("vertices", "vertices: click above the table line (z > 0)"); return; }
  clearErrors();
  const v = state.vertices;
  if (v.length >= 3) {
    const d = Math.hypot(p[0] - v[0][0], p[1] - v[0][1]);
    if (d < unit() * 3) { closeOutline(); return; }
  }
  pushUndo();
  v.push([round(p[0], 3), round(p[1], 3)]);
  invalidateDesign();
  drawPart(); updatePermalink();
  // live feedback while drawing: the open outline must not cross itself
  const n = v.length;
  for (let i = 0; i + 1 < n - 2; i++) {
    if (segmentsCross(v[i], v[i + 1], v[n - 2], v[n - 1])) {
      showError("vertices", "vertices: the last side crosses the outline; Undo it, or close and use the convex hull");
      break;
    }
  }
}

function checkOutline() {
  const v = state.vertices;
  $("use-hull").hidden = true;
  if (v.length < 3) { showError("vertices", `vertices: a part needs at least 3 vertices, got ${v.length}`); return false; }
  if (selfIntersects(v)) { offerHull("vertices: the outline crosses itself; jawopt needs a convex outline."); return false; }
  if (!isConvex(v)) { offerHull("vertices: the outline is not convex; jawopt needs a convex outline."); return false; }
  return true;
}
function offerHull(message) {
  showError("vertices", message + " Use its convex hull, or drag the vertices.");
  state.hull = convexHull(state.vertices);
  $("use-hull").hidden = false;
}

async function closeOutline() {
  if (state.vertices.length < 3) { showError("vertices", `vertices: a part needs at least 3 vertices, got ${state.vertices.length}`); return; }
  pushUndo();
  state.mode = "closed";
  $("canvas").dataset.mode = "closed";
  $("hint").textContent = "Drag vertices to edit, drag the centre of mass, drag the part to rotate it.";
  await placePart(lowestEdge());
}
function lowestEdge() {
  const v = state.vertices; let best = 0, bz = Infinity;
  for (let k = 0; k < v.length; k++) { const z = (v[k][1] + v[(k + 1) % v.length][1]) / 2; if (z < bz) { bz = z; best = k; } }
  return best;
}

async function placePart(edge) {
  // ask the server for the part's stable poses; show the pose on `edge` (or the first stable one)
  clearErrors();
  drawPart();
  if (!checkOutline()) return;
  if (state.com && !inside(state.vertices, state.com)) { showError("com", "com: the centre of mass must lie inside the part"); return; }
  let doc;
  try { doc = instanceDoc(); } catch (e) { showError(e.field, e.message); return; }
  doc.initial_edge = edge; doc.rotation_deg = 1e-6;
  try {
    const info = await api("/api/part", { vertices: doc.vertices, com: doc.com ?? null });
    state.poses = info.poses;
    let k = info.poses.findIndex((p) => p.edge === edge);
    if (k < 0) { k = 0; if (info.poses.length) note("vertices", `edge ${edge} is not a stable pose; showing the part on edge ${info.poses[0].edge}`); }
    const keep = k === info.poses.findIndex((p) => p.edge === edge) ? state.rotation : 0;
    setPose(k, false);
    const pose = state.poses[k];
    if (pose && keep && keep <= pose.ccw_limit_deg && -keep <= pose.cw_limit_deg) {
      state.rotation = keep;  // editing the outline keeps the desired rotation
      drawPart(); updatePermalink();
    }
  } catch (e) {
    showError(e.field || "vertices", e.message);
  }
}

function setPose(k, animate) {
  const pose = state.poses[k];
  if (!pose) return;
  const from = state.vertices.slice();
  state.poseIndex = k;
  state.info = pose;
  const to = pose.placed, com = state.com ? pose.com : null;
  state.rotation = 0;
  invalidateDesign();
  const finish = () => {
    state.vertices = to.map((p) => p.slice());
    state.com = com; state.undo = [];
    $("pose-readout").textContent = `on edge ${pose.edge} (${k + 1} of ${state.poses.length} stable poses)`;
    $("canvas").dataset.poseEdge = String(pose.edge);
    fitView(state.vertices.concat(state.vertices.map((p) => [p[0] - pose.support_length, p[1]]), state.vertices.map((p) => [p[0] + pose.support_length, p[1]])));
    drawGrid(); drawPart(); updatePermalink();
  };
  if (!animate || from.length !== to.length) return finish();
  // animate the settle: blend the outline from its old pose to the new one
  const t0 = performance.now();
  const step = (t) => {
    const a = Math.min(1, (t - t0) / 350);
    state.vertices = from.map((p, i) => [p[0] + (to[i][0] - p[0]) * a, p[1] + (to[i][1] - p[1]) * a]);
    drawPart();
    if (a < 1) requestAnimationFrame(step); else finish();
  };
  requestAnimationFrame(step);
}

let drag = null;
function startVertexDrag(evt, k) {
  evt.stopPropagation();
  if (state.mode === "draw" && k === 0 && state.vertices.length >= 3) { closeOutline(); return; }
  pushUndo();
  drag = { kind: "vertex", k };
  $("canvas").setPointerCapture(evt.pointerId);
}
function startComDrag(evt) {
  evt.stopPropagation();
  if (state.rotation !== 0) return;
  pushUndo();
  drag = { kind: "com" };
  $("canvas").setPointerCapture(evt.pointerId);
}
function onPointerDown(evt) {
  if (state.mode !== "closed" || drag || state.result) return;
  const p = toWorld(evt);
  if (!inside(rotatedOutline(), p)) return;
  drag = { kind: "rotate", start: p, base: state.rotation };
  $("canvas").setPointerCapture(evt.pointerId);
}
function onPointerMove(evt) {
  const p = toWorld(evt);
  $("cursor").textContent = `(${fmt(p[0], 4)}, ${fmt(p[1], 4)})`;
  if (!drag) return;
  if (drag.kind === "vertex") {
    if (p[1] < 0) p[1] = 0;
    state.vertices[drag.k] = [round(p[0], 3), round(p[1], 3)];
    invalidateDesign(); drawPart();
    if (state.mode === "closed") { clearErrors(); checkOutline(); }
  } else if (drag.kind === "com") {
    if (!inside(state.vertices, p)) { showError("com", "com: the centre of mass cannot leave the part"); return; }
    clearErrors();
    state.com = [round(p[0], 3), round(p[1], 3)];
    invalidateDesign(); drawPart(); comReadout();
  } else if (drag.kind === "rotate") {
    state.rotation = rotationFromDrag(drag.start, p, evt.shiftKey);
    invalidateDesign(); drawPart();
  }
}
function rotationFromDrag(start, p, whole) {
  const info = state.info; if (!info) return 0;
  const ang = (c) => Math.atan2(p[1] - c[1], p[0] - c[0]) - Math.atan2(start[1] - c[1], start[0] - c[0]);
  const norm = (a) => Math.atan2(Math.sin(a), Math.cos(a)) * 180 / Math.PI;
  let deg = norm(ang([0, 0]));
  if (deg < 0) deg = norm(ang([info.support_length, 0]));
  deg = Math.max(-info.cw_limit_deg, Math.min(info.ccw_limit_deg, deg));
  if (whole) deg = Math.round(deg);
  // snap onto the next stable pose (the neighbouring edge landing) within 1.5°
  if (Math.abs(deg - info.ccw_limit_deg) < 1.5) deg = info.ccw_limit_deg;
  if (Math.abs(deg + info.cw_limit_deg) < 1.5) deg = -info.cw_limit_deg;
  return deg;
}
async function onPointerUp(evt) {
  if (!drag) return;
  const kind = drag.kind; drag = null;
  try { $("canvas").releasePointerCapture(evt.pointerId); } catch (_) { /* already released */ }
  if (kind === "vertex" && state.mode === "closed") await placePart(state.info ? 0 : lowestEdge());
  updatePermalink();
}
function comReadout() { $("com-readout").textContent = state.com ? `(${fmt(state.com[0], 4)}, ${fmt(state.com[1], 4)})` : "centroid"; }

// ---------- designing ----------
function optionsDoc() {
  const out = {};
  const num = (id) => ($(id).value === "" ? null : Number($(id).value));
  for (const [id, key] of [["min-height", "min_module_height"], ["min-gap", "min_gap"], ["tip-margin", "tip_margin"]]) {
    const v = num(id); if (v !== null) out[key] = v;
  }
  const mm = num("max-modules"); if (mm !== null) out.max_modules = mm;
  return out;
}
async function design() {
  clearErrors();
  if (state.mode !== "closed") { showError("vertices", "vertices: close the outline first"); return; }
  if (state.rotation === 0) { showError("rotation_deg", "rotation_deg: drag the part to the desired pose first (the rotation is 0)"); return; }
  let doc;
  try { doc = instanceDoc(); } catch (e) { showError(e.field, e.message); return; }
  $("busy").hidden = false; $("design").disabled = true;
  try {
    const res = await api("/api/design", { instance: doc, top: Number($("top").value || 5), closure: $("closure").value, options: optionsDoc() });
    state.result = res; state.designIndex = 0; state.frame = -1;
    showResult();
  } catch (e) {
    showError(e.field || "design", e.message);
  } finally {
    $("busy").hidden = true; $("design").disabled = false;
  }
}
function certifiedText(d) {
  if (d.certified) return "the instance's whole friction ranges";
  if (d.table_range) return `table friction μ_s ${fmt(d.table_range[0], 3)} – ${fmt(d.table_range[1], 3)} only (see the notes)`;
  return `no table friction in the instance's range: it needs μ_s ≥ ${fmt(d.table_friction_needed, 3)}`;
}
function showResult() {
  const r = state.result;
  const n = r.scenes.length;
  $("results").hidden = n === 0; $("diagnosis").hidden = n !== 0;
  $("dl-design").disabled = false;
  for (const id of ["dl-dxf", "dl-stl", "dl-png"]) $(id).disabled = n === 0;
  $("play").disabled = n === 0; $("theta-slider").disabled = n === 0;
  if (n === 0) {
    $("diagnosis").textContent = "No design: " + r.result.diagnosis;
    drawPart();
    return;
  }
  const d = r.result.designs[state.designIndex], sc = r.scenes[state.designIndex];
  const certified = r.result.designs.filter((x) => x.certified).length;
  const least = r.result.least_table_friction;
  $("design-index").textContent = `design ${state.designIndex + 1} of ${n}` +
    (certified === n ? "" : certified > 0 ? ` (${certified} certified for the whole friction ranges)` :
      (r.result.designs.some((x) => x.table_range)
        ? ` (none certified for the whole friction ranges; certified from table friction μ_s ≥ ${fmt(least, 3)})`
        : ` (none certified in the instance's friction ranges: they need table friction μ_s ≥ ${fmt(least, 3)})`));
  $("prev").disabled = state.designIndex === 0; $("next").disabled = state.designIndex === n - 1;
  const rows = [
    ["contact length", fmt(d.objective, 5)],
    ["closure margin", `${fmt(d.closure.margin, 3)} (${d.closure.method})`],
    ["tips", `A′ on e_${d.tips.pushing_edge} at z = ${fmt(d.tips.z_pushing, 4)}; A on e_${d.tips.toppling_edge} at z = ${fmt(d.tips.z_toppling, 4)}`],
    ["A tolerance", `± ${fmt(sc.tolerance, 3)} (feasible ${fmt(d.tips.z_toppling_tolerance[0], 4)} – ${fmt(d.tips.z_toppling_tolerance[1], 4)})`],
    ["toppling module", d.tips.toppling_module],
    ["left jaw", d.left_jaw.map((m) => (m.kind === "tip" ? "tip" : `e_${m.edge} ${fmt(m.z_lo, 4)}–${fmt(m.z_hi, 4)}`)).join(", ")],
    ["right jaw", d.right_jaw.map((m) => (m.kind === "tip" ? `tip ${fmt(m.z_lo, 4)}–${fmt(m.z_hi, 4)}` : `e_${m.edge} ${fmt(m.z_lo, 4)}–${fmt(m.z_hi, 4)}`)).join(", ")],
    ["θ_f / θ_d", `${fmt(d.theta_f_deg, 4)}° / ${fmt(r.result.theta_d_deg, 4)}°`],
    ["certified for", certifiedText(d)],
    ["margins", `the rear support can keep up to ${fmt(100 * d.push_rear_share, 3)} % of the weight in the push; modules ${fmt(r.result.module_clearance, 3)} clear of the part`],
    ...(d.notes || []).map((n) => ["note", n]),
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
function stopPlay() { state.playing = false; $("play").textContent = "▶ Play"; }
function play() {
  if (!state.result || !state.result.scenes.length) return;
  if (state.playing) { stopPlay(); return; }
  state.playing = true; $("play").textContent = "⏸ Pause";
  const frames = state.result.scenes[state.designIndex].frames;
  if (state.frame < 0 || state.frame >= frames.length - 1) state.frame = 0;
  let last = performance.now();
  const tick = (t) => {
    if (!state.playing) return;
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

// ---------- permalink and downloads ----------
function b64encode(text) { return btoa(String.fromCharCode(...new TextEncoder().encode(text))).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, ""); }
function b64decode(s) {
  const bin = atob(s.replace(/-/g, "+").replace(/_/g, "/"));
  return new TextDecoder().decode(Uint8Array.from(bin, (c) => c.charCodeAt(0)));
}
function updatePermalink() {
  if (state.mode !== "closed") return;
  let doc; try { doc = instanceDoc(); } catch (_) { return; }
  const hash = "#i=" + b64encode(JSON.stringify(doc));
  $("permalink").href = hash;
  history.replaceState(null, "", hash);
}
async function loadDoc(doc) {
  // show an instance document: outline, COM, friction, pose and rotation
  invalidateDesign(); clearErrors();
  const f = doc.friction || {};
  const deg = "table_max_deg" in f || "jaw_min_deg" in f || !("table_max" in f);
  document.querySelector(`input[name="units"][value="${deg ? "deg" : "coef"}"]`).checked = true;
  $("mu-s-min").value = deg ? (f.table_min_deg ?? 0) : (f.table_min ?? 0);
  $("mu-s").value = deg ? (f.table_max_deg ?? 10) : f.table_max;
  $("mu-t-min").value = deg ? (f.jaw_min_deg ?? 10) : f.jaw_min;
  $("mu-t-max").value = deg ? (f.jaw_max_deg ?? 10) : f.jaw_max;
  $("epsilon").value = doc.epsilon ?? 0;
  state.vertices = doc.vertices.map((p) => p.slice());
  state.com = doc.com ? doc.com.slice() : null;
  state.mode = "closed"; $("canvas").dataset.mode = "closed";
  $("hint").textContent = "Drag vertices to edit, drag the centre of mass, drag the part to rotate it.";
  const rotation = doc.rotation_deg || 0;
  try {
    const info = await api("/api/part", { vertices: doc.vertices, com: doc.com ?? null });
    state.poses = info.poses;
    // the document's vertices are in its own frame: show them placed on its initial edge
    const k = Math.max(0, info.poses.findIndex((p) => p.edge === (doc.initial_edge || 0)));
    setPose(k, false);
    state.rotation = rotation; comReadout(); drawPart(); updatePermalink();
  } catch (e) { showError(e.field || "vertices", e.message); drawPart(); }
}
function download(name, type, text) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name; document.body.appendChild(a); a.click(); a.remove();
}
async function exportFile(fmt) {
  // the server's exports of the selected design (the same files as `jawopt export`)
  clearErrors();
  let doc;
  try { doc = instanceDoc(); } catch (e) { showError(e.field, e.message); return; }
  const body = { instance: doc, top: Number($("top").value || 5), closure: $("closure").value, options: optionsDoc(), design: state.designIndex + 1, format: fmt };
  const res = await fetch("/api/export", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  if (!res.ok) {
    const data = await res.json().catch(() => ({}));
    showError("export", (data.error && data.error.message) || `server answered ${res.status}`);
    return;
  }
  const a = document.createElement("a");
  a.href = URL.createObjectURL(await res.blob());
  a.download = `jawopt-design-${state.designIndex + 1}.${fmt}`;
  document.body.appendChild(a); a.click(); a.remove();
}
function svgText() {
  const svg = $("canvas").cloneNode(true);
  svg.setAttribute("xmlns", SVGNS);
  return new XMLSerializer().serializeToString(svg);
}

// ---------- wiring ----------
function wire() {
  const svg = $("canvas");
  svg.addEventListener("click", onCanvasClick);
  svg.addEventListener("pointerdown", onPointerDown);
  svg.addEventListener("pointermove", onPointerMove);
  svg.addEventListener("pointerup", onPointerUp);
  $("close").addEventListener("click", () => { if (state.mode === "draw") closeOutline(); });
  $("undo").addEventListener("click", async () => {
    const prev = state.undo.pop(); if (!prev) return;
    const s = JSON.parse(prev);
    state.vertices = s.v; state.com = s.c; state.rotation = s.r;
    if (s.m === "draw") { state.mode = "draw"; $("canvas").dataset.mode = "draw"; state.poses = []; }
    invalidateDesign(); clearErrors(); drawPart(); comReadout();
  });
  $("clear").addEventListener("click", () => {
    pushUndo();
    Object.assign(state, { mode: "draw", vertices: [], com: null, poses: [], rotation: 0, info: null });
    $("canvas").dataset.mode = "draw";
    $("hint").textContent = "Click above the table to place vertices; click the first vertex (or Close) to close the outline.";
    invalidateDesign(); clearErrors(); drawPart(); comReadout(); history.replaceState(null, "", "#");
  });
  $("use-hull").addEventListener("click", async () => {
    if (!state.hull) return;
    pushUndo(); state.vertices = state.hull; state.hull = null; $("use-hull").hidden = true;
    if (state.mode === "closed") await placePart(lowestEdge()); else drawPart();
  });
  $("reset-com").addEventListener("click", async () => { state.com = null; comReadout(); invalidateDesign(); drawPart(); updatePermalink(); });
  $("next-pose").addEventListener("click", () => {
    if (!state.poses.length) { showError("rotation_deg", "close the outline first"); return; }
    setPose((state.poseIndex + 1) % state.poses.length, true);
  });
  $("design").addEventListener("click", design);
  $("prev").addEventListener("click", () => { if (state.designIndex > 0) { state.designIndex--; showResult(); } });
  $("next").addEventListener("click", () => { if (state.result && state.designIndex < state.result.scenes.length - 1) { state.designIndex++; showResult(); } });
  $("play").addEventListener("click", play);
  $("theta-slider").addEventListener("input", (e) => { stopPlay(); state.frame = Number(e.target.value); drawDesign(); });
  for (const id of ["mu-s-min", "mu-s", "mu-t-min", "mu-t-max", "epsilon"]) $(id).addEventListener("change", () => { invalidateDesign(); clearErrors(); try { frictionDoc(); } catch (e) { showError(e.field, e.message); } drawPart(); updatePermalink(); });
  for (const r of document.querySelectorAll('input[name="units"]')) r.addEventListener("change", () => { invalidateDesign(); updatePermalink(); });
  // the design shown and its downloads are those of the options it was designed with
  for (const id of ["top", "closure", "min-height", "min-gap", "max-modules", "tip-margin"]) $(id).addEventListener("change", () => { invalidateDesign(); drawPart(); });
  $("dl-instance").addEventListener("click", () => { try { download("instance.json", "application/json", JSON.stringify(instanceDoc(), null, 2)); } catch (e) { showError(e.field, e.message); } });
  $("dl-design").addEventListener("click", () => { if (state.result) download("design.json", "application/json", JSON.stringify(state.result.result, null, 2)); });
  $("dl-svg").addEventListener("click", () => {
    // with a design: the dimensioned drawing from the server; otherwise this page's picture
    if (state.result && state.result.scenes.length) exportFile("svg");
    else download("jawopt.svg", "image/svg+xml", svgText());
  });
  for (const id of ["dl-dxf", "dl-stl", "dl-png"]) $(id).addEventListener("click", () => exportFile($(id).dataset.format));
  $("load-example").addEventListener("click", async () => {
    const name = $("examples").value; if (!name) return;
    try { await loadDoc(await api(`/api/examples/${encodeURIComponent(name)}`)); } catch (e) { showError(e.field || "vertices", e.message); }
  });
}

// for tests and tools: the client (screen) position of a world point
window.jawoptWorldToClient = (x, z) => {
  const pt = $("canvas").createSVGPoint(); pt.x = x; pt.y = z;
  const c = pt.matrixTransform($("world").getScreenCTM());
  return [c.x, c.y];
};

async function start() {
  wire(); drawGrid(); drawPart();
  try {
    const list = await api("/api/examples");
    for (const ex of list) { const o = document.createElement("option"); o.value = ex.name; o.textContent = `${ex.name} (n = ${ex.n})`; $("examples").appendChild(o); }
  } catch (e) { showError("design", e.message); }
  const m = location.hash.match(/^#i=([A-Za-z0-9_-]+)$/);
  if (m) {
    try { await loadDoc(JSON.parse(b64decode(m[1]))); note("design", "state restored from the link"); } catch (e) { showError("vertices", `permalink: could not read the instance (${e.message || e})`); }
  }
  document.body.dataset.ready = "1";
}
start();
