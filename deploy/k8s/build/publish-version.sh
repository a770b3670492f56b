#!/bin/sh
# Publishes the snapshot that the assemble stage wrote as the next version of a
# collection on the shared work volume, where the replicas' init step
# (../base/fetch-versions.sh) finds it, then clears the build's work directory.
#   usage: publish-version.sh SNAPSHOT PUBLISHED_DIR COLLECTION [WORK_DIR_TO_CLEAR]
# The version file is written under a temporary name and renamed, so a reader never
# sees half a version; versions are never rewritten (v<8+ digits>.cmaps, as the
# server names them in its data directory).
set -eu
snapshot=$1
name=$3
dir=$2/collections/$name
if ! printf '%s\n' "$name" | grep -Eqx '[a-z0-9][a-z0-9_-]{0,63}'; then
  echo "publish-version: '$name' is not a collection name ([a-z0-9][a-z0-9_-]{0,63})" >&2
  exit 2
fi
# The snapshot is read whole and its checksums verified before anything is published.
if ! "${CMAPS:-cmaps}" stats --network "$snapshot" >/dev/null; then
  echo "publish-version: $snapshot is not a valid snapshot: nothing published" >&2
  exit 1
fi
mkdir -p "$dir"
last=$(ls "$dir" | grep -Ex 'v[0-9]{8,}\.cmaps' | sed 's/^v0*//; s/\.cmaps$//' | sort -n | tail -n 1)
next=$((${last:-0} + 1))
file=$(printf 'v%08d.cmaps' "$next")
cp "$snapshot" "$dir/$file.tmp-publish"
mv "$dir/$file.tmp-publish" "$dir/$file"
echo "publish-version: $name version $next: $dir/$file"
# The stage records are bound to this build's inputs: the next build starts afresh.
if [ $# -ge 4 ]; then
  rm -rf "$4/stages" "$snapshot"
fi
