// The scripts that move versions (deploy/k8s/build/publish-version.sh, run by the
// publish Job; deploy/k8s/base/fetch-versions.sh, the replicas' init step) and the
// local sharded driver's failure path, run here on temporary folders; then the whole
// way a version takes in the cluster: cmaps build -> publish -> fetch -> a server
// started with the ConfigMap's flags serves it.
import assert from "node:assert/strict";
import { execFileSync, spawnSync } from "node:child_process";
import { chmodSync, existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { after, describe, test } from "node:test";
import { startServer, waitForHealth } from "./lib/health.mjs";
import { repoRoot } from "./lib/render.mjs";

const publish = join(repoRoot, "deploy/k8s/build/publish-version.sh");
const fetch = join(repoRoot, "deploy/k8s/base/fetch-versions.sh");
const flagfile = join(repoRoot, "deploy/k8s/base/server.flags");
const serverBinary = process.env.CMAPS_SERVER_BINARY ?? join(repoRoot, "build/bin/cmaps-server");
const cliBinary = process.env.CMAPS_CLI_BINARY ?? join(repoRoot, "build/bin/cmaps");
const makeCollection =
  process.env.CMAPS_TEST_COLLECTION_BINARY ?? join(repoRoot, "build/tests/python_test_collection");

const scratch = mkdtempSync(join(tmpdir(), "cmaps-deploy-scripts-"));
after(() => rmSync(scratch, { recursive: true, force: true }));
let folders = 0;
const folder = () => {
  const dir = join(scratch, String(folders++));
  mkdirSync(dir, { recursive: true });
  return dir;
};

function sh(script, args, env = {}) {
  return spawnSync("sh", [script, ...args], { encoding: "utf8", env: { ...process.env, ...env } });
}

describe("publish-version.sh", () => {
  test("publishes versions 1, 2, ... atomically and clears the build's work", () => {
    const dir = folder();
    const published = join(dir, "published");
    for (const [k, text] of ["first", "second"].entries()) {
      mkdirSync(join(dir, "build", "stages", "preprocess"), { recursive: true });
      writeFileSync(join(dir, "build", "collection.cmaps"), text);
      const run = sh(publish, [join(dir, "build", "collection.cmaps"), published, "alpha", join(dir, "build")], { CMAPS: "true" });
      assert.equal(run.status, 0, run.stderr);
      assert.match(run.stdout, new RegExp(`alpha version ${k + 1}:`));
      assert.ok(!existsSync(join(dir, "build", "stages")), "stage records cleared");
      assert.ok(!existsSync(join(dir, "build", "collection.cmaps")), "snapshot moved out");
    }
    const versions = join(published, "collections", "alpha");
    assert.deepEqual(readdirSync(versions).sort(), ["v00000001.cmaps", "v00000002.cmaps"]);
    assert.equal(readFileSync(join(versions, "v00000002.cmaps"), "utf8"), "second");
  });

  test("publishes nothing when the snapshot does not verify, or the name is no collection name", () => {
    const dir = folder();
    writeFileSync(join(dir, "collection.cmaps"), "not a snapshot");
    const bad = sh(publish, [join(dir, "collection.cmaps"), join(dir, "published"), "alpha"], { CMAPS: "false" });
    assert.equal(bad.status, 1);
    assert.match(bad.stderr, /not a valid snapshot: nothing published/);
    assert.ok(!existsSync(join(dir, "published")));
    const name = sh(publish, [join(dir, "collection.cmaps"), join(dir, "published"), "../etc"], { CMAPS: "true" });
    assert.equal(name.status, 2);
    assert.ok(!existsSync(join(dir, "published")));
    assert.ok(existsSync(join(dir, "collection.cmaps")), "a refused snapshot is kept");
  });
});

describe("fetch-versions.sh", () => {
  test("copies the newest --keep_versions versions of every collection, whole, and again idempotently", () => {
    const dir = folder();
    const put = (name, file, text) => {
      mkdirSync(join(dir, "published", "collections", name), { recursive: true });
      writeFileSync(join(dir, "published", "collections", name, file), text);
    };
    for (const v of ["v00000001.cmaps", "v00000002.cmaps", "v00000010.cmaps"]) put("alpha", v, v);
    put("alpha", "v00000011.cmaps.tmp-publish", "half");
    put("beta", "v00000001.cmaps", "b1");
    put("Not_A_Name", "v00000001.cmaps", "x");
    const flags = join(dir, "server.flags");
    writeFileSync(flags, readFileSync(flagfile, "utf8").replace(/^--keep_versions=.*$/m, "--keep_versions=2"));
    for (let run = 0; run < 2; run++) {
      const result = sh(fetch, [join(dir, "published"), join(dir, "data"), flags]);
      assert.equal(result.status, 0, result.stderr);
      assert.match(result.stderr, /skipping Not_A_Name/);
    }
    const data = join(dir, "data", "collections");
    assert.deepEqual(readdirSync(data).sort(), ["alpha", "beta"]);
    assert.deepEqual(readdirSync(join(data, "alpha")).sort(), ["v00000002.cmaps", "v00000010.cmaps"]);
    assert.equal(readFileSync(join(data, "alpha", "v00000010.cmaps"), "utf8"), "v00000010.cmaps");
    assert.deepEqual(readdirSync(join(data, "beta")), ["v00000001.cmaps"]);
  });

  test("with nothing published yet, the replica starts with no collection", () => {
    const dir = folder();
    const result = sh(fetch, [join(dir, "published"), join(dir, "data"), flagfile]);
    assert.equal(result.status, 0, result.stderr);
    assert.deepEqual(readdirSync(join(dir, "data", "collections")), []);
  });
});

describe("sharded-build.sh", () => {
  test("a failing shard fails its stage, names it, and no later stage runs", () => {
    const dir = folder();
    const fake = join(dir, "cmaps");
    writeFileSync(
      fake,
      `#!/usr/bin/env bash
if [[ "$*" == "build --list-stages" ]]; then printf 'one shardable\\ntwo whole\\n'; exit 0; fi
echo "$JOB_COMPLETION_INDEX $*" >> '${join(dir, "log")}'
[[ "$*" == *"--stage one"* && $JOB_COMPLETION_INDEX == 2 ]] && exit 3
exit 0
`,
    );
    chmodSync(fake, 0o755);
    const run = spawnSync("bash", [join(repoRoot, "deploy/sharded-build.sh"), "--cmaps", fake, "--shards", "3",
      "--work-dir", join(dir, "work"), "--", "--shapes", "in", "--out", "out.cmaps"], { encoding: "utf8" });
    assert.equal(run.status, 1);
    assert.match(run.stderr, /stage one failed \(shards 2 of 3\)/);
    const log = readFileSync(join(dir, "log"), "utf8");
    assert.equal(log.trim().split("\n").length, 3);
    assert.doesNotMatch(log, /--stage two/);
  });

  test("usage errors exit 2", () => {
    for (const args of [["--shards", "0", "--work-dir", "w", "--", "--shapes", "x"], ["--work-dir", "w"], ["--", "--shapes", "x"]]) {
      const run = spawnSync("bash", [join(repoRoot, "deploy/sharded-build.sh"), ...args], { encoding: "utf8" });
      assert.equal(run.status, 2, args.join(" "));
    }
  });
});

describe("run-build.sh, against a stand-in kubectl", () => {
  // The stand-in logs every call and answers what the script asks: the Jobs (listed
  // out of order), and each Job's conditions: running on the first look, then
  // Complete, or Failed for $FAIL_JOB.
  function fakeKubectl(dir) {
    const fake = join(dir, "kubectl");
    writeFileSync(
      fake,
      `#!/usr/bin/env bash
echo "$*" >> '${join(dir, "log")}'
if [[ "$*" == "-n cmaps get jobs -l app.kubernetes.io/component=build -o name" ]]; then
  printf 'job.batch/cmaps-build-03-c\njob.batch/cmaps-build-01-a\njob.batch/cmaps-build-02-b\n'
elif [[ $3 == get && $4 == job.batch/* ]]; then
  seen='${dir}'/seen-\${4#job.batch/}
  if [[ -f $seen ]]; then
    [[ \${4#job.batch/} == "\${FAIL_JOB:-}" ]] && printf 'FailureTarget\nFailed\n' || printf 'SuccessCriteriaMet\nComplete\n'
  fi
  touch "$seen"
fi
`,
    );
    chmodSync(fake, 0o755);
    return { PATH: `${dir}:${process.env.PATH}`, CMAPS_RUN_BUILD_POLL_SECONDS: "0" };
  }
  const runBuild = join(repoRoot, "deploy/k8s/run-build.sh");

  test("applies the overlay, runs the Jobs one by one in name order, then rolls the replicas", () => {
    const dir = folder();
    const run = spawnSync("bash", [runBuild, "deploy/k8s/overlays/large"], { encoding: "utf8", env: { ...process.env, ...fakeKubectl(dir) } });
    assert.equal(run.status, 0, run.stderr);
    const calls = readFileSync(join(dir, "log"), "utf8").trim().split("\n");
    const patch = (job) => `-n cmaps patch job.batch/${job} --type=merge -p {"spec":{"suspend":false}}`;
    const get = (job) => `-n cmaps get job.batch/${job} -o jsonpath={range .status.conditions[?(@.status=="True")]}{.type}{"\\n"}{end}`;
    assert.deepEqual(calls, [
      "-n cmaps delete jobs -l app.kubernetes.io/component=build --ignore-not-found --wait",
      "apply -k deploy/k8s/overlays/large",
      "-n cmaps get jobs -l app.kubernetes.io/component=build -o name",
      ...["cmaps-build-01-a", "cmaps-build-02-b", "cmaps-build-03-c"].flatMap((j) => [patch(j), get(j), get(j)]),
      "-n cmaps rollout restart deployment/cmaps-server",
      "-n cmaps rollout status deployment/cmaps-server --timeout=21600s",
    ]);
  });

  test("a failed Job stops the run: no later Job starts, the replicas are not rolled", () => {
    const dir = folder();
    const env = { ...process.env, ...fakeKubectl(dir), FAIL_JOB: "cmaps-build-02-b" };
    const run = spawnSync("bash", [runBuild, "overlay"], { encoding: "utf8", env });
    assert.equal(run.status, 1);
    assert.match(run.stderr, /cmaps-build-02-b failed/);
    const log = readFileSync(join(dir, "log"), "utf8");
    assert.doesNotMatch(log, /cmaps-build-03-c|rollout/);
  });
});

describe("a version's way through the cluster, on this machine", () => {
  test("cmaps build -> publish -> fetch -> the replica serves it", async (t) => {
    if (!existsSync(makeCollection)) return t.skip(`no ${makeCollection}`);
    const dir = folder();
    execFileSync(makeCollection, [join(dir, "input"), "4"], { stdio: "ignore" });
    mkdirSync(join(dir, "bin"));
    execFileSync("ln", ["-s", cliBinary, join(dir, "bin", "cmaps")]);
    const env = { PATH: `${join(dir, "bin")}:${process.env.PATH}` };
    const snapshot = join(dir, "work", "build", "collection.cmaps");
    mkdirSync(join(dir, "work", "build"), { recursive: true });
    for (let k = 0; k < 3; k++) {
      execFileSync(cliBinary, ["build", "--shapes", join(dir, "input", "shapes"), "--initial-maps",
        join(dir, "input", "initial_maps.csv"), "--samples", "64", "--out", snapshot, "--quiet"], { stdio: "ignore" });
      const run = sh(publish, [snapshot, join(dir, "work", "published"), "figures", join(dir, "work", "build")], env);
      assert.equal(run.status, 0, run.stderr);
    }
    const fetched = sh(fetch, [join(dir, "work", "published"), join(dir, "data"), flagfile]);
    assert.equal(fetched.status, 0, fetched.stderr);
    assert.deepEqual(readdirSync(join(dir, "data", "collections", "figures")), ["v00000002.cmaps", "v00000003.cmaps"]);

    writeFileSync(join(dir, "write.token"), "w\n");
    writeFileSync(join(dir, "read.token"), "r\n");
    const server = await startServer(serverBinary, [`--flagfile=${flagfile}`, "--listen=127.0.0.1:0",
      `--data_dir=${join(dir, "data")}`, `--token_file=${join(dir, "write.token")}`,
      `--read_token_file=${join(dir, "read.token")}`, "--grace_seconds=1"]);
    try {
      const address = `127.0.0.1:${server.port}`;
      await waitForHealth(address, "cmaps.v1.Maps", "SERVING");
      // The replica serves the versions it fetched (2 and 3), not the older one.
      const stats = (version) =>
        spawnSync(cliBinary, ["--server", address, "--token-file", join(dir, "read.token"), "stats",
          "--collection", "figures", "--version", String(version), "--json"], { encoding: "utf8" });
      for (const version of [2, 3]) {
        const run = stats(version);
        assert.equal(run.status, 0, run.stderr);
        assert.match(run.stdout, /"shapes": 4/);
      }
      const gone = stats(1);
      assert.equal(gone.status, 1);
      assert.match(gone.stderr, /FAILED_PRECONDITION.*version 1 .*is gone \(current: 3\)/);
    } finally {
      const exited = new Promise((resolve) => server.child.on("exit", resolve));
      server.child.kill("SIGTERM");
      assert.equal(await exited, 0);
    }
    assert.match(server.stderr, /serving 1 collection\(s\)/);
  });
});
