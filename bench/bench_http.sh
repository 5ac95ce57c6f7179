#!/usr/bin/env bash
# bench_http.sh - HTTP throughput and latency of `colimpact serve` (make bench).
#
# Starts the server on loopback (--threads 2, --port 0, a temporary --db),
# then runs wrk against it, DURATION seconds at CONNECTIONS connections for:
#   1. a cached solve   (one first-order request, warmed first: every answer a hit),
#      then a cached boundary lookup and a cached design query (likewise)
#   2. uncached solves  (m = 1 + k*1e-7, every request distinct: solve + store),
#                       "history":0
#   3. GET /healthz     (the server's own overhead)
# then stops it (SIGTERM) and starts a second server, same flags, on a fresh
# cache for
#   4. uncached solves with the default history (400 samples), after which
#      that server is stopped with SIGTERM (it drains its cache writes) and
#      the cache growth per answer is measured: the size of the cache file
#      and its -wal over the rows of the table `results` (python3's sqlite3).
# The server and wrk share this machine's cores (wrk -t$WRK_THREADS, default
# 1), so the numbers are for both on the same 2 cores.  Targets:
#   cached solve, boundary, design  >= 20,000 req/s, p99 < 5 ms, 0 errors
#   uncached, history 0        >= 0.3 x this run's /healthz req/s, p99 < 50 ms, 0 errors
#   uncached, default history  >= 0.05 x this run's /healthz req/s, p99 < 50 ms, 0 errors
#   cache growth               at most 25 KB (25,000 bytes) per default-history answer
#
# Environment: COLIMPACT_BIN (default build/colimpact), DURATION (10),
# CONNECTIONS (50), WRK_THREADS (1), SERVER_THREADS (2), BENCH_STRICT=1 to
# exit 1 when a target is missed (otherwise the exit status only says whether
# the bench ran).  The server is stopped on any exit (trap).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
bin=${COLIMPACT_BIN:-$top/build/colimpact}
duration=${DURATION:-10}
conns=${CONNECTIONS:-50}
wrk_threads=${WRK_THREADS:-1}
server_threads=${SERVER_THREADS:-2}
python=${PYTHON:-python3}
export BENCH_DIR="$here" WRK_THREADS="$wrk_threads"

if ! command -v wrk >/dev/null 2>&1; then
    echo "bench_http: wrk is not installed (Debian package wrk: apt-get install wrk)" >&2
    exit 1
fi
if [ ! -x "$bin" ]; then
    echo "bench_http: no executable $bin (make all)" >&2
    exit 1
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/colimpact-bench.XXXXXX")
wrk_pid=""
# shellcheck source=../tools/serve_lib.sh
. "$(dirname "$0")/../tools/serve_lib.sh"
stop_server() { serve_stop bench_http; }
cleanup() {
    local rc=$?
    if [ -n "$wrk_pid" ]; then
        kill -TERM "$wrk_pid" 2>/dev/null || true
        wait "$wrk_pid" 2>/dev/null || true
    fi
    stop_server
    rm -rf "$work"
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# A server on the cache file $1 with the log $2; sets server_pid and url.
start_server() {
    serve_start bench_http "$bin" "$1" "$2" "$work/server.out" --threads "$server_threads"
}
start_server "$work/bench.db" "$work/server.log"

cached_body='{"model":"first_order","params":{"m":6,"v":1,"e":0.01,"alpha":0},"options":{"history":0}}'
boundary_body='{"e":0.01,"alpha":0,"v":0.1}'
design_body='{"physical":{"E":70e9,"rho":2700,"A":7.54e-5,"r":8.49e-3,"L":1.0,"mass":50,"imperfection":1e-3},"target":"no_collapse"}'
# Warm the cache: the second answer must be a hit.
warm() { # path body
    for _ in 1 2; do
        code=$(curl -sS -o "$work/warm.json" -D "$work/warm.head" -w '%{http_code}' \
            -H 'Content-Type: application/json' --data-binary "$2" "$url$1")
        if [ "$code" != 200 ]; then
            echo "bench_http: warm-up of $1 answered $code:" >&2
            cat "$work/warm.json" >&2
            exit 1
        fi
    done
    if ! grep -qi '^x-cache: *hit' "$work/warm.head"; then
        echo "bench_http: warning: the repeated warm-up of $1 was not a cache hit" >&2
    fi
}
warm /v1/solve "$cached_body"
warm /v1/boundary "$boundary_body"
warm /v1/design "$design_body"

cores=$(nproc 2>/dev/null || echo '?')
echo "== HTTP bench: $url, server --threads $server_threads, wrk -t$wrk_threads -c$conns -d${duration}s --latency"
echo "   (server and wrk share this machine's $cores cores; solve bodies have \"history\":0 but in"
echo "   uncached_hist, which runs on a second server with a fresh cache)"

declare -A rps p50 p99 reqs non2xx sockerr
run() { # name script path
    local name=$1 script=$2 path=$3 out
    echo
    echo "-- $name: $path"
    # In the background, so that a signal to this script is handled at once
    # (bash runs traps only between foreground commands).
    wrk -t"$wrk_threads" -c"$conns" -d"${duration}s" --latency -s "$here/$script" "$url$path" \
        >"$work/$name.wrk" 2>&1 &
    wrk_pid=$!
    if ! wait "$wrk_pid"; then
        wrk_pid=""
        cat "$work/$name.wrk"
        echo "bench_http: wrk failed on $name" >&2
        exit 1
    fi
    wrk_pid=""
    out=$(cat "$work/$name.wrk")
    echo "$out" | grep -v '^BENCH '
    local line
    line=$(echo "$out" | grep '^BENCH ' | tail -n 1)
    if [ -z "$line" ]; then
        echo "bench_http: no summary line from wrk for $name" >&2
        exit 1
    fi
    get() { echo "$line" | tr ' ' '\n' | sed -n "s/^$1=//p"; }
    rps[$name]=$(get rps)
    p50[$name]=$(get p50_ms)
    p99[$name]=$(get p99_ms)
    reqs[$name]=$(get requests)
    non2xx[$name]=$(get non2xx)
    sockerr[$name]=$(($(get connect) + $(get read) + $(get write) + $(get timeout)))
    echo "   socket errors: connect $(get connect), read $(get read), write $(get write), timeout $(get timeout); non-2xx: ${non2xx[$name]}"
}

run cached_solve solve_cached.lua /v1/solve
run cached_boundary boundary_cached.lua /v1/boundary
run cached_design design_cached.lua /v1/design
run uncached_solve solve_uncached.lua /v1/solve
run healthz healthz.lua /healthz
stop_server

# The default-history workload on a fresh cache; the cache is measured with
# the server stopped (its writes drained).
start_server "$work/hist.db" "$work/server_hist.log"
echo
echo "   (second server for uncached_hist: $url, fresh cache)"
export BENCH_HISTORY=default
run uncached_hist solve_uncached.lua /v1/solve
unset BENCH_HISTORY
stop_server
cache_line=$("$python" -c '
import os, sqlite3, sys
db = sys.argv[1]
size = sum(os.path.getsize(p) for p in (db, db + "-wal") if os.path.exists(p))
con = sqlite3.connect("file:%s?mode=ro" % db, uri=True)
rows = con.execute("SELECT count(*) FROM results").fetchone()[0]
con.close()
print(size, rows)
' "$work/hist.db")
read -r cache_bytes cache_rows <<<"$cache_line"

# The request log's 8th field is the cache's outcome (server/reqlog.h).
hits=$(cat "$work/server.log" "$work/server_hist.log" | awk '$8 == "hit"' | wc -l)
misses=$(cat "$work/server.log" "$work/server_hist.log" | awk '$8 == "miss"' | wc -l)

# The verdict of workload $1: at least $2 req/s, p99 under $3 ms, no errors;
# $4 says the target.  "met (...)" or "MISSED by ... (...)".
verdict() {
    local name=$1 min=$2 p99max=$3 what=$4 errs short
    errs=$((non2xx[$name] + sockerr[$name]))
    short=$(awk -v r="${rps[$name]}" -v m="$min" -v p="${p99[$name]}" -v pm="$p99max" \
        -v e="$errs" 'BEGIN {
        s = ""
        if (r < m) s = sprintf("%.0f req/s (needs %.1fx)", m - r, r > 0 ? m / r : 0)
        if (!(p < pm)) s = s sprintf("%sp99 %.1f ms over", s == "" ? "" : ", ", p - pm)
        if (e > 0) s = s sprintf("%s%d errors", s == "" ? "" : ", ", e)
        print s }')
    if [ -z "$short" ]; then
        echo "met ($what)"
    else
        echo "MISSED by $short ($what)"
    fi
}

echo
echo "== Summary (wrk -t$wrk_threads -c$conns -d${duration}s, server --threads $server_threads)"
printf '%-16s %12s %10s %10s %12s %8s %8s  %s\n' workload 'req/s' 'p50 ms' 'p99 ms' '2xx' 'non-2xx' 'sock err' 'target'
missed=0
h_rps=${rps[healthz]}
for name in cached_solve cached_boundary cached_design uncached_solve uncached_hist healthz; do
    ok2xx=$((reqs[$name] - non2xx[$name]))
    case $name in
    cached_solve | cached_boundary | cached_design)
        target=$(verdict "$name" 20000 5 '>= 20000 req/s, p99 < 5 ms, 0 errors') ;;
    uncached_solve)
        min=$(awk -v h="$h_rps" 'BEGIN { printf "%.0f", 0.3 * h }')
        target=$(verdict "$name" "$min" 50 ">= 0.3 x healthz = $min req/s, p99 < 50 ms, 0 errors") ;;
    uncached_hist)
        min=$(awk -v h="$h_rps" 'BEGIN { printf "%.0f", 0.05 * h }')
        target=$(verdict "$name" "$min" 50 ">= 0.05 x healthz = $min req/s, p99 < 50 ms, 0 errors") ;;
    *)
        target=$(verdict "$name" 0 1e9 '0 errors') ;;
    esac
    case $target in MISSED*) missed=1 ;; esac
    printf '%-16s %12s %10s %10s %12s %8s %8s  %s\n' "$name" "${rps[$name]}" "${p50[$name]}" \
        "${p99[$name]}" "$ok2xx" "${non2xx[$name]}" "${sockerr[$name]}" "$target"
done
if [ "${cache_rows:-0}" -gt 0 ]; then
    per=$((cache_bytes / cache_rows))
    if [ "$per" -le 25000 ]; then
        target="met (at most 25,000 bytes per answer)"
    else
        target=$(awk -v p="$per" 'BEGIN { printf "MISSED by %d bytes, %.1fx (at most 25,000 bytes per answer)", p - 25000, p / 25000 }')
        missed=1
    fi
else
    per='-'
    target="MISSED (no rows stored)"
    missed=1
fi
echo "cache growth per default-history answer: $per bytes ($cache_bytes bytes in the cache file"
echo "   and its -wal after SIGTERM, $cache_rows rows in results): $target"
echo "server logs: $hits cache hits, $misses misses over the whole bench"

if [ "$missed" -ne 0 ] && [ "${BENCH_STRICT:-0}" = 1 ]; then
    exit 1
fi
exit 0
