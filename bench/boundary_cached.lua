-- The same boundary lookup again and again: after the warm-up in
-- bench_http.sh every answer comes from the cache (X-Cache: hit).
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = '{"e":0.01,"alpha":0,"v":0.1}'
dofile((os.getenv("BENCH_DIR") or "bench") .. "/wrk_report.lua")
