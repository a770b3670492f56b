// Renders every kustomization under deploy/k8s and validates every rendered object
// against the Kubernetes API schema, offline (lib/schema.mjs); then checks
// deploy/compose.yaml against the Compose spec and lints deploy/Dockerfile
// (lib/files.mjs). Run by .ci/deploy-checks; by hand:
// node tests/deploy/validate-manifests.mjs. Exit status 1 on any error.
import { composeErrors, dockerfileErrors } from "./lib/files.mjs";
import { kustomizations, parseObjects, plainManifests, render } from "./lib/render.mjs";
import { readRepoFile } from "./lib/sources.mjs";
import { validateObjects } from "./lib/schema.mjs";

const objects = [];
const origins = [];
let unrendered = 0;
for (const kustomization of kustomizations) {
  try {
    const rendered = render(kustomization);
    const kinds = [...new Set(rendered.map((o) => o.kind))].sort().join(", ");
    console.log(`${kustomization}: renders ${rendered.length} objects (${kinds})`);
    for (const object of rendered) {
      objects.push(object);
      origins.push(kustomization);
    }
  } catch (e) {
    console.log(`${kustomization}: does not render: ${e.message}`);
    unrendered++;
  }
}
// Manifests applied by hand, outside any kustomization.
for (const file of plainManifests) {
  const parsed = parseObjects(readRepoFile(file), file);
  console.log(`${file}: ${parsed.length} object(s)`);
  for (const object of parsed) {
    objects.push(object);
    origins.push(file);
  }
}
const errors = await validateObjects(objects, origins);
for (const e of errors) console.log(`  ${e}`);
// Messages start with the kustomization of their object (lib/schema.mjs).
const sources = [...kustomizations, ...plainManifests];
const failedSources = new Set(errors.map((e) => e.split(": ")[0]));
let failed = unrendered + sources.filter((k) => failedSources.has(k)).length;
const unattributed = errors.some((e) => !sources.includes(e.split(": ")[0]));
console.log(`deploy-manifests: ${objects.length} objects checked against the Kubernetes API schema`);

for (const [file, check] of [["deploy/compose.yaml", composeErrors], ["deploy/Dockerfile", dockerfileErrors]]) {
  const found = check(readRepoFile(file));
  console.log(`${file}: ${found.length ? `${found.length} error(s)` : "valid"}`);
  for (const e of found) console.log(`  ${e}`);
  if (found.length) failed++;
}
const checked = sources.length + 2;
console.log(`deploy-manifests: ${checked - failed} passed, ${failed} failed`);
process.exit(failed || unattributed ? 1 : 0);
