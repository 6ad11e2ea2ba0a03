#!/usr/bin/env node
// Validates the messages of a run log against JSON schemas, with ajv:
//
//   node tests/foxglove_schemas.js DUMP.json NPM_DIR
//
// DUMP.json (written by tests/mcap.rs from the log): {"schemas": {name: schema written in the file},
// "messages": [{"topic", "schema", "data"}]}. NPM_DIR holds node_modules with @foxglove/schemas and ajv
// (tests/setup.sh installs them).
//
// Every message is validated against the schema the file carries for it; a `foxglove.*` message also against
// the official schema of @foxglove/schemas, as published and in a strict copy that allows no property the
// official one does not list. The schema the file carries for a `foxglove.*` name must list the same fields
// with the same types as the official one (see compare()). Every schema in the file must have at least one message.
// Exit 0 when all pass, 1 otherwise.
"use strict";
const fs = require("fs");
const path = require("path");
const { createRequire } = require("module");

const [dumpPath, npmDir] = process.argv.slice(2);
if (!dumpPath || !npmDir) {
  console.error("usage: node foxglove_schemas.js DUMP.json NPM_DIR");
  process.exit(2);
}
const req = createRequire(path.join(path.resolve(npmDir), "package.json"));
const official = req("@foxglove/schemas/jsonschema");
const Ajv = req("ajv");
const ajv = new Ajv({ allErrors: true, strict: false });
const version = JSON.parse(fs.readFileSync(req.resolve("@foxglove/schemas/package.json"), "utf8")).version;

const dump = JSON.parse(fs.readFileSync(dumpPath, "utf8"));
const failures = [];

// A copy of a schema in which no object may carry a property it does not list.
function strict(schema) {
  if (Array.isArray(schema)) return schema.map(strict);
  if (!schema || typeof schema !== "object") return schema;
  const out = {};
  for (const [k, v] of Object.entries(schema)) out[k] = k === "properties" ? mapValues(v, strict) : strict(v);
  if (schema.type === "object" && schema.properties) out.additionalProperties = false;
  return out;
}
function mapValues(o, f) {
  return Object.fromEntries(Object.entries(o).map(([k, v]) => [k, f(v)]));
}

// Field-by-field comparison of the file's schema with the official one: the same field names, types, enums and
// content encodings, and every field the official one requires required in the file's too.
function compare(ours, theirs, at, problems) {
  const kind = (s) => (s.oneOf ? "enum:" + s.oneOf.map((a) => a.const).join(",") : s.type);
  if (kind(ours) !== kind(theirs)) {
    problems.push(`${at}: ${kind(ours)} in the file, ${kind(theirs)} officially`);
    return;
  }
  if (ours.contentEncoding !== theirs.contentEncoding) problems.push(`${at}: contentEncoding differs`);
  if (theirs.type === "array") return compare(ours.items || {}, theirs.items || {}, at + "[]", problems);
  if (theirs.type !== "object") return;
  const a = Object.keys(ours.properties || {}).sort();
  const b = Object.keys(theirs.properties || {}).sort();
  if (a.join() !== b.join()) problems.push(`${at}: fields [${a}] in the file, [${b}] officially`);
  const optional = (theirs.required || []).filter((k) => !(ours.required || []).includes(k));
  if (optional.length) problems.push(`${at}: [${optional}] required officially, not in the file`);
  for (const k of b) if (ours.properties && ours.properties[k]) compare(ours.properties[k], theirs.properties[k], `${at}.${k}`, problems);
}

const validators = {};
for (const [name, schema] of Object.entries(dump.schemas)) {
  const v = { own: ajv.compile(schema), count: 0 };
  if (name.startsWith("foxglove.")) {
    const theirs = official[name.slice("foxglove.".length)];
    if (!theirs) {
      failures.push(`${name}: no such schema in @foxglove/schemas ${version}`);
    } else {
      v.official = ajv.compile(theirs);
      v.strict = ajv.compile(strict(theirs));
      const problems = [];
      compare(schema, theirs, name, problems);
      for (const p of problems) failures.push(`schema ${p}`);
    }
  }
  validators[name] = v;
}

// Failing messages, grouped: "topic (schema) fails the X schema" -> count and the first error.
const failed = new Map();
let checked = 0;
for (const m of dump.messages) {
  const v = validators[m.schema];
  if (!v) {
    failures.push(`${m.topic}: schema ${m.schema} not in the file`);
    continue;
  }
  v.count++;
  checked++;
  for (const which of ["own", "official", "strict"]) {
    const f = v[which];
    if (f && !f(m.data)) {
      const key = `${m.topic} (${m.schema}) fails the ${which} schema`;
      const entry = failed.get(key) || { count: 0, first: ajv.errorsText(f.errors) };
      entry.count++;
      failed.set(key, entry);
    }
  }
}
for (const [key, { count, first }] of failed) failures.push(`${key}: ${count} messages, first: ${first}`);

for (const [name, v] of Object.entries(validators)) {
  const against = v.official ? "its own schema and the official one (as published and strict)" : "its own schema";
  console.log(`${name}: ${v.count} messages checked against ${against}`);
  if (v.count === 0) failures.push(`${name}: no message to validate`);
}
console.log(`@foxglove/schemas ${version}, ajv ${req("ajv/package.json").version}: ${checked} messages`);
if (failures.length) {
  for (const f of failures) console.error("FAIL " + f);
  process.exit(1);
}
console.log("ok");
