-- The same design query (the README's aluminium tube, allowable speed for
-- no collapse) again and again: after the warm-up every answer is a hit.
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = '{"physical":{"E":70e9,"rho":2700,"A":7.54e-5,"r":8.49e-3,"L":1.0,"mass":50,"imperfection":1e-3},"target":"no_collapse"}'
dofile((os.getenv("BENCH_DIR") or "bench") .. "/wrk_report.lua")
