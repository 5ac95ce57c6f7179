#!/usr/bin/env bash
# cluster.sh - three `colimpact serve` instances and HAProxy in front of them,
# on loopback ports (make cluster, make cluster-stop, make cluster-status).
#
#   deploy/cluster.sh start    start the instances, then HAProxy with
#                              deploy/haproxy.cfg; returns once HAProxy's
#                              health checks see every instance up (15 s)
#   deploy/cluster.sh stop     SIGTERM to HAProxy and the instances (each
#                              finishes its requests and commits its cache),
#                              SIGKILL after 30 s
#   deploy/cluster.sh status   each instance as HAProxy sees it
#
# Ports (CLUSTER_PORT, default 18080): the service on CLUSTER_PORT, the
# instances on CLUSTER_PORT+1..+3 (s1..s3), HAProxy's stats page on
# CLUSTER_PORT+10 (/ and /;csv, Prometheus at /metrics); all on 127.0.0.1.
# Everything else in CLUSTER_RUN (default build/cluster): s1.db.. (each
# instance's cache, kept across restarts), s1.log.. (request logs),
# haproxy.log (abnormal exchanges: retries, redispatches, errors),
# haproxy.sock (stats socket), *.pid.
#
# Environment: COLIMPACT_BIN (build/colimpact), CLUSTER_PORT (18080),
# CLUSTER_RUN (build/cluster), CLUSTER_THREADS (--threads of each instance,
# 2), HAPROXY (haproxy, else /usr/sbin/haproxy).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
# shellcheck source=../tools/serve_lib.sh
. "$top/tools/serve_lib.sh" # stop_pid
bin=${COLIMPACT_BIN:-$top/build/colimpact}
port=${CLUSTER_PORT:-18080}
run=${CLUSTER_RUN:-$top/build/cluster}
threads=${CLUSTER_THREADS:-2}
haproxy=${HAPROXY:-$(command -v haproxy || echo /usr/sbin/haproxy)}
names="s1 s2 s3"
stats="127.0.0.1:$((port + 10))"

die() {
    echo "cluster: $*" >&2
    exit 2
}

alive() { # name: its pid file names a live process
    local pid
    [ -f "$run/$1.pid" ] || return 1
    pid=$(cat "$run/$1.pid")
    [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null
}

stats_csv() { curl -sS --max-time 2 "http://$stats/;csv" 2>/dev/null || true; }

# "s1 UP L7OK" ... from HAProxy's stats, one line per instance: its state
# and the outcome of its last health check (INI before the first: HAProxy
# counts an instance up until a check says otherwise).
server_states() {
    stats_csv | awk -F, 'NR == 1 { sub(/^# /, ""); for (i = 1; i <= NF; i++) col[$i] = i; next }
        $1 == "instances" && $2 != "BACKEND" { print $2, $col["status"], $col["check_status"] }'
}

start_instance() { # name port
    local name=$1 p=$2 url=""
    "$bin" serve --bind 127.0.0.1 --port "$p" --db "$run/$name.db" --threads "$threads" \
        </dev/null >>"$run/$name.out" 2>"$run/$name.log" &
    echo $! >"$run/$name.pid"
    for _ in $(seq 1 150); do
        url=$(sed -n 's/.*listening on \(http:\/\/[0-9.]*:[0-9]*\).*/\1/p' "$run/$name.log" | head -n 1)
        [ -n "$url" ] && return 0
        alive "$name" || {
            cat "$run/$name.log" >&2
            die "$name exited before listening (port $p taken?)"
        }
        sleep 0.1
    done
    cat "$run/$name.log" >&2
    die "$name printed no 'listening on' line within 15 s"
}

start() {
    [ -x "$bin" ] || die "no executable $bin (make)"
    [ -x "$haproxy" ] || command -v "$haproxy" >/dev/null 2>&1 ||
        die "no haproxy (Debian package haproxy; make deps installs it)"
    mkdir -p "$run"
    run=$(cd "$run" && pwd) # HAProxy's stats socket: an absolute path
    for n in $names haproxy; do
        alive "$n" && die "$n is running already (pid $(cat "$run/$n.pid")): $0 stop first"
    done
    export COLIMPACT_LB_BIND="127.0.0.1:$port" COLIMPACT_LB_STATS="$stats" COLIMPACT_LB_RUN="$run"
    export COLIMPACT_S1="127.0.0.1:$((port + 1))" COLIMPACT_S2="127.0.0.1:$((port + 2))" \
        COLIMPACT_S3="127.0.0.1:$((port + 3))"
    "$haproxy" -c -q -f "$here/haproxy.cfg" || die "deploy/haproxy.cfg does not validate"
    # A start that fails half way stops what it started.
    trap 'rc=$?; [ "$rc" -eq 0 ] || stop >/dev/null 2>&1; exit "$rc"' EXIT
    local i=1
    for n in $names; do
        start_instance "$n" $((port + i))
        i=$((i + 1))
    done
    # -db: in the foreground of its own (background) process, logging to
    # stderr; the pid is the one to signal.
    "$haproxy" -db -f "$here/haproxy.cfg" </dev/null >>"$run/haproxy.log" 2>&1 &
    echo $! >"$run/haproxy.pid"
    local up=0
    for _ in $(seq 1 150); do
        alive haproxy || {
            cat "$run/haproxy.log" >&2
            die "haproxy exited"
        }
        up=$(server_states | awk '$2 == "UP" && $3 == "L7OK"' | wc -l)
        [ "$up" -eq 3 ] && break
        sleep 0.1
    done
    [ "$up" -eq 3 ] || {
        server_states >&2
        die "HAProxy's health checks do not see 3 instances up within 15 s"
    }
    trap - EXIT
    echo "cluster: http://127.0.0.1:$port (HAProxy) -> s1 :$((port + 1)), s2 :$((port + 2)), s3 :$((port + 3))"
    echo "cluster: stats http://$stats/ (CSV /;csv, Prometheus /metrics); files in $run"
    echo "cluster: make cluster-stop (or $0 stop) stops it"
}

stop_one() { # name
    local pid
    alive "$1" || {
        rm -f "$run/$1.pid"
        return 0
    }
    pid=$(cat "$run/$1.pid")
    stop_pid "cluster: $1 (pid $pid)" "$pid" 30
    rm -f "$run/$1.pid"
    echo "cluster: stopped $1"
}

stop() {
    stop_one haproxy
    for n in $names; do stop_one "$n"; done
}

status() {
    alive haproxy || die "HAProxy is not running (files: $run)"
    server_states
}

case "${1:-}" in
start) start ;;
stop) stop ;;
status) status ;;
*)
    echo "usage: $0 start|stop|status" >&2
    exit 2
    ;;
esac
