-- A first-order solve that is never the same twice, so every answer is
-- computed and stored: m = 1 + k*1e-7 with k distinct across the wrk
-- threads (k = counter * threads + thread index) and across runs (BENCH_SEED
-- offsets k).  History 0, or with BENCH_HISTORY=default the default
-- 400-sample history (no "options": the answer is printed with its history
-- and stored; bench_http.sh runs that on a server of its own with a fresh
-- cache, to measure the cache growth per answer).
local threads_n = tonumber(os.getenv("WRK_THREADS") or "1")
local seed = tonumber(os.getenv("BENCH_SEED") or "0")
local options = os.getenv("BENCH_HISTORY") == "default" and "" or ',"options":{"history":0}'
local counter = 0
local thread_no = 0

-- setup() runs in wrk's main Lua state; thread:set() makes `index` a global
-- of that thread's own state (so it must not be a local here).
function setup(thread)
   thread:set("index", thread_no)
   thread_no = thread_no + 1
end

function request()
   local k = seed + counter * threads_n + (index or 0)
   counter = counter + 1
   local body = string.format(
      '{"model":"first_order","params":{"m":%.9f,"v":1,"e":0.01,"alpha":0}%s}', 1 + k * 1e-7,
      options)
   return wrk.format("POST", "/v1/solve", {["Content-Type"] = "application/json"}, body)
end

dofile((os.getenv("BENCH_DIR") or "bench") .. "/wrk_report.lua")
