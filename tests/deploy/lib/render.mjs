// Renders a kustomization with `kubectl kustomize` and parses the objects.
import { execFileSync } from "node:child_process";
import { existsSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { parseAllDocuments } from "yaml";

export const repoRoot = join(dirname(fileURLToPath(import.meta.url)), "..", "..", "..");

// Every kustomization under deploy/k8s: each must render and validate on its own.
export const kustomizations = [
  "deploy/k8s",
  "deploy/k8s/base",
  "deploy/k8s/build",
  "deploy/k8s/overlays/small",
  "deploy/k8s/overlays/large",
];

// Manifests applied by hand (kubectl apply -f), validated as they are.
export const plainManifests = ["deploy/k8s/loader-pod.yaml"];

// kubectl from PATH, else the one .ci/deploy-checks unpacked when PATH had none.
export function kubectlPath() {
  const local = join(repoRoot, "tests", "deploy", ".tools", "kubectl");
  for (const dir of (process.env.PATH ?? "").split(":")) {
    if (dir && existsSync(join(dir, "kubectl"))) return join(dir, "kubectl");
  }
  return existsSync(local) ? local : null;
}

export function parseObjects(text, origin) {
  const objects = [];
  for (const doc of parseAllDocuments(text)) {
    if (doc.errors.length) throw new Error(`${origin}: ${doc.errors[0].message}`);
    const object = doc.toJS();
    if (object !== null) objects.push(object);
  }
  return objects;
}

export function render(kustomization) {
  const kubectl = kubectlPath();
  if (!kubectl) throw new Error("kubectl not found (bash .ci/deploy-checks installs it)");
  const text = execFileSync(kubectl, ["kustomize", join(repoRoot, kustomization)], {
    encoding: "utf8",
    maxBuffer: 64 << 20,
  });
  return parseObjects(text, kustomization);
}

export function findObject(objects, kind, name) {
  const found = objects.filter((o) => o.kind === kind && o.metadata?.name === name);
  if (found.length !== 1) throw new Error(`expected one ${kind} ${name}, found ${found.length}`);
  return found[0];
}
