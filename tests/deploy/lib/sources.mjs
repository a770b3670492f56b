// What the other files of the repository say, read the way their programs read them:
// the server's flags and health service names (server/), Abseil flagfiles, the
// Dockerfile's runtime packages, a systemd unit.
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { repoRoot } from "./render.mjs";

export function readRepoFile(path) {
  return readFileSync(join(repoRoot, path), "utf8");
}

// The names of the ABSL_FLAGs that server/main.cc defines.
export function serverFlagNames() {
  const source = readRepoFile("server/main.cc");
  const names = [...source.matchAll(/ABSL_FLAG\(\s*[\w:<>]+\s*,\s*(\w+)\s*,/g)].map((m) => m[1]);
  if (names.length < 5) throw new Error("server/main.cc: too few ABSL_FLAGs found");
  return new Set(names);
}

// The service names the server reports health for besides "" (server/cmaps_server.h).
export function healthServiceNames() {
  const source = readRepoFile("server/cmaps_server.h");
  const list = source.match(/kServiceNames\[\]\s*=\s*\{([^}]*)\}/);
  if (!list) throw new Error("server/cmaps_server.h: no kServiceNames");
  return [...list[1].matchAll(/"([^"]+)"/g)].map((m) => m[1]);
}

// An Abseil flagfile: "--name=value" a line; blank lines and "#" lines are skipped.
// Returns a Map name -> value (the last one wins, as in Abseil).
export function parseFlagfile(text, origin) {
  const flags = new Map();
  for (const raw of text.split("\n")) {
    const line = raw.trim();
    if (line === "" || line.startsWith("#")) continue;
    const m = line.match(/^--([A-Za-z0-9_]+)(?:=(.*))?$/);
    if (!m) throw new Error(`${origin}: not a flag line: '${line}'`);
    flags.set(m[1], m[2] ?? "true");
  }
  return flags;
}

// A command line's flags ("--name=value" or "--name value" for the server's own
// spelling with dashes), as the server reads them (dashes in names are underscores).
export function parseArgs(args) {
  const flags = new Map();
  for (const arg of args) {
    const m = arg.match(/^--([A-Za-z0-9_-]+)(?:=(.*))?$/);
    if (!m) throw new Error(`not a --name=value argument: '${arg}'`);
    flags.set(m[1].replaceAll("-", "_"), m[2] ?? "true");
  }
  return flags;
}

export function portOf(listen) {
  const m = listen.match(/:(\d+)$/);
  if (!m) throw new Error(`--listen=${listen}: no port`);
  return Number(m[1]);
}

// The packages that the runtime stage of deploy/Dockerfile installs with apt-get.
export function dockerRuntimePackages(dockerfile) {
  const lines = dockerfile.split("\n").filter((l) => !l.trimStart().startsWith("#"));
  const joined = lines.join("\n").replace(/\\\n/g, " ");
  const stages = joined.split(/^FROM\s+/m).slice(1);
  const runtime = stages.find((s) => /^\S+\s+AS\s+runtime\b/i.test(s));
  if (!runtime) throw new Error("deploy/Dockerfile: no stage 'AS runtime'");
  const installs = [...runtime.matchAll(/apt-get install\s+([^&\n]*)/g)];
  if (installs.length !== 1) throw new Error("runtime stage: expected one apt-get install");
  return installs[0][1].split(/\s+/).filter((w) => w && !w.startsWith("-"));
}

// [Section] Key=Value of a systemd unit: Map "Section.Key" -> value.
export function parseUnit(text) {
  const keys = new Map();
  let section = "";
  for (const raw of text.split("\n")) {
    const line = raw.trim();
    if (line === "" || line.startsWith("#") || line.startsWith(";")) continue;
    const s = line.match(/^\[(\w+)\]$/);
    if (s) {
      section = s[1];
      continue;
    }
    const kv = line.match(/^(\w+)=(.*)$/);
    if (kv) keys.set(`${section}.${kv[1]}`, kv[2]);
  }
  return keys;
}

// Kubernetes' $(VAR) expansion of a container's command and args from its env.
export function expandEnv(words, env) {
  const values = new Map((env ?? []).filter((e) => "value" in e).map((e) => [e.name, e.value]));
  return words.map((w) => w.replace(/\$\((\w+)\)/g, (all, name) => values.get(name) ?? all));
}
