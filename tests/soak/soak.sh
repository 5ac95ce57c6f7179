#!/usr/bin/env bash
# soak.sh - mixed load on `colimpact serve` for SOAK_SECONDS (make soak).
#
# Starts build/colimpact serve on 127.0.0.1, --port 0, a temporary --db (and
# SOAK_SERVER_ARGS, default "--threads 2"), warms the cache (the solves of
# tests/soak/cached.jsonl twice each, the region map of e = 0.01 that
# /v1/classify reads), then runs wrk on the same machine:
#   wrk -t$SOAK_CONNECTIONS -c$SOAK_CONNECTIONS -d${SOAK_SECONDS}s --timeout 10s -s mixed.lua
# (defaults: 16 keep-alive connections, 300 s), one connection per wrk
# thread so that mixed.lua can time every request itself (wrk's own
# histogram is corrected for coordinated omission, which a few long requests
# in a closed loop turn into nonsense: see mixed.lua).  The mix is
# mixed.lua's: mostly cheap requests (healthz, cache hits, uncached solves,
# classification from the cached map, small sweeps) and 0.5 % long ones
# (small region maps, finite-element solves).
#
# Reports requests/s, p50 / p99 / max latency over every request (each timed
# by mixed.lua from its sending to its answer; wrk's corrected p99 beside
# it, for reference only), the same for each kind of request, the answers by
# status class (2xx, 4xx, 5xx), wrk's socket errors (connect, read, write,
# timeout), the server's resident memory before and after, its 503s and its
# exit status after SIGTERM, and one machine-readable line
#   SOAK_RESULT requests=N rps=X p50_ms=X p99_ms=X max_ms=X short_p99_ms=X
#               long_p99_ms=X n4xx=N n5xx=N sockerr=N exit=N pass=0|1
# Exits 1 when p99 (every request) >= SOAK_P99_MS (50) or there was any
# error: a 4xx, a 5xx, a socket error, a server that did not exit 0 (2 when
# the soak could not run at all).  The server is stopped on any exit (trap).
#
# Environment: COLIMPACT_BIN (default build/colimpact), SOAK_SECONDS (300),
# SOAK_CONNECTIONS (16), SOAK_SERVER_ARGS ("--threads 2"), SOAK_P99_MS
# (50), SOAK_SEED (1), SOAK_LONG (long requests per 10,000: 50), SOAK_LOG
# (keep the server's log at this path).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
bin=${COLIMPACT_BIN:-$top/build/colimpact}
seconds=${SOAK_SECONDS:-300}
conns=${SOAK_CONNECTIONS:-16}
wrk_threads=$conns # one connection per thread: mixed.lua times each request
server_args=${SOAK_SERVER_ARGS:---threads 2}
p99_max=${SOAK_P99_MS:-50}
export SOAK_DIR="$here" SOAK_SEED="${SOAK_SEED:-1}" SOAK_LONG="${SOAK_LONG:-50}"

if ! command -v wrk >/dev/null 2>&1; then
    echo "soak: wrk is not installed (Debian package wrk; make soak installs it)" >&2
    exit 2
fi
if [ ! -x "$bin" ]; then
    echo "soak: no executable $bin (make)" >&2
    exit 2
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/colimpact-soak.XXXXXX")
wrk_pid=""
# shellcheck source=../../tools/serve_lib.sh
. "$(dirname "$0")/../../tools/serve_lib.sh"
stop_server() { serve_stop soak; }
cleanup() {
    local rc=$?
    if [ -n "$wrk_pid" ]; then
        kill -TERM "$wrk_pid" 2>/dev/null || true
        wait "$wrk_pid" 2>/dev/null || true
    fi
    stop_server
    if [ -n "${SOAK_LOG:-}" ] && [ -f "$work/server.log" ]; then
        cp "$work/server.log" "$SOAK_LOG"
    fi
    rm -rf "$work"
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# shellcheck disable=SC2086  # SOAK_SERVER_ARGS is a list of words
serve_start soak "$bin" "$work/soak.db" "$work/server.log" "$work/server.out" $server_args

# Warm-up: every cached body twice (the second must be a hit), the map that
# classify reads (the second classification must be a hit).
warm() { # method path [body]: prints the X-Cache value; fails unless 200
    local code
    if [ $# -ge 3 ]; then
        code=$(curl -sS -o "$work/warm.json" -D "$work/warm.head" -w '%{http_code}' -X "$1" \
            -H 'Content-Type: application/json' --data-binary "$3" "$url$2")
    else
        code=$(curl -sS -o "$work/warm.json" -D "$work/warm.head" -w '%{http_code}' "$url$2")
    fi
    if [ "$code" != 200 ]; then
        echo "soak: warm-up $1 $2 answered $code:" >&2
        cat "$work/warm.json" >&2
        exit 2
    fi
    sed -n 's/^[Xx]-[Cc]ache: *\([a-z]*\).*/\1/p' "$work/warm.head"
}
while IFS= read -r body; do
    [ -n "$body" ] || continue
    warm POST /v1/solve "$body" >/dev/null
    if [ "$(warm POST /v1/solve "$body")" != hit ]; then
        echo "soak: warning: a repeated warm-up solve was not a cache hit: $body" >&2
    fi
done <"$here/cached.jsonl"
warm GET '/v1/classify?m=6&v=1&e=0.01' >/dev/null
if [ "$(warm GET '/v1/classify?m=7&v=1.2&e=0.01')" != hit ]; then
    echo "soak: warning: the classification map of e = 0.01 was not cached" >&2
fi

rss_kb() { awk '/^VmRSS:/ { print $2 }' "/proc/$server_pid/status" 2>/dev/null || echo 0; }
rss0=$(rss_kb)
log0=$(wc -l <"$work/server.log")
cores=$(nproc 2>/dev/null || echo '?')
echo "== soak: $url, server $server_args, wrk -t$wrk_threads -c$conns -d${seconds}s --timeout 10s"
echo "   (server and wrk share this machine's $cores cores; mix: tests/soak/mixed.lua, $SOAK_LONG long per 10,000)"

timeout -k 5 "$((seconds + 60))" wrk -t"$wrk_threads" -c"$conns" -d"${seconds}s" --timeout 10s --latency -s "$here/mixed.lua" "$url" \
    >"$work/wrk.out" 2>&1 &
wrk_pid=$!
if ! wait "$wrk_pid"; then
    wrk_pid=""
    cat "$work/wrk.out"
    echo "soak: wrk failed" >&2
    exit 2
fi
wrk_pid=""
rss1=$(rss_kb)
echo "-- wrk's own output (its latency corrected for coordinated omission: not the soak's measure)"
grep -v '^SOAK ' "$work/wrk.out" || true
line=$(grep '^SOAK ' "$work/wrk.out" | tail -n 1)
if [ -z "$line" ]; then
    echo "soak: no summary line from wrk" >&2
    exit 2
fi
get() { echo "$line" | tr ' ' '\n' | sed -n "s/^$1=//p"; }

stop_server
# The request log of the soak (after the warm-up): answers by status.
tail -n +"$((log0 + 1))" "$work/server.log" >"$work/soak.log"
n503=$(awk '$5 == 503' "$work/soak.log" | wc -l)
cancelled=$(grep -c 'computation cancelled' "$work/soak.log" || true)

requests=$(get requests)
n4xx=$(get n4xx)
n5xx=$(get n5xx)
sockerr=$(($(get connect) + $(get read) + $(get write) + $(get timeout)))
p99=$(get p99_ms)
errors=$((n4xx + n5xx + sockerr + $(get n3xx)))
[ "$server_exit" = 0 ] || errors=$((errors + 1))
verdict=PASS
why=""
if ! awk -v p="$p99" -v m="$p99_max" 'BEGIN { exit !(p < m) }'; then
    verdict=FAIL
    why="p99 $p99 ms >= $p99_max ms"
fi
if [ "$errors" -ne 0 ]; then
    verdict=FAIL
    why="${why:+$why; }$errors errors"
fi

echo
echo "== soak summary ($seconds s, $conns connections, server $server_args)"
printf '   requests     %s (%s req/s)\n' "$requests" "$(get rps)"
printf '   latency      p50 %s ms, p99 %s ms, max %s ms, every request timed one by one (target: p99 < %s ms)\n' \
    "$(get p50_ms)" "$p99" "$(get max_ms)" "$p99_max"
printf '                all but the long: p99 %s ms, max %s ms; wrk'"'"'s corrected p99: %s ms\n' \
    "$(get short_p99_ms)" "$(get short_max_ms)" "$(get wrk_p99_ms)"
printf '   %-10s %9s %10s %10s %10s %8s\n' kind answered 'p50 ms' 'p99 ms' 'max ms' 'not 2xx'
for k in healthz cached uncached classify sweep long; do
    printf '   %-10s %9s %10s %10s %10s %8s\n' "$k" "$(get "${k}_n")" "$(get "${k}_p50_ms")" \
        "$(get "${k}_p99_ms")" "$(get "${k}_max_ms")" "$(get "${k}_bad")"
done
printf '   answers      2xx %s, 3xx %s, 4xx %s, 5xx %s\n' "$(get n2xx)" "$(get n3xx)" "$n4xx" "$n5xx"
printf '   server log   %s answers 503, %s computations cancelled (a request in flight when wrk\n' \
    "$n503" "$cancelled"
printf '                stops is cancelled as its client leaves, and logged 503: not an error)\n'
printf '   socket errs  connect %s, read %s, write %s, timeout %s\n' \
    "$(get connect)" "$(get read)" "$(get write)" "$(get timeout)"
printf '   server       RSS %s MB after the warm-up, %s MB at the end; exit %s after SIGTERM\n' \
    "$(awk -v k="$rss0" 'BEGIN { printf "%.1f", k / 1024 }')" \
    "$(awk -v k="$rss1" 'BEGIN { printf "%.1f", k / 1024 }')" "$server_exit"
echo "   verdict      $verdict${why:+ ($why)}"
echo "SOAK_RESULT requests=$requests rps=$(get rps) p50_ms=$(get p50_ms) p99_ms=$p99 max_ms=$(get max_ms)" \
    "short_p99_ms=$(get short_p99_ms) long_p99_ms=$(get long_p99_ms)" \
    "n4xx=$n4xx n5xx=$n5xx sockerr=$sockerr exit=$server_exit pass=$([ $verdict = PASS ] && echo 1 || echo 0)"
[ "$verdict" = PASS ]
