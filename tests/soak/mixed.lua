-- mixed.lua: the mixed load of tests/soak/soak.sh (wrk -s).  Each request is
-- drawn at random (weights per 10,000 below):
--   healthz    GET /healthz
--   cached     one of the solves of cached.jsonl (soak.sh warms them: hits)
--   uncached   a first-order solve with random m, v (9 decimals: misses)
--   classify   GET /v1/classify at a random (m, v) of the map of e = 0.01
--              (soak.sh computes that map first: read from the cached map)
--   sweep      a 10-point sweep in m from a random start, random v
--   long       0.5 %: a 30 x 30 region map with a random e (20-230 ms alone)
--              or an 8 x 8-element finite-element solve (~40 ms alone)
-- done() prints one line
--   SOAK requests=N rps=X p50_ms=X p99_ms=X max_ms=X n2xx=N n3xx=N n4xx=N
--        n5xx=N connect=N read=N write=N timeout=N sent_<kind>=N...
-- that soak.sh reads.  Status classes are counted in response() (wrk's own
-- non-2xx count lumps 4xx and 5xx together).  SOAK_SEED seeds the draws.
local dir = os.getenv("SOAK_DIR") or "tests/soak"
local seed = tonumber(os.getenv("SOAK_SEED") or "1")
local KINDS = {"healthz", "cached", "uncached", "classify", "sweep", "long"}
-- SOAK_LONG: the long requests per 10,000 (default 50, 0.5 %); healthz
-- takes up the difference.
local long = tonumber(os.getenv("SOAK_LONG") or "50")
local WEIGHTS = {2550 - long, 3000, 2000, 1450, 1000, long}

local cached = {}
for line in io.lines(dir .. "/cached.jsonl") do
   if line ~= "" then cached[#cached + 1] = line end
end

local threads = {}
function setup(thread)
   thread:set("index", #threads)
   threads[#threads + 1] = thread
end

local JSON = {["Content-Type"] = "application/json"}

function init(args)
   math.randomseed(seed * 7919 + (index or 0))
   n2xx, n3xx, n4xx, n5xx = 0, 0, 0, 0
   sent = {}
   for _, k in ipairs(KINDS) do sent[k] = 0 end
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

function request()
   local kind = pick()
   sent[kind] = sent[kind] + 1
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

function response(status, headers, body)
   if status < 300 then n2xx = n2xx + 1
   elseif status < 400 then n3xx = n3xx + 1
   elseif status < 500 then n4xx = n4xx + 1
   else n5xx = n5xx + 1 end
end

function done(summary, latency, requests)
   local c = {n2xx = 0, n3xx = 0, n4xx = 0, n5xx = 0}
   local s = {}
   for _, k in ipairs(KINDS) do s[k] = 0 end
   for _, t in ipairs(threads) do
      for k in pairs(c) do c[k] = c[k] + (t:get(k) or 0) end
      local ts = t:get("sent")
      for _, k in ipairs(KINDS) do s[k] = s[k] + ts[k] end
   end
   local e = summary.errors
   local secs = summary.duration / 1e6
   local line = string.format(
      "SOAK requests=%d rps=%.1f p50_ms=%.3f p99_ms=%.3f max_ms=%.3f n2xx=%d n3xx=%d n4xx=%d n5xx=%d "
         .. "connect=%d read=%d write=%d timeout=%d",
      summary.requests, summary.requests / secs, latency:percentile(50) / 1000,
      latency:percentile(99) / 1000, latency.max / 1000, c.n2xx, c.n3xx, c.n4xx, c.n5xx,
      e.connect, e.read, e.write, e.timeout)
   for _, k in ipairs(KINDS) do line = line .. string.format(" sent_%s=%d", k, s[k]) end
   io.write(line .. "\n")
end
