#!/usr/bin/env bash
# bench_http.sh - HTTP throughput and latency of `colimpact serve` (make bench).
#
# Starts the server on loopback (--threads 2, --port 0, a temporary --db),
# then runs wrk against it, DURATION seconds at CONNECTIONS connections for:
#   1. a cached solve   (one first-order request, warmed first: every answer a hit)
#   2. uncached solves  (m = 1 + k*1e-7, every request distinct: solve + store)
#   3. GET /healthz     (the server's own overhead)
# Every solve body has "history":0.  The server and wrk share this machine's
# cores (wrk -t$WRK_THREADS, default 1), so the numbers are for both on the
# same 2 cores.  Targets (cached solve): >= 20,000 req/s, p99 < 5 ms, no errors.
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
server_pid=""
wrk_pid=""
cleanup() {
    local rc=$?
    if [ -n "$wrk_pid" ]; then
        kill -TERM "$wrk_pid" 2>/dev/null || true
        wait "$wrk_pid" 2>/dev/null || true
    fi
    if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then
        kill -TERM "$server_pid" 2>/dev/null || true
        for _ in $(seq 1 100); do
            kill -0 "$server_pid" 2>/dev/null || break
            sleep 0.1
        done
        if kill -0 "$server_pid" 2>/dev/null; then
            echo "bench_http: server did not stop on SIGTERM; killing it" >&2
            kill -KILL "$server_pid" 2>/dev/null || true
        fi
        wait "$server_pid" 2>/dev/null || true
    fi
    rm -rf "$work"
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

"$bin" serve --bind 127.0.0.1 --port 0 --db "$work/bench.db" --threads "$server_threads" \
    >"$work/server.out" 2>"$work/server.log" &
server_pid=$!

url=""
for _ in $(seq 1 150); do
    url=$(sed -n 's/.*listening on \(http:\/\/[0-9.]*:[0-9]*\).*/\1/p' "$work/server.log" | head -n 1)
    [ -n "$url" ] && break
    if ! kill -0 "$server_pid" 2>/dev/null; then
        echo "bench_http: the server exited before listening:" >&2
        cat "$work/server.log" >&2
        exit 1
    fi
    sleep 0.1
done
if [ -z "$url" ]; then
    echo "bench_http: no 'listening on' line from the server within 15 s:" >&2
    cat "$work/server.log" >&2
    exit 1
fi

cached_body='{"model":"first_order","params":{"m":6,"v":1,"e":0.01,"alpha":0},"options":{"history":0}}'
# Warm the cache: the second answer must be a hit.
for i in 1 2; do
    code=$(curl -sS -o "$work/warm.json" -D "$work/warm.head" -w '%{http_code}' \
        -H 'Content-Type: application/json' --data-binary "$cached_body" "$url/v1/solve")
    if [ "$code" != 200 ]; then
        echo "bench_http: warm-up solve answered $code:" >&2
        cat "$work/warm.json" >&2
        exit 1
    fi
done
if ! grep -qi '^x-cache: *hit' "$work/warm.head"; then
    echo "bench_http: warning: the repeated warm-up solve was not a cache hit" >&2
fi

cores=$(nproc 2>/dev/null || echo '?')
echo "== HTTP bench: $url, server --threads $server_threads, wrk -t$wrk_threads -c$conns -d${duration}s --latency"
echo "   (server and wrk share this machine's $cores cores; every solve body has \"history\":0)"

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
run uncached_solve solve_uncached.lua /v1/solve
run healthz healthz.lua /healthz

hits=$(grep -c ' hit$' "$work/server.log" || true)
misses=$(grep -c ' miss$' "$work/server.log" || true)

echo
echo "== Summary (wrk -t$wrk_threads -c$conns -d${duration}s, server --threads $server_threads, history 0)"
printf '%-16s %12s %10s %10s %12s %8s %8s  %s\n' workload 'req/s' 'p50 ms' 'p99 ms' '2xx' 'non-2xx' 'sock err' 'target'
missed=0
for name in cached_solve uncached_solve healthz; do
    ok2xx=$((reqs[$name] - non2xx[$name]))
    target='-'
    if [ "$name" = cached_solve ]; then
        if awk -v r="${rps[$name]}" -v p="${p99[$name]}" 'BEGIN { exit !(r >= 20000 && p < 5) }' &&
            [ "${non2xx[$name]}" -eq 0 ] && [ "${sockerr[$name]}" -eq 0 ]; then
            target='met (>= 20000 req/s, p99 < 5 ms, 0 errors)'
        else
            target='MISSED (>= 20000 req/s, p99 < 5 ms, 0 errors)'
            missed=1
        fi
    elif [ "${non2xx[$name]}" -ne 0 ] || [ "${sockerr[$name]}" -ne 0 ]; then
        target='ERRORS (target: 0)'
        missed=1
    else
        target='0 errors'
    fi
    printf '%-16s %12s %10s %10s %12s %8s %8s  %s\n' "$name" "${rps[$name]}" "${p50[$name]}" \
        "${p99[$name]}" "$ok2xx" "${non2xx[$name]}" "${sockerr[$name]}" "$target"
done
echo "server log: $hits cache hits, $misses misses over the whole bench"

if [ "$missed" -ne 0 ] && [ "${BENCH_STRICT:-0}" = 1 ]; then
    exit 1
fi
exit 0
