"""The soak in short: tests/soak/soak.sh for 10 s (`make soak` runs it for
SOAK_SECONDS, default 300): wrk with 16 connections on this machine, the
mixed load of tests/soak/mixed.lua (0.5 % long requests), 0 errors and p99
under 50 ms.

The p99 is over every request, each timed by mixed.lua from its sending to
its answer (wrk's own percentiles are corrected for coordinated omission,
which the long requests of a closed loop turn into nonsense; see mixed.lua).

NOT in `make test` for now: it runs only with COLIMPACT_SOAK=1 (otherwise it
is skipped, saying so).  Whether it joins `make test` is to be decided once
its stability is known: it measures a tail latency on a shared 2-core
machine, and takes ~15 s.  Before the two lanes it fails:
p99 148 ms in a 10 s run (the long requests hold the threads the cheap
ones need); with them (main at 4a815f1) p99 was 6.9 ms.
"""

import os
import re
import shutil
import subprocess

import pytest

from conftest import BIN, TOP

SECONDS = 10


def test_soak_short():
    if os.environ.get("COLIMPACT_SOAK") != "1":
        pytest.skip("the soak runs only with COLIMPACT_SOAK=1 (10 s of wrk; not yet part of make test)")
    if not shutil.which("wrk"):
        pytest.skip("wrk is not installed (Debian package wrk; make soak installs it)")
    env = dict(os.environ, COLIMPACT_BIN=BIN, SOAK_SECONDS=str(SECONDS))
    r = subprocess.run(["bash", os.path.join(TOP, "tests", "soak", "soak.sh")], cwd=TOP, env=env,
                       capture_output=True, text=True, timeout=SECONDS + 60)
    out = r.stdout + r.stderr
    print(out)
    m = re.search(r"^SOAK_RESULT (.*)$", r.stdout, re.M)
    assert m, "soak.sh printed no SOAK_RESULT line (exit %d):\n%s" % (r.returncode, out[-3000:])
    res = dict(kv.split("=", 1) for kv in m.group(1).split())
    errors = int(res["n4xx"]) + int(res["n5xx"]) + int(res["sockerr"])
    assert int(res["requests"]) > 1000, res
    assert errors == 0, "%d errors in the soak: %s" % (errors, m.group(0))
    assert res["exit"] == "0", "the server exited %s after SIGTERM" % res["exit"]
    assert float(res["p99_ms"]) < 50, "soak p99 %s ms (>= 50 ms): %s" % (res["p99_ms"], m.group(0))
    assert r.returncode == 0 and res["pass"] == "1", out[-3000:]
