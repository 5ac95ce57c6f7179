"""docker/Dockerfile stays honest without a container engine: its build
steps are Makefile targets that exist, the file it copies out is what `make
all` builds, its runtime packages provide every shared library the binary
links, and its port and health check come from the environment.
tests/integration/test_image.py builds and runs it where an engine works."""
import os
import re
import subprocess

TOP = os.environ.get("COLIMPACT_TOP", os.getcwd())
BIN = os.environ.get("COLIMPACT_BIN", os.path.join(TOP, "build", "colimpact"))
DOCKERFILE = os.path.join(TOP, "docker", "Dockerfile")


def stages():
    """[(name, [instructions])] with continuation lines joined."""
    text = open(DOCKERFILE).read().replace("\\\n", " ")
    out = []
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        if line.upper().startswith("FROM "):
            m = re.match(r"FROM\s+(\S+)(?:\s+AS\s+(\S+))?", line, re.I)
            out.append((m.group(2) or m.group(1), []))
        elif out:
            out[-1][1].append(line)
    return out


def test_two_stages_on_a_debian_12_base():
    """Both stages FROM ${BASE}, by default the local base `make image`
    makes with debootstrap (docker/base.sh), Debian 12 as
    debian:bookworm-slim is (which --build-arg BASE=... may give instead)."""
    st = stages()
    assert len(st) == 2
    text = open(DOCKERFILE).read()
    assert re.search(r"^ARG BASE=localhost/colimpact-base:bookworm$", text, re.M)
    assert len(re.findall(r"^FROM \$\{BASE\}", text, re.M)) == 2
    assert "bookworm" in open(os.path.join(TOP, "docker", "base.sh")).read()
    mk = open(os.path.join(TOP, "Makefile")).read()
    assert re.search(r"^IMAGE_BASE\s*\?=\s*localhost/colimpact-base:bookworm$", mk, re.M)


def test_build_steps_are_makefile_targets():
    build = stages()[0][1]
    makes = [i for i in build if i.upper().startswith("RUN MAKE ")]
    assert makes, "the build stage must build with the Makefile"
    for run in makes:
        targets = run.split()[2:]
        assert targets
        # make -n: the target exists and its recipe expands
        r = subprocess.run(["make", "-n", "-C", TOP] + targets, capture_output=True, text=True)
        assert r.returncode == 0, (run, r.stderr)
    assert any("all" in r.split() for r in makes)


def test_copies_what_make_builds():
    runtime = stages()[1][1]
    copies = [i for i in runtime if i.upper().startswith("COPY --FROM=BUILD")]
    assert copies
    src = copies[0].split()[2]
    assert src == "/src/build/colimpact"
    assert os.access(BIN, os.X_OK)


def test_runtime_packages_provide_the_linked_libraries():
    runtime = " ".join(stages()[1][1])
    m = re.search(r"--no-install-recommends\s+(.*?)(?:&&|$)", runtime)
    assert m
    pkgs = set(m.group(1).split())
    # The binary's direct dependencies (DT_NEEDED); their own come with the packages.
    dyn = subprocess.run(["readelf", "-d", BIN], capture_output=True, text=True,
                         check=True).stdout
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[(.+?)\]", dyn)
    assert needed
    where = {}
    for line in subprocess.run(["ldd", BIN], capture_output=True, text=True,
                               check=True).stdout.splitlines():
        parts = line.split("=>")
        if len(parts) == 2 and parts[1].strip().startswith("/"):
            where[parts[0].strip()] = parts[1].split()[0]
    owners = set()
    for lib in needed:
        path = where[lib]
        owner = subprocess.run(["dpkg", "-S", path], capture_output=True, text=True)
        if owner.returncode != 0:  # /lib is /usr/lib on bookworm
            owner = subprocess.run(["dpkg", "-S", os.path.realpath(path)],
                                   capture_output=True, text=True)
        assert owner.returncode == 0, path
        owners.add(owner.stdout.split(":")[0])
    # libc6 is in every Debian image; a sanitizer build (make sanitize) also
    # links the sanitizer runtimes, which the image's production build does not.
    owners = {o for o in owners if not re.match(r"lib(a|ub|l|t)san\d", o)}
    missing = owners - pkgs - {"libc6"}
    assert not missing, f"runtime stage lacks {sorted(missing)}"


def test_port_from_the_environment_and_health_checked_there():
    """The server's port is COLIMPACT_PORT (8080 unless the container is run
    with another), never a flag of CMD, and the HEALTHCHECK asks that port:
    a check on a fixed 8080 passed while the server listened elsewhere."""
    text = open(DOCKERFILE).read().replace("\\\n", " ")
    assert "HEALTHCHECK" in text and "/healthz" in text
    hc = re.search(r"^HEALTHCHECK .*$", text, re.M).group(0)
    assert "/dev/tcp/127.0.0.1/${COLIMPACT_PORT:-8080}" in hc
    assert "/8080" not in hc
    env = re.search(r"^ENV (.*)$", text, re.M).group(1).split()
    assert {"COLIMPACT_PORT=8080", "COLIMPACT_BIND=0.0.0.0", "COLIMPACT_DB=/data/colimpact.db"} <= set(env)
    cmd = re.search(r"^CMD (.*)$", text, re.M).group(1)
    assert cmd == '["serve"]', cmd
    # The names are the server's own (colimpact serve --help).
    helptext = subprocess.run([BIN, "serve", "--help"], capture_output=True, text=True).stdout
    for var in ("COLIMPACT_PORT", "COLIMPACT_BIND", "COLIMPACT_DB"):
        assert "env " + var in helptext, var
    assert "EXPOSE 8080" in text
    assert re.search(r"USER\s+colimpact", text)
    assert re.search(r"VOLUME\s+/data", text)
