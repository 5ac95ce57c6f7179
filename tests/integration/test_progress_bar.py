"""The command line's progress bar: on stderr, redrawn in place, only when
stderr is a terminal (a pty here), for maps, sweeps and batches; never in
the answer on stdout, never on a pipe."""

import json
import os
import pty
import re
import subprocess
import tempfile

from conftest import BIN, TOP

MAP = {"e": 0.01, "alpha": 0, "N": 1, "m_range": [0.01, 1000], "v_range": [0.03, 30],
       "grid": [300, 300]}  # ~2 s on 2 cores: several redraws
BAR = re.compile(rb"\r(regions|batch) \[[#.]{24}\] +(\d+)% (\d+)/(\d+) solves, [0-9.]+ s")


def run_on_pty(args, stdin=None):
    """(exit status, stdout bytes, what the terminal on stderr got)."""
    master, slave = pty.openpty()
    sink = tempfile.TemporaryFile()  # not a pipe: a large answer must not block the child
    p = subprocess.Popen([BIN] + args, cwd=TOP, stdin=subprocess.PIPE if stdin else None,
                         stdout=sink, stderr=slave)
    os.close(slave)
    if stdin:
        p.stdin.write(stdin)
        p.stdin.close()
    term = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # the other end closed
            break
        if not chunk:
            break
        term += chunk
    p.wait(timeout=300)
    os.close(master)
    sink.seek(0)
    out = sink.read()
    sink.close()
    return p.returncode, out, term


def test_a_long_map_draws_a_bar_on_a_terminal_and_clears_it(tmp_path):
    f = tmp_path / "map.json"
    f.write_text(json.dumps(MAP))
    rc, out, term = run_on_pty(["regions", str(f)])
    assert rc == 0, term[-500:]
    bars = BAR.findall(term)
    assert len(bars) >= 2, "fewer than two redraws: %r" % term[:500]
    pct = [int(b[1]) for b in bars]
    done = [int(b[2]) for b in bars]
    assert pct == sorted(pct) and done == sorted(done), bars
    assert all(0 <= p <= 99 for p in pct) and all(int(b[2]) <= int(b[3]) for b in bars), bars
    assert term.endswith(b"\r\x1b[K"), "the bar is not cleared at the end: %r" % term[-80:]
    doc = json.loads(out)  # the answer is untouched by the bar
    assert doc["cost"]["solves"] >= done[-1], (doc["cost"], done[-1])


def test_no_bar_when_stderr_is_not_a_terminal(tmp_path):
    f = tmp_path / "map.json"
    f.write_text(json.dumps(MAP))
    r = subprocess.run([BIN, "regions", str(f)], cwd=TOP, capture_output=True, timeout=300)
    assert r.returncode == 0 and r.stderr == b"", r.stderr[:300]
    assert json.loads(r.stdout)["cost"]["solves"] > 0


def test_a_batch_file_counts_its_lines_and_a_pipe_is_read_once(tmp_path):
    # 60 finite element solves of ~35 ms each: ~2 s, several redraws
    lines = [json.dumps({"model": "fe", "params": {"m": 6, "v": 1 + k / 100, "e": 0.01,
                                                    "eps_E": 1e-4},
                         "options": {"history": 0, "fe_elements": 32}})
             for k in range(60)]
    f = tmp_path / "batch.jsonl"
    f.write_text("\n".join(lines) + "\n")
    rc, out, term = run_on_pty(["batch", str(f)])
    assert rc == 0, term[-300:]
    assert len(out.splitlines()) == 60, out[:300]
    bars = BAR.findall(term)
    assert bars and all(b[0] == b"batch" and int(b[3]) >= 60 for b in bars), term[:300]
    # From a pipe the lines are not counted ahead (it cannot be read twice):
    # every line is still answered.
    rc, out, term = run_on_pty(["batch"], stdin=("\n".join(lines) + "\n").encode())
    assert rc == 0 and len(out.splitlines()) == 60, (term[-300:], out[:200])
