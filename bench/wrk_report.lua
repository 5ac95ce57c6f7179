-- wrk_report.lua: the done() of every bench/*.lua script.  Prints one line
--   BENCH requests=N non2xx=N connect=N read=N write=N timeout=N rps=X p50_ms=X p99_ms=X
-- that bench_http.sh reads.  non2xx is wrk's count of answers outside
-- 2xx/3xx (the server sends no 3xx), so 2xx = requests - non2xx.
function done(summary, latency, requests)
   local e = summary.errors
   local secs = summary.duration / 1e6
   io.write(string.format(
      "BENCH requests=%d non2xx=%d connect=%d read=%d write=%d timeout=%d rps=%.1f p50_ms=%.3f p99_ms=%.3f max_ms=%.3f\n",
      summary.requests, e.status, e.connect, e.read, e.write, e.timeout,
      summary.requests / secs,
      latency:percentile(50) / 1000, latency:percentile(99) / 1000, latency.max / 1000))
end
