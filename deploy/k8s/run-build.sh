#!/usr/bin/env bash
# Builds a collection on a cluster with the Jobs of deploy/k8s/build, then rolls the
# query replicas out so that they serve the new version (docs/DEPLOY.md, "Building a
# collection"):
#   1. deletes the build Jobs of the last run, applies the overlay (the Jobs are
#      created suspended; the Deployment and the ConfigMaps are left as they are when
#      unchanged);
#   2. resumes the Jobs one at a time in the order of their names (cmaps-build-NN-...),
#      each after the one before has completed; a failed Job stops the run (its pods'
#      logs: kubectl -n NS logs job/NAME);
#   3. restarts the Deployment: new pods fetch the published versions, become ready,
#      and only then do old pods drain (maxUnavailable 0).
# usage: deploy/k8s/run-build.sh [-n NAMESPACE] [--timeout SECONDS] OVERLAY_DIR
#   -n NAMESPACE        the overlay's namespace (default cmaps)
#   --timeout SECONDS   longest a Job, or the rollout, may take (default 21600)
# Exit status: 0 when the new version is published and served, 1 when a Job failed or
# timed out, 2 on a usage error.
set -euo pipefail
namespace=cmaps
timeout=21600
poll=${CMAPS_RUN_BUILD_POLL_SECONDS:-10}
overlay=
while (($#)); do
  case $1 in
    -n) namespace=${2:?}; shift 2 ;;
    --timeout) timeout=${2:?}; shift 2 ;;
    -h | --help) sed -n '/^# usage:/,/^#   --timeout/p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2 ;;
    -*) echo "run-build: unknown option '$1'" >&2; exit 2 ;;
    *) [[ -z $overlay ]] || { echo "run-build: one overlay only" >&2; exit 2; }; overlay=$1; shift ;;
  esac
done
[[ -n $overlay ]] || { echo "usage: run-build.sh [-n NAMESPACE] [--timeout SECONDS] OVERLAY_DIR" >&2; exit 2; }
[[ $timeout =~ ^[1-9][0-9]*$ ]] || { echo "run-build: --timeout: seconds, not '$timeout'" >&2; exit 2; }
k=(kubectl -n "$namespace")
selector=app.kubernetes.io/component=build

"${k[@]}" delete jobs -l "$selector" --ignore-not-found --wait
kubectl apply -k "$overlay"
jobs=$("${k[@]}" get jobs -l "$selector" -o name | sort)
[[ -n $jobs ]] || { echo "run-build: the overlay made no build Job" >&2; exit 1; }

# Complete or Failed, from the Job's conditions, or "" while it runs.
state() {
  "${k[@]}" get "$1" -o jsonpath='{range .status.conditions[?(@.status=="True")]}{.type}{"\n"}{end}' |
    grep -Ex 'Complete|Failed' | head -n 1 || true
}

for job in $jobs; do
  echo "run-build: $job" >&2
  "${k[@]}" patch "$job" --type=merge -p '{"spec":{"suspend":false}}' >/dev/null
  start=$SECONDS
  while :; do
    case $(state "$job") in
      Complete) break ;;
      Failed)
        echo "run-build: $job failed: kubectl -n $namespace logs $job" >&2
        exit 1 ;;
    esac
    if ((SECONDS - start > timeout)); then
      echo "run-build: $job still running after $timeout s" >&2
      exit 1
    fi
    sleep "$poll"
  done
  echo "run-build: $job complete in $((SECONDS - start)) s" >&2
done

"${k[@]}" rollout restart deployment/cmaps-server
"${k[@]}" rollout status deployment/cmaps-server --timeout="${timeout}s"
echo "run-build: published and served" >&2
