"""The command line as a user meets it: `colimpact help`, `--help` for the
binary and for each command (meanings and defaults), unknown options named
as unknown, every option of `colimpact serve` also from its environment
variable (flags winning, a bad value named), the man page holding the same
options and rendering without a warning, and `make install` putting the
binary and the man page in place."""
import os
import re
import shutil
import subprocess
import time
import urllib.request

import pytest

from conftest import BIN, LISTENING_RE, TOP

COMMANDS = ["solve", "batch", "sweep", "regions", "boundary", "design", "serve"]
MAN = os.path.join(TOP, "man", "colimpact.1")


def run(*args, env=None, timeout=30):
    return subprocess.run([BIN] + list(args), capture_output=True, text=True, timeout=timeout,
                          cwd=TOP, env=env, stdin=subprocess.DEVNULL)


def serve_options():
    """(flag, variable) of every option `colimpact serve --help` lists."""
    out = run("serve", "--help").stdout
    flags = re.findall(r"^  (--[a-z-]+) ", out, re.M)
    envs = re.findall(r"env (COLIMPACT_[A-Z_]+)$", out, re.M)
    assert flags and len(flags) == len(envs), out
    return list(zip(flags, envs))


def test_help_lists_every_command():
    for args in (["help"], ["--help"], ["-h"]):
        r = run(*args)
        assert r.returncode == 0 and r.stdout.startswith("usage: colimpact"), args
        for c in COMMANDS:
            assert re.search(r"^  %s " % c, r.stdout, re.M), (args, c)


@pytest.mark.parametrize("command", COMMANDS)
def test_each_command_has_its_help(command):
    a, b = run(command, "--help"), run("help", command)
    assert a.returncode == 0 and b.returncode == 0 and a.stdout == b.stdout, command
    assert a.stdout.startswith("usage: colimpact %s" % command)
    assert not a.stderr


def test_serve_help_gives_meaning_range_default_and_variable():
    out = run("serve", "--help").stdout
    for flag, env in serve_options():
        block = out[out.index("  %s " % flag):].split("\n")[:3]
        meaning, facts = block[1].strip(), block[2].strip()
        assert len(meaning) > 10 and meaning.endswith("."), (flag, meaning)
        assert "; default " in facts and facts.endswith("env " + env), (flag, facts)
    assert "default 8080; env COLIMPACT_PORT" in out


@pytest.mark.parametrize("args,says", [
    (["serve", "--bogus", "1"], "unknown option --bogus"),
    (["serve", "--port"], "--port needs a value"),
    (["serve", "--port", "70000"], "--port 70000: the value must be a whole number in [0, 65535]"),
    (["serve", "--log-format", "xml"], "--log-format xml: the value must be text or json"),
    (["solve", "--bogus"], "unknown option --bogus"),
    (["solve", "a.json", "b.json"], "one FILE at most"),
    (["help", "nope"], "no command 'nope'"),
    (["nope"], "unknown command 'nope'"),
])
def test_bad_usage_is_named(args, says):
    r = run(*args)
    assert r.returncode == 2 and says in r.stderr, (args, r.stderr)


def start(args, env, tmp_path):
    """colimpact serve with args and env: (process, port) once it listens."""
    proc = subprocess.Popen([BIN, "serve"] + args, cwd=tmp_path, env=env, text=True,
                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    deadline = time.monotonic() + 30
    for line in proc.stderr:
        m = LISTENING_RE.search(line)
        if m:
            return proc, int(m.group(2))
        assert time.monotonic() < deadline, "no 'listening on' line"
    proc.wait()
    raise AssertionError("serve ended before listening (exit %s)" % proc.returncode)


def stop(proc):
    proc.terminate()
    assert proc.wait(timeout=30) == 0
    proc.stderr.close()


def test_environment_configures_and_flags_win(tmp_path):
    env = dict(os.environ, COLIMPACT_BIND="127.0.0.1", COLIMPACT_PORT="0",
               COLIMPACT_DB=str(tmp_path / "from_env.db"), COLIMPACT_THREADS="1")
    proc, port = start([], env, tmp_path)
    try:
        with urllib.request.urlopen("http://127.0.0.1:%d/healthz" % port, timeout=10) as r:
            assert r.status == 200
    finally:
        stop(proc)
    assert (tmp_path / "from_env.db").exists()
    proc, port = start(["--db", str(tmp_path / "from_flag.db")], env, tmp_path)
    stop(proc)
    assert (tmp_path / "from_flag.db").exists()


@pytest.mark.parametrize("var,value", [("COLIMPACT_THREADS", "0"), ("COLIMPACT_PORT", "x"),
                                       ("COLIMPACT_LOG_FORMAT", "yaml"), ("COLIMPACT_DB", "")])
def test_a_bad_variable_is_named(var, value):
    r = run("serve", env=dict(os.environ, **{var: value}), timeout=10)
    assert r.returncode == 2 and var in r.stderr, r.stderr


def test_the_man_page_lists_every_option_and_renders_clean():
    text = open(MAN, encoding="utf-8").read()
    plain = text.replace("\\-", "-")
    for flag, env in serve_options():
        assert flag in plain and env in plain, flag
    for c in COMMANDS:
        assert ".B %s" % c in text, c
    groff = shutil.which("groff")
    if not groff:
        pytest.skip("groff is not installed (Debian groff-base): the page was checked as text only")
    r = subprocess.run([groff, "-man", "-Tutf8", "-ww", MAN], capture_output=True, timeout=30)
    assert r.returncode == 0 and not r.stderr, r.stderr.decode()[:500]
    shown = re.sub(rb".\x08", b"", r.stdout)  # the terminal's overstruck bold
    assert b"SERVE OPTIONS" in shown and b"--max-request-seconds N" in shown


def test_make_install_puts_binary_and_man_page(tmp_path):
    build = os.path.relpath(os.path.dirname(BIN), TOP)
    r = subprocess.run(["make", "-s", "install", "DESTDIR=" + str(tmp_path), "PREFIX=/usr",
                        "BUILD=" + build], cwd=TOP, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-1000:]
    binary, page = tmp_path / "usr/bin/colimpact", tmp_path / "usr/share/man/man1/colimpact.1"
    assert os.access(binary, os.X_OK) and page.read_bytes() == open(MAN, "rb").read()
    v = subprocess.run([str(binary), "--version"], capture_output=True, text=True, timeout=10)
    assert v.returncode == 0 and v.stdout.startswith("colimpact ")
