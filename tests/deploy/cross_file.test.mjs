// What must hold across the files of deploy/ and the rest of the repository (issue 14):
// the probes ask the port and the health service names that the server listens on and
// reports; the grace periods exceed the server's drain; the headless Service selects
// the Deployment's pods; the runtime image holds exactly the libraries the binaries
// need; the build Jobs run the commands of the local sharded driver. Run by ctest
// (deploy_cross_file_test) or: node --test tests/deploy/
import assert from "node:assert/strict";
import { execFileSync, spawnSync } from "node:child_process";
import { chmodSync, mkdtempSync, readFileSync, realpathSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { describe, test } from "node:test";
import { parse as parseYaml } from "yaml";
import { healthCheck, startServer, waitForHealth } from "./lib/health.mjs";
import { findObject, kustomizations, render, repoRoot } from "./lib/render.mjs";
import {
  dockerRuntimePackages,
  expandEnv,
  healthServiceNames,
  parseArgs,
  parseFlagfile,
  parseUnit,
  portOf,
  readRepoFile,
  serverFlagNames,
} from "./lib/sources.mjs";

const serverBinary = process.env.CMAPS_SERVER_BINARY ?? join(repoRoot, "build/bin/cmaps-server");
const cliBinary = process.env.CMAPS_CLI_BINARY ?? join(repoRoot, "build/bin/cmaps");
const overlays = ["deploy/k8s", "deploy/k8s/overlays/small", "deploy/k8s/overlays/large"];
const rendered = new Map(kustomizations.map((k) => [k, render(k)]));

// The query server's pieces in one rendered kustomization.
function serverParts(objects) {
  const deployment = findObject(objects, "Deployment", "cmaps-server");
  const pod = deployment.spec.template.spec;
  const container = pod.containers.find((c) => c.name === "server");
  const volumeAt = (mountPath) => {
    const mount = container.volumeMounts.find((m) => m.mountPath === mountPath);
    assert.ok(mount, `server container: nothing mounted at ${mountPath}`);
    return pod.volumes.find((v) => v.name === mount.name);
  };
  const args = parseArgs(container.args);
  const flagfile = args.get("flagfile");
  assert.ok(flagfile, "server args: no --flagfile");
  const dir = flagfile.slice(0, flagfile.lastIndexOf("/"));
  const key = flagfile.slice(flagfile.lastIndexOf("/") + 1);
  const configMap = findObject(objects, "ConfigMap", volumeAt(dir).configMap.name);
  const flags = parseFlagfile(configMap.data[key], `ConfigMap ${configMap.metadata.name}`);
  for (const [name, value] of args) if (name !== "flagfile") flags.set(name, value);
  return { deployment, pod, container, flags, volumeAt };
}

function probes(container) {
  return ["startupProbe", "readinessProbe", "livenessProbe"].map((kind) => {
    assert.ok(container[kind]?.grpc, `${kind}: not a native grpc probe`);
    return { kind, port: container[kind].grpc.port, service: container[kind].grpc.service ?? "" };
  });
}

describe("the server's flags", () => {
  const known = serverFlagNames();
  const files = ["deploy/server.flags", "deploy/systemd/server.flags", "deploy/k8s/base/server.flags"];
  const parsed = new Map(files.map((f) => [f, parseFlagfile(readRepoFile(f), f)]));

  test("every flag in every flagfile and command line is one that server/main.cc defines", () => {
    const compose = parseYaml(readRepoFile("deploy/compose.yaml"));
    const unit = parseUnit(readRepoFile("deploy/systemd/cmaps-server.service"));
    const commandLines = {
      "deploy/compose.yaml": compose.services["cmaps-server"].command,
      "deploy/systemd/cmaps-server.service": unit.get("Service.ExecStart").split(/\s+/).slice(1),
    };
    for (const [k, objects] of rendered) {
      const deployment = objects.find((o) => o.kind === "Deployment");
      if (deployment) commandLines[k] = deployment.spec.template.spec.containers[0].args;
    }
    for (const [file, flags] of parsed) {
      for (const name of flags.keys()) assert.ok(known.has(name), `${file}: --${name} is no server flag`);
    }
    for (const [file, args] of Object.entries(commandLines)) {
      for (const name of parseArgs(args).keys()) {
        assert.ok(name === "flagfile" || known.has(name), `${file}: --${name} is no server flag`);
      }
    }
  });

  test("the image, compose, systemd and Kubernetes run the server with the same flags", () => {
    // Paths and the listen address differ by where the server runs; nothing else.
    const placeDependent = new Set(["listen", "data_dir", "token_file", "read_token_file"]);
    const reference = parsed.get("deploy/k8s/base/server.flags");
    for (const [file, flags] of parsed) {
      for (const [name, value] of reference) {
        if (placeDependent.has(name)) continue;
        assert.equal(flags.get(name), value, `${file}: --${name}`);
      }
      for (const name of flags.keys()) {
        assert.ok(reference.has(name) || placeDependent.has(name), `${file}: --${name} only here`);
      }
    }
  });
});

for (const overlay of overlays) {
  describe(`query servers of ${overlay}`, () => {
    const objects = rendered.get(overlay);
    const { deployment, pod, container, flags, volumeAt } = serverParts(objects);

    test("every probe asks the server's port for a health service it reports", () => {
      const port = portOf(flags.get("listen"));
      const services = new Set(["", ...healthServiceNames()]);
      assert.deepEqual(container.ports.map((p) => p.containerPort), [port]);
      for (const probe of probes(container)) {
        assert.equal(probe.port, port, `${probe.kind}: port`);
        assert.ok(services.has(probe.service), `${probe.kind}: the server reports no '${probe.service}'`);
      }
      assert.ok(!flags.has("tls_cert"), "kubelet gRPC probes speak no TLS: TLS would fail every probe");
    });

    test("the termination grace period exceeds the preStop pause plus the drain", () => {
      const drain = Number(flags.get("grace_seconds"));
      const [sleep, seconds] = container.lifecycle.preStop.exec.command;
      assert.equal(sleep, "sleep");
      assert.ok(drain > 0 && Number(seconds) >= 0);
      assert.ok(
        pod.terminationGracePeriodSeconds > Number(seconds) + drain,
        `${pod.terminationGracePeriodSeconds} s <= ${seconds} s + ${drain} s`,
      );
      assert.ok(Number(flags.get("max_connection_age_seconds")) > 0, "connections must age out");
    });

    test("the headless Service, the PDB and the HPA address the Deployment's pods", () => {
      const service = findObject(objects, "Service", "cmaps");
      const labels = deployment.spec.template.metadata.labels;
      const selects = (selector) =>
        Object.entries(selector).every(([k, v]) => labels[k] === v) && Object.keys(selector).length > 0;
      assert.equal(service.spec.clusterIP, "None");
      assert.ok(selects(service.spec.selector), "Service selector");
      assert.deepEqual(service.spec.selector, deployment.spec.selector.matchLabels);
      const port = portOf(flags.get("listen"));
      assert.deepEqual(service.spec.ports.map((p) => [p.port, p.targetPort]), [[port, port]]);
      const pdb = findObject(objects, "PodDisruptionBudget", "cmaps-server");
      assert.ok(selects(pdb.spec.selector.matchLabels), "PDB selector");
      const hpa = findObject(objects, "HorizontalPodAutoscaler", "cmaps-server");
      assert.deepEqual(hpa.spec.scaleTargetRef, { apiVersion: "apps/v1", kind: "Deployment", name: "cmaps-server" });
      assert.ok(hpa.spec.minReplicas >= 1 && hpa.spec.maxReplicas >= hpa.spec.minReplicas);
      assert.equal(deployment.spec.replicas, undefined, "the replica count is the HPA's");
      // No build pod is a query server.
      for (const job of objects.filter((o) => o.kind === "Job")) {
        const jobLabels = job.spec.template.metadata.labels;
        const matches = Object.entries(service.spec.selector).every(([k, v]) => jobLabels[k] === v);
        assert.ok(!matches, `the Service selects the pods of Job ${job.metadata.name}`);
      }
    });

    test("tokens come from the Secret, flags from the ConfigMap, data from the pod's own volume", () => {
      for (const name of ["token_file", "read_token_file"]) {
        const path = flags.get(name);
        assert.ok(path, `--${name} not set`);
        const volume = volumeAt(path.slice(0, path.lastIndexOf("/")));
        assert.ok(volume.secret?.secretName, `--${name}: not on a Secret volume`);
      }
      assert.ok(volumeAt(flags.get("data_dir")).emptyDir, "--data_dir: not the pod's emptyDir");
      const init = pod.initContainers.find((c) => c.name === "fetch-versions");
      assert.equal(init.command[3], flags.get("data_dir"), "fetch-versions writes the data dir");
    });
  });
}

for (const overlay of overlays) {
  test(`${overlay}: every ConfigMap, key and claim a pod names exists; the only Secret is cmaps-tokens`, () => {
    const objects = rendered.get(overlay);
    const configMaps = new Map(objects.filter((o) => o.kind === "ConfigMap").map((o) => [o.metadata.name, o]));
    const claims = new Set(objects.filter((o) => o.kind === "PersistentVolumeClaim").map((o) => o.metadata.name));
    const pods = objects.flatMap((o) => (o.spec?.template?.spec ? [[`${o.kind} ${o.metadata.name}`, o.spec.template.spec]] : []));
    assert.ok(pods.length >= 7);
    for (const [owner, pod] of pods) {
      for (const volume of pod.volumes ?? []) {
        if (volume.configMap) assert.ok(configMaps.has(volume.configMap.name), `${owner}: ConfigMap ${volume.configMap.name}`);
        if (volume.persistentVolumeClaim) assert.ok(claims.has(volume.persistentVolumeClaim.claimName), `${owner}: claim`);
        if (volume.secret) assert.equal(volume.secret.secretName, "cmaps-tokens", `${owner}: Secret`);
      }
      for (const container of [...(pod.initContainers ?? []), ...pod.containers]) {
        for (const env of container.env ?? []) {
          const ref = env.valueFrom?.configMapKeyRef;
          if (ref) assert.ok(configMaps.get(ref.name)?.data?.[ref.key] !== undefined, `${owner}: ${ref.name}/${ref.key}`);
        }
        // A script run from a mounted ConfigMap is a key of that ConfigMap.
        if (container.command?.[0] === "sh") {
          const script = container.command[1];
          const mount = container.volumeMounts.find((m) => script.startsWith(`${m.mountPath}/`));
          const volume = pod.volumes.find((v) => v.name === mount?.name);
          const key = script.slice(mount.mountPath.length + 1);
          assert.ok(configMaps.get(volume?.configMap?.name)?.data?.[key], `${owner}: ${script} is in no mounted ConfigMap`);
        }
      }
    }
  });
}

describe("the container image", () => {
  const dockerfile = readRepoFile("deploy/Dockerfile");

  test("the runtime stage installs exactly the packages that own the libraries ldd lists", (t) => {
    let dpkg = true;
    try {
      execFileSync("dpkg", ["--version"], { stdio: "ignore" });
    } catch {
      dpkg = false;
    }
    if (!dpkg) return t.skip("no dpkg: not a Debian machine");
    // dpkg knows a library by the path its package ships: /lib or /usr/lib (merged
    // /usr), the name ldd shows or the file it links to. One dpkg -S for all of them
    // (each call reads the whole file database).
    const libraries = new Set();
    for (const binary of [serverBinary, cliBinary]) {
      const ldd = execFileSync("ldd", [binary], { encoding: "utf8" });
      for (const m of ldd.matchAll(/(\/\S+)\s+\(0x/g)) libraries.add(m[1]);
    }
    const candidatesOf = (path) => [...new Set([path, `/usr${path}`, path.replace(/^\/usr/, ""), realpathSync(path)])];
    const all = [...libraries].flatMap(candidatesOf);
    let output;
    try {
      output = execFileSync("dpkg-query", ["-S", ...all], { encoding: "utf8", stdio: ["ignore", "pipe", "ignore"] });
    } catch (e) {
      output = e.stdout; // exit 1 when some candidate is not known: expected
    }
    const owner = new Map();
    for (const line of output.split("\n")) {
      const m = line.match(/^([^:,\s]+)(?::[a-z0-9]+)?: (\S+)$/);
      if (m) owner.set(m[2], m[1]);
    }
    const needed = new Set();
    for (const path of libraries) {
      const found = candidatesOf(path).map((c) => owner.get(c)).find(Boolean);
      assert.ok(found, `no Debian package owns ${path}`);
      needed.add(found);
    }
    assert.deepEqual([...dockerRuntimePackages(dockerfile)].sort(), [...needed].sort());
  });

  test("it runs as the non-root user with /data, both binaries and no HEALTHCHECK", () => {
    const runtime = dockerfile.slice(dockerfile.search(/^FROM .* AS runtime/m));
    assert.match(runtime, /^USER 10001:10001$/m);
    assert.match(runtime, /^VOLUME \/data$/m);
    assert.match(runtime, /^ENTRYPOINT \["\/usr\/local\/bin\/cmaps-server"\]$/m);
    assert.match(runtime, /COPY --from=build \S*cmaps-server \S*\/cmaps \/usr\/local\/bin\//);
    assert.doesNotMatch(dockerfile, /^HEALTHCHECK/m);
    assert.match(dockerfile, /^FROM debian:bookworm AS build$/m);
    assert.match(dockerfile, /RUN bash setup.sh/);
    const flags = parseFlagfile(readRepoFile("deploy/server.flags"), "deploy/server.flags");
    assert.equal(flags.get("data_dir"), "/data");
    for (const overlay of overlays) {
      const { pod } = serverParts(rendered.get(overlay));
      assert.equal(pod.securityContext.runAsUser, 10001);
      assert.equal(pod.securityContext.fsGroup, 10001);
    }
  });
});

describe("one machine and single host", () => {
  test("compose and systemd wait longer than the drain before they kill", () => {
    const drain = Number(parseFlagfile(readRepoFile("deploy/server.flags"), "").get("grace_seconds"));
    const compose = parseYaml(readRepoFile("deploy/compose.yaml")).services["cmaps-server"];
    assert.ok(Number(compose.stop_grace_period.replace(/s$/, "")) > drain);
    const unit = parseUnit(readRepoFile("deploy/systemd/cmaps-server.service"));
    const systemdDrain = Number(parseFlagfile(readRepoFile("deploy/systemd/server.flags"), "").get("grace_seconds"));
    assert.ok(Number(unit.get("Service.TimeoutStopSec")) > systemdDrain);
    assert.equal(unit.get("Service.KillSignal"), "SIGTERM");
    assert.match(unit.get("Service.ExecStart"), /--flagfile=\/etc\/cmaps\/server.flags$/);
  });
});

describe("the systemd unit", () => {
  // systemd-analyze verify reads the unit as systemd would: unknown keys and bad
  // values are warnings on stderr, so any output is a failure. ExecStart must name an
  // executable that exists, hence a copy that points at the binary built here.
  function verify(unitText) {
    const dir = mkdtempSync(join(tmpdir(), "cmaps-unit-"));
    try {
      const file = join(dir, "cmaps-server.service");
      writeFileSync(file, unitText.replace("/usr/local/bin/cmaps-server", serverBinary));
      const run = spawnSync("systemd-analyze", ["verify", file], { encoding: "utf8" });
      return { status: run.status, output: `${run.stdout}${run.stderr}`.trim(), missing: run.error };
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  }

  test("systemd-analyze verify finds nothing to say about it, and does about a misspelt key", (t) => {
    const unit = readRepoFile("deploy/systemd/cmaps-server.service");
    const real = verify(unit);
    if (real.missing) return t.skip("no systemd-analyze");
    assert.deepEqual([real.status, real.output], [0, ""]);
    assert.match(verify(unit.replace("KillMode=", "KilMode=")).output, /Unknown key 'KilMode'/);
  });
});

describe("the running server", () => {
  test("started with the rendered ConfigMap's flags, it reports SERVING on every probe's service, then drains and exits 0", async () => {
    const { container, flags } = serverParts(rendered.get("deploy/k8s"));
    const dir = mkdtempSync(join(tmpdir(), "cmaps-deploy-"));
    try {
      const lines = [...flags].map(([k, v]) => `--${k}=${v}`);
      writeFileSync(join(dir, "server.flags"), lines.join("\n") + "\n");
      writeFileSync(join(dir, "write.token"), "write-secret\n");
      writeFileSync(join(dir, "read.token"), "read-secret\n");
      // The flagfile as mounted, then only what differs on a test machine (later flags
      // win in Abseil): a loopback port of its own, temporary paths.
      const server = await startServer(serverBinary, [
        `--flagfile=${join(dir, "server.flags")}`,
        "--listen=127.0.0.1:0",
        `--data_dir=${join(dir, "data")}`,
        `--token_file=${join(dir, "write.token")}`,
        `--read_token_file=${join(dir, "read.token")}`,
        "--grace_seconds=1",
      ]);
      const address = `127.0.0.1:${server.port}`;
      try {
        for (const probe of probes(container)) await waitForHealth(address, probe.service, "SERVING");
        await assert.rejects(healthCheck(address, "cmaps.v1.NoSuchService"), /NOT_FOUND/);
        // The clients' service config (docs/DEPLOY.md) parses, and round_robin over a
        // dns:/// target reaches the server.
        const config = readRepoFile("deploy/client-service-config.json");
        assert.equal(
          await healthCheck(`dns:///${address}`, "", { "grpc.service_config": config }),
          "SERVING",
        );
        // (A malformed retry policy is refused when the channel is made: the check bites.)
        assert.throws(
          () => healthCheck(address, "", { "grpc.service_config": config.replace('"0.1s"', '"0.1"') }),
          /initialBackoff/,
        );
      } finally {
        const exited = new Promise((resolve) => server.child.on("exit", (code) => resolve(code)));
        server.child.kill("SIGTERM");
        assert.equal(await exited, 0, server.stderr);
      }
      assert.match(server.stderr, /SIGTERM: draining for up to 1\.0 s/);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });
});

describe("the sharded build Jobs", () => {
  // The stages: the CLI's own list when it has one, else the Jobs' (the driver's
  // commands are then still checked against the Jobs).
  function cliStages() {
    try {
      return execFileSync(cliBinary, ["build", "--list-stages"], { encoding: "utf8", stdio: ["ignore", "pipe", "ignore"] });
    } catch {
      return null;
    }
  }
  const realStages = cliStages();

  function buildJobs(objects) {
    return objects
      .filter((o) => o.kind === "Job" && o.metadata.labels["cmaps/stage"] !== "publish")
      .sort((a, b) => Number(a.metadata.labels["cmaps/stage-order"]) - Number(b.metadata.labels["cmaps/stage-order"]));
  }

  // What each Job's pods run: [JOB_COMPLETION_INDEX or "unset", argv after "cmaps"].
  function jobInvocations(job) {
    const c = job.spec.template.spec.containers[0];
    const command = expandEnv(c.command, c.env);
    assert.equal(command[0], "cmaps", `${job.metadata.name}: runs cmaps from PATH`);
    const indexed = job.spec.completionMode === "Indexed";
    return Array.from({ length: job.spec.completions }, (_, k) => `${indexed ? k : "unset"}\t${command.slice(1).join(" ")}`);
  }

  for (const overlay of overlays) {
    test(`${overlay}: the Jobs run, stage by stage, exactly what deploy/sharded-build.sh runs`, () => {
      const jobs = buildJobs(rendered.get(overlay));
      const stageOf = (job) => {
        const c = job.spec.template.spec.containers[0].command;
        return c[c.indexOf("--stage") + 1];
      };
      const shardable = (job) => job.spec.completionMode === "Indexed";
      const jobStages = jobs.map((j) => `${stageOf(j)} ${shardable(j) ? "shardable" : "whole"}`).join("\n") + "\n";
      if (realStages !== null) assert.equal(jobStages, realStages, "the Jobs are not the CLI's stages");
      assert.equal(stageOf(jobs.at(-1)), "assemble", "the last Job assembles");
      // deploy/k8s/run-build.sh runs the Jobs in the order of their names.
      const all = rendered.get(overlay).filter((o) => o.kind === "Job");
      const byOrder = all.sort((a, b) => Number(a.metadata.labels["cmaps/stage-order"]) - Number(b.metadata.labels["cmaps/stage-order"]));
      const names = byOrder.map((j) => j.metadata.name);
      assert.deepEqual([...names].sort(), names, "Job names sort in stage order");
      assert.equal(byOrder.at(-1).metadata.labels["cmaps/stage"], "publish", "publish runs last");
      const sharded = jobs.filter(shardable);
      assert.ok(sharded.length > 0);
      const shards = sharded[0].spec.completions;
      for (const job of sharded) {
        const env = job.spec.template.spec.containers[0].env;
        assert.equal(job.spec.completions, shards, `${job.metadata.name}: completions`);
        assert.equal(env.find((e) => e.name === "CMAPS_SHARDS").value, String(shards), `${job.metadata.name}: --shards`);
      }
      for (const job of jobs.filter((j) => !shardable(j))) assert.equal(job.spec.completions, 1);
      // The driver's build flags and work dir, taken from the assemble Job.
      const last = jobs.at(-1).spec.template.spec.containers[0].command;
      const workDir = last[last.indexOf("--work-dir") + 1];
      const buildFlags = last.slice(2, last.indexOf("--work-dir"));

      const dir = mkdtempSync(join(tmpdir(), "cmaps-driver-"));
      try {
        const log = join(dir, "invocations");
        const fake = join(dir, "cmaps");
        writeFileSync(join(dir, "stages"), jobStages);
        writeFileSync(
          fake,
          `#!/usr/bin/env bash\n` +
            `if [[ "$*" == "build --list-stages" ]]; then cat '${join(dir, "stages")}'; exit 0; fi\n` +
            `printf '%s\\t%s\\n' "\${JOB_COMPLETION_INDEX-unset}" "$*" >> '${log}'\n`,
        );
        chmodSync(fake, 0o755);
        execFileSync("bash", [join(repoRoot, "deploy/sharded-build.sh"), "--cmaps", fake, "--shards", String(shards),
          "--parallel", "3", "--work-dir", workDir, "--", ...buildFlags], { stdio: ["ignore", "ignore", "pipe"] });
        const ran = readFileSync(log, "utf8").trim().split("\n");
        // Stage by stage (every process of a stage ends before the next starts), in
        // any order within a stage, as the pods of one Job.
        let at = 0;
        for (const job of jobs) {
          const expected = jobInvocations(job);
          assert.deepEqual(ran.slice(at, at + expected.length).sort(), expected.sort(), job.metadata.name);
          at += expected.length;
        }
        assert.equal(at, ran.length);
      } finally {
        rmSync(dir, { recursive: true, force: true });
      }
    });
  }

  test("the Jobs write to the work volume that the replicas read, where the replicas look", () => {
    const objects = rendered.get("deploy/k8s");
    const { pod } = serverParts(objects);
    const claimOf = (spec, mountPath) => {
      const mount = spec.containers.concat(spec.initContainers ?? []).flatMap((c) => c.volumeMounts).find((m) => m.mountPath === mountPath);
      return spec.volumes.find((v) => v.name === mount.name).persistentVolumeClaim;
    };
    const stageJob = (stage) => {
      const found = objects.filter((o) => o.kind === "Job" && o.metadata.labels["cmaps/stage"] === stage);
      assert.equal(found.length, 1, `one Job of stage ${stage}`);
      return found[0];
    };
    const publish = stageJob("publish").spec.template.spec;
    assert.equal(claimOf(publish, "/work").claimName, claimOf(pod, "/work").claimName);
    assert.equal(claimOf(pod, "/work").readOnly, true, "replicas mount the work volume read-only");
    findObject(objects, "PersistentVolumeClaim", claimOf(pod, "/work").claimName);
    const fetch = pod.initContainers.find((c) => c.name === "fetch-versions").command;
    assert.equal(publish.containers[0].command[3], fetch[2], "publish and fetch agree on the folder");
    const assemble = stageJob("assemble").spec.template.spec.containers[0].command;
    assert.equal(publish.containers[0].command[2], assemble[assemble.indexOf("--out") + 1], "publish takes assemble's --out");
  });
});
