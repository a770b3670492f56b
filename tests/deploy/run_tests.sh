#!/usr/bin/env bash
# ctest's deploy_test: the node tests of tests/deploy (*.test.mjs). They need node, the
# pinned node packages and kubectl that `bash .ci/deploy-checks` installs (CI runs it
# before ctest); without them the test is skipped (exit 77) and says how to get them.
set -euo pipefail
dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
skip() {
  echo "deploy_test skipped: $* (bash .ci/deploy-checks installs it)"
  exit 77
}
command -v node >/dev/null || skip "no node"
stamp=$dir/node_modules/.cmaps-lock.sha256
[[ -f $stamp && $(cat "$stamp") == $(sha256sum "$dir/package-lock.json" | cut -d' ' -f1) ]] ||
  skip "tests/deploy/node_modules missing or not from package-lock.json"
command -v kubectl >/dev/null || [[ -x $dir/.tools/kubectl ]] || skip "no kubectl"
exec node --test "$dir"/*.test.mjs
