-- GET /healthz: the server's own overhead (no handler, no cache).
wrk.method = "GET"
wrk.path = "/healthz"
dofile((os.getenv("BENCH_DIR") or "bench") .. "/wrk_report.lua")
