// Validates Kubernetes objects offline against the API schema, twice over:
// - kubernetes-models' validators (JSON Schema from the Kubernetes OpenAPI spec, via
//   ajv): types, required fields, enums, formats;
// - a TypeScript type check of each object against the same package's interfaces,
//   which rejects fields that do not exist (the JSON Schema allows unknown fields, so
//   a misspelt "terminationGracePeriod" would pass the first check, and the API server
//   would drop it silently).
// Objects of a kind the package does not know are errors: nothing goes unchecked.
import { mkdirSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import ts from "typescript";
import { repoRoot } from "./render.mjs";

function modelPath(object) {
  const { apiVersion, kind } = object;
  if (typeof apiVersion !== "string" || typeof kind !== "string" || !/^[A-Za-z]+$/.test(kind)) {
    return null;
  }
  if (!/^([a-z0-9.-]+\/)?v[0-9]+([a-z]+[0-9]+)?$/.test(apiVersion)) return null;
  return `kubernetes-models/${apiVersion}/${kind}`;
}

function describe(object, origins, k) {
  const where = origins?.[k] ? `${origins[k]}: ` : "";
  return `${where}${object?.kind ?? "?"} ${object?.metadata?.name ?? "?"}`;
}

// Errors of the JSON Schema check, one string per object that fails.
async function schemaErrors(objects, origins) {
  const errors = [];
  for (const [k, object] of objects.entries()) {
    const describe_ = (o) => describe(o, origins, k);
    const path = modelPath(object);
    if (!path) {
      errors.push(`${describe_(object)}: no apiVersion/kind that names a model`);
      continue;
    }
    let module;
    try {
      module = await import(path);
    } catch {
      errors.push(`${describe_(object)}: ${object.apiVersion} ${object.kind} is not a Kubernetes API kind`);
      continue;
    }
    try {
      new module[object.kind](object).validate();
    } catch (e) {
      errors.push(`${describe_(object)}: ${e.message}`);
    }
  }
  return errors;
}

// Errors of the type check: one source line per object, so a diagnostic's line names
// its object.
function typeErrors(objects, origins) {
  const dir = join(repoRoot, "tests", "deploy", "node_modules", ".cmaps-validate");
  mkdirSync(dir, { recursive: true });
  const file = join(dir, "objects.ts");
  const lines = [];
  const checked = [];
  objects.forEach((object, k) => {
    const path = modelPath(object);
    if (!path) return;
    lines.push(`import type { I${object.kind} as T${k} } from "${path}";`);
    checked.push(k);
  });
  const first = lines.length;
  for (const k of checked) lines.push(`export const o${k}: T${k} = ${JSON.stringify(objects[k])};`);
  writeFileSync(file, lines.join("\n") + "\n");
  const program = ts.createProgram([file], {
    strict: true,
    noEmit: true,
    skipLibCheck: true,
    module: ts.ModuleKind.NodeNext,
    moduleResolution: ts.ModuleResolutionKind.NodeNext,
    target: ts.ScriptTarget.ES2022,
  });
  const errors = [];
  for (const d of ts.getPreEmitDiagnostics(program)) {
    const message = ts.flattenDiagnosticMessageText(d.messageText, "\n");
    if (!d.file || d.file.fileName !== file) {
      errors.push(`type check: ${message}`);
      continue;
    }
    const { line } = d.file.getLineAndCharacterOfPosition(d.start ?? 0);
    const k = line >= first ? checked[line - first] : undefined;
    const where = k === undefined ? `line ${line + 1}` : describe(objects[k], origins, k);
    errors.push(`${where}: ${message}`);
  }
  return errors;
}

// Every error found in `objects`; empty when all are valid. origins[k], when given,
// names where objects[k] came from in the messages. One type-check program checks
// all objects (a program costs seconds to set up, an object next to nothing).
export async function validateObjects(objects, origins = []) {
  return [...(await schemaErrors(objects, origins)), ...typeErrors(objects, origins)];
}
