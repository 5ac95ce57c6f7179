# serve_lib.sh - start and stop `colimpact serve` from a shell script
# (sourced by tests/soak/soak.sh and bench/bench_http.sh).
#
#   serve_start NAME BIN DB LOG OUT [SERVE ARGS...]
#       BIN serve on 127.0.0.1, a free port, cache DB, stderr to LOG, stdout
#       appended to OUT; waits for its "listening on" line (15 s) and sets
#       server_pid and url; exits 2 with the log when the server does not
#       start.  NAME prefixes the messages.
#   serve_stop NAME
#       SIGTERM and wait (the server finishes its requests and commits its
#       cache writes); SIGKILL after 60 s.  Sets server_exit (its status).
#   stop_pid WHAT PID SECONDS
#       SIGTERM to PID (any process, not only a child), then wait until it is
#       gone; SIGKILL after SECONDS, saying so as WHAT.

server_pid=""
server_exit=""
url=""

serve_start() {
    local name=$1 bin=$2 db=$3 log=$4 out=$5
    shift 5
    "$bin" serve --bind 127.0.0.1 --port 0 --db "$db" "$@" >>"$out" 2>"$log" &
    server_pid=$!
    url=""
    for _ in $(seq 1 150); do
        url=$(sed -n 's/.*listening on \(http:\/\/[0-9.]*:[0-9]*\).*/\1/p' "$log" | head -n 1)
        [ -n "$url" ] && return 0
        if ! kill -0 "$server_pid" 2>/dev/null; then
            echo "$name: the server exited before listening:" >&2
            cat "$log" >&2
            exit 2
        fi
        sleep 0.1
    done
    echo "$name: no 'listening on' line from the server within 15 s:" >&2
    cat "$log" >&2
    exit 2
}

stop_pid() {
    local what=$1 pid=$2 seconds=$3
    kill -0 "$pid" 2>/dev/null || return 0
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 1 $((seconds * 10))); do
        kill -0 "$pid" 2>/dev/null || return 0
        sleep 0.1
    done
    echo "$what did not stop within $seconds s of SIGTERM; killing it" >&2
    kill -KILL "$pid" 2>/dev/null || true
}

serve_stop() {
    local name=$1
    [ -n "$server_pid" ] || return 0
    stop_pid "$name: the server" "$server_pid" 60
    server_exit=0
    wait "$server_pid" 2>/dev/null || server_exit=$?
    server_pid=""
}
