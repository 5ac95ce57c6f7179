"""The service image (docker/Dockerfile, `make image`) built and run.

The engine is docker/engine.sh's: podman when `podman info` works, else
docker when its daemon answers.  Where neither works the tests are skipped
with the reason (COLIMPACT_REQUIRE_IMAGE=1, as in `make image-test`: they
fail instead).

The image is built by `make image` here only when COLIMPACT_IMAGE_TEST=1 or
COLIMPACT_REQUIRE_IMAGE=1, or when the image exists already (then the
engine's layer cache makes a build of unchanged sources take seconds, and a
changed source is built into it): a first build makes the Debian base with
debootstrap and compiles the project in a container, minutes of work that
`make test` does not start on its own.  Without those the tests are skipped
and say how to run them.

What is checked: a container serving on a port other than 8080 given by
COLIMPACT_PORT alone (no flag), published, its cache on a named volume for
/data; a solve is computed, then a new container on the same volume answers
it from the cache; the image's HEALTHCHECK (kept: podman builds with
--format docker) asks the environment's port, passes there, and fails when
the server listens on 8080 but the configured port is another; the server
runs as the image's user colimpact, not root.  Every container and volume a
test makes is removed at its end.
"""

import http.client
import json
import os
import shlex
import socket
import subprocess
import time
import uuid

import pytest

TOP = os.path.abspath(os.environ.get("COLIMPACT_TOP") or ".")
IMAGE = os.environ.get("COLIMPACT_IMAGE", "localhost/colimpact:latest")
REQUIRE = os.environ.get("COLIMPACT_REQUIRE_IMAGE") == "1"
BUILD = REQUIRE or os.environ.get("COLIMPACT_IMAGE_TEST") == "1"

BUILD_TIMEOUT = 3600  # s: make image from nothing (debootstrap, compile)
CMD_TIMEOUT = 120  # s: any other engine command
START_TIMEOUT = 60  # s: a container's server to answer /healthz
SOLVE = {
    "model": "first_order",
    "params": {"m": 6, "v": 1, "e": 0.01, "alpha": 0},
    "options": {"history": 0},
}


def unavailable(reason):
    if REQUIRE:
        pytest.fail("COLIMPACT_REQUIRE_IMAGE=1: " + reason)
    pytest.skip(reason)


class Engine:
    """podman or docker, with the flags docker/engine.sh found."""

    def __init__(self, name, flags, run_flags):
        self.name = name
        self.flags = shlex.split(flags)
        self.run_flags = shlex.split(run_flags)

    def __call__(self, *args, timeout=CMD_TIMEOUT, check=True):
        cmd = [self.name] + self.flags + list(args)
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        if check:
            assert r.returncode == 0, "%s: exit %d\n%s%s" % (
                " ".join(cmd), r.returncode, r.stdout[-2000:], r.stderr[-2000:])
        return r


def engine_sh(*args):
    r = subprocess.run(["bash", os.path.join(TOP, "docker", "engine.sh")] + list(args),
                       capture_output=True, text=True, timeout=600, cwd=TOP)
    if r.returncode != 0:
        return None, r.stderr.strip() or "docker/engine.sh exit %d" % r.returncode
    env = {}
    for line in r.stdout.splitlines():
        k, _, v = line.partition("=")
        env[k] = " ".join(shlex.split(v))  # printf %q quoting undone
    return env, None


@pytest.fixture(scope="module")
def engine():
    found, why = engine_sh()
    if not found:
        unavailable(why)
    name = found["ENGINE"]
    have = subprocess.run([name, "image", "inspect", IMAGE], capture_output=True,
                          timeout=CMD_TIMEOUT).returncode == 0
    if not (BUILD or have):
        unavailable("%s not built and COLIMPACT_IMAGE_TEST is not 1: `make image` (a Debian base by "
                    "debootstrap, then the project compiled in a container: about 3 min on 2 cores) or "
                    "COLIMPACT_IMAGE_TEST=1 builds it; `make image-test` runs these tests" % IMAGE)
    start = time.monotonic()
    # Not the variables of a make that runs this suite (make sanitize's
    # BUILD, OPT...): the image is built as `make image` builds it.
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}
    r = subprocess.run(["make", "-C", TOP, "image", "IMAGE=" + IMAGE], capture_output=True,
                       text=True, timeout=BUILD_TIMEOUT, env=env)
    assert r.returncode == 0, "make image failed:\n%s\n%s" % (r.stdout[-4000:], r.stderr[-4000:])
    print("make image: %.0f s" % (time.monotonic() - start))
    found, why = engine_sh(IMAGE)
    if not found:
        unavailable(why)
    return Engine(found["ENGINE"], found["ENGINE_FLAGS"], found["RUN_FLAGS"])


def free_port():
    while True:
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
        s.close()
        if port != 8080:
            return port


class Containers:
    """Containers and volumes of one test, all removed at its end."""

    def __init__(self, engine):
        self.engine = engine
        self.tag = "colimpact-test-%s" % uuid.uuid4().hex[:8]
        self.containers = []
        self.volumes = []

    def volume(self):
        name = "%s-v%d" % (self.tag, len(self.volumes))
        self.engine("volume", "create", name)
        self.volumes.append(name)
        return name

    def run(self, env, publish, volume=None, args=()):
        """A detached container; publish: [(host port, container port)]."""
        name = "%s-c%d" % (self.tag, len(self.containers))
        cmd = ["run", "-d", "--name", name] + self.engine.run_flags
        for k, v in env.items():
            cmd += ["-e", "%s=%s" % (k, v)]
        for host, ctr in publish:
            cmd += ["-p", "127.0.0.1:%d:%d" % (host, ctr)]
        if volume:
            cmd += ["-v", "%s:/data" % volume]
        self.containers.append(name)
        self.engine(*(cmd + [IMAGE] + list(args)))
        return name

    def logs(self, name):
        r = self.engine("logs", name, check=False)
        return (r.stdout + r.stderr)[-3000:]

    def remove(self, name):
        self.engine("rm", "-f", "-v", "-t", "5", name, check=False)  # -v: its anonymous volumes

    def cleanup(self):
        for c in self.containers:
            self.remove(c)
        for v in self.volumes:
            self.engine("volume", "rm", "-f", v, check=False)


@pytest.fixture
def containers(engine, request):
    c = Containers(engine)
    request.addfinalizer(c.cleanup)
    return c


def request(port, method, path, body=None, headers=None, timeout=30):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    try:
        conn.request(method, path, body=body, headers=headers or {})
        r = conn.getresponse()
        return r.status, r.headers, r.read()
    finally:
        conn.close()


def wait_healthz(port, containers, name):
    deadline = time.monotonic() + START_TIMEOUT
    last = None
    while time.monotonic() < deadline:
        try:
            status, _, body = request(port, "GET", "/healthz", timeout=5)
            if status == 200:
                return json.loads(body)
            last = status
        except (OSError, http.client.HTTPException) as e:
            last = e
        time.sleep(0.5)
    raise AssertionError("no /healthz on 127.0.0.1:%d within %d s (%r); logs:\n%s"
                         % (port, START_TIMEOUT, last, containers.logs(name)))


def solve(port):
    status, headers, body = request(port, "POST", "/v1/solve", json.dumps(SOLVE).encode(),
                                    {"Content-Type": "application/json"}, timeout=60)
    assert status == 200, (status, body[:500])
    return headers, json.loads(body)


def inspect(engine, name):
    return json.loads(engine("inspect", name).stdout)[0]


def test_image_keeps_its_healthcheck(engine):
    """--format docker: the built image carries the Dockerfile's HEALTHCHECK,
    on the environment's port, and its user and volume."""
    cfg = json.loads(engine("image", "inspect", IMAGE).stdout)[0]
    conf = cfg.get("Config") or {}
    hc = conf.get("Healthcheck") or cfg.get("Healthcheck")
    assert hc and hc.get("Test"), "image %s has no HEALTHCHECK: %s" % (IMAGE, json.dumps(conf)[:1000])
    test = " ".join(hc["Test"])
    assert "/healthz" in test and "${COLIMPACT_PORT:-8080}" in test, test
    assert conf.get("User") == "colimpact"
    assert "/data" in (conf.get("Volumes") or {})
    assert "COLIMPACT_PORT=8080" in conf.get("Env", [])


def test_serve_cache_across_containers_health_on_env_port(engine, containers):
    port = free_port()
    vol = containers.volume()
    env = {"COLIMPACT_PORT": str(port)}

    first = containers.run(env, [(port, port)], vol)
    assert wait_healthz(port, containers, first) == {"status": "ok"}
    headers, body = solve(port)
    assert body.get("cached") is False, body
    assert headers.get("X-Cache") != "hit"
    # The server, PID 1 of the container, runs as the image's user.
    status = engine("exec", first, "cat", "/proc/1/status").stdout
    uid = [line.split()[1] for line in status.splitlines() if line.startswith("Uid:")][0]
    assert uid != "0", status
    assert uid == engine("exec", first, "id", "-u", "colimpact").stdout.strip(), status
    engine("stop", "-t", "30", first)
    containers.remove(first)

    second = containers.run(env, [(port, port)], vol)
    wait_healthz(port, containers, second)
    headers, again = solve(port)
    assert again.get("cached") is True, again
    assert headers.get("X-Cache") == "hit", dict(headers)
    assert again.get("result") == body.get("result")

    # The image's health check, run now, on the port of the environment.
    ins = inspect(engine, second)
    test = " ".join(ins["Config"]["Healthcheck"]["Test"])
    assert "${COLIMPACT_PORT:-8080}" in test, test
    assert "COLIMPACT_PORT=%d" % port in ins["Config"]["Env"]
    if engine.name == "podman":
        r = engine("healthcheck", "run", second, check=False)
        assert r.returncode == 0, "healthcheck run: exit %d %s%s\n%s" % (
            r.returncode, r.stdout, r.stderr, containers.logs(second))
    else:
        deadline = time.monotonic() + START_TIMEOUT
        while inspect(engine, second)["State"].get("Health", {}).get("Status") != "healthy":
            assert time.monotonic() < deadline, inspect(engine, second)["State"]
            time.sleep(1)


def test_healthcheck_is_not_fooled_by_port_8080(engine, containers):
    """The server told to listen on 8080 (a flag wins over the environment)
    while the container's COLIMPACT_PORT is another port: /healthz answers
    on 8080, which a check hard-wired to 8080 would take for health, and the
    image's check, asking the configured port, fails."""
    port = free_port()
    host = free_port()
    name = containers.run({"COLIMPACT_PORT": str(port)}, [(host, 8080)],
                          args=["serve", "--port", "8080"])
    assert wait_healthz(host, containers, name) == {"status": "ok"}
    # What the check was: 8080 answers ok inside the container.
    old = ("exec 3<>/dev/tcp/127.0.0.1/8080 && printf \"GET /healthz HTTP/1.0\\r\\n\\r\\n\" >&3"
           " && grep -q '\"ok\"' <&3")
    assert engine("exec", name, "bash", "-c", old, check=False).returncode == 0
    if engine.name != "podman":
        pytest.skip("healthcheck run is podman's; docker reports health only every interval")
    time.sleep(6)  # past the start period (5 s): a failure counts
    r = engine("healthcheck", "run", name, check=False)
    assert r.returncode != 0, "health check passed with nothing on COLIMPACT_PORT=%d: %s%s" % (
        port, r.stdout, r.stderr)
    assert "unhealthy" in (r.stdout + r.stderr), (r.stdout, r.stderr)
