// The checks every log and live message goes through (check_mcap.mjs for MCAP files, check_live.mjs for the live
// view): valid against its channel's JSON Schema (the subset the logs use: type, enum, properties, required, items),
// and, on a channel whose schema is one of Foxglove's (foxglove.*), also against Foxglove's own published JSON
// Schema of that name (@foxglove/schemas) with every field it defines present.
import foxgloveJsonSchemas from "@foxglove/schemas/jsonschema.js";

// A small JSON Schema checker (the subset the logs use: type, enum, properties, required, items).
export function validate(value, schema, path, requireAll = false) {
  const t = schema.type;
  const is = {
    object: (v) => v !== null && typeof v === "object" && !Array.isArray(v),
    array: Array.isArray,
    number: (v) => typeof v === "number" && Number.isFinite(v),
    integer: Number.isInteger,
    string: (v) => typeof v === "string",
    boolean: (v) => typeof v === "boolean",
  };
  if (Array.isArray(t)) {
    // A union of simple types, e.g. ["number", "null"].
    const ok = t.some((u) => (u === "null" ? value === null : is[u] && is[u](value)));
    if (!ok) return `${path}: expected one of ${t.join("|")}, got ${JSON.stringify(value)?.slice(0, 80)}`;
    return null;
  }
  if (t !== undefined) {
    if (!is[t]) return `${path}: schema type '${t}' not supported by this checker`;
    if (!is[t](value)) return `${path}: expected ${t}, got ${JSON.stringify(value)?.slice(0, 80)}`;
  }
  if (schema.enum && !schema.enum.includes(value)) {
    return `${path}: ${JSON.stringify(value)?.slice(0, 80)} is not one of ${schema.enum.join("|")}`;
  }
  if (t === "object") {
    for (const r of schema.required ?? []) if (!(r in value)) return `${path}: missing required field '${r}'`;
    for (const [k, s] of Object.entries(schema.properties ?? {})) {
      if (requireAll && !(k in value)) return `${path}: missing field '${k}' of Foxglove's schema`;
      if (k in value) {
        const e = validate(value[k], s, `${path}.${k}`, requireAll);
        if (e) return e;
      }
    }
  }
  if (t === "array" && schema.items) {
    for (let i = 0; i < value.length; ++i) {
      const e = validate(value[i], schema.items, `${path}[${i}]`, requireAll);
      if (e) return e;
    }
  }
  return null;
}

// null when the message (parsed JSON) passes both checks, else the reason ("on /tf.transforms[0]: ...").
export function checkMessage(message, schemaName, schema, topic) {
  const err = validate(message, schema, topic);
  if (err) return `on ${err}`;
  if (schemaName.startsWith("foxglove.")) {
    const official = foxgloveJsonSchemas[schemaName.slice("foxglove.".length)];
    if (!official) return `on ${topic}: ${schemaName} is not one of Foxglove's schemas`;
    const e2 = validate(message, official, topic, true);
    if (e2) return `against Foxglove's ${schemaName}: ${e2}`;
  }
  return null;
}
