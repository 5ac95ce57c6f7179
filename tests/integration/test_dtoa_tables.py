"""server/dtoa_tables.h, the powers of ten (Schubfach) and of five (Ryu) of
server/dtoa.c, is exactly what tools/gen_dtoa_tables.py writes: the script is
run into a temporary file and the result compared byte for byte with the
committed header (so neither can be edited alone).  The script's own checks
run on the way: the C code's integer logarithms exact over the range,
Schubfach's shift h in 1..4, its powers of ten in [2^127, 2^128), Ryu's
shifts inside 64..128 bits."""
import os
import subprocess
import sys

TOP = os.environ.get("COLIMPACT_TOP", os.getcwd())
SCRIPT = os.path.join(TOP, "tools", "gen_dtoa_tables.py")
HEADER = os.path.join(TOP, "server", "dtoa_tables.h")


def test_committed_tables_are_the_generated_ones(tmp_path):
    out = tmp_path / "dtoa_tables.h"
    subprocess.run([sys.executable, SCRIPT, str(out)], check=True, timeout=120)
    with open(HEADER, "rb") as f:
        committed = f.read()
    generated = out.read_bytes()
    assert generated == committed, (
        "server/dtoa_tables.h differs from what tools/gen_dtoa_tables.py writes; "
        "regenerate: python3 tools/gen_dtoa_tables.py server/dtoa_tables.h")


def test_stdout_is_the_same_text():
    text = subprocess.run([sys.executable, SCRIPT], check=True, timeout=120,
                          stdout=subprocess.PIPE).stdout
    with open(HEADER, "rb") as f:
        assert text == f.read()

