#!/usr/bin/env bash
# Runs a sharded `cmaps build` on one machine exactly as the Jobs of deploy/k8s/build
# run it on a cluster: for each stage that `cmaps build --list-stages` prints, in its
# order, a shardable stage runs as N separate processes, process K with
# JOB_COMPLETION_INDEX=K (as pod K of an Indexed Job with N completions), and a whole
# stage runs as one process; a stage starts when every process of the one before has
# succeeded. Every process runs
#   CMAPS build BUILD_FLAGS... --work-dir DIR --stage NAME [--shards N]
# which is, word for word, the command of that stage's Job (tests/deploy checks it).
#
# usage: deploy/sharded-build.sh [--cmaps BIN] [--shards N] [--parallel P] [--dry-run]
#                                --work-dir DIR -- BUILD_FLAGS...
#   --cmaps BIN    the cmaps binary (default: build/bin/cmaps of this repository)
#   --shards N     processes per shardable stage (default 4)
#   --parallel P   processes of one stage running at once (default N; a Job's
#                  parallelism)
#   --dry-run      print the commands, one a line, instead of running them
# BUILD_FLAGS are the flags of `cmaps build` that name the inputs and the output, e.g.
#   -- --shapes meshes/ --out net.cmaps
# Exit status: 0 when every stage succeeded, 1 when a process failed (the failed
# stage and shards are named; later stages do not run), 2 on a usage error.
set -euo pipefail

usage() {
  sed -n '/^# usage:/,/^#   -- --shapes/p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
fail_usage() {
  echo "sharded-build: $*" >&2
  usage
}

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cmaps=$repo/build/bin/cmaps
shards=4
parallel=
dry_run=0
work_dir=
while (($#)); do
  case $1 in
    --cmaps) cmaps=${2:?}; shift 2 ;;
    --shards) shards=${2:?}; shift 2 ;;
    --parallel) parallel=${2:?}; shift 2 ;;
    --work-dir) work_dir=${2:?}; shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    --) shift; break ;;
    -h | --help) usage ;;
    *) fail_usage "unknown option '$1' (build flags go after --)" ;;
  esac
done
build_flags=("$@")
[[ -n $work_dir ]] || fail_usage "--work-dir is required"
((${#build_flags[@]})) || fail_usage "no build flags after -- (e.g. -- --shapes DIR --out net.cmaps)"
[[ $shards =~ ^[1-9][0-9]*$ ]] || fail_usage "--shards: a positive count, not '$shards'"
parallel=${parallel:-$shards}
[[ $parallel =~ ^[1-9][0-9]*$ ]] || fail_usage "--parallel: a positive count, not '$parallel'"

# The stages, "<name> <shardable|whole>" a line, in the order they run.
stage_list=$("$cmaps" build --list-stages) || {
  echo "sharded-build: '$cmaps build --list-stages' failed" >&2
  exit 1
}
names=()
kinds=()
while read -r name kind extra; do
  [[ -z $name ]] && continue
  if [[ ! $name =~ ^[a-z][a-z0-9_]*$ || ! $kind =~ ^(shardable|whole)$ || -n $extra ]]; then
    echo "sharded-build: unexpected line from --list-stages: '$name $kind $extra'" >&2
    exit 1
  fi
  names+=("$name")
  kinds+=("$kind")
done <<<"$stage_list"
((${#names[@]})) || { echo "sharded-build: --list-stages listed no stage" >&2; exit 1; }

# Runs the processes of one stage, at most $parallel at once, and waits for all of them
# (a Job runs its remaining pods after one fails; here the stage fails as a whole).
run_stage() {
  local name=$1 count=$2 indexed=$3
  shift 3
  local -a command=("$@")
  local -A shard_of=()
  local -a failed=()
  local next=0 pid status
  while ((next < count || ${#shard_of[@]})); do
    while ((next < count && ${#shard_of[@]} < parallel)); do
      if ((indexed)); then
        JOB_COMPLETION_INDEX=$next "${command[@]}" &
      else
        (unset JOB_COMPLETION_INDEX && exec "${command[@]}") &
      fi
      shard_of[$!]=$next
      next=$((next + 1))
    done
    status=0
    wait -n -p pid "${!shard_of[@]}" || status=$?
    if ((status != 0)); then failed+=("${shard_of[$pid]}"); fi
    unset "shard_of[$pid]"
  done
  if ((${#failed[@]})); then
    echo "sharded-build: stage $name failed (shards ${failed[*]} of $count)" >&2
    return 1
  fi
}

for k in "${!names[@]}"; do
  name=${names[$k]}
  command=("$cmaps" build "${build_flags[@]}" --work-dir "$work_dir" --stage "$name")
  count=1
  indexed=0
  if [[ ${kinds[$k]} == shardable ]]; then
    command+=(--shards "$shards")
    count=$shards
    indexed=1
  fi
  if ((dry_run)); then
    for ((index = 0; index < count; index++)); do
      if ((indexed)); then printf 'JOB_COMPLETION_INDEX=%d ' "$index"; fi
      printf '%q ' "${command[@]}"
      printf '\n'
    done
    continue
  fi
  echo "sharded-build: stage $name (${kinds[$k]}, $count process(es))" >&2
  start=$SECONDS
  run_stage "$name" "$count" "$indexed" "${command[@]}" || exit 1
  echo "sharded-build: stage $name done in $((SECONDS - start)) s" >&2
done
