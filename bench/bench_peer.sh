#!/usr/bin/env bash
# bench_peer.sh - whole-process speed of `colimpact batch` against the peer
# program build/peer_gsl (bench/peer_gsl.c: a plain GSL rkf45 program for the
# same first-order job), on the 24 scenes of bench_solve / bench_batch
# (e = 0.01, N = 1; m in {1, 4.5, 10, 30}, v in {0.3, 1, 3}, alpha in {0, 0.05}).
#
#   no history:      24 x REPEAT_NOHIST lines (default 200), colimpact with
#                    "options":{"history":0}, the peer with "m v e alpha 0"
#   default history: 24 x REPEAT_HIST lines (default 20), colimpact with no
#                    history option (400 samples), the peer with history 400
#
# Each case: one untimed warm-up of each program, then RUNS (default 5)
# pairs run one after the other (colimpact, peer, colimpact, peer, ...),
# output to a file.  Reported: the median per-line wall time of each program
# and the ratio peer / colimpact of each pair (its median, min and max).
# Pairs, because the machine may be busy with other work: two runs side by
# side see about the same load, so their ratio is steadier than either time.
# Target: colimpact at least 3 times faster than the peer
# (ratio >= 3) in both cases.  Sanity check: the worst |C_R difference|
# between the two over the 24 scenes (expected about 1e-3 or less; a scene
# refused by either side is named, not hidden).
#
# Environment: COLIMPACT_BIN (default build/colimpact), PEER_BIN (default
# build/peer_gsl), RUNS, REPEAT_NOHIST, REPEAT_HIST, BENCH_STRICT=1 to exit 1
# when a target is missed.  Needs bash >= 5 (EPOCHREALTIME) and python3.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
bin=${COLIMPACT_BIN:-$top/build/colimpact}
peer=${PEER_BIN:-$top/build/peer_gsl}
runs=${RUNS:-5}
rep_nohist=${REPEAT_NOHIST:-200}
rep_hist=${REPEAT_HIST:-20}
python=${PYTHON:-python3}

for x in "$bin" "$peer"; do
    if [ ! -x "$x" ]; then
        echo "bench_peer: no executable $x (make all)" >&2
        exit 1
    fi
done
if [ -z "${EPOCHREALTIME:-}" ]; then
    echo "bench_peer: needs bash >= 5 (EPOCHREALTIME)" >&2
    exit 1
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/colimpact-peer.XXXXXX")
trap 'rm -rf "$work"' EXIT

# The inputs: repetitions outside, scenes inside.
"$python" - "$work" "$rep_nohist" "$rep_hist" <<'EOF'
import sys
work, rn, rh = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
scenes = [(m, v, a) for a in (0, 0.05) for v in (0.3, 1, 3) for m in (1, 4.5, 10, 30)]
def req(m, v, a, opts):
    return ('{"model":"first_order","params":{"m":%g,"v":%g,"e":0.01,"alpha":%g,"N":1}%s}\n'
            % (m, v, a, opts))
for name, reps, opts, hist in (("nohist", rn, ',"options":{"history":0}', 0),
                               ("hist", rh, "", 400)):
    with open(f"{work}/{name}.jsonl", "w") as c, open(f"{work}/{name}.txt", "w") as p:
        for _ in range(reps):
            for m, v, a in scenes:
                c.write(req(m, v, a, opts))
                p.write("%g %g 0.01 %g %d\n" % (m, v, a, hist))
EOF

# Wall time of one run in microseconds into T; exit status 0 or 1 accepted
# (1: a scene refused, which the check below names).  The first argument
# is the output file, the second the input file (stdin), then the command.
time_us() {
    local out=$1 in=$2 t0 t1 rc=0
    shift 2
    t0=$EPOCHREALTIME
    "$@" <"$in" >"$out" 2>>"$work/stderr" || rc=$?
    t1=$EPOCHREALTIME
    if [ "$rc" -gt 1 ]; then
        echo "bench_peer: $* exited with $rc:" >&2
        tail -n 5 "$work/stderr" >&2
        exit 1
    fi
    T=$((10#${t1/./} - 10#${t0/./}))
}

cores=$(nproc 2>/dev/null || echo '?')
echo "== Peer comparison: \`colimpact batch FILE\` against \`peer_gsl < FILE\` (bench/peer_gsl.c:"
echo "   GSL rkf45 at 1e-4, regula falsi events), whole processes, 24 scenes, $runs pairs per case"
echo "   (load average before: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?') on $cores cores;"
echo "   other work on the machine makes the times noisy: read the pair-by-pair ratios)"

summary=()
missed=0
for case in nohist hist; do
    lines=$(wc -l <"$work/$case.jsonl")
    time_us "$work/$case.col" /dev/null "$bin" batch "$work/$case.jsonl"
    time_us "$work/$case.peer" "$work/$case.txt" "$peer"
    tc=() tp=()
    for _ in $(seq 1 "$runs"); do
        time_us "$work/$case.col" /dev/null "$bin" batch "$work/$case.jsonl"
        tc+=("$T")
        time_us "$work/$case.peer" "$work/$case.txt" "$peer"
        tp+=("$T")
    done
    res=$("$python" - "$lines" "${tc[*]}" "${tp[*]}" <<'EOF'
import statistics, sys
n = int(sys.argv[1])
tc = [int(x) / n for x in sys.argv[2].split()]
tp = [int(x) / n for x in sys.argv[3].split()]
r = [p / c for c, p in zip(tc, tp)]
print("%.2f %.2f %.3f %.3f %.3f" % (statistics.median(tc), statistics.median(tp),
                                    statistics.median(r), min(r), max(r)))
EOF
)
    read -r mc mp rmed rmin rmax <<<"$res"
    label=$([ "$case" = nohist ] && echo "no history (24 x $rep_nohist lines)" ||
        echo "default history, 400 samples (24 x $rep_hist lines)")
    if awk -v r="$rmed" 'BEGIN { exit !(r >= 3) }'; then
        v="met (colimpact $rmed times faster than the peer; target >= 3)"
    else
        v=$(awk -v r="$rmed" 'BEGIN { printf "MISSED by %.1fx (peer / colimpact = %.3f, target >= 3: colimpact needs to be %.1f times faster)", 3 / r, r, 3 / r }')
        missed=1
    fi
    printf '\n-- %s\n' "$label"
    printf '   colimpact batch: median %10.2f us per line\n' "$mc"
    printf '   peer_gsl:        median %10.2f us per line\n' "$mp"
    printf '   peer / colimpact, pair by pair: median %s (min %s, max %s over %s pairs)\n' \
        "$rmed" "$rmin" "$rmax" "$runs"
    summary+=("$(printf '%-24s %12s %12s %8s  %s' "$case" "$mc" "$mp" "$rmed" "$v")")
done

# Sanity: C_R of the two programs scene by scene (first 24 answers of the
# no-history outputs), and the history lengths of the history outputs.
echo
echo "-- agreement (colimpact cr_raw, first_order default options, against the peer's C_R)"
"$python" - "$work" <<'EOF'
import json, math, sys
work = sys.argv[1]
col = [json.loads(l) for _, l in zip(range(24), open(f"{work}/nohist.col"))]
peer = [l.split() for _, l in zip(range(24), open(f"{work}/nohist.peer"))]
scenes = [(m, v, a) for a in (0, 0.05) for v in (0.3, 1, 3) for m in (1, 4.5, 10, 30)]
worst, at, both, bad = 0.0, None, 0, []
for (m, v, a), c, p in zip(scenes, col, peer):
    cr_c = c.get("cr_raw") if "error" not in c else None
    cr_p = float(p[0])
    name = "m=%g v=%g alpha=%g" % (m, v, a)
    if cr_c is None or math.isnan(cr_p):
        why_c = c["error"]["message"] if "error" in c else "answered"
        print("   %s: colimpact: %s; peer: %s" % (name, why_c[:90],
              "no answer" if math.isnan(cr_p) else "C_R %.6f" % cr_p))
        continue
    both += 1
    d = abs(cr_c - cr_p)
    if d > worst:
        worst, at = d, name
    if d > 1e-3:
        bad.append("%s (|dC_R| = %.2e)" % (name, d))
print("   worst |C_R(colimpact) - C_R(peer)| = %.2e at %s, over the %d scenes both answer"
      % (worst, at, both))
print("   %s" % ("every one within 1e-3" if not bad else "over 1e-3: " + ", ".join(bad)))
# History lengths, on the first 24 answers.
hc = [json.loads(l) for _, l in zip(range(24), open(f"{work}/hist.col"))]
ns = sorted({len(c["history"]["tau"]) for c in hc if "history" in c})
samples = []
for l in open(f"{work}/hist.peer"):
    if len(l.split()) == 3:
        if len(samples) == 24:
            break
        samples.append(0)
    else:
        samples[-1] += 1
print("   history (first 24 lines): colimpact: %d answers, samples per answer %s; peer: %d answers, samples per "
      "answer %s" % (sum(1 for c in hc if "history" in c), ns,
                     sum(1 for x in samples if x), sorted(set(x for x in samples if x))))
EOF

echo
echo "== Summary (whole process, median per line, peer / colimpact median of $runs pairs)"
printf '%-24s %12s %12s %8s  %s\n' case 'colimp. us' 'peer us' 'ratio' 'target: colimpact >= 3x faster'
for s in "${summary[@]}"; do
    echo "$s"
done
if [ "$missed" -ne 0 ] && [ "${BENCH_STRICT:-0}" = 1 ]; then
    exit 1
fi
exit 0
