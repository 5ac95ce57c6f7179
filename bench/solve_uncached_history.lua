-- Like solve_uncached.lua, but with the default 400-sample history: every
-- answer (about 47 KB of JSON) is computed and handed to the cache writer.
-- For measuring the cost of storing answers (not run by make bench).
local threads_n = tonumber(os.getenv("WRK_THREADS") or "1")
local seed = tonumber(os.getenv("BENCH_SEED") or "0")
local counter = 0
local thread_no = 0

function setup(thread)
   thread:set("index", thread_no)
   thread_no = thread_no + 1
end

function request()
   local k = seed + counter * threads_n + (index or 0)
   counter = counter + 1
   local body = string.format(
      '{"model":"first_order","params":{"m":%.9f,"v":1,"e":0.01,"alpha":0}}', 1 + k * 1e-7)
   return wrk.format("POST", "/v1/solve", {["Content-Type"] = "application/json"}, body)
end

dofile((os.getenv("BENCH_DIR") or "bench") .. "/wrk_report.lua")
