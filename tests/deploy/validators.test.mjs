// The offline validators reject what they are there to reject (a validator that
// passes everything would make .ci/deploy-checks green for any manifest): each broken
// copy of a real deploy/ file below must fail, naming the fault, and the real file
// must pass.
import assert from "node:assert/strict";
import { before, describe, test } from "node:test";
import { composeErrors, dockerfileErrors } from "./lib/files.mjs";
import { findObject, render } from "./lib/render.mjs";
import { validateObjects } from "./lib/schema.mjs";
import { readRepoFile } from "./lib/sources.mjs";

const objects = render("deploy/k8s/base");
const deployment = findObject(objects, "Deployment", "cmaps-server");

function brokenDeployment(edit) {
  const copy = structuredClone(deployment);
  edit(copy, copy.spec.template.spec);
  return copy;
}

describe("Kubernetes API schema", () => {
  const cases = [
    ["a field that does not exist", (d, pod) => { pod.terminationGracePeriod = 30; }, /terminationGracePeriod/],
    ["a misspelt probe field", (d, pod) => { pod.containers[0].readinessProbe.grpc.servce = "x"; }, /servce/],
    ["a string where an integer goes", (d, pod) => { pod.containers[0].startupProbe.failureThreshold = "120"; }, /startupProbe\/failureThreshold must be integer/],
    ["a missing required field", (d, pod) => { delete pod.containers[0].name; }, /containers\/0 must have required property name/],
    ["an enum value that does not exist", (d) => { d.spec.strategy.type = "Rolling"; }, /strategy\/type must be equal to one of the allowed values/],
  ];
  // One validation of all the cases at once (a type-check program costs seconds), each
  // case's messages told apart by its origin.
  const inputs = [["the real Deployment", deployment], ...cases.map(([what, edit]) => [what, brokenDeployment(edit)])];
  inputs.push(["an unknown kind", { apiVersion: "apps/v1", kind: "Deploymnet", metadata: { name: "x" } }]);
  let errors;
  before(async () => {
    errors = await validateObjects(inputs.map(([, o]) => o), inputs.map(([what]) => what));
  });
  const errorsOf = (what) =>
    errors.filter((e) => e.startsWith(`${what}: `)).map((e) => e.slice(what.length + 2)).join("\n");

  test("the real Deployment passes", () => {
    assert.equal(errorsOf("the real Deployment"), "");
  });
  for (const [what, , message] of cases) {
    test(`rejects ${what}`, () => {
      assert.match(errorsOf(what), message);
    });
  }
  test("rejects a kind that the API does not have", () => {
    assert.match(errorsOf("an unknown kind"), /not a Kubernetes API kind/);
  });
});

describe("compose spec and Dockerfile lint", () => {
  const compose = readRepoFile("deploy/compose.yaml");
  const dockerfile = readRepoFile("deploy/Dockerfile");
  test("the real files pass", () => {
    assert.deepEqual(composeErrors(compose), []);
    assert.deepEqual(dockerfileErrors(dockerfile), []);
  });
  test("a misspelt compose key fails", () => {
    assert.match(composeErrors(compose.replace("stop_grace_period:", "stop_grace_perod:")).join("\n"), /stop_grace_perod/);
  });
  test("a compose value of the wrong type fails", () => {
    assert.ok(composeErrors(compose.replace("read_only: true", "read_only: [yes]")).length > 0);
  });
  test("a broken Dockerfile instruction fails", () => {
    assert.match(dockerfileErrors(dockerfile.replace("ENTRYPOINT [", "ENTRYPOIN [")).join("\n"), /Unknown instruction/);
    assert.ok(dockerfileErrors(dockerfile.replace("USER 10001:10001", "USER")).length > 0);
  });
});
