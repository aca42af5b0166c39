// docs/api.md is what api_page.mjs makes of api/openapi.json, and names every operation of the
// document and no other (a route added to the document and not to the page, or the reverse,
// fails here).
import { test } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { DOCS, OPENAPI } from "./harness.mjs";
import { apiPage } from "./api_page.mjs";

const doc = JSON.parse(fs.readFileSync(OPENAPI, "utf8"));
const page = fs.readFileSync(path.join(DOCS, "api.md"), "utf8");

test("docs/api.md lists exactly the document's operations", () => {
  const inDoc = [];
  for (const [p, item] of Object.entries(doc.paths)) {
    for (const m of ["get", "put", "post", "delete", "patch"]) if (item[m]) inDoc.push(m.toUpperCase() + " " + p);
  }
  const inPage = [...page.matchAll(/^### (GET|PUT|POST|DELETE|PATCH) (\/\S*)$/gm)].map((m) => m[1] + " " + m[2]);
  assert.deepEqual([...inPage].sort(), [...inDoc].sort());
  assert.equal(new Set(inPage).size, inPage.length, "an operation is listed twice");
});

test("docs/api.md is generated from api/openapi.json (node tests/docs/api_page.mjs > docs/api.md)", () => {
  const expected = apiPage(doc);
  if (page !== expected) {
    const a = page.split("\n");
    const b = expected.split("\n");
    let i = 0;
    while (i < a.length && a[i] === b[i]) ++i;
    assert.fail("docs/api.md differs from the document at line " + (i + 1) + ":\n  page:     " + a[i] +
                "\n  document: " + b[i] + "\nregenerate: node tests/docs/api_page.mjs > docs/api.md");
  }
});
