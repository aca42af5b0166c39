// Writes docs/api.md from api/openapi.json: `node tests/docs/api_page.mjs > docs/api.md`.
// api_page.test.mjs fails when docs/api.md is not what this prints, so the page cannot drift
// from the document (edit the document, then regenerate).
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

const HERE = path.dirname(fileURLToPath(import.meta.url));
const METHODS = ["get", "put", "post", "delete", "patch"];

function resolve(doc, node) {
  while (node && node.$ref) {
    node = node.$ref.replace(/^#\//, "").split("/").reduce((o, k) => o[k], doc);
  }
  return node;
}

function refName(node) {
  return node && node.$ref ? node.$ref.split("/").pop() : null;
}

// One line for a schema: its type and bounds, a referenced schema by name.
function typeOf(doc, schema) {
  if (!schema) return "any";
  const name = refName(schema);
  if (name) return "[" + name + "](#schema-" + name.toLowerCase() + ")";
  if (schema.allOf && schema.allOf.length === 1) return typeOf(doc, schema.allOf[0]);
  if (schema.oneOf) return schema.oneOf.map((s) => typeOf(doc, s)).join(" or ");
  let t = schema.type || "any";
  if (t === "array") t = "array of " + typeOf(doc, schema.items);
  if (schema.enum) t += " (" + schema.enum.map((v) => JSON.stringify(v)).join(", ") + ")";
  const bounds = [];
  if (schema.minimum !== undefined) bounds.push((schema.exclusiveMinimum ? "> " : ">= ") + schema.minimum);
  if (schema.maximum !== undefined) bounds.push((schema.exclusiveMaximum ? "< " : "<= ") + schema.maximum);
  if (schema.minItems !== undefined && schema.minItems === schema.maxItems) bounds.push(schema.minItems + " items");
  else {
    if (schema.minItems !== undefined) bounds.push(">= " + schema.minItems + " items");
    if (schema.maxItems !== undefined) bounds.push("<= " + schema.maxItems + " items");
  }
  if (schema.pattern) bounds.push("`" + schema.pattern + "`");
  if (schema.nullable) bounds.push("or null");
  return t + (bounds.length ? ", " + bounds.join(", ") : "");
}

const cell = (s) => String(s ?? "").replace(/\|/g, "\\|").replace(/\n+/g, " ");

function schemaTable(doc, schema, lines) {
  schema = resolve(doc, schema);
  if (!schema || !schema.properties) return false;
  const required = new Set(schema.required || []);
  lines.push("| field | type | required | description |", "| --- | --- | --- | --- |");
  for (const [k, v] of Object.entries(schema.properties)) {
    const r = resolve(doc, v);
    const d = v.description || (r && r.description) || "";
    const def = r && r.default !== undefined ? " Default " + JSON.stringify(r.default) + "." : "";
    lines.push("| `" + k + "` | " + cell(typeOf(doc, v)) + " | " + (required.has(k) ? "yes" : "") + " | " +
               cell(d + def) + " |");
  }
  if (schema.additionalProperties === false) lines.push("", "Other fields are refused.");
  return true;
}

export function apiPage(doc) {
  const out = [];
  out.push("# The HTTP API", "");
  out.push("<!-- Generated from api/openapi.json by tests/docs/api_page.mjs: do not edit; " +
           "tests/docs/api_page.test.mjs fails when this page and the document differ. -->", "");
  out.push(doc.info.description, "");
  out.push("Base path: `" + doc.servers[0].url + "` (ptzcovd serves it on its `api.listen` address, " +
           "default `127.0.0.1:8080`). The daemon serves this document itself at `GET " +
           doc.servers[0].url + "/openapi.json`. Examples of every write are in " +
           "[integrators.md](integrators.md).", "");
  out.push("Roles: an operation needs a token of its role or a higher one " +
           "(viewer < operator < admin); `none` needs no token. " + doc.components.securitySchemes.bearer.description +
           ".", "");
  out.push("## Operations", "");
  out.push("| method | path | role | summary |", "| --- | --- | --- | --- |");
  const ops = [];
  for (const [p, item] of Object.entries(doc.paths)) {
    for (const m of METHODS) if (item[m]) ops.push({ p, m, item, op: item[m] });
  }
  for (const { p, m, op } of ops) {
    const anchor = (m + "-" + p).toLowerCase().replace(/[^a-z0-9]+/g, "-").replace(/-+$/, "");
    out.push("| " + m.toUpperCase() + " | [`" + p + "`](#" + anchor + ") | " + op["x-ptzcov-role"] + " | " +
             cell(op.summary) + " |");
  }
  out.push("");
  for (const { p, m, item, op } of ops) {
    out.push("### " + m.toUpperCase() + " " + p, "");
    out.push("**" + op.summary + ".** Role: " + op["x-ptzcov-role"] + ".", "");
    if (op.description) out.push(op.description, "");
    const params = [...(item.parameters || []), ...(op.parameters || [])].map((x) => resolve(doc, x));
    if (params.length) {
      out.push("| parameter | in | type | description |", "| --- | --- | --- | --- |");
      for (const x of params) {
        out.push("| `" + x.name + "` | " + x.in + (x.required ? " (required)" : "") + " | " +
                 cell(typeOf(doc, x.schema)) + " | " + cell(x.description) + " |");
      }
      out.push("");
    }
    if (op.requestBody) {
      const rb = resolve(doc, op.requestBody);
      const [type, media] = Object.entries(rb.content)[0];
      out.push("Request body (" + type + (rb.required ? ", required" : "") + "): " +
               typeOf(doc, media.schema) + (rb.description ? ": " + rb.description : "") + ".", "");
    }
    out.push("| status | meaning |", "| --- | --- |");
    for (const [code, resp] of Object.entries(op.responses)) {
      const r = resolve(doc, resp);
      const content = r.content ? Object.entries(r.content).map(([t, c]) =>
        t + (c.schema ? " " + typeOf(doc, c.schema) : "")).join("; ") : "";
      out.push("| " + code + " | " + cell(r.description + (content ? " (" + content + ")" : "")) + " |");
    }
    out.push("");
  }
  out.push("## Schemas", "");
  for (const [name, schema] of Object.entries(doc.components.schemas)) {
    out.push('<a id="schema-' + name.toLowerCase() + '"></a>', "", "### " + name, "");
    if (schema.description) out.push(schema.description, "");
    if (!schemaTable(doc, schema, out)) out.push(typeOf(doc, schema) + ".");
    out.push("");
  }
  return out.join("\n").replace(/\n+$/, "\n");
}

if (process.argv[1] && fileURLToPath(import.meta.url) === path.resolve(process.argv[1])) {
  const file = process.argv[2] || path.resolve(HERE, "../../api/openapi.json");
  process.stdout.write(apiPage(JSON.parse(fs.readFileSync(file, "utf8"))));
}
