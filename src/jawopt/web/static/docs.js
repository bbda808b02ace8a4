// The API reference page (/docs): drawn from the app's own /openapi.json, no CDN, no
// inline script (the app's Content-Security-Policy allows neither).
"use strict";

function node(tag, text, cls) {
  const e = document.createElement(tag);
  if (text !== undefined) e.textContent = text;
  if (cls) e.className = cls;
  return e;
}
const refName = (ref) => String(ref).split("/").pop();
function typeText(s) {
  if (!s) return "any";
  if (s.$ref) return refName(s.$ref);
  if (s.anyOf) return s.anyOf.map(typeText).join(" | ");
  if (s.type === "array") return `array of ${typeText(s.items)}`;
  if (s.type === "object" && s.additionalProperties) return `object of ${typeText(s.additionalProperties)}`;
  let t = s.type || "any";
  if (s.pattern) t += ` matching ${s.pattern}`;
  if (s.minimum !== undefined) t += ` ≥ ${s.minimum}`;
  if (s.maximum !== undefined) t += ` ≤ ${s.maximum}`;
  return t;
}
function schemaTable(schema) {
  const table = node("table", undefined, "doc-table");
  const head = table.insertRow();
  for (const h of ["field", "type", "default", "description"]) head.appendChild(node("th", h));
  const required = new Set(schema.required || []);
  for (const [name, p] of Object.entries(schema.properties || {})) {
    const tr = table.insertRow();
    tr.insertCell().appendChild(node("code", name + (required.has(name) ? " *" : "")));
    tr.insertCell().textContent = typeText(p);
    tr.insertCell().textContent = p.default === undefined ? "" : JSON.stringify(p.default);
    tr.insertCell().textContent = p.description || "";
  }
  return table;
}
async function start() {
  const intro = document.getElementById("doc-intro");
  let spec;
  try {
    const res = await fetch("/openapi.json");
    spec = await res.json();
  } catch (e) {
    intro.textContent = `Could not read /openapi.json (${e.message || e}); the schema itself is at /openapi.json.`;
    return;
  }
  intro.textContent = `${spec.info.title} ${spec.info.version}: ${spec.info.description || ""} ` +
    "Every error is {\"error\": {\"field\", \"message\"}} with a 4xx or 5xx status; fields marked * are required.";
  const ops = document.getElementById("doc-ops");
  for (const [path, methods] of Object.entries(spec.paths)) {
    for (const [method, op] of Object.entries(methods)) {
      const sec = node("section", undefined, "doc-op");
      sec.dataset.path = path;
      const h = node("h2");
      h.appendChild(node("span", method.toUpperCase(), `doc-method doc-${method}`));
      h.appendChild(node("code", " " + path));
      sec.appendChild(h);
      if (op.summary) sec.appendChild(node("p", op.summary, "doc-summary"));
      if (op.description) sec.appendChild(node("p", op.description));
      const body = op.requestBody && op.requestBody.content && op.requestBody.content["application/json"];
      if (body) sec.appendChild(node("p", `request body: ${typeText(body.schema)}`));
      for (const p of op.parameters || []) sec.appendChild(node("p", `parameter ${p.name} (${p.in}): ${typeText(p.schema)}`));
      const codes = Object.entries(op.responses || {}).map(([c, r]) => `${c} ${r.description || ""}`);
      if (codes.length) sec.appendChild(node("p", "responses: " + codes.join("; "), "hint"));
      ops.appendChild(sec);
    }
  }
  const schemas = document.getElementById("doc-schemas");
  for (const [name, schema] of Object.entries((spec.components || {}).schemas || {})) {
    if (name.startsWith("HTTPValidationError") || name.startsWith("ValidationError")) continue;
    const sec = node("section", undefined, "doc-schema");
    sec.appendChild(node("h3", name));
    if (schema.description) sec.appendChild(node("p", schema.description));
    sec.appendChild(schemaTable(schema));
    schemas.appendChild(sec);
  }
  document.body.dataset.ready = "1";
}
start();
