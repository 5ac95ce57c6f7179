-- mixed.lua: the mixed load of tests/soak/soak.sh (wrk -s), for wrk with ONE
-- connection per thread (wrk -tN -cN): each request is timed here, from
-- request() to response() of the same thread (LuaJIT's ffi, CLOCK_MONOTONIC),
-- which only pairs them right when a thread has a single connection.
--
-- Why not wrk's own latency: wrk 4 "corrects" its histogram for coordinated
-- omission before printing it and before done() sees it (stats_correct: every
-- sample longer than the mean interval between a connection's requests adds
-- synthetic samples down to that interval; wg/wrk issues 326, 485).  With a
-- few long requests in a closed loop that swamps the real samples: 0.5 % of
-- requests taking 1 s and the rest 0.4 ms, wrk prints p75 453 ms and p99
-- 983 ms where the requests measured one by one give p75 0.5 ms, p99 2 ms.
-- soak.sh still shows wrk's numbers, as such.
--
-- Each request is drawn at random (weights per 10,000 below):
--   healthz    GET /healthz
--   cached     one of the solves of cached.jsonl (soak.sh warms them: hits)
--   uncached   a first-order solve with random m, v (9 decimals: misses)
--   classify   GET /v1/classify at a random (m, v) of the map of e = 0.01
--              (soak.sh computes that map first: read from the cached map)
--   sweep      a 10-point sweep in m from a random start, random v
--   long       SOAK_LONG per 10,000 (default 50: 0.5 %): a 30 x 30 region map
--              with a random e (20-230 ms alone on 2 cores) or an 8 x 8-element
--              finite-element solve (~40 ms alone)
-- done() prints one line
--   SOAK requests=N rps=X p50_ms=X p99_ms=X max_ms=X n2xx=N n3xx=N n4xx=N
--        n5xx=N connect=N read=N write=N timeout=N wrk_p99_ms=X
--        short_p99_ms=X short_max_ms=X
--        <kind>_n=N <kind>_p50_ms=X <kind>_p99_ms=X <kind>_max_ms=X <kind>_bad=N ...
-- that soak.sh reads: p50/p99/max over every answered request measured here
-- (short_: all but the long ones; <kind>_bad: answers not 2xx), wrk_p99_ms
-- wrk's corrected p99.  SOAK_SEED seeds the draws.
local ffi = require("ffi")
ffi.cdef [[
typedef struct { long tv_sec; long tv_nsec; } soak_timespec;
int clock_gettime(int clk_id, soak_timespec *tp);
]]
local CLOCK_MONOTONIC = 1
local ts = ffi.new("soak_timespec")
local function now_us()
   ffi.C.clock_gettime(CLOCK_MONOTONIC, ts)
   return tonumber(ts.tv_sec) * 1e6 + tonumber(ts.tv_nsec) / 1e3
end

local dir = os.getenv("SOAK_DIR") or "tests/soak"
local seed = tonumber(os.getenv("SOAK_SEED") or "1")
local long = tonumber(os.getenv("SOAK_LONG") or "50")
local KINDS = {"healthz", "cached", "uncached", "classify", "sweep", "long"}
local WEIGHTS = {2550 - long, 3000, 2000, 1450, 1000, long} -- healthz takes up the difference

local cached = {}
for line in io.lines(dir .. "/cached.jsonl") do
   if line ~= "" then cached[#cached + 1] = line end
end

local threads = {}
function setup(thread)
   thread:set("index", #threads)
   threads[#threads + 1] = thread
end

-- Latency histograms in buckets: 10 us wide below 100 ms, 1 ms above.
local function bucket(us)
   if us < 100000 then return math.floor(us / 10) end
   return 10000 + math.floor((us - 100000) / 1000)
end
local function bucket_ms(b) -- the bucket's upper end, ms
   if b < 10000 then return (b + 1) / 100 end
   return 100 + (b - 10000 + 1)
end

local JSON = {["Content-Type"] = "application/json"}

-- Per thread, in globals that done() reads with thread:get(): flat tables
-- and numbers only (this wrk's thread:get() hangs or crashes on nested
-- tables).  hist_<kind>[bucket] = count; n_, max_ (us), bad_<kind>.
local hist, count, maxus, bad = {}, {}, {}, {}

function init(args)
   math.randomseed(seed * 7919 + (index or 0))
   n2xx, n3xx, n4xx, n5xx = 0, 0, 0, 0
   for _, k in ipairs(KINDS) do
      hist[k] = {}
      _G["hist_" .. k] = hist[k]
      count[k], maxus[k], bad[k] = 0, 0, 0
   end
   pending_kind, pending_t0 = nil, 0
end

local function uniform(a, b) return a + (b - a) * math.random() end
local function loguniform(a, b) return math.exp(uniform(math.log(a), math.log(b))) end

local function pick()
   local r = math.random(10000)
   for i, w in ipairs(WEIGHTS) do
      if r <= w then return KINDS[i] end
      r = r - w
   end
   return KINDS[1]
end

local function make(kind)
   if kind == "healthz" then
      return wrk.format("GET", "/healthz")
   elseif kind == "cached" then
      return wrk.format("POST", "/v1/solve", JSON, cached[math.random(#cached)])
   elseif kind == "uncached" then
      local body = string.format(
         '{"model":"first_order","params":{"m":%.9f,"v":%.9f,"e":0.01},"options":{"history":0}}',
         uniform(1, 20), uniform(0.5, 3))
      return wrk.format("POST", "/v1/solve", JSON, body)
   elseif kind == "classify" then
      return wrk.format("GET", string.format("/v1/classify?m=%.6g&v=%.6g&e=0.01",
                                             loguniform(0.02, 900), loguniform(0.04, 25)))
   elseif kind == "sweep" then
      local from = uniform(1, 10)
      local body = string.format(
         '{"vary":"m","values":{"from":%.6f,"to":%.6f,"points":10},"fixed":{"v":%.6f,"e":0.01},'
            .. '"options":{"history":0}}', from, from + 5, uniform(0.5, 2))
      return wrk.format("POST", "/v1/sweep", JSON, body)
   end
   if math.random(2) == 1 then
      local body = string.format('{"e":%.6f,"alpha":0,"N":1,"grid":[30,30]}', uniform(0.005, 0.05))
      return wrk.format("POST", "/v1/regions", JSON, body)
   end
   local body = string.format(
      '{"model":"fe","params":{"m":%.6f,"v":1,"e":0.01,"eps_E":0.001,"N":8},'
         .. '"options":{"fe_elements":8,"history":0}}', uniform(4, 10))
   return wrk.format("POST", "/v1/solve", JSON, body)
end

function request()
   pending_kind = pick()
   local req = make(pending_kind)
   pending_t0 = now_us()
   return req
end

function response(status, headers, body)
   local us = now_us() - pending_t0
   local k = pending_kind or "healthz"
   local h = hist[k]
   local b = bucket(us)
   h[b] = (h[b] or 0) + 1
   count[k] = count[k] + 1
   if us > maxus[k] then maxus[k] = us end
   if status < 300 then n2xx = n2xx + 1
   elseif status < 400 then n3xx = n3xx + 1
   elseif status < 500 then n4xx = n4xx + 1
   else n5xx = n5xx + 1 end
   if status >= 300 then bad[k] = bad[k] + 1 end
   _G["n_" .. k], _G["max_" .. k], _G["bad_" .. k] = count[k], maxus[k], bad[k]
end

-- p-th percentile (ms) of merged histograms
local function percentile(hs, p)
   local n, buckets = 0, {}
   local merged = {}
   for _, h in ipairs(hs) do
      for b, c in pairs(h) do
         if not merged[b] then buckets[#buckets + 1] = b end
         merged[b] = (merged[b] or 0) + c
         n = n + c
      end
   end
   if n == 0 then return 0 end
   table.sort(buckets)
   local rank = math.ceil(p / 100 * n)
   local seen = 0
   for _, b in ipairs(buckets) do
      seen = seen + merged[b]
      if seen >= rank then return bucket_ms(b) end
   end
   return bucket_ms(buckets[#buckets])
end

function done(summary, latency, requests)
   local c = {n2xx = 0, n3xx = 0, n4xx = 0, n5xx = 0}
   local per = {} -- kind -> {hists, n, max, bad}
   for _, k in ipairs(KINDS) do per[k] = {hists = {}, n = 0, max = 0, bad = 0} end
   for _, t in ipairs(threads) do
      for k in pairs(c) do c[k] = c[k] + (t:get(k) or 0) end
      for _, k in ipairs(KINDS) do
         local e = per[k]
         e.hists[#e.hists + 1] = t:get("hist_" .. k) or {}
         e.n = e.n + (t:get("n_" .. k) or 0)
         e.bad = e.bad + (t:get("bad_" .. k) or 0)
         e.max = math.max(e.max, t:get("max_" .. k) or 0)
      end
   end
   local all, short = {}, {}
   local all_max, short_max = 0, 0
   for _, k in ipairs(KINDS) do
      for _, h in ipairs(per[k].hists) do
         all[#all + 1] = h
         if k ~= "long" then short[#short + 1] = h end
      end
      all_max = math.max(all_max, per[k].max)
      if k ~= "long" then short_max = math.max(short_max, per[k].max) end
   end
   local e = summary.errors
   local secs = summary.duration / 1e6
   local line = string.format(
      "SOAK requests=%d rps=%.1f p50_ms=%.3f p99_ms=%.3f max_ms=%.3f n2xx=%d n3xx=%d n4xx=%d n5xx=%d "
         .. "connect=%d read=%d write=%d timeout=%d wrk_p99_ms=%.3f short_p99_ms=%.3f short_max_ms=%.3f",
      summary.requests, summary.requests / secs, percentile(all, 50), percentile(all, 99),
      all_max / 1000, c.n2xx, c.n3xx, c.n4xx, c.n5xx, e.connect, e.read, e.write, e.timeout,
      latency:percentile(99) / 1000, percentile(short, 99), short_max / 1000)
   for _, k in ipairs(KINDS) do
      local p = per[k]
      line = line .. string.format(" %s_n=%d %s_p50_ms=%.3f %s_p99_ms=%.3f %s_max_ms=%.3f %s_bad=%d",
                                   k, p.n, k, percentile(p.hists, 50), k, percentile(p.hists, 99),
                                   k, p.max / 1000, k, p.bad)
   end
   io.write(line .. "\n")
end
