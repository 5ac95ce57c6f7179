-- The same first-order solve again and again (history 0): after the warm-up
-- in bench_http.sh every answer comes from the cache (X-Cache: hit).
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = '{"model":"first_order","params":{"m":6,"v":1,"e":0.01,"alpha":0},"options":{"history":0}}'
dofile((os.getenv("BENCH_DIR") or "bench") .. "/wrk_report.lua")
