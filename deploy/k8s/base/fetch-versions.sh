#!/bin/sh
# The init step of every query replica: copies the newest --keep_versions versions of
# every published collection from the shared work volume (mounted read-only) into the
# pod's own data directory, each file under a temporary name and then renamed, so the
# server only ever sees whole versions.
#   usage: fetch-versions.sh PUBLISHED_DIR DATA_DIR FLAGFILE
# A replica's versions never change while it runs: a new version reaches the replicas
# by a rollout (new pods fetch it, old pods drain), docs/DEPLOY.md says why.
set -eu
published=$1/collections
data=$2/collections
keep=$(sed -n 's/^[[:space:]]*--keep_versions=\([0-9][0-9]*\)[[:space:]]*$/\1/p' "$3" | tail -n 1)
keep=${keep:-2}
mkdir -p "$data"
if [ ! -d "$published" ]; then
  echo "fetch-versions: $published does not exist: no collection published yet"
  exit 0
fi
for dir in "$published"/*/; do
  [ -d "$dir" ] || continue
  name=$(basename "$dir")
  # The server's collection names (server/collection_store.h); others are left out.
  if ! printf '%s\n' "$name" | grep -Eqx '[a-z0-9][a-z0-9_-]{0,63}'; then
    echo "fetch-versions: skipping $name: not a collection name" >&2
    continue
  fi
  mkdir -p "$data/$name"
  for file in $(ls "$dir" | grep -Ex 'v[0-9]{8,}\.cmaps' | sort -V | tail -n "$keep"); do
    if [ ! -f "$data/$name/$file" ]; then
      # ".tmp-" marks a temporary that the server removes at start (collection_store).
      cp "$dir$file" "$data/$name/$file.tmp-fetch"
      mv "$data/$name/$file.tmp-fetch" "$data/$name/$file"
    fi
    echo "fetch-versions: $name/$file"
  done
done
