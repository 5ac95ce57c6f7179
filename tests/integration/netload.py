"""Load and latency helpers of the availability tests: test_lanes.py
and test_slow_clients.py.

Everything here uses raw sockets and measures with time.monotonic():

- `exchange()`: one request on a NEW connection (connect, send, read the
  whole answer), blocking with a timeout; the latency runs from just before
  connect() to the last byte of the answer, so it includes the accept (what
  a health check or a new client sees).
- `Prober`: a thread with a selectors loop that starts a new exchange every
  `interval` seconds whatever the earlier ones are doing (an answer that
  hangs does not delay the next probe, and the probes do not queue behind
  each other in the test process), each one on a NEW connection, optionally
  from a given source address; every outcome is recorded (latency, status,
  or the error: timeout, refused, reset, closed).
- `SlowClients`: a thread holding N non-blocking connections that send a
  partial request and then one header line every `drip` seconds, never
  finishing; it records which connections the server closed and when.

The `serve` flags of the two lanes and the connection limits are
new.  `serve_args()` passes them; with COLIMPACT_BASELINE=1 it drops
them, so that the same harness can be pointed at a server that does not know
them and report what it measures there (the assertions still apply, and fail
on such a server: that is the point of them).
"""

import errno
import json
import os
import selectors
import socket
import threading
import time

NEW_FLAGS = (
    "--long-threads",
    "--long-queue",
    "--short-lane-ms",
    "--max-connections",
    "--max-connections-per-ip",
    "--request-read-seconds",
)


def baseline():
    return os.environ.get("COLIMPACT_BASELINE") == "1"


def serve_args(*args):
    """The serve arguments (flag, value, flag, value...); without the flags of
    the lanes when COLIMPACT_BASELINE=1."""
    args = [str(a) for a in args]
    if not baseline():
        return args
    out = []
    i = 0
    while i < len(args):
        if args[i] in NEW_FLAGS:
            i += 2
            continue
        out.append(args[i])
        i += 1
    return out


def raw_request(method, path, body=None, headers=None, close=True):
    """The bytes of an HTTP/1.1 request."""
    if isinstance(body, (dict, list)):
        body = json.dumps(body)
    if isinstance(body, str):
        body = body.encode("utf-8")
    h = {"Host": "colimpact"}
    if body is not None:
        h["Content-Type"] = "application/json"
        h["Content-Length"] = str(len(body))
    if close:
        h["Connection"] = "close"
    h.update(headers or {})
    head = "%s %s HTTP/1.1\r\n" % (method, path) + "".join("%s: %s\r\n" % kv for kv in h.items())
    return head.encode("ascii") + b"\r\n" + (body or b"")


def parse_head(data):
    """(status, headers dict with lower-case names, header length) of an
    answer whose head is complete in data, else None."""
    end = data.find(b"\r\n\r\n")
    if end < 0:
        return None
    lines = data[:end].decode("latin-1").split("\r\n")
    parts = lines[0].split(" ", 2)
    status = int(parts[1]) if len(parts) > 1 and parts[1].isdigit() else -1
    headers = {}
    for line in lines[1:]:
        k, _, v = line.partition(":")
        headers[k.strip().lower()] = v.strip()
    return status, headers, end + 4


class Result:
    """The outcome of one exchange."""

    def __init__(self, tag, start):
        self.tag = tag
        self.start = start  # time.monotonic() just before connect()
        self.latency = None  # seconds to the whole answer (None: no answer)
        self.status = None
        self.headers = {}
        self.body = b""
        self.error = None  # "timeout", "refused", "reset", "closed", "error: ..."
        self.ended = None  # time.monotonic() at the answer or the error

    @property
    def ok(self):
        return self.latency is not None

    def json(self):
        return json.loads(self.body.decode("utf-8"))

    def __repr__(self):
        if self.ok:
            return "<%s %d in %.1f ms>" % (self.tag, self.status, self.latency * 1e3)
        if self.error is None:
            return "<%s pending>" % self.tag
        return "<%s %s after %.1f ms>" % (self.tag, self.error, ((self.ended or time.monotonic()) - self.start) * 1e3)


def _complete(data):
    """(status, headers, body) when data holds a whole answer, else None."""
    head = parse_head(data)
    if head is None:
        return None
    status, headers, n = head
    if "content-length" in headers:
        want = int(headers["content-length"])
        if len(data) - n >= want:
            return status, headers, data[n : n + want]
        return None
    return None  # no length: complete at EOF only


def _finish_at_eof(res, data):
    head = parse_head(data)
    if head is None:
        res.error = "closed" if not data else "closed mid-answer"
        return
    status, headers, n = head
    res.status, res.headers, res.body = status, headers, data[n:]
    if "content-length" in headers and len(res.body) < int(headers["content-length"]):
        res.error = "closed mid-body"
        return
    res.latency = time.monotonic() - res.start


def exchange(host, port, raw, tag="", source=None, timeout=5.0):
    """One request on a new connection (blocking, at most `timeout` seconds
    in all): a Result."""
    res = Result(tag, time.monotonic())
    deadline = res.start + timeout
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        if source:
            s.bind((source, 0))
        s.settimeout(timeout)
        s.connect((host, port))
        s.sendall(raw)
        data = b""
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise socket.timeout()
            s.settimeout(left)
            chunk = s.recv(65536)
            if not chunk:
                _finish_at_eof(res, data)
                return res
            data += chunk
            done = _complete(data)
            if done:
                res.latency = time.monotonic() - res.start
                res.status, res.headers, res.body = done
                return res
    except socket.timeout:
        res.error = "timeout"
    except ConnectionRefusedError:
        res.error = "refused"
    except (ConnectionResetError, BrokenPipeError):
        res.error = "reset"
    except OSError as e:
        res.error = "error: %s" % e
    finally:
        s.close()
        res.ended = time.monotonic()
    return res


def exchange_async(host, port, raw, tag="", source=None, timeout=5.0):
    """exchange() in a thread: (thread, holder) where holder[0] is the Result
    once thread.join() returns."""
    holder = [None]

    def run():
        holder[0] = exchange(host, port, raw, tag, source, timeout)

    t = threading.Thread(target=run, daemon=True)
    t.start()
    return t, holder


class _Pending:
    def __init__(self, res, sock, raw, deadline):
        self.res, self.sock, self.raw, self.deadline = res, sock, raw, deadline
        self.sent = 0
        self.data = b""


class Prober(threading.Thread):
    """Starts make(i) -> (tag, raw request) every `interval` seconds for
    `duration` seconds, each on a new connection (from `source` if given),
    in one selectors loop; `results` holds every Result in start order."""

    def __init__(self, host, port, make, interval, duration, source=None, timeout=3.0):
        super().__init__(daemon=True)
        self.host, self.port, self.make = host, port, make
        self.interval, self.duration = interval, duration
        self.source, self.timeout = source, timeout
        self.results = []
        self.failure = None

    def run(self):
        try:
            self._loop()
        except Exception as e:  # reported by the test, not lost in the thread
            self.failure = e

    def _start(self, sel, i):
        tag, raw = self.make(i)
        res = Result(tag, time.monotonic())
        self.results.append(res)
        s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        s.setblocking(False)
        try:
            if self.source:
                s.bind((self.source, 0))
            rc = s.connect_ex((self.host, self.port))
        except OSError as e:
            res.error = "error: %s" % e
            res.ended = time.monotonic()
            s.close()
            return
        if rc not in (0, errno.EINPROGRESS):
            res.error = "refused" if rc == errno.ECONNREFUSED else "error: %s" % os.strerror(rc)
            res.ended = time.monotonic()
            s.close()
            return
        p = _Pending(res, s, raw, res.start + self.timeout)
        sel.register(s, selectors.EVENT_WRITE, p)

    def _end(self, sel, p, error=None):
        sel.unregister(p.sock)
        p.sock.close()
        p.res.ended = time.monotonic()
        if error:
            p.res.error = error

    def _loop(self):
        sel = selectors.DefaultSelector()
        t0 = time.monotonic()
        end = t0 + self.duration
        i = 0
        next_at = t0
        while True:
            now = time.monotonic()
            while now >= next_at and next_at < end:
                self._start(sel, i)
                i += 1
                next_at = t0 + i * self.interval
            pending = [key.data for key in sel.get_map().values()]
            if next_at >= end and not pending:
                break
            wait = 0.05
            if next_at < end:
                wait = min(wait, max(0.0, next_at - now))
            for p in pending:
                wait = min(wait, max(0.0, p.deadline - now))
            for key, ev in sel.select(wait):
                self._event(sel, key.data, ev)
            now = time.monotonic()
            for key in list(sel.get_map().values()):
                if now >= key.data.deadline:
                    self._end(sel, key.data, "timeout")
        sel.close()

    def _event(self, sel, p, ev):
        try:
            if ev & selectors.EVENT_WRITE:
                if p.sent == 0:
                    err = p.sock.getsockopt(socket.SOL_SOCKET, socket.SO_ERROR)
                    if err:
                        self._end(sel, p, "refused" if err == errno.ECONNREFUSED else "error: %s" % os.strerror(err))
                        return
                p.sent += p.sock.send(p.raw[p.sent :])
                if p.sent >= len(p.raw):
                    sel.modify(p.sock, selectors.EVENT_READ, p)
                return
            chunk = p.sock.recv(65536)
        except (BlockingIOError, InterruptedError):
            return
        except (ConnectionResetError, BrokenPipeError):
            self._end(sel, p, "reset")
            return
        except OSError as e:
            self._end(sel, p, "error: %s" % e)
            return
        if not chunk:
            _finish_at_eof(p.res, p.data)
            self._end(sel, p)
            return
        p.data += chunk
        done = _complete(p.data)
        if done:
            p.res.latency = time.monotonic() - p.res.start
            p.res.status, p.res.headers, p.res.body = done
            self._end(sel, p)


class SlowClients(threading.Thread):
    """n connections from `source` that send `first` and then one header line
    every `drip` seconds (staggered), never ending the request.  Counts
    the connections established, and records the time (since its start)
    at which the server closed each one (EOF or reset) and any bytes it
    answered.  finish() sends the blank line that ends each open request;
    stop() closes them all."""

    def __init__(self, host, port, n, source="127.0.0.1", drip=3.0,
                 first=b"GET /healthz HTTP/1.1\r\nHost: x\r\n"):
        super().__init__(daemon=True)
        self.host, self.port, self.n, self.source = host, port, n, source
        self.drip, self.first = drip, first
        self.started = threading.Event()  # every connect() issued and done or failed
        self.stopping = threading.Event()
        self.finishing = threading.Event()
        self.t0 = None
        self.connected = 0  # established and the partial request sent
        self.connected_ids = set()
        self.connect_failed = 0
        self.closed = {}  # index -> seconds since t0 when the server closed it
        self.answered = {}  # index -> first bytes the server sent
        self.lines_sent = 0
        self.failure = None

    def open_count(self):
        return self.connected - len(self.closed)

    def finish(self, timeout=10.0):
        """End every open request (its blank line) and wait until each open
        connection has an answer or was closed: the number answered 200."""
        open_before = set(self.connected_ids) - set(self.closed)
        self.finishing.set()
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            pending = [i for i in open_before if i not in self.answered and i not in self.closed]
            if not pending:
                break
            time.sleep(0.05)
        return sum(1 for v in list(self.answered.values()) if v.startswith(b"HTTP/1.1 200"))

    def stop(self):
        self.stopping.set()
        self.join(10)

    def run(self):
        try:
            self._loop()
        except Exception as e:
            self.failure = e
        finally:
            self.started.set()

    def _loop(self):
        sel = selectors.DefaultSelector()
        socks = {}
        self.t0 = time.monotonic()
        connecting = {}
        for i in range(self.n):
            s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            s.setblocking(False)
            s.bind((self.source, 0))
            rc = s.connect_ex((self.host, self.port))
            if rc not in (0, errno.EINPROGRESS):
                self.connect_failed += 1
                s.close()
                continue
            connecting[i] = s
            sel.register(s, selectors.EVENT_WRITE, i)
        # Established connections send the partial request, then are watched
        # for EOF; the drip schedule is one line per connection per `drip` s.
        next_drip = {}
        deadline_connect = time.monotonic() + 10
        finished = False
        while not self.stopping.is_set():
            now = time.monotonic()
            if self.finishing.is_set() and not finished and not connecting:
                finished = True
                next_drip.clear()
                for s in socks.values():
                    try:
                        s.send(b"\r\n")
                    except OSError:
                        pass  # seen as a close by recv
            if connecting and now > deadline_connect:
                for i, s in connecting.items():
                    sel.unregister(s)
                    s.close()
                    self.connect_failed += 1
                connecting.clear()
            if not connecting:
                self.started.set()
            for key, ev in sel.select(0.02):
                i = key.data
                s = key.fileobj
                if i in connecting:
                    err = s.getsockopt(socket.SOL_SOCKET, socket.SO_ERROR)
                    del connecting[i]
                    if err:
                        sel.unregister(s)
                        s.close()
                        self.connect_failed += 1
                        continue
                    try:
                        s.send(self.first)
                    except OSError:
                        pass  # seen as a close below
                    self.connected += 1
                    self.connected_ids.add(i)
                    socks[i] = s
                    sel.modify(s, selectors.EVENT_READ, i)
                    next_drip[i] = time.monotonic() + self.drip * (1 + (i % 100) / 100.0)
                    continue
                try:
                    chunk = s.recv(4096)
                except (BlockingIOError, InterruptedError):
                    continue
                except OSError:
                    chunk = b""
                if chunk:
                    self.answered.setdefault(i, chunk[:200])
                    continue
                self.closed[i] = time.monotonic() - self.t0
                sel.unregister(s)
                s.close()
                del socks[i]
                next_drip.pop(i, None)
            now = time.monotonic()
            for i, at in list(next_drip.items()):
                if now >= at:
                    try:
                        socks[i].send(b"X-Slow-%d: %d\r\n" % (i, self.lines_sent))
                        self.lines_sent += 1
                    except (BlockingIOError, InterruptedError):
                        pass
                    except OSError:
                        pass  # the close is seen by recv
                    next_drip[i] = now + self.drip
        for s in list(socks.values()) + list(connecting.values()):
            try:
                sel.unregister(s)
            except (KeyError, ValueError):
                pass
            s.close()
        sel.close()


def percentile(values, p):
    """Nearest-rank percentile (p in 0..100) of a non-empty list."""
    v = sorted(values)
    k = max(0, min(len(v) - 1, int(-(-p * len(v) // 100)) - 1))
    return v[k]


def summary(results):
    """A line: answered/total, p50/p99/max in ms of the answered, the errors."""
    lat = [r.latency * 1e3 for r in results if r.ok]
    errs = {}
    for r in results:
        if not r.ok:
            errs[r.error] = errs.get(r.error, 0) + 1
    if not lat:
        return "0/%d answered; errors %s" % (len(results), errs)
    return "%d/%d answered, p50 %.2f ms, p99 %.2f ms, max %.2f ms; errors %s" % (
        len(lat), len(results), percentile(lat, 50), percentile(lat, 99), max(lat), errs or "none")
