#!/usr/bin/env bash
# check.sh OLD_BIN NEW_BIN [COUNT] - the answers of two builds of colimpact
# to the same random solve requests (gen_requests.py), compared value by
# value (compare.py).  Run it before and after a refactoring: build the old
# commit into one directory, the new into another.  For the whole
# integration suite, record each build's exchanges with
#   COLIMPACT_RECORD=FILE COLIMPACT_BIN=... make check
# and compare the two files with `compare.py suite OLD NEW`.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
old=$1 new=$2 count=${3:-1000}
work=$(mktemp -d "${TMPDIR:-/tmp}/colimpact-golden.XXXXXX")
trap 'rm -rf "$work"' EXIT
python3 "$here/gen_requests.py" "$count" > "$work/requests.jsonl"
"$old" batch "$work/requests.jsonl" > "$work/old.jsonl" || true
"$new" batch "$work/requests.jsonl" > "$work/new.jsonl" || true
python3 "$here/compare.py" batch "$work/old.jsonl" "$work/new.jsonl"
