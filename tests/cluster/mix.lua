-- mix.lua: the request mix of tests/integration/test_cluster.py (wrk -s).
-- Each wrk thread cycles through the POST /v1/solve bodies of the file
-- $CLUSTER_BODIES (one JSON body a line), each thread from a different one,
-- so that every body is asked again and again: once the test has warmed them
-- (each asked through HAProxy, and of the instance measured directly), every
-- answer is a cache hit and the load measures the service path (HTTP, the
-- routing, the cache read), not solves.
--
-- done() prints one line that the test reads:
--   CLUSTER requests=N rps=X n2xx=N n4xx=N n5xx=N nother=N hits=N
--           connect=N read=N write=N timeout=N
-- the answers by status class and those with X-Cache: hit (counted by
-- response() in every thread), and wrk's own request count and socket
-- errors.  Per thread the counts are number globals (done() reads them with
-- thread:get(), which copies flat values only).
local path = os.getenv("CLUSTER_BODIES") or "bodies.jsonl"
local bodies = {}
for line in io.lines(path) do
   if line ~= "" then bodies[#bodies + 1] = line end
end

local threads = {}
function setup(thread)
   thread:set("index", #threads)
   threads[#threads + 1] = thread
end

local i = 0
function init(args)
   i = (index or 0) % #bodies
   n2xx, n4xx, n5xx, nother, hits = 0, 0, 0, 0, 0
end

-- CLUSTER_FRESH=1: every request a new question instead (the first body
-- with its "v" replaced by one no other request asks: $CLUSTER_RUN, the
-- thread index and a counter), so that every answer is computed: the load measures solves
-- through the service, as users with new questions make it.
local fresh = os.getenv("CLUSTER_FRESH") == "1"
local run = tonumber(os.getenv("CLUSTER_RUN") or "0") -- each run its own questions
local n = 0

local headers = {["Content-Type"] = "application/json"}
function request()
   if fresh then
      n = n + 1
      local v = string.format("%.12f", 1 + ((run * 64 + (index or 0)) * 1e6 + n) * 1e-9)
      local b = bodies[1]:gsub('"v": *[0-9.eE+-]+', '"v":' .. v, 1)
      return wrk.format("POST", "/v1/solve", headers, b)
   end
   i = i % #bodies + 1
   return wrk.format("POST", "/v1/solve", headers, bodies[i])
end

function response(status, hdrs, body)
   if status >= 200 and status < 300 then
      n2xx = n2xx + 1
   elseif status >= 400 and status < 500 then
      n4xx = n4xx + 1
   elseif status >= 500 and status < 600 then
      n5xx = n5xx + 1
   else
      nother = nother + 1
   end
   if (hdrs["X-Cache"] or hdrs["x-cache"]) == "hit" then hits = hits + 1 end
end

function done(summary, latency, requests)
   local c = {n2xx = 0, n4xx = 0, n5xx = 0, nother = 0, hits = 0}
   for _, t in ipairs(threads) do
      for k in pairs(c) do c[k] = c[k] + (t:get(k) or 0) end
   end
   local e = summary.errors
   io.write(string.format(
      "CLUSTER requests=%d rps=%.1f n2xx=%d n4xx=%d n5xx=%d nother=%d hits=%d" ..
         " connect=%d read=%d write=%d timeout=%d\n",
      summary.requests, summary.requests / (summary.duration / 1e6), c.n2xx, c.n4xx, c.n5xx,
      c.nother, c.hits, e.connect, e.read, e.write, e.timeout))
end
