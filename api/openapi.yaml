openapi: 3.0.3
info:
  title: colimpact
  version: 0.1.0
  description: |
    An elastic column of N bays with a mass at one end strikes a rigid wall.
    colimpact computes the coefficient of restitution C_R, the response
    region, loads, phases, contacts, energies and time histories with the
    linear solution or the first-order nonlinear 2-DOF model (the physics:
    docs/model.md).

    The command line runs the same handler on the same JSON:
    `colimpact solve [FILE|-]` prints the response (or the error object) on
    stdout and exits 0 on success (200), 2 for a bad request (400, 413) and
    1 when the computation failed (422, 500).
    `colimpact batch [FILE|-]` reads JSON lines (one solve request per line,
    at most 100000 request lines, blank lines skipped) and prints one line
    per request line, in order: the solve response, or the
    `BatchItemError` with the line number; it exits with the code of the
    worst line (2 over 1 over 0) after every line.

    Units. Times are in tau and loads in units of the Euler load P_E
    whatever the input (docs/model.md, nondimensional form); for physical input the SI
    values are added under names that say so (`derived`, `history_si`,
    `..._s`, `..._N`, `..._ms`).

    Strictness. The body must be strict RFC 8259 JSON of at most 1 MiB
    (1048576 bytes): no leading zeros, NaN, Infinity, trailing commas,
    comments, byte order mark, control characters or `\u0000` in strings,
    invalid UTF-8, numbers longer than 63 characters or nesting deeper than
    64. Every object accepts exactly the keys listed here (an unknown key is
    a 400 `unknown_field`, a repeated key a 400 `duplicate_field`); every
    value must have the listed type (a number given as a string is refused);
    numbers must be finite (`1e999` is refused); integer fields accept any
    spelling of an integer (`6`, `6.0`, `6e0`) within the 32-bit range.
    Key order and number spelling do not change the answer.

    Strict HTTP (before any route is looked at; JSON errors, code
    `bad_request` with the header's name or `path` as `field`, then
    `Connection: close`, since nothing after a request whose framing is
    doubtful can be read safely): two `Content-Length` headers (even
    equal), `Content-Length` with `Transfer-Encoding`, two
    `Transfer-Encoding` headers, `Transfer-Encoding` in HTTP/1.0, a list
    other than one `chunked`, a header name with whitespace before the
    colon (`Transfer-Encoding : chunked`), an HTTP/1.1 request without
    `Host` or with two, and a request target with a NUL byte, `%00`, a
    space or control byte, or a byte above 0x7e (percent-encode it) are a
    400; a transfer coding other than `chunked` (`gzip`) is a 501
    `not_implemented` naming `Transfer-Encoding`.  A POST must say
    `Content-Type: application/json` or `application/<x>+json` (any case,
    parameters allowed, a `charset` must be `utf-8`); anything else, two
    of them or none at all is a 415 `unsupported_media_type` naming
    `Content-Type` (the connection is kept): a web page can send
    `text/plain`, a form or a typeless body to a local server without a
    CORS preflight, but not JSON, and no preflight is granted (`OPTIONS` is
    a 405) unless the server was started with `--cors-origin` naming the
    page's origin (CORS below; the 415 holds then too).  HEAD is answered on every GET endpoint: the GET's status and
    headers, no body.  A few malformed requests are refused by
    libmicrohttpd itself before the service sees them, with its own small
    HTML page, and close the connection: a malformed request line (400),
    a `Content-Length` that is not a number (400), malformed chunked
    framing (400), a `Content-Length` or chunk size past 64 bits (413), a
    request line, headers or trailers over the 32 KiB connection buffer
    (414, 431; a chunk line over it: 500) and an HTTP version other than
    1.x (505); the library offers no hook there.

    A path not listed here is a 404 `not_found` (field `path`); a listed
    path with another method a 405 `method_not_allowed` (field `method`,
    `Allow` lists the methods).  Every error answer is the `Error` object;
    the statuses each operation can give are listed with it.

    Every answer carries `X-Request-Id`: the request's own when it is 1
    to 128 printable ASCII characters without spaces, else one the server
    made; the server's log line for the request has it too.

    CORS is off unless the server runs with `--cors-origin ORIGINS`
    (comma-separated `scheme://host[:port]`, or `*`): then a request whose
    `Origin` is listed gets `Access-Control-Allow-Origin` (its origin, or
    `*` for `*`) and `Access-Control-Expose-Headers` (X-Cache,
    X-Request-Id, Retry-After, ETag, Allow, Accept-Post), every answer says
    `Vary: Origin`, and `OPTIONS` with `Access-Control-Request-Method` from
    a listed origin is the preflight's 204 (each path's `options`).  Any
    other origin gets no CORS header, and `OPTIONS` stays a 405.

    gzip: an answer of 1024 bytes or more with status 200 is sent
    `Content-Encoding: gzip` when `Accept-Encoding` takes gzip (`gzip` or
    `x-gzip` with q > 0, or `*` with q > 0 when gzip is not named;
    `gzip;q=0` or `identity` alone do not), and says `Vary:
    Accept-Encoding` coded or not; smaller answers and errors are plain.
    `Content-Length` is the coded body's; HEAD answers the GET's headers.

    ETag: the 200 of a cached answer (solve, regions, boundary, design
    while the cache is on; classify always) carries a strong `ETag`, the
    hash of the answer as the cache stores it: the same for the first
    answer and its repeats, across restarts with the same cache file
    (`"cached"` and how the copy was produced are not part of it); the
    gzip-coded form has its own (`"<hash>-gzip"`).  `If-None-Match` (a
    list, weak comparison, or `*`) matching it on a GET or HEAD
    (`/v1/classify`) is a 304 without a body.  On a POST `If-None-Match` is
    ignored: the target has no current representation (no GET), so the
    condition holds and the answer is sent, 200, with its ETag.

    Numbers in responses read back to exactly the double the service
    computed (shortest of 15, 16 or 17 significant digits); a value that is
    not finite is written as null.
  license:
    name: see the repository
servers:
  - url: http://127.0.0.1:8080
    description: "`colimpact serve` (`make run`)"
paths:
  /v1/solve:
    options:
      summary: CORS preflight (only with --cors-origin)
      operationId: preflightSolve
      description: |
        A browser's preflight before a cross-origin request: a 204 when
        the server runs with `--cors-origin` and the `Origin` is listed;
        otherwise a 405 (`Allow` lists the methods), as without CORS.
      parameters:
        - $ref: '#/components/parameters/Origin'
        - $ref: '#/components/parameters/AccessControlRequestMethod'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
    post:
      summary: Solve one impact
      operationId: solve
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/SolveRequest'
            examples:
              first_order:
                summary: The README's worked example (api/examples/solve_first_order.json)
                value: {"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01, "alpha": 0}}
              linear:
                summary: Linear solution, C_R = 1 (api/examples/solve_linear.json)
                value: {"model": "linear", "params": {"m": 6, "v": 1, "e": 0, "alpha": 0}}
              oblique:
                summary: Oblique impact, alpha_bar = 0.05 (api/examples/solve_alpha.json)
                value: {"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01, "alpha": 0.05, "N": 1}}
              collapse:
                summary: Collapse region, the paper's Fig. 15 (api/examples/solve_collapse.json)
                value: {"model": "first_order", "params": {"m": 15, "v": 1, "e": 0.01}}
              physical:
                summary: Aluminium tube in SI units (api/examples/solve_physical.json); m = 0.372, v = 9.93
                value:
                  model: auto
                  physical: {"E": 7.0e+10, "rho": 2700, "A": 1.0e-4, "r": 0.01, "L": 1, "N": 1,
                             "mass": 10, "v0": 5, "angle_deg": 10, "imperfection": 1.0e-4}
              adaptive:
                summary: Adaptive integrator, 50 history samples (api/examples/solve_options.json)
                value:
                  model: first_order
                  params: {"m": 6, "v": 1, "e": 0.01, "alpha": 0}
                  options: {"integrator": "adaptive", "history": 50, "tolerance": 1.0e-9}
              paper:
                summary: The paper's integrator with a fixed step, no history (api/examples/solve_paper.json)
                value:
                  model: first_order
                  params: {"m": 6, "v": 1, "e": 0.01, "alpha": 0}
                  options: {"integrator": "paper", "step": 0.001, "history": 0}
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: |
            The solution.  Results are cached in SQLite, keyed by the
            canonical validated request (fixed field order, defaults filled
            in, numbers in their shortest exact form) and the service,
            model and answer versions: a repeated question is answered from
            the cache with `X-Cache: hit` and `"cached": true`, byte for
            byte the first answer otherwise (its `cost` included).

            Shape: `options.fields` keeps only the named top-level members
            (`model`, `warnings` with `warning_codes`, and `cached` are
            always written; a member that does not apply, such as `derived`
            for nondimensional input, stays out), so such an answer holds a subset of SolveResponse's
            required members; `options.history_series` likewise keeps only
            the named series of `history` and `history_si`.  A request that
            gives neither is answered in full.

            `"format": "csv"` (or `Accept: text/csv` with the request not
            saying `"format": "json"`) answers the history as a table
            (`text/csv; charset=utf-8; header=present`): a header line, one
            row per sample, the chosen series in the order tau, u0, du0, f,
            P, P1, contact, then for physical input the SI columns t_s, u0_m,
            du0_ms, f_m, P_N, P1_N; LF line ends; numbers exact as in JSON.
            It needs a history (`options.history` >= 2; 0 is a 400 naming
            `options.history`) and takes no `options.fields`; errors stay
            JSON.  `/v1/batch` and `colimpact batch` answer JSON only
            (`"format": "csv"` or `"svg"` there is an item error naming
            `format`).

            `"format": "svg"` (or `Accept: image/svg+xml` with the request
            not saying another format) answers the history as a picture
            (`image/svg+xml`): four panels over one time axis (u0, u0', f,
            P), the contact intervals shaded, the C_R moment dashed, the
            primary peak circled, the linear solution of the same scene
            dashed beside another model's, model, parameters and C_R in the
            caption; axes in ms, mm, m/s and kN for physical input.  It
            needs a history as csv does and takes neither `options.fields`
            nor `options.history_series` (a 400 naming it).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            ETag:
              $ref: '#/components/headers/ETag'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
            X-Cache:
              description: "`hit` (from the cache) or `miss` (computed now; stored by the cache writer unless its queue is full).  Absent while the cache is off (see /healthz): the answer is computed and not stored."
              schema: {type: string, enum: [hit, miss]}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SolveResponse'
            text/csv:
              schema:
                type: string
                description: "The history table (\"format\": \"csv\" or Accept: text/csv)."
            image/svg+xml:
              schema:
                type: string
                description: "The history as a picture (\"format\": \"svg\" or Accept: image/svg+xml)."
        '400':
          description: |
            Malformed or invalid request (command line: exit 2). Codes:
            `bad_json` (field `body`: not strict JSON, empty body),
            `invalid_type` (a value of the wrong JSON type; field `body` when
            the top level is not an object), `unknown_field`,
            `duplicate_field`, `missing_field`, `invalid_value` (not finite,
            not an integer, not one of the allowed names, both or neither of
            two exclusive fields), `invalid_request` (a value outside the
            model's limits, as the core checks them; the limits are the
            schema's `minimum` / `maximum`), `io_error` (command line only:
            the file cannot be read; field `file`), `bad_request` (the HTTP
            framing or target, see Strict HTTP: the header's name or `path`
            as `field`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
              examples:
                unknown_field:
                  value: {"error": {"code": "unknown_field", "field": "params.mass",
                                    "message": "unknown field \"params.mass\"; params accepts: m, v, e, alpha, N, eps_E"}}
                out_of_range:
                  value: {"error": {"code": "invalid_request", "field": "params.m",
                                    "message": "params.m = 0 must be > 0"}}
        '413':
          description: Body larger than 1 MiB (code `too_large`, field `body`; command line exit 2).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '422':
          description: |
            A valid request the model cannot answer (command line: exit 1).
            Codes: `unstable_step` (options.step above the stability limit
            2/omega_max of the explicit or paper integrator, 2 sqrt(2)/omega_max
            of rk4, field
            `options.step`), `limit_exceeded` (the solve needs more than
            options.max_steps steps, field `options.max_steps`),
            `model_error` (for instance a singular mass matrix in free
            flight), `not_implemented` (the finite element drop test with
            alpha != 0, field `params.alpha`).  Also `limit_exceeded` before
            any work when the estimated cost exceeds the work budget
            (`options.max_seconds`, at most the server's
            `--max-request-seconds`, default 30 s): the message names the
            product (elements x bays x time steps for fe, steps for
            first-order) and the limit, the field what drives it
            (`options.fe_elements` or `params.N` for fe, `options.tolerance`
            for auto / fe to a tolerance, `options.step`,
            `options.tolerance` or `params.m` for first-order).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
              examples:
                unstable:
                  value: {"error": {"code": "unstable_step", "field": "options.step",
                                    "message": "step 5 exceeds the stability limit 2.83/omega_max = 2.82834 at impact"}}
                over_budget:
                  value: {"error": {"code": "limit_exceeded", "field": "options.fe_elements",
                                    "message": "estimated 3.84e+04 s of work exceeds the limit of 30 s (options.max_seconds, at most the server's --max-request-seconds): 256 elements/bay x 1000 bays = 256000 elements x 2e+06 steps = 5.12e+11 element-steps; options.fe_elements drives it"}}
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '501':
          $ref: '#/components/responses/NotImplementedCoding'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          description: |
            The lane the request needs is full; code `overloaded`.  Short
            work (estimated under the server's `--short-lane-ms`, default
            20 ms) is refused when more than `--max-inflight` run at once;
            long work (above it: finite elements, maps, large sweeps and
            batches) when the long lane's `--long-threads` workers and
            `--long-queue` waiting places (default 16) are all taken.
            Answered at once; retry after the `Retry-After` seconds.  Or
            code `deadline_exceeded` (field `options.max_seconds`, no
            Retry-After): the computation passed its deadline
            (`options.max_seconds`, at most the server's
            `--max-request-seconds`, counted from the request's arrival, so
            a long request's wait in the queue counts) and was stopped, or
            was not started; a smaller request
            (fewer elements, bays, points, a looser tolerance) fits.  A
            client that disconnects has its computation stopped the same way
            (the server's log says so).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Retry-After:
              description: "Seconds to wait before retrying; sent with `overloaded` only."
              schema: {type: integer, minimum: 1}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
              examples:
                overloaded:
                  value: {"error": {"code": "overloaded", "field": null,
                                    "message": "too many solves in progress; retry shortly"}}
                deadline_exceeded:
                  value: {"error": {"code": "deadline_exceeded", "field": "options.max_seconds",
                                    "message": "the computation passed its deadline of 30 s and was stopped"}}
  /v1/jobs/{id}:
    get:
      summary: A job's state, progress and, when done, its result
      operationId: getJob
      description: |
        `state`: queued, running, done, failed or cancelled.  `progress`
        counts the model runs done against the solves the job's work
        expects (an upper bound: `fraction` stays below 1 until the end),
        with the time elapsed since it started and the time remaining at
        the rate so far.  When the job has ended: its `status` (the HTTP
        status the synchronous request would have had), `result_url`, and
        the answer itself as `result` (a 2xx JSON answer) or
        `error_result` (an error); a CSV or SVG answer only by
        `result_url`.  `restarts` counts the times the server died while
        the job ran (each time it runs again from the start; after 2 it
        fails with `interrupted`).  Jobs are kept in the job store of the
        instance that took them (SQLite, beside the cache) until deleted
        or past the newest `--jobs-keep` finished ones.
      parameters:
        - name: id
          in: path
          required: true
          description: The id of the 202 answer (32 hex digits).
          schema: {type: string, pattern: '^[0-9a-f]{32}$'}
          example: 00000000000000000000000000000a01
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The job.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobState'
        '404':
          $ref: '#/components/responses/NoSuchJob'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/JobsOff'
    delete:
      summary: Cancel a job, or remove a finished one
      operationId: deleteJob
      description: |
        A queued or running job is cancelled (its computation stops within
        about a millisecond; 200 with its state `cancelled`); a finished
        job (done, failed, cancelled) is removed with its result (204).
      parameters:
        - name: id
          in: path
          required: true
          description: The id of the 202 answer (32 hex digits).
          schema: {type: string, pattern: '^[0-9a-f]{32}$'}
          example: 00000000000000000000000000000d01
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          description: The finished job and its result are removed.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '200':
          description: The job, cancelled.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobState'
        '404':
          $ref: '#/components/responses/NoSuchJob'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/JobsOff'
  /v1/jobs/{id}/result:
    get:
      summary: A finished job's answer, exactly as the synchronous request has it
      operationId: getJobResult
      description: |
        The answer of the job's request with its status and media type
        (JSON, CSV or SVG), as the same request without `async` answers
        (its `cost.compute_ms` is the job's).  409 `not_ready` while the
        job is queued or running, or when it was cancelled.
      parameters:
        - name: id
          in: path
          required: true
          description: The id of the 202 answer (32 hex digits).
          schema: {type: string, pattern: '^[0-9a-f]{32}$'}
          example: 00000000000000000000000000000a01
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The answer (the schema of the job's endpoint).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema: {type: object}
            text/csv:
              schema: {type: string}
            image/svg+xml:
              schema: {type: string}
        '404':
          $ref: '#/components/responses/NoSuchJob'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '409':
          description: The job has no result (queued, running or cancelled).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '503':
          $ref: '#/components/responses/JobsOff'
  /healthz:
    options:
      summary: CORS preflight (only with --cors-origin)
      operationId: preflightHealthz
      description: |
        A browser's preflight before a cross-origin request: a 204 when
        the server runs with `--cors-origin` and the `Origin` is listed;
        otherwise a 405 (`Allow` lists the methods), as without CORS.
      parameters:
        - $ref: '#/components/parameters/Origin'
        - $ref: '#/components/parameters/AccessControlRequestMethod'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
    get:
      summary: Liveness, and whether the result cache is in use
      operationId: healthz
      description: >
        `{"status":"ok"}` exactly while the result cache is on.  A cache
        database that cannot be used (at start: a read-only directory or file,
        a full disk, a path that is not a file; while running: a full disk, a
        read-only file system, an I/O error) turns the cache off instead of
        stopping the server: every request is still answered, computed and
        not stored (no `X-Cache` header), and this answer adds
        `"cache":"off"` and `cache_reason`, the warning the log also has.
        The server tries the path again after 1 s, then twice as long each
        time up to 16 s, and turns the cache back on when it can (then
        `{"status":"ok"}` again).  A database file deleted, replaced or
        truncated while running, or found corrupt by a lookup or a write, is
        replaced by a new one (a corrupt, truncated or foreign file is moved
        aside to `<db>.corrupt`) without turning the cache off.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The server answers.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
          content:
            application/json:
              schema:
                type: object
                required: [status]
                additionalProperties: false
                properties:
                  status: {type: string, enum: [ok]}
                  cache:
                    type: string
                    enum: ['off']
                    description: Present only while the cache is off.
                  cache_reason:
                    type: string
                    description: "Why the cache is off (present with `cache`), e.g. `cache: /var/lib/colimpact.db: cannot create the database: directory /var/lib: Read-only file system`."
                anyOf: # both or neither
                  - required: [cache, cache_reason]
                  - not:
                      anyOf:
                        - required: [cache]
                        - required: [cache_reason]
        '400':
          $ref: '#/components/responses/BadHttp'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '500':
          $ref: '#/components/responses/Internal'
        '501':
          $ref: '#/components/responses/NotImplementedCoding'
    head:
      summary: Liveness, headers only
      operationId: healthzHead
      description: The GET's status and headers (`Content-Type`, `Content-Length`), no body.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: As GET, without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
        '400':
          description: As GET (a refused request target or header), without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '500':
          description: As GET, without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '501':
          description: As GET (a transfer coding other than chunked), without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
  /v1/version:
    options:
      summary: CORS preflight (only with --cors-origin)
      operationId: preflightVersion
      description: |
        A browser's preflight before a cross-origin request: a 204 when
        the server runs with `--cors-origin` and the `Origin` is listed;
        otherwise a 405 (`Allow` lists the methods), as without CORS.
      parameters:
        - $ref: '#/components/parameters/Origin'
        - $ref: '#/components/parameters/AccessControlRequestMethod'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
    get:
      summary: Versions of the service and of each model (part of every cache key)
      operationId: version
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: Versions.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
          content:
            application/json:
              schema:
                type: object
                required: [service, api, models]
                additionalProperties: false
                properties:
                  service: {type: string}
                  api: {type: string, enum: [v1]}
                  models:
                    type: object
                    required: [linear, first_order]
                    additionalProperties: {type: string}
        '400':
          $ref: '#/components/responses/BadHttp'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '500':
          $ref: '#/components/responses/Internal'
        '501':
          $ref: '#/components/responses/NotImplementedCoding'
    head:
      summary: Versions, headers only
      operationId: versionHead
      description: The GET's status and headers (`Content-Type`, `Content-Length`), no body.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: As GET, without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
        '400':
          description: As GET (a refused request target or header), without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '500':
          description: As GET, without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '501':
          description: As GET (a transfer coding other than chunked), without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
  /v1/regions:
    options:
      summary: CORS preflight (only with --cors-origin)
      operationId: preflightRegions
      description: |
        A browser's preflight before a cross-origin request: a 204 when
        the server runs with `--cors-origin` and the `Origin` is listed;
        otherwise a 405 (`Allow` lists the methods), as without CORS.
      parameters:
        - $ref: '#/components/parameters/Origin'
        - $ref: '#/components/parameters/AccessControlRequestMethod'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
    post:
      summary: Region boundaries (the paper's interaction curves, Figs. 10-11)
      operationId: regions
      description: |
        The curves C_R = 0.98 (linear / transition) and C_R = 0 (transition /
        collapse) of the first-order model in the (m, v) plane, and the Euler
        line (linear peak load = P_E), over the box, in log-log coordinates.
        Found by contouring raw C_R on a log grid and refining every crossing
        on its cell edge by root finding to `tol_m` (relative, in m); every
        branch is followed.  Where C_R jumps across a level (the end
        grazing the wall) the boundary runs on through the jump: its points
        there are flagged `kind: jump`, with C_R on both sides, located by
        the same refinement to `tol_m`, and listed under `jumps` too.  The
        picture draws the jump stretches dotted.  Cached like solves
        (`X-Cache`).
        With `"format": "svg"` the answer is the map as an SVG picture
        (Content-Type image/svg+xml).  Command line: `colimpact regions`.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/RegionsRequest'
            examples:
              fig10:
                summary: Normal impact (api/examples/regions_fig10.json)
                value: {"e": 0.01, "alpha": 0, "N": 1, "m_range": [0.01, 1000], "v_range": [0.03, 30]}
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '202':
          $ref: '#/components/responses/JobAccepted'
        '200':
          description: The curves (JSON), or the map (SVG) when format is svg.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            ETag:
              $ref: '#/components/headers/ETag'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
            X-Cache:
              schema: {type: string, enum: [hit, miss]}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RegionsResponse'
            image/svg+xml:
              schema: {type: string}
        '400':
          description: |
            Invalid request (field named): a value outside its limits, an
            unknown or repeated key, an option of `options` that a region map
            cannot use (only integrator, tolerance, max_steps, damping and
            max_seconds steer its solves; anything else, such as
            `options.step` or `options.history`, is refused naming it), or a
            strict-HTTP `bad_request`.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '501':
          $ref: '#/components/responses/NotImplementedCoding'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          description: Body larger than 1 MiB.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '422':
          description: A valid request the model cannot answer, or `limit_exceeded` before any work when the grid size times the estimated cost of a solve exceeds the work budget (field `grid`; see /v1/solve).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'
  /v1/sweep:
    options:
      summary: CORS preflight (only with --cors-origin)
      operationId: preflightSweep
      description: |
        A browser's preflight before a cross-origin request: a 204 when
        the server runs with `--cors-origin` and the `Origin` is listed;
        otherwise a 405 (`Allow` lists the methods), as without CORS.
      parameters:
        - $ref: '#/components/parameters/Origin'
        - $ref: '#/components/parameters/AccessControlRequestMethod'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
    post:
      summary: C_R and primary peak load along m or v (the paper's Figs. 8, 9, 12, 14)
      operationId: sweep
      description: |
        Every point is a first-order (or linear, or auto) solve stopped at the
        C_R moment (options.cr_only): C_R, region and the primary peak load
        (largest compression before the C_R moment, what the paper's Fig. 14
        plots) are those of the full solve; the linear prediction beside it.
        A point the model cannot answer carries an `error` and the sweep goes
        on.  The command line: `colimpact sweep [FILE|-]`.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/SweepRequest'
            examples:
              fig8:
                summary: C_R against m at v = 1 (api/examples/sweep_m.json)
                value: {"vary": "m", "values": {"from": 1, "to": 30, "points": 12, "log": true},
                        "fixed": {"v": 1, "e": 0.01, "alpha": 0}, "model": "first_order"}
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '202':
          $ref: '#/components/responses/JobAccepted'
        '200':
          description: |
            One point per value, in order.  `"format": "csv"` (or `Accept:
            text/csv` with the request not saying `"format": "json"`) gives
            the points as a table (`text/csv; charset=utf-8; header=present`):
            the header `m,v,cr,cr_raw,region,peak_load,linear_peak_load,model,error`,
            one row per point, empty cells where a point has no value (a
            point the model cannot answer has m, v and its error code).

            `"format": "svg"` (or `Accept: image/svg+xml` with the request
            not saying another format) gives the sweep as a picture
            (`image/svg+xml`): C_R (raw) and the primary peak load in two
            panels against the swept parameter (a log axis when the values
            span more than a decade or are log-spaced), the linear
            prediction dashed beside another model's, the points' regions
            shaded along the axis (linear, transition, collapse), the levels
            C_R = 0.98 and 0 faint, a point without an answer a gap, with
            model auto a marker per point naming the model that answered;
            the caption names the model and the fixed parameters, and for
            SI input the column (axes in kg or m/s, loads in kN).  Errors
            stay JSON.  Sweeps are not cached (no `X-Cache`), in any format.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SweepResponse'
            text/csv:
              schema:
                type: string
                description: "The points as a table (\"format\": \"csv\" or Accept: text/csv)."
            image/svg+xml:
              schema:
                type: string
                description: "The sweep as a picture (\"format\": \"svg\" or Accept: image/svg+xml)."
        '400':
          description: |
            Malformed or invalid request (field named; `values[i]` for a
            value outside the limits of `params`), an option
            of `options` that a sweep cannot use (only integrator, step,
            tolerance, max_steps, allow_unstable, damping and max_seconds
            steer its solves; `options.history`, `options.fields` and the
            others are refused naming them), or a strict-HTTP `bad_request`.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '501':
          $ref: '#/components/responses/NotImplementedCoding'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          description: Body larger than 1 MiB.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '422':
          description: |
            `limit_exceeded` before any work: the points times the model's
            estimated cost per point exceed the work budget (field `points`).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/Unavailable'
  /v1/batch:
    options:
      summary: CORS preflight (only with --cors-origin)
      operationId: preflightBatch
      description: |
        A browser's preflight before a cross-origin request: a 204 when
        the server runs with `--cors-origin` and the `Origin` is listed;
        otherwise a 405 (`Allow` lists the methods), as without CORS.
      parameters:
        - $ref: '#/components/parameters/Origin'
        - $ref: '#/components/parameters/AccessControlRequestMethod'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
    post:
      summary: Many solves in one request (design tools, benchmarks)
      operationId: batch
      description: |
        The body is an object `{"requests": [...]}` of at most 1000 solve
        requests (a bare array is refused with a 400 naming `requests`).
        Each item is answered exactly as `POST /v1/solve` would answer it,
        through the same result cache (a hit carries `"cached": true`), in
        order; an item that fails is `{"error": {...}, "status": S}` with the
        status the single solve would have had, and the other items are
        answered all the same.  The answer is 200 even when every item
        failed; only a malformed body (not JSON, not that object, more than
        1000 items) is a 400.  The answer is bounded to 128 MiB: the item
        that would pass the bound and every item after it are not computed
        and get a 413 `too_large` item.  Items are solved one after the
        other on one worker thread.  The command line's counterpart is
        `colimpact batch` (JSON lines).
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/BatchRequest'
            examples:
              scenes:
                summary: Six scenes (api/examples/batch.json)
                value: {"requests": [{"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01}, "options": {"history": 0}},
                                     {"model": "linear", "params": {"m": 6, "v": 1}, "options": {"history": 0}}]}
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '202':
          $ref: '#/components/responses/JobAccepted'
        '200':
          description: One result per request, in order (each a solve response or an item error).
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/BatchResponse'
        '400':
          description: |
            Malformed body: not JSON (field `body`), not an object (a bare
            array: field `requests`), an unknown or repeated key, `requests`
            missing, not an array or longer than 1000 items (field
            `requests`), or a strict-HTTP `bad_request`.  A bad item is not
            a 400: it is answered by its own item error inside the 200.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '501':
          $ref: '#/components/responses/NotImplementedCoding'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          description: Body larger than 1 MiB.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          description: |
            Too many computations in flight (`overloaded`, `Retry-After`); a
            batch counts as one.  Or `deadline_exceeded` for the whole batch
            when it waited in the long lane's queue past its deadline.  The
            items share one work budget and one deadline: an item estimated
            past what is left is answered 422 `limit_exceeded` (field
            `items`), items cut by the deadline 503 `deadline_exceeded`, each
            in its place inside a 200.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Retry-After:
              description: "Seconds to wait before retrying; sent with `overloaded` only."
              schema: {type: integer, minimum: 1}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
  /v1/boundary:
    options:
      summary: CORS preflight (only with --cors-origin)
      operationId: preflightBoundary
      description: |
        A browser's preflight before a cross-origin request: a 204 when
        the server runs with `--cors-origin` and the `Origin` is listed;
        otherwise a 405 (`Allow` lists the methods), as without CORS.
      parameters:
        - $ref: '#/components/parameters/Origin'
        - $ref: '#/components/parameters/AccessControlRequestMethod'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
    post:
      summary: Every boundary point on one line of the (m, v) plane
      operationId: boundary
      description: |
        For fixed e, alpha, N and a fixed `v` (m varies) or `m` (v varies):
        every value of the varied parameter in `range` where the raw C_R of
        the first-order model crosses or jumps across one of `levels`
        (default 0.98 and 0: linear / transition, transition / collapse),
        ordered, each located to `tolerance` (relative).  Method: C_R on
        `scan` log-spaced nodes per decade (C_R-only adaptive solves at
        1e-10, as the region maps), then the region maps' bracketed root
        find in every scan interval where C_R - level changes sign; a
        bracket of `tolerance` across which C_R still differs by more than
        0.02 is a jump (`kind: jump`: the end grazing the wall, C_R
        discontinuous), with C_R on both sides.  Two crossings of one level
        closer than one scan interval can be missed.  Where the flexural
        orbit reaches alpha f = 1 after the C_R moment the C_R stands
        (the solve rule).  Cached like solves (`X-Cache`).  Command line:
        `colimpact boundary`.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/BoundaryRequest'
            examples:
              grazing:
                summary: Along m at v = 0.1 (api/examples/boundary_v01.json)
                value: {"e": 0.01, "alpha": 0, "v": 0.1}
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The boundary points.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            ETag:
              $ref: '#/components/headers/ETag'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
            X-Cache:
              schema: {type: string, enum: [hit, miss]}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/BoundaryResponse'
        '400':
          description: |
            Invalid request (field named): an unknown or repeated key, both
            or neither of `v` and `m`, a value outside its limits (`range`
            within the limits of params.m or params.v, and 2 alpha^2 below
            every m of the line), more than 8 levels or one outside [-1, 1],
            `tolerance` outside [1e-9, 0.05], `scan` outside [4, 400]; or a
            strict-HTTP `bad_request`.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '413':
          description: Body larger than 1 MiB.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '422':
          description: "`limit_exceeded` before any work when the scan and its refinements are estimated over the work budget (field `range`; see /v1/solve)."
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '500':
          $ref: '#/components/responses/Internal'
        '501':
          $ref: '#/components/responses/NotImplementedCoding'
        '503':
          $ref: '#/components/responses/Unavailable'
  /v1/design:
    options:
      summary: CORS preflight (only with --cors-origin)
      operationId: preflightDesign
      description: |
        A browser's preflight before a cross-origin request: a 204 when
        the server runs with `--cors-origin` and the `Origin` is listed;
        otherwise a 405 (`Allow` lists the methods), as without CORS.
      parameters:
        - $ref: '#/components/parameters/Origin'
        - $ref: '#/components/parameters/AccessControlRequestMethod'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
    post:
      summary: Allowable impact speed or mass of a physical column, in SI
      operationId: design
      description: |
        For a column given in SI without its impact speed `v0` (or without
        its attached mass), the speeds (or masses) at which it stays in the
        target region: `linear` (C_R >= 0.98, rebound without loss) or
        `no_collapse` (C_R > 0).  m is proportional to the mass and v to the
        speed, so the free quantity runs along one line of the (m, v) plane;
        its boundary points (/v1/boundary, first-order model) give the
        intervals, in SI and nondimensional.  An interval end at a boundary
        carries the first-order model's C_R error bound there against finite
        elements (`cr_error`; eps_E is known from the column, so axial
        inertia is counted), what that bound moves a crossing by
        (`position_error`, relative), and the margin to the next boundary of
        the other level (`margin`: for `linear`, where collapse starts).  An
        end at the search range's edge says `range`: the target may hold
        beyond it.  A closed linear lobe (alpha != 0) gives more than one
        interval.  Cached like solves.  Command line: `colimpact design`.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/DesignRequest'
            examples:
              tube:
                summary: The README's aluminium tube (api/examples/design_tube.json)
                value: {"physical": {"E": 7.0e+10, "rho": 2700, "A": 7.54e-5, "r": 8.49e-3, "L": 1, "mass": 50, "imperfection": 1.0e-3}, "target": "no_collapse"}
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The allowable intervals.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            ETag:
              $ref: '#/components/headers/ETag'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
            X-Cache:
              schema: {type: string, enum: [hit, miss]}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/DesignResponse'
        '400':
          description: |
            Invalid request (field named): an unknown or repeated key, a
            missing `physical` or `target`, both or neither of `physical.v0`
            and `physical.mass`, a physical value outside its limits (as for
            /v1/solve), a `range` whose nondimensional image leaves the
            limits of params.m or params.v (field `range`), `tolerance` or
            `scan` as for /v1/boundary; or a strict-HTTP `bad_request`.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '413':
          description: Body larger than 1 MiB.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '422':
          description: "`limit_exceeded` before any work (field `range`; see /v1/boundary)."
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '500':
          $ref: '#/components/responses/Internal'
        '501':
          $ref: '#/components/responses/NotImplementedCoding'
        '503':
          $ref: '#/components/responses/Unavailable'
  /v1/classify:
    options:
      summary: CORS preflight (only with --cors-origin)
      operationId: preflightClassify
      description: |
        A browser's preflight before a cross-origin request: a 204 when
        the server runs with `--cors-origin` and the `Origin` is listed;
        otherwise a 405 (`Allow` lists the methods), as without CORS.
      parameters:
        - $ref: '#/components/parameters/Origin'
        - $ref: '#/components/parameters/AccessControlRequestMethod'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
    get:
      summary: Region of a point from the cached boundaries
      operationId: classify
      description: |
        The region of (m, v) read off the cached region map of the box
        m [max(0.01, 4 alpha^2), 1000] x v [0.03, 30] for (e, alpha, N)
        (computed and cached on a miss, `X-Cache`; the box starts above
        2 alpha^2, where the first-order model holds).  e, alpha and N
        default to 0, 0 and 1, and the answer lists those it took by default
        (`defaults`).  A point within the refinement tolerance of a
        boundary, outside the box, or on a line of constant v that one of the
        curves does not cross is solved directly (`method: solved`, with its
        `cr_raw`).  The query takes exactly the parameters listed, each at
        most once: an unknown or repeated one is a 400 naming it.  In SI:
        the column and the point as a solve's `physical` members (E, rho,
        A, I or r, L, N, mass, v0, angle_deg, imperfection) instead of m,
        v, e, alpha: converted as a solve converts them (mixing both is a
        400 naming the nondimensional one).
      parameters:
        - $ref: '#/components/parameters/ClassifyM'
        - $ref: '#/components/parameters/ClassifyV'
        - $ref: '#/components/parameters/ClassifyE'
        - $ref: '#/components/parameters/ClassifyAlpha'
        - $ref: '#/components/parameters/ClassifyN'
        - $ref: '#/components/parameters/ClassifySIE'
        - $ref: '#/components/parameters/ClassifySIRho'
        - $ref: '#/components/parameters/ClassifySIA'
        - $ref: '#/components/parameters/ClassifySII'
        - $ref: '#/components/parameters/ClassifySIR'
        - $ref: '#/components/parameters/ClassifySIL'
        - $ref: '#/components/parameters/ClassifySIMass'
        - $ref: '#/components/parameters/ClassifySIV0'
        - $ref: '#/components/parameters/ClassifySIAngleDeg'
        - $ref: '#/components/parameters/ClassifySIImperfection'
        - $ref: '#/components/parameters/IfNoneMatch'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '304':
          $ref: '#/components/responses/NotModified'
        '200':
          description: The region.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            ETag:
              $ref: '#/components/headers/ETag'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
            X-Cache:
              description: "`hit` or `miss`: the region map of (e, alpha, N) was in the cache or computed now.  Absent while the cache is off."
              schema: {type: string, enum: [hit, miss]}
          content:
            application/json:
              schema:
                type: object
                required: [m, v, e, alpha, N, region, method, reason, tol_m, defaults]
                additionalProperties: false
                properties:
                  m: {type: number}
                  v: {type: number}
                  e: {type: number}
                  alpha: {type: number}
                  N: {type: integer}
                  region: {type: string, enum: [linear, transition, collapse]}
                  method: {type: string, enum: [boundaries, solved]}
                  reason: {type: string}
                  cr_raw: {type: number, description: "when solved directly"}
                  boundary_distance_m: {type: number, description: "relative distance in m to the nearest boundary crossing at this v"}
                  tol_m: {type: number}
                  defaults:
                    type: array
                    items: {type: string, enum: [e, alpha, N]}
                    description: "The parameters the query left out, at their defaults (e = 0, alpha = 0, N = 1): `?m=6&v=1` is a perfect column (e = 0), which never bends."
        '400':
          description: |
            A missing, invalid, out-of-range, unknown or repeated query
            parameter (named in `field`: `m`, `v`, `e`, `alpha`, `N`, or the
            unknown name; the limits of `params`, and 2 alpha^2 < m), or a
            strict-HTTP `bad_request`.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
              examples:
                missing:
                  value: {"error": {"code": "missing_field", "field": "v",
                                    "message": "query parameter v is required"}}
                out_of_range:
                  value: {"error": {"code": "invalid_request", "field": "m",
                                    "message": "params.m = 0 must be > 0"}}
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '422':
          description: |
            A point solved directly that the model cannot answer (for
            instance `limit_exceeded` when its estimated cost exceeds the
            work budget, see /v1/solve), or a region map that cannot be
            computed.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '500':
          $ref: '#/components/responses/Internal'
        '501':
          $ref: '#/components/responses/NotImplementedCoding'
        '503':
          $ref: '#/components/responses/Unavailable'
    head:
      summary: Region of a point, headers only
      operationId: classifyHead
      description: The GET's status and headers (`Content-Type`, `Content-Length`, `X-Cache`; the map is computed on a miss as for GET), no body.
      parameters:
        - $ref: '#/components/parameters/ClassifyM'
        - $ref: '#/components/parameters/ClassifyV'
        - $ref: '#/components/parameters/ClassifyE'
        - $ref: '#/components/parameters/ClassifyAlpha'
        - $ref: '#/components/parameters/ClassifyN'
        - $ref: '#/components/parameters/ClassifySIE'
        - $ref: '#/components/parameters/ClassifySIRho'
        - $ref: '#/components/parameters/ClassifySIA'
        - $ref: '#/components/parameters/ClassifySII'
        - $ref: '#/components/parameters/ClassifySIR'
        - $ref: '#/components/parameters/ClassifySIL'
        - $ref: '#/components/parameters/ClassifySIMass'
        - $ref: '#/components/parameters/ClassifySIV0'
        - $ref: '#/components/parameters/ClassifySIAngleDeg'
        - $ref: '#/components/parameters/ClassifySIImperfection'
        - $ref: '#/components/parameters/IfNoneMatch'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '304':
          $ref: '#/components/responses/NotModified'
        '200':
          description: As GET, without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            ETag:
              $ref: '#/components/headers/ETag'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
        '400':
          description: As GET (a bad query parameter, a refused request target or header), without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '422':
          description: As GET, without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '500':
          description: As GET, without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '501':
          description: As GET (a transfer coding other than chunked), without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '503':
          description: As GET (`Retry-After` with `overloaded`), without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Retry-After:
              schema: {type: integer, minimum: 1}
  /metrics:
    options:
      summary: CORS preflight (only with --cors-origin)
      operationId: preflightMetrics
      description: |
        A browser's preflight before a cross-origin request: a 204 when
        the server runs with `--cors-origin` and the `Origin` is listed;
        otherwise a 405 (`Allow` lists the methods), as without CORS.
      parameters:
        - $ref: '#/components/parameters/Origin'
        - $ref: '#/components/parameters/AccessControlRequestMethod'
        - $ref: '#/components/parameters/RequestId'
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
    get:
      summary: Counters and gauges of the server, in the Prometheus text format
      operationId: metrics
      description: |
        The Prometheus text exposition format 0.0.4 (HELP and TYPE lines,
        one sample a line), for a Prometheus server or any scraper.  Never
        cached; answered at once in the thread that read it, also while the
        long lane is full.  The names (README, "Operations"):
        `colimpact_requests_total{endpoint,code}` (answers sent, by
        endpoint path, `other` for no such path, and status code),
        `colimpact_request_duration_seconds{endpoint}` (histogram, buckets
        0.0005 to 30 s and +Inf, from arrival to answer),
        `colimpact_solves_total{model}` (solves computed, by the model that
        answered: `linear`, `first_order`, `fe`),
        `colimpact_refusals_total{reason}` (every answer other than 2xx has
        one reason: `bad_request`, `protocol`, `not_found`,
        `method_not_allowed`, `too_large`, `media_type`, `budget`,
        `unanswerable`, `busy`, `long_lane_full`, `deadline`,
        `client_gone`, `internal`, `other`),
        `colimpact_cache_hits_total`, `colimpact_cache_misses_total`,
        `colimpact_cache_write_drops_total`,
        `colimpact_cache_write_failures_total`,
        `colimpact_cache_writes_total`, the gauges
        `colimpact_cache_write_queue`, `colimpact_cache_rows`,
        `colimpact_cache_bytes`, `colimpact_cache_enabled`,
        `colimpact_lane_in_flight{lane}`,
        `colimpact_lane_in_flight_limit{lane}`,
        `colimpact_lane_queue_depth{lane}`,
        `colimpact_lane_queue_limit{lane}` (`lane`: `short` or `long`),
        `colimpact_requests_in_progress`,
        `colimpact_build_info{version,api,linear,first_order,fe}` (1) and
        `process_start_time_seconds`.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: The exposition.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
          content:
            text/plain; version=0.0.4; charset=utf-8:
              schema:
                type: string
                description: The Prometheus text format, version 0.0.4.
              example: |
                # HELP colimpact_requests_total HTTP answers sent, by endpoint ("other": no such path) and status code.
                # TYPE colimpact_requests_total counter
                colimpact_requests_total{endpoint="/v1/solve",code="200"} 2
        '400':
          $ref: '#/components/responses/BadHttp'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '500':
          $ref: '#/components/responses/Internal'
        '501':
          $ref: '#/components/responses/NotImplementedCoding'
    head:
      summary: The metrics' headers only
      operationId: metricsHead
      description: The GET's status and headers, no body.
      parameters:
        - $ref: '#/components/parameters/RequestId'
      responses:
        '200':
          description: As GET, without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
            Vary:
              $ref: '#/components/headers/Vary'
            Content-Encoding:
              $ref: '#/components/headers/ContentEncoding'
            Access-Control-Allow-Origin:
              $ref: '#/components/headers/AllowOrigin'
            Access-Control-Expose-Headers:
              $ref: '#/components/headers/ExposeHeaders'
        '400':
          description: As GET (a refused request target or header), without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '500':
          description: As GET, without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
        '501':
          description: As GET (a transfer coding other than chunked), without the body.
          headers:
            X-Request-Id:
              $ref: '#/components/headers/RequestId'
components:
  headers:
    ETag:
      description: >
        Strong entity tag of a cached answer: 16 hex digits of the hash of
        the answer as the cache stores it, `-gzip` added for the gzip-coded
        form.  The same for the same answer across repeats and restarts.
        `If-None-Match` with it gives a 304 on GET and HEAD and is ignored on
        POST.
      schema: {type: string, pattern: '^"[0-9a-f]{16}(-gzip)?"$'}
    Vary:
      description: >
        `Accept-Encoding` on a 200 of 1024 bytes or more (gzip-coded or not);
        `Origin` on every answer while `--cors-origin` is set.
      schema: {type: string}
    ContentEncoding:
      description: "`gzip` when the answer is 1024 bytes or more and `Accept-Encoding` takes gzip; absent otherwise."
      schema: {type: string, enum: [gzip]}
    AllowOrigin:
      description: "With `--cors-origin`, to a listed `Origin`: that origin, or `*`.  Absent otherwise."
      schema: {type: string}
    ExposeHeaders:
      description: "With `--cors-origin`, to a listed `Origin`: `X-Cache, X-Request-Id, Retry-After, ETag, Allow, Accept-Post`."
      schema: {type: string}
    RequestId:
      description: >
        The request's id: the request's own `X-Request-Id` when it is 1 to
        128 printable ASCII characters without spaces (`!` to `~`), else one
        made by the server (16 lowercase hex digits, unique within the
        process).  Sent on every answer, errors included, and written in the
        request's log line.
      schema: {type: string, minLength: 1, maxLength: 128, pattern: '^[!-~]+$'}
  parameters:
    IfNoneMatch:
      name: If-None-Match
      in: header
      required: false
      description: >
        Entity tags of answers the client holds (`W/` ignored), or `*`: a
        match is a 304 Not Modified without a body.
      schema: {type: string}
      example: '"0000000000000000"'
    Origin:
      name: Origin
      in: header
      required: true
      description: The page's origin; the preflight is granted only to one `--cors-origin` lists.
      schema: {type: string}
      example: http://localhost:3000
    AccessControlRequestMethod:
      name: Access-Control-Request-Method
      in: header
      required: true
      description: The method the page means to send (what makes OPTIONS a preflight).
      schema: {type: string}
      example: POST
    RequestId:
      name: X-Request-Id
      in: header
      required: false
      description: >
        An id for the request, kept when it is 1 to 128 printable ASCII
        characters without spaces, echoed in the answer's `X-Request-Id`
        and the log line; anything else is replaced by a made one (never
        refused).
      schema: {type: string}
      example: req-42
    ClassifyM:
      name: m
      in: query
      required: false
      description: Mass parameter, as `params.m` of a solve.  Required unless the point is given in SI (E, rho, A, I or r, L, mass, v0, ...).
      schema: {type: number, minimum: 1.0e-6, maximum: 1.0e+6}
      example: 6
    ClassifyV:
      name: v
      in: query
      required: false
      description: Velocity parameter, as `params.v` of a solve.  Required unless the point is given in SI.
      schema: {type: number, minimum: 1.0e-6, maximum: 1000}
      example: 1
    ClassifyE:
      name: e
      in: query
      description: Imperfection parameter, as `params.e` of a solve.
      schema: {type: number, default: 0, minimum: -100, maximum: 100}
      example: 0.01
    ClassifyAlpha:
      name: alpha
      in: query
      description: Impact-angle parameter, as `params.alpha` of a solve (2 alpha^2 < m).  The map's box starts at m = max(0.01, 4 alpha^2); a point below it is solved directly.
      schema: {type: number, default: 0, minimum: 0, maximum: 10}
      example: 0
    ClassifyN:
      name: N
      in: query
      description: Number of bays, as `params.N` of a solve.
      schema: {type: integer, default: 1, minimum: 1, maximum: 1000}
      example: 1
    ClassifySIE:
      name: E
      in: query
      description: "Young's modulus, Pa (SI point: as physical.E of a solve)."
      schema: {type: number, exclusiveMinimum: true, minimum: 0}
      example: 7.0e+10
    ClassifySIRho:
      name: rho
      in: query
      description: "Density, kg/m^3 (SI point)."
      schema: {type: number, exclusiveMinimum: true, minimum: 0}
      example: 2700
    ClassifySIA:
      name: A
      in: query
      description: "Cross-section area, m^2 (SI point)."
      schema: {type: number, exclusiveMinimum: true, minimum: 0}
      example: 7.54e-5
    ClassifySII:
      name: I
      in: query
      description: "Second moment of area, m^4 (SI point; or r)."
      schema: {type: number, exclusiveMinimum: true, minimum: 0}
      example: 1.0e-8
    ClassifySIR:
      name: r
      in: query
      description: "Radius of gyration, m (SI point; or I)."
      schema: {type: number, exclusiveMinimum: true, minimum: 0}
      example: 8.49e-3
    ClassifySIL:
      name: L
      in: query
      description: "Column length, m (SI point)."
      schema: {type: number, exclusiveMinimum: true, minimum: 0}
      example: 1
    ClassifySIMass:
      name: mass
      in: query
      description: "Attached mass, kg (SI point)."
      schema: {type: number, exclusiveMinimum: true, minimum: 0}
      example: 50
    ClassifySIV0:
      name: v0
      in: query
      description: "Impact speed, m/s (SI point)."
      schema: {type: number, exclusiveMinimum: true, minimum: 0}
      example: 1
    ClassifySIAngleDeg:
      name: angle_deg
      in: query
      description: "Angle to the wall normal, degrees, [0, 90) (SI point; default 0)."
      schema: {type: number, minimum: 0, exclusiveMaximum: true, maximum: 90}
      example: 0
    ClassifySIImperfection:
      name: imperfection
      in: query
      description: "Imperfection amplitude, m (SI point; default 0)."
      schema: {type: number, minimum: -1.0e+30, maximum: 1.0e+30}
      example: 1.0e-3
  responses:
    Preflight:
      description: |
        The CORS preflight granted (the server runs with `--cors-origin`
        and the `Origin` is listed; otherwise `OPTIONS` is a 405): no body.
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
        Access-Control-Allow-Origin:
          required: true
          description: "The listed `Origin`, or `*` when `--cors-origin` is `*`."
          schema: {type: string}
        Access-Control-Allow-Methods:
          required: true
          description: "The path's methods: `POST`, or `GET, HEAD`."
          schema: {type: string}
        Access-Control-Allow-Headers:
          required: true
          description: "`Content-Type, Accept, X-Request-Id, If-None-Match, Accept-Encoding`."
          schema: {type: string}
        Access-Control-Max-Age:
          required: true
          description: Seconds the browser may keep the preflight's answer (600).
          schema: {type: integer, minimum: 1}
        Vary:
          $ref: '#/components/headers/Vary'
    NotModified:
      description: |
        `If-None-Match` matched the answer's `ETag` (GET and HEAD only): no
        body; `Content-Length` is the 200's.
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
        ETag:
          $ref: '#/components/headers/ETag'
        Vary:
          $ref: '#/components/headers/Vary'
    BadHttp:
      description: |
        A request refused before any route is looked at (see Strict HTTP):
        code `bad_request`, the header's name or `path` as `field`; the
        connection closes.
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            {"error": {"code": "bad_request", "field": "Host", "message": "more than one Host header"}}
    JobAccepted:
      description: |
        `"async": true`: the request was checked (a bad one is answered as
        without async) and kept as a job; poll `Location`.  A request the
        cache answers is a job done at once (`state` done).  503
        `overloaded` (with Retry-After) past `--max-jobs`; 422
        `limit_exceeded` when its estimate is over `--job-max-seconds`.
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
        Location:
          description: /v1/jobs/{id}
          schema: {type: string}
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/JobAccepted'
    NoSuchJob:
      description: No job of that id on this instance (field `id`), or a path below it other than /result (field `path`).
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    JobsOff:
      description: "`jobs_off`: the server's job store could not be opened (its log says why)."
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    Internal:
      description: Out of memory (code `out_of_memory`) or an internal error (code `internal`).
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    Unavailable:
      description: |
        Too many computations in flight (`overloaded`, with `Retry-After`),
        or the computation passed its deadline (`deadline_exceeded`, field
        `options.max_seconds`, no `Retry-After`; see /v1/solve).
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
        Retry-After:
          description: "Seconds to wait before retrying; sent with `overloaded` only."
          schema: {type: integer, minimum: 1}
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          examples:
            overloaded:
              value: {"error": {"code": "overloaded", "field": null,
                                "message": "the long lane is full (1 running, 16 waiting); retry shortly"}}
            deadline_exceeded:
              value: {"error": {"code": "deadline_exceeded", "field": "options.max_seconds",
                                "message": "the computation passed its deadline of 30 s and was stopped"}}
    UnsupportedMediaType:
      description: |
        The body is not declared JSON: `Content-Type` missing, repeated or
        not `application/json` / `application/<x>+json` (parameters
        allowed, a `charset` must be `utf-8`); code
        `unsupported_media_type`, field `Content-Type`.  The body is not
        read as a request; the connection is kept.
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
        Accept-Post:
          description: "What a POST may send: `application/json, application/*+json`."
          schema: {type: string}
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            {"error": {"code": "unsupported_media_type", "field": "Content-Type",
                       "message": "Content-Type \"text/plain\" is not accepted: send application/json or application/*+json (a charset must be utf-8)"}}
    NotImplementedCoding:
      description: |
        A transfer coding other than `chunked` (code `not_implemented`,
        field `Transfer-Encoding`), answered at once; the connection closes.
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    MethodNotAllowed:
      description: "The path exists with another method (code `method_not_allowed`; `Allow` lists the methods: `POST`, or `GET, HEAD`)."
      headers:
        X-Request-Id:
          $ref: '#/components/headers/RequestId'
        Allow:
          schema: {type: string}
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
  schemas:
    MV:
      type: object
      required: [m, v]
      additionalProperties: false
      properties:
        m: {type: number}
        v: {type: number}
    CurvePoint:
      type: object
      required: [m, v, kind]
      additionalProperties: false
      properties:
        m: {type: number}
        v: {type: number}
        kind: {type: string, enum: [crossing, jump], description: "crossing: C_R passes the level here; jump: C_R jumps across it (the end grazing the wall), the boundary runs on through it."}
        mass_kg: {type: number, description: "SI maps: the point's mass."}
        v0_ms: {type: number, description: "SI maps: the point's impact speed."}
        cr_a: {type: number, description: "Jumps only: raw C_R at the lower end of the final bracket (smaller m on an edge at fixed v, smaller v at fixed m)."}
        cr_b: {type: number, description: "Jumps only: raw C_R at the upper end."}
    Branches:
      type: array
      description: |
        Branches of a level's curve; each an ordered list of points (a
        closed loop repeats its first point), every point flagged `crossing`
        or `jump`: the region boundary runs through the jumps, so that for
        every v in the box the curves give every m where the region changes.
      items:
        type: array
        items:
          $ref: '#/components/schemas/CurvePoint'
    EulerBranches:
      type: array
      description: Branches of the Euler line; each an ordered list of points (SI maps add mass_kg and v0_ms).
      items:
        type: array
        items:
          type: object
          required: [m, v]
          additionalProperties: false
          properties:
            m: {type: number}
            v: {type: number}
            mass_kg: {type: number}
            v0_ms: {type: number}
    RegionsRequest:
      type: object
      additionalProperties: false
      description: |
        Nondimensional (e, alpha, N, m_range, v_range) or in SI (physical,
        the column without mass and v0, with mass_range and v0_range): then
        every curve point also carries `mass_kg` and `v0_ms`, and the answer
        the factors (`physical_plane`).  The picture stays nondimensional.
      properties:
        e: {type: number, default: 0, minimum: -100, maximum: 100, example: 0.01, description: "Imperfection parameter, as params.e."}
        alpha: {type: number, default: 0, minimum: 0, maximum: 10, example: 0, description: "alpha_bar, as params.alpha; 2 alpha^2 < m_range[0] (else a 400 naming alpha)."}
        N: {type: integer, default: 1, minimum: 1, maximum: 1000, example: 1, description: "Number of bays."}
        m_range:
          type: array
          description: "[lo, hi] in m, 0 < lo < hi, both within the limits of params.m."
          items: {type: number, minimum: 1.0e-6, maximum: 1.0e+6}
          minItems: 2
          maxItems: 2
          default: [0.01, 1000]
          example: [0.01, 1000]
        v_range:
          type: array
          description: "[lo, hi] in v, 0 < lo < hi, both within the limits of params.v."
          items: {type: number, minimum: 1.0e-6, maximum: 1000}
          minItems: 2
          maxItems: 2
          default: [0.03, 30]
          example: [0.03, 30]
        grid:
          type: array
          description: Grid nodes in m and in v (log-spaced), each in [4, 400]; default 12 per decade of m, 8 per decade of v (at least 9).
          items: {type: integer, minimum: 4, maximum: 400}
          minItems: 2
          maxItems: 2
          example: [41, 25]
        tol_m:
          type: number
          default: 0.001
          minimum: 0
          maximum: 0.05
          not: {type: number, exclusiveMinimum: true, minimum: 0, exclusiveMaximum: true, maximum: 1.0e-6}
          example: 0.001
          description: "Relative accuracy in m of a boundary point, [1e-6, 0.05]; 0 = the default."
        format: {type: string, enum: [json, svg], default: json, example: json}
        async: {type: boolean, default: false, example: false, description: "true: answered 202 with a job (Location: /v1/jobs/{id}) once the request is checked; poll GET /v1/jobs/{id} for its progress and result (README, Jobs). false or absent: the answer itself."}
        physical:
          $ref: '#/components/schemas/PlanePhysical'
        mass_range:
          type: array
          description: "With physical: [lo, hi] of the attached mass, kg (default: m_range's default in kg)."
          items: {type: number, exclusiveMinimum: true, minimum: 0}
          minItems: 2
          maxItems: 2
          example: [1, 1000]
        v0_range:
          type: array
          description: "With physical: [lo, hi] of the impact speed, m/s (default: v_range's default in m/s)."
          items: {type: number, exclusiveMinimum: true, minimum: 0}
          minItems: 2
          maxItems: 2
          example: [0.01, 10]
        options:
          $ref: '#/components/schemas/RegionsOptions'
    RegionsOptions:
      type: object
      additionalProperties: false
      description: |
        The options of a region map's solves (first-order model, C_R only,
        no history).  Only these steer them; any other option of a solve is
        a 400 naming it.
      properties:
        integrator:
          type: string
          enum: [rk4, explicit, paper, adaptive]
          default: adaptive
          example: adaptive
          description: The grid's integrator (default adaptive, the converged reference).
        tolerance:
          type: number
          minimum: 1.0e-13
          maximum: 0.1
          example: 1.0e-10
          description: The integrator's accuracy target (default 1e-10 for adaptive, 1e-6 for the others).
        step: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1000, example: 0.01, description: "Fixed step dtau, as for /v1/solve; only with integrator rk4, explicit or paper (400 with adaptive, which chooses its own steps)."}
        allow_unstable: {type: boolean, default: false, example: false, description: "As for /v1/solve; only with integrator rk4, explicit or paper (400 with adaptive)."}
        max_steps: {type: integer, minimum: 1, maximum: 20000000, default: 2000000, example: 2000000}
        max_seconds: {type: number, minimum: 0, maximum: 86400, default: 0, example: 30, description: "Work budget in seconds, as for /v1/solve; 0 = the server's."}
        damping:
          description: |
            Coefficients only: a ratio stands for a coefficient that changes
            over the map (c_u = 2 zeta_u v sqrt(m), c_f = zeta_f v), so
            zeta_u and zeta_f are a 400 naming them.
          example: {c_u: 1, c_f: 1}
          allOf:
            - $ref: '#/components/schemas/DampingCoefficients'
    RegionsResponse:
      type: object
      required: [linear_transition, transition_collapse, euler, jumps, unresolved, tol_m, grid, cost, cached]
      additionalProperties: false
      properties:
        e: {type: number}
        alpha: {type: number}
        N: {type: integer}
        m_range: {type: array, items: {type: number}}
        v_range: {type: array, items: {type: number}}
        linear_transition:
          $ref: '#/components/schemas/Branches'
        transition_collapse:
          $ref: '#/components/schemas/Branches'
        physical_plane:
          type: object
          description: SI maps only.
          additionalProperties: false
          properties:
            m_per_kg: {type: number}
            v_per_ms: {type: number}
            eps_E: {type: number}
            mass_range: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
            v0_range: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
        euler:
          $ref: '#/components/schemas/EulerBranches'
        jumps:
          type: array
          items:
            type: object
            additionalProperties: false
            properties:
              m: {type: number}
              v: {type: number}
              level: {type: number}
              cr_a: {type: number, description: "raw C_R at the lower end of the final bracket"}
              cr_b: {type: number, description: "raw C_R at the upper end"}
        unresolved:
          type: array
          description: |
            Boxes where a level's curve is not resolved by the grid: about
            every jump (two grid cells on each side, both levels: where the
            end grazes the wall C_R has structure finer than a cell, lobes
            and oscillations about a level, and a jump's place moves with
            the solve error) and about every segment whose added point lay
            far off its chord (one cell).  Outside them a grid twice as
            fine moves no crossing by more than `tol_m` (measured at e =
            0.01, alpha 0 and 0.05, on 200 lines of constant v).
          items:
            type: object
            additionalProperties: false
            properties:
              level: {type: number}
              m_range: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
              v_range: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
        tol_m: {type: number}
        tolerance: {type: number, description: "solve tolerance used"}
        grid:
          type: object
          properties:
            m: {type: integer}
            v: {type: integer}
        diagnostics:
          type: object
          description: Grid solves that failed, cells skipped, crossings dropped, Euler points skipped.
          additionalProperties: {type: integer}
        cost:
          type: object
          properties:
            solves: {type: integer}
            threads: {type: integer}
            compute_ms: {type: number}
        cached: {type: boolean}
        versions: {type: object}
    BoundaryRequest:
      type: object
      additionalProperties: false
      description: |
        Exactly one of `v`, `m` (nondimensional, with e, alpha, N) and
        `physical` (SI: the column without `v0`, then the speed varies, or
        without `mass`, then the mass does; `range` is then in m/s or kg,
        and every point carries `v0_ms` or `mass_kg` too).
      properties:
        physical:
          $ref: '#/components/schemas/DesignPhysical'

        e: {type: number, default: 0, minimum: -100, maximum: 100, example: 0.01, description: "Imperfection parameter, as params.e."}
        alpha: {type: number, default: 0, minimum: 0, maximum: 10, example: 0, description: "alpha_bar, as params.alpha; 2 alpha^2 below every m of the line."}
        N: {type: integer, default: 1, minimum: 1, maximum: 1000, example: 1}
        v: {type: number, minimum: 1.0e-6, maximum: 1000, example: 0.1, description: "The fixed v: m varies along the line."}
        m: {type: number, minimum: 1.0e-6, maximum: 1.0e+6, example: 6, description: "The fixed m: v varies along the line."}
        range:
          type: array
          description: |
            [lo, hi] of the varied parameter, 0 < lo < hi within its limits.
            Default: m in [max(0.01, 4 alpha^2), 1000], v in [0.03, 30].
          items: {type: number, minimum: 1.0e-6, maximum: 1.0e+6}
          minItems: 2
          maxItems: 2
          example: [0.01, 1000]
        levels:
          type: array
          description: The C_R levels (default [0.98, 0]).
          items: {type: number, minimum: -1, maximum: 1}
          minItems: 1
          maxItems: 8
          example: [0.98, 0]
        tolerance:
          type: number
          default: 1.0e-4
          minimum: 0
          maximum: 0.05
          not: {type: number, exclusiveMinimum: true, minimum: 0, exclusiveMaximum: true, maximum: 1.0e-9}
          example: 1.0e-4
          description: "Relative accuracy of each point in the varied parameter, [1e-9, 0.05]; 0 = the default."
        scan: {type: integer, default: 40, minimum: 0, maximum: 400, not: {type: integer, minimum: 1, maximum: 3}, example: 40, description: "Scan nodes per decade of the range, [4, 400]; 0 = the default.  At most 4001 nodes in all."}
      oneOf:
        - required: [v]
          not: {anyOf: [{required: [m]}, {required: [physical]}]}
        - required: [m]
          not: {anyOf: [{required: [v]}, {required: [physical]}]}
        - required: [physical]
          not: {anyOf: [{required: [v]}, {required: [m]}, {required: [e]}, {required: [alpha]}, {required: [N]}]}
    BoundaryPoint:
      type: object
      required: [level, kind, bracket, cr_below, cr_above, region_below, region_above]
      additionalProperties: false
      properties:
        mass_kg: {type: number, description: "SI input, the mass varying: the boundary's mass."}
        v0_ms: {type: number, description: "SI input, the speed varying: the boundary's impact speed."}
        m: {type: number, description: "The boundary's m (when m varies)."}
        v: {type: number, description: "The boundary's v (when v varies)."}
        level: {type: number, description: "The C_R level crossed."}
        kind: {type: string, enum: [crossing, jump], description: "crossing: C_R passes the level continuously (the secant root of the final bracket); jump: C_R jumps across it (the middle of the bracket)."}
        bracket: {type: array, items: {type: number}, minItems: 2, maxItems: 2, description: "The final bracket of the root find (at most `tolerance` wide, relative): the point lies in it."}
        cr_below: {type: number, description: "Raw C_R just below the point (the final bracket's lower end)."}
        cr_above: {type: number, description: "Raw C_R just above it."}
        region_below: {type: string, enum: [linear, transition, collapse]}
        region_above: {type: string, enum: [linear, transition, collapse]}
    BoundaryResponse:
      type: object
      required: [e, alpha, N, vary, range, levels, tolerance, scan, points, diagnostics, cost, cached, versions]
      additionalProperties: false
      properties:
        e: {type: number}
        alpha: {type: number}
        N: {type: integer}
        v: {type: number, description: "The fixed v (when m varies)."}
        m: {type: number, description: "The fixed m (when v varies)."}
        vary: {type: string, enum: [m, v]}
        range: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
        physical_line:
          type: object
          description: SI input only.
          additionalProperties: false
          properties:
            free: {type: string, enum: [v0, mass]}
            v_per_ms: {type: number}
            m_per_kg: {type: number}
            eps_E: {type: number}
            range_ms: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
            range_kg: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
        levels: {type: array, items: {type: number}}
        tolerance: {type: number}
        scan: {type: integer}
        points:
          type: array
          description: Ordered by the varied parameter (each point names it, `m` or `v`).
          items:
            $ref: '#/components/schemas/BoundaryPoint'
        diagnostics:
          type: object
          additionalProperties: false
          properties:
            scan_nodes: {type: integer}
            failed_nodes: {type: integer, description: "Scan solves that failed: their intervals were not searched."}
            failed_points: {type: integer, description: "Crossings whose refinement hit a failed solve: dropped."}
            solve_tolerance: {type: number}
            integrator: {type: string}
        cost:
          type: object
          properties:
            solves: {type: integer}
            threads: {type: integer}
            compute_ms: {type: number}
        cached: {type: boolean}
        versions: {type: object}
    DesignRequest:
      type: object
      required: [physical, target]
      additionalProperties: false
      properties:
        physical:
          $ref: '#/components/schemas/DesignRangedPhysical'
        target: {type: string, enum: [linear, no_collapse], example: linear, description: "linear: C_R >= 0.98; no_collapse: C_R > 0."}
        samples: {type: integer, minimum: 2, maximum: 33, default: 9, example: 9, description: "With a range of imperfection or angle: samples per ranged quantity, evenly spaced, ends included (a 400 without a range)."}
        range:
          type: array
          description: |
            [lo, hi] of the free quantity in SI (m/s or kg), 0 < lo < hi;
            default: the nondimensional line's default range (v in [0.03,
            30], m in [max(0.01, 4 alpha^2), 1000]) in SI.
          items: {type: number, exclusiveMinimum: true, minimum: 0}
          minItems: 2
          maxItems: 2
          example: [0.01, 10]
        tolerance: {type: number, default: 1.0e-4, minimum: 0, maximum: 0.05, example: 1.0e-4, description: "As for /v1/boundary."}
        scan: {type: integer, default: 40, minimum: 0, maximum: 400, example: 40, description: "As for /v1/boundary."}
    DesignPhysical:
      type: object
      additionalProperties: false
      required: [E, rho, A, L]
      allOf:
        - oneOf:
            - required: [I]
            - required: [r]
        - oneOf:
            - required: [mass]
              not: {required: [v0]}
            - required: [v0]
              not: {required: [mass]}
      description: |
        The column as in `Physical` (SI), with exactly one of `v0` and
        `mass` left out: that is the quantity asked for (both given is a
        400 naming `physical.v0`, neither a 400 naming `physical.mass`).
      properties:
        E: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 7.0e+10, description: "Young's modulus, Pa (> 0)."}
        rho: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 2700, description: "Density, kg/m^3 (> 0)."}
        A: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1.0e-4, description: "Cross-section area, m^2 (> 0)."}
        I: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1.0e-8, description: "Second moment of area, m^4 (> 0); r = sqrt(I/A)."}
        r: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 0.01, description: "Radius of gyration, m (> 0)."}
        L: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1, description: "Column length l, m (> 0)."}
        N: {type: integer, default: 1, minimum: 1, maximum: 1000, example: 1, description: "Number of bays."}
        mass: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 10, description: "Attached mass m_a, kg (> 0)."}
        v0: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 5, description: "Impact speed, m/s (> 0)."}
        angle_deg:
          type: number
          default: 0
          minimum: 0
          exclusiveMaximum: true
          maximum: 90
          example: 10
          description: Angle between the column axis and the wall normal, degrees, in [0, 90).
        imperfection:
          type: number
          default: 0
          minimum: -1.0e+30
          maximum: 1.0e+30
          example: 1.0e-4
          description: Imperfection amplitude e, m (the half sine e sin(N pi s / l) in every bay).
    DesignRangedPhysical:
      type: object
      additionalProperties: false
      required: [E, rho, A, L]
      allOf:
        - oneOf:
            - required: [I]
            - required: [r]
        - oneOf:
            - required: [mass]
              not: {required: [v0]}
            - required: [v0]
              not: {required: [mass]}
      description: |
        The column as in `DesignPhysical`, and `imperfection` and
        `angle_deg` each either a number or a range `[min, max]`: then the
        answer is the worst case over the ranges (`worst_case`).
      properties:
        E: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 7.0e+10, description: "Young's modulus, Pa (> 0)."}
        rho: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 2700, description: "Density, kg/m^3 (> 0)."}
        A: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1.0e-4, description: "Cross-section area, m^2 (> 0)."}
        I: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1.0e-8, description: "Second moment of area, m^4 (> 0); r = sqrt(I/A)."}
        r: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 0.01, description: "Radius of gyration, m (> 0)."}
        L: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1, description: "Column length l, m (> 0)."}
        N: {type: integer, default: 1, minimum: 1, maximum: 1000, example: 1, description: "Number of bays."}
        mass: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 10, description: "Attached mass m_a, kg (> 0)."}
        v0: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 5, description: "Impact speed, m/s (> 0)."}
        angle_deg:
          description: Angle between the column axis and the wall normal, degrees, in [0, 90); or a range [min, max].
          example: [0, 2]
          oneOf:
            - {type: number, default: 0, minimum: 0, exclusiveMaximum: true, maximum: 90}
            - type: array
              minItems: 2
              maxItems: 2
              items: {type: number, minimum: 0, exclusiveMaximum: true, maximum: 90}
        imperfection:
          description: Imperfection amplitude e, m; or a range [min, max].
          example: [2.0e-4, 2.0e-3]
          oneOf:
            - {type: number, default: 0, minimum: -1.0e+30, maximum: 1.0e+30}
            - type: array
              minItems: 2
              maxItems: 2
              items: {type: number, minimum: -1.0e+30, maximum: 1.0e+30}
    DesignEnd:
      type: object
      nullable: true
      description: An interval end at a boundary point (null at the search range's edge).
      required: [kind, level, region_below, region_above, cr_error, position_error, margin]
      additionalProperties: false
      properties:
        kind: {type: string, enum: [crossing, jump]}
        level: {type: number}
        region_below: {type: string, enum: [linear, transition, collapse]}
        region_above: {type: string, enum: [linear, transition, collapse]}
        cr_error: {type: number, nullable: true, description: "The first-order C_R error bound at the point against finite elements (null: no bound holds)."}
        position_error: {type: number, nullable: true, description: "What cr_error moves a crossing by, relative (null for a jump or without a bound)."}
        margin:
          type: object
          nullable: true
          description: The next boundary of the other level beyond this end (null if none in the range).
          additionalProperties: false
          properties:
            level: {type: number}
            v0_ms: {type: number}
            mass_kg: {type: number}
            v: {type: number}
            m: {type: number}
            ratio: {type: number, description: "Its value over this end's."}
    DesignResponse:
      type: object
      required: [target, free, unit, allowable, range, region_at_range_start, params, model, boundaries, cost, cached, versions]
      additionalProperties: false
      properties:
        target: {type: string, enum: [linear, no_collapse]}
        free: {type: string, enum: [v0, mass]}
        unit: {type: string, enum: ["m/s", kg]}
        allowable:
          type: array
          description: Intervals of the free quantity where the target holds, increasing.
          items:
            type: object
            required: [lo_end, hi_end, lo_boundary, hi_boundary]
            additionalProperties: false
            properties:
              v0_ms: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
              mass_kg: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
              v: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
              m: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
              lo_end: {type: string, enum: [range, boundary]}
              hi_end: {type: string, enum: [range, boundary]}
              lo_boundary:
                $ref: '#/components/schemas/DesignEnd'
              hi_boundary:
                $ref: '#/components/schemas/DesignEnd'
        range:
          type: object
          description: The search range, in SI and nondimensional.
          additionalProperties: {type: array, items: {type: number}}
        region_at_range_start: {type: string, enum: [linear, transition, collapse]}
        params:
          type: object
          description: The fixed nondimensional parameters, and the free one's factor per SI unit (v_per_ms or m_per_kg).
          additionalProperties: {type: number}
        model: {type: string, enum: [first_order]}
        decided_by: {type: string}
        boundaries:
          type: array
          items:
            type: object
            additionalProperties: false
            properties:
              v0_ms: {type: number}
              mass_kg: {type: number}
              v: {type: number}
              m: {type: number}
              level: {type: number}
              kind: {type: string, enum: [crossing, jump]}
              region_below: {type: string, enum: [linear, transition, collapse]}
              region_above: {type: string, enum: [linear, transition, collapse]}
        worst_case:
          type: object
          description: |
            With imperfection or angle as a range: the design of the sample
            whose first allowable interval ends lowest is the answer above;
            here where it is (`at`), the intervals where the target holds at
            every sample, and C_R over all samples at the worst end (how
            much it moves across the ranges).
          additionalProperties: false
          properties:
            imperfection: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
            angle_deg: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
            samples: {type: integer}
            at:
              type: object
              properties:
                imperfection: {type: number}
                angle_deg: {type: number}
            allowable_everywhere:
              type: array
              items:
                type: object
                additionalProperties: false
                properties:
                  v0_ms: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
                  mass_kg: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
                  lo_end: {type: string, enum: [range, boundary]}
                  hi_end: {type: string, enum: [range, boundary]}
            cr_across:
              type: object
              nullable: true
              additionalProperties: false
              properties:
                v0_ms: {type: number}
                mass_kg: {type: number}
                cr_min: {type: number}
                cr_max: {type: number}
        tolerance: {type: number}
        scan: {type: integer}
        cost: {type: object}
        cached: {type: boolean}
        versions: {type: object}
    SweepRequest:
      type: object
      required: [vary, values]
      additionalProperties: false
      description: |
        `options.tolerance` is the target error on C_R for model `auto`
        and, without `options.fe_elements`, the target the mesh of model
        `fe` is refined to at each point (in [1e-8, 0.5]), and the
        integrator's accuracy target for `linear` and `first_order` (in
        [1e-13, 0.1]).  Nondimensional: vary `m` or
        `v` with `fixed`, which must not hold the varied parameter
        (`values` give it): that is a 400 naming it.  In SI: vary `mass`
        (kg) or `v0` (m/s) with `physical`, the column without the varied
        quantity; each point then also carries it (`mass_kg`, `v0_ms`).
      oneOf:
        - required: [fixed]
          not: {required: [physical]}
          properties:
            vary: {enum: [m], example: m}
            fixed: {not: {required: [m]}, example: {v: 1, e: 0.01}}
        - required: [fixed]
          not: {required: [physical]}
          properties:
            vary: {enum: [v], example: v}
            fixed: {not: {required: [v]}, example: {m: 6, e: 0.01}}
        - required: [physical]
          not: {required: [fixed]}
          properties:
            vary: {enum: [mass], example: mass}
            physical: {not: {required: [mass]}, example: {E: 7.0e+10, rho: 2700, A: 7.54e-5, r: 8.49e-3, L: 1, v0: 1}}
        - required: [physical]
          not: {required: [fixed]}
          properties:
            vary: {enum: [v0], example: v0}
            physical: {not: {required: [v0]}, example: {E: 7.0e+10, rho: 2700, A: 7.54e-5, r: 8.49e-3, L: 1, mass: 50}}
      anyOf:
        - required: [model]
          properties:
            model: {enum: [linear, first_order]}
            options:
              properties:
                tolerance: {maximum: 0.1}
        - properties:
            model: {enum: [auto]}
            options:
              properties:
                tolerance: {minimum: 1.0e-8}
        - required: [model]
          properties:
            model: {enum: [fe]}
            options:
              properties:
                tolerance: {minimum: 1.0e-8}
      properties:
        vary: {type: string, enum: [m, v, mass, v0], example: m}
        physical:
          $ref: '#/components/schemas/DesignPhysical'
        format: {type: string, enum: [json, csv, svg], default: json, example: json, description: "csv: the points as a table; svg: the sweep as a picture (see the 200 answer); without format, Accept: text/csv or Accept: image/svg+xml asks for the same."}
        async: {type: boolean, default: false, example: false, description: "true: answered 202 with a job (Location: /v1/jobs/{id}) once the request is checked; poll GET /v1/jobs/{id} for its progress and result (README, Jobs). false or absent: the answer itself."}
        values:
          description: |
            The values of the varied parameter (1 to 10000), or a range.
            Each is checked against the limits of `params` (a 400 naming
            `values[i]`); a point the model cannot answer (an unstable
            fixed step, a step limit) is answered by that point's `error`.
          oneOf:
            - type: array
              minItems: 1
              maxItems: 10000
              items: {type: number}
              example: [1, 3, 6, 15]
            - type: object
              required: [from, to, points]
              additionalProperties: false
              properties:
                from: {type: number, example: 1, description: "> 0 for a log sweep (else a 400 naming values.from)."}
                to: {type: number, example: 30, description: "> 0 for a log sweep."}
                points: {type: integer, minimum: 2, maximum: 10000, example: 12}
                log: {type: boolean, default: true, example: true, description: "log spacing (from, to > 0)"}
        fixed:
          description: The other parameters (as `params` of a solve, with its limits), without the varied one.
          type: object
          additionalProperties: false
          properties:
            m: {type: number, minimum: 1.0e-6, maximum: 1.0e+6, example: 6}
            v: {type: number, minimum: 1.0e-6, maximum: 1000, example: 1}
            e: {type: number, minimum: -100, maximum: 100, default: 0, example: 0.01}
            alpha: {type: number, minimum: 0, maximum: 10, default: 0, example: 0}
            N: {type: integer, minimum: 1, maximum: 1000, default: 1, example: 1}
            eps_E: {type: number, minimum: 0, exclusiveMaximum: true, maximum: 1, default: 0, example: 0.001}
        model: {type: string, enum: [auto, linear, first_order, fe], default: auto, example: first_order, description: "fe: every point by finite elements (needs fixed.eps_E, or physical input: a 400 naming fixed.eps_E); options.fe_elements sets the mesh, or options.tolerance refines it per point."}
        options:
          $ref: '#/components/schemas/SweepOptions'
    SweepOptions:
      type: object
      additionalProperties: false
      description: |
        The options of a sweep's solves (stopped at the C_R moment, no
        history).  Only these steer them; any other option of a solve is a
        400 naming it.
      properties:
        integrator: {type: string, enum: [rk4, explicit, paper, adaptive], default: rk4, example: rk4}
        step: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1000, example: 0.01, description: "Fixed step dtau, as for /v1/solve."}
        tolerance: {type: number, minimum: 1.0e-13, maximum: 0.5, example: 0.01, description: "See SweepRequest: the range depends on the model."}
        max_steps: {type: integer, minimum: 1, maximum: 20000000, default: 2000000, example: 2000000}
        allow_unstable: {type: boolean, default: false, example: false}
        max_seconds: {type: number, minimum: 0, maximum: 86400, default: 0, example: 30}
        damping:
          description: |
            Coefficients, or along m the ratio zeta_f alone (c_f = zeta_f v
            is then the same at every point).  zeta_u (c_u = 2 zeta_u v
            sqrt(m)), and zeta_f along v, stand for a coefficient that
            changes from point to point: a 400 naming them.
          oneOf:
            - $ref: '#/components/schemas/DampingCoefficients'
            - type: object
              additionalProperties: false
              required: [zeta_f]
              properties:
                zeta_f: {type: number, minimum: 0, example: 0.05, description: "Flexural damping ratio; only in a sweep along m."}
        fe_elements: {type: integer, minimum: 0, maximum: 256, example: 8, description: "Finite elements per bay, as for /v1/solve; only with model fe (0 or absent: 8, or refined per point to options.tolerance); 400 with the other models."}
        fe_geometric: {type: boolean, default: true, example: true, description: "As for /v1/solve; only with model fe or auto (the finite element points it may choose); 400 with the other models."}
        fe_scaled_inertia: {type: boolean, default: false, example: false, description: "As for /v1/solve; only with model fe or auto; 400 with the other models."}
        fe_scene: {type: integer, enum: [0, 1, 2], default: 0, example: 0, description: "As for /v1/solve; only with model fe or auto; 400 with the other models."}
    SweepResponse:
      type: object
      required: [vary, model, fixed, points, cost, cached, versions]
      additionalProperties: false
      properties:
        vary: {type: string, enum: [m, v, mass, v0]}
        model: {type: string}
        fixed:
          type: object
          description: Every fixed nondimensional parameter (eps_E 0 when unknown), derived from `physical` for SI input.
        points:
          type: array
          items:
            type: object
            required: [m, v]
            additionalProperties: false
            properties:
              mass_kg: {type: number, description: "SI input along mass: the point's mass."}
              v0_ms: {type: number, description: "SI input along v0: the point's impact speed."}
              m: {type: number}
              v: {type: number}
              cr: {type: number}
              cr_raw: {type: number}
              region: {type: string, enum: [linear, transition, collapse]}
              peak_load: {type: number, description: "primary peak compression, units of P_E"}
              linear_peak_load: {type: number}
              model:
                type: string
                enum: [linear, first_order, fe]
                description: The model that answered this point (with model auto, chosen point by point).
              error:
                $ref: '#/components/schemas/ErrorObject'
        cost:
          type: object
          properties:
            solves: {type: integer}
            steps: {type: integer}
            threads: {type: integer}
            compute_ms: {type: number}
        cached: {type: boolean}
        versions: {type: object}
    BatchRequest:
      type: object
      required: [requests]
      additionalProperties: false
      properties:
        async: {type: boolean, default: false, example: false, description: "true: answered 202 with a job (Location: /v1/jobs/{id}) once the request is checked; poll GET /v1/jobs/{id} for its progress and result (README, Jobs). false or absent: the answer itself."}
        requests:
          type: array
          maxItems: 1000
          description: |
            Solve requests (each as `SolveRequest`).  An item is not checked
            as part of the batch: any JSON value is taken, and one that is
            not a valid solve request is answered by its own item error
            (`BatchItemError`, status 400) inside the 200, the other items
            answered all the same.
          items:
            description: A solve request (SolveRequest); anything else is an item error, not a 400.
          example:
            - {"model": "first_order", "params": {"m": 6, "v": 1, "e": 0.01}, "options": {"history": 0}}
            - {"model": "linear", "params": {"m": 6, "v": 1}, "options": {"history": 0}}
    BatchResponse:
      type: object
      required: [results]
      additionalProperties: false
      properties:
        results:
          type: array
          maxItems: 1000
          items:
            oneOf:
              - $ref: '#/components/schemas/SolveResponse'
              - $ref: '#/components/schemas/BatchItemError'
    BatchItemError:
      type: object
      description: |
        A failed batch item: the single solve's error object and the HTTP
        status it would have had (command line: also the line number).
      required: [error, status]
      additionalProperties: false
      properties:
        error:
          $ref: '#/components/schemas/ErrorObject'
        status: {type: integer, enum: [400, 413, 422, 500, 503]}
        line: {type: integer, minimum: 1, description: "`colimpact batch` only: the input line (blank lines counted)."}
    SolveRequest:
      type: object
      additionalProperties: false
      description: |
        Exactly one of `params` and `physical` (both or neither is a 400
        with field `params`).  `options.tolerance` is the target error on
        C_R for models `auto` and `fe` (in [1e-8, 0.5]) and the
        integrator's accuracy target for `linear` and `first_order` (in
        [1e-13, 0.1]).
      oneOf:
        - required: [params]
        - required: [physical]
      anyOf:
        - required: [model]
          properties:
            model: {enum: [linear, first_order]}
            options:
              properties:
                tolerance: {maximum: 0.1}
        - properties:
            model: {enum: [auto, fe]}
            options:
              properties:
                tolerance: {minimum: 1.0e-8}
      properties:
        format:
          type: string
          enum: [json, csv, svg]
          default: json
          example: json
          description: |
            `csv`: the history as a table; `svg`: the history as a picture
            (see the 200 answer); without `format`, `Accept: text/csv` or
            `Accept: image/svg+xml` asks for the same.
        model:
          type: string
          enum: [auto, linear, first_order, fe]
          default: auto
          example: first_order
          description: |
            `auto` takes the cheapest model whose measured error bound on C_R
            (against the converged finite element answer) meets
            `options.tolerance` (default 0.01): linear (exact for e = alpha =
            0; bound e^2/(1 - v sqrt(m))^2 below the Euler line at alpha = 0),
            first-order (bound from its own solve: integrator error, 2
            alpha^2/m, 0.15 alpha f_max up to alpha f_max = 0.1, and the axial
            inertia bound 0.04 w^2 + 1/transits^2 + 0.7 eps_E when eps_E is
            known), else
            finite elements refined until C_R moves less than the tolerance
            (needs eps_E). `reason` names the deciding numbers,
            `error_estimate` the bound; a tolerance no model meets gives the
            best one with a warning. `fe`: the corotational beam finite
            element model (axial inertia, exact unilateral wall); it needs
            `params.eps_E` (400 without it); for alpha != 0 and N > 1 the
            joints are held on the turning chord.
        params:
          oneOf:
            - $ref: '#/components/schemas/Params'
            - $ref: '#/components/schemas/RangedParams'
        physical:
          oneOf:
            - $ref: '#/components/schemas/Physical'
            - $ref: '#/components/schemas/RangedPhysical'
        options:
          $ref: '#/components/schemas/Options'
    Params:
      type: object
      additionalProperties: false
      required: [m, v]
      description: Nondimensional parameters (docs/model.md, nondimensional form).
      properties:
        m:
          type: number
          minimum: 1.0e-6
          maximum: 1.0e+6
          example: 6
          description: Mass parameter (N pi)^2 eps_E (m_a / m_c) / cos^2(alpha); 1e-6 <= m <= 1e6.
        v:
          type: number
          minimum: 1.0e-6
          maximum: 1000
          example: 1
          description: Velocity parameter v0 cos(alpha) / (N pi c eps_E^1.5); 1e-6 <= v <= 1e3.
        e:
          type: number
          default: 0
          minimum: -100
          maximum: 100
          example: 0.01
          description: Imperfection parameter e_bar = e / r; |e| <= 100.
        alpha:
          type: number
          default: 0
          minimum: 0
          maximum: 10
          example: 0
          description: |
            Impact-angle parameter alpha_bar = sqrt(eps_E) tan(alpha);
            0 <= alpha <= 10 and 2 alpha^2 < m (a 400 naming `params.alpha`
            otherwise; the first-order model assumes alpha^2 << m; a warning
            above alpha^2/m = 0.01).
        N:
          type: integer
          default: 1
          minimum: 1
          maximum: 1000
          example: 1
          description: Number of bays; enters only through s = (-1)^N.
        eps_E:
          type: number
          default: 0
          minimum: 0
          exclusiveMaximum: true
          maximum: 1
          example: 0.001
          description: |
            Euler strain (N pi r / l)^2, 0 < eps_E < 1, or 0 when unknown.
            The linear and first-order equations do not contain it (they
            neglect axial inertia); it measures what they neglect: the
            validity warnings (axial-wave parameter w = N pi v sqrt(eps_E)
            and axial transits per contact), the first-order
            `error_estimate` (its axial inertia term) and so `auto`'s model
            choice (without it `auto` takes axial inertia as negligible and
            cannot choose `fe`). Model `fe` needs it (400 without it): it sets the
            column's slenderness and the axial wave speed.
    RangedParams:
      type: object
      additionalProperties: false
      required: [m, v]
      description: |
        As `Params`, with e or alpha (or both) a range [min, max]: the
        answer is the solve at the sample of lowest C_R (9 evenly spaced
        samples per range, ends included), with `worst_case` saying where
        it is and C_R's spread over the samples.
      anyOf:
        - required: [e]
          properties:
            e: {type: array}
        - required: [alpha]
          properties:
            alpha: {type: array}
      properties:
        m:
          type: number
          minimum: 1.0e-6
          maximum: 1.0e+6
          example: 6
          description: Mass parameter (N pi)^2 eps_E (m_a / m_c) / cos^2(alpha); 1e-6 <= m <= 1e6.
        v:
          type: number
          minimum: 1.0e-6
          maximum: 1000
          example: 1
          description: Velocity parameter v0 cos(alpha) / (N pi c eps_E^1.5); 1e-6 <= v <= 1e3.
        e:
          description: Imperfection parameter e_bar, or a range [min, max] of it; |e| <= 100.
          example: [0.005, 0.02]
          oneOf:
            - {type: number, minimum: -100, maximum: 100}
            - {type: array, minItems: 2, maxItems: 2, items: {type: number, minimum: -100, maximum: 100}}
        alpha:
          description: alpha_bar, or a range [min, max] of it; each value in [0, 10], 2 alpha^2 < m.
          example: [0, 0.05]
          oneOf:
            - {type: number, minimum: 0, maximum: 10}
            - {type: array, minItems: 2, maxItems: 2, items: {type: number, minimum: 0, maximum: 10}}
        N:
          type: integer
          default: 1
          minimum: 1
          maximum: 1000
          example: 1
          description: Number of bays; enters only through s = (-1)^N.
        eps_E:
          type: number
          default: 0
          minimum: 0
          exclusiveMaximum: true
          maximum: 1
          example: 0.001
          description: |
            Euler strain (N pi r / l)^2, 0 < eps_E < 1, or 0 when unknown.
            The linear and first-order equations do not contain it (they
            neglect axial inertia); it measures what they neglect: the
            validity warnings (axial-wave parameter w = N pi v sqrt(eps_E)
            and axial transits per contact), the first-order
            `error_estimate` (its axial inertia term) and so `auto`'s model
            choice (without it `auto` takes axial inertia as negligible and
            cannot choose `fe`). Model `fe` needs it (400 without it): it sets the
            column's slenderness and the axial wave speed.
    Physical:
      type: object
      additionalProperties: false
      required: [E, rho, A, L, mass, v0]
      oneOf:
        - required: [I]
        - required: [r]
      description: |
        Physical input in SI units (docs/model.md, the scene). Exactly one of `I`
        and `r` (both, or neither, is a 400 with field `physical.I`). Every
        length, modulus and mass is > 0 and at most 1e30. The derived
        nondimensional parameters must lie within the limits of `Params`;
        if not, the error names the physical input they come from
        (m: `physical.mass`, v: `physical.v0`, e: `physical.imperfection`,
        alpha: `physical.angle_deg`). The Euler strain (N pi r / L)^2 must be
        below 1 (else field `physical.L`).
      properties:
        E: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 7.0e+10, description: "Young's modulus, Pa (> 0)."}
        rho: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 2700, description: "Density, kg/m^3 (> 0)."}
        A: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1.0e-4, description: "Cross-section area, m^2 (> 0)."}
        I: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1.0e-8, description: "Second moment of area, m^4 (> 0); r = sqrt(I/A)."}
        r: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 0.01, description: "Radius of gyration, m (> 0)."}
        L: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1, description: "Column length l, m (> 0)."}
        N: {type: integer, default: 1, minimum: 1, maximum: 1000, example: 1, description: "Number of bays."}
        mass: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 10, description: "Attached mass m_a, kg (> 0)."}
        v0: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 5, description: "Impact speed, m/s (> 0)."}
        angle_deg:
          type: number
          default: 0
          minimum: 0
          exclusiveMaximum: true
          maximum: 90
          example: 10
          description: Angle between the column axis and the wall normal, degrees, in [0, 90).
        imperfection:
          type: number
          default: 0
          minimum: -1.0e+30
          maximum: 1.0e+30
          example: 1.0e-4
          description: Imperfection amplitude e, m (the half sine e sin(N pi s / l) in every bay).
    PlanePhysical:
      type: object
      additionalProperties: false
      required: [E, rho, A, L]
      oneOf:
        - required: [I]
        - required: [r]
      description: |
        The column as in `Physical` (SI) without `mass` and `v0`: a region
        map of it spans mass and impact speed (`mass_range`, `v0_range`).
      properties:
        E: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 7.0e+10, description: "Young's modulus, Pa (> 0)."}
        rho: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 2700, description: "Density, kg/m^3 (> 0)."}
        A: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1.0e-4, description: "Cross-section area, m^2 (> 0)."}
        I: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1.0e-8, description: "Second moment of area, m^4 (> 0); r = sqrt(I/A)."}
        r: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 0.01, description: "Radius of gyration, m (> 0)."}
        L: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1, description: "Column length l, m (> 0)."}
        N: {type: integer, default: 1, minimum: 1, maximum: 1000, example: 1, description: "Number of bays."}
        angle_deg:
          type: number
          default: 0
          minimum: 0
          exclusiveMaximum: true
          maximum: 90
          example: 10
          description: Angle between the column axis and the wall normal, degrees, in [0, 90).
        imperfection:
          type: number
          default: 0
          minimum: -1.0e+30
          maximum: 1.0e+30
          example: 1.0e-4
          description: Imperfection amplitude e, m (the half sine e sin(N pi s / l) in every bay).
    RangedPhysical:
      type: object
      additionalProperties: false
      required: [E, rho, A, L, mass, v0]
      allOf:
        - oneOf:
            - required: [I]
            - required: [r]
        - anyOf:
            - required: [imperfection]
              properties:
                imperfection: {type: array}
            - required: [angle_deg]
              properties:
                angle_deg: {type: array}
      description: |
        As `Physical`, with imperfection or angle_deg (or both) a range
        [min, max]: the worst case, as for `RangedParams`.
      properties:
        E: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 7.0e+10, description: "Young's modulus, Pa (> 0)."}
        rho: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 2700, description: "Density, kg/m^3 (> 0)."}
        A: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1.0e-4, description: "Cross-section area, m^2 (> 0)."}
        I: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1.0e-8, description: "Second moment of area, m^4 (> 0); r = sqrt(I/A)."}
        r: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 0.01, description: "Radius of gyration, m (> 0)."}
        L: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 1, description: "Column length l, m (> 0)."}
        N: {type: integer, default: 1, minimum: 1, maximum: 1000, example: 1, description: "Number of bays."}
        mass: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 10, description: "Attached mass m_a, kg (> 0)."}
        v0: {type: number, exclusiveMinimum: true, minimum: 0, maximum: 1.0e+30, example: 5, description: "Impact speed, m/s (> 0)."}
        angle_deg:
          description: Degrees in [0, 90), or a range [min, max].
          example: [0, 2]
          oneOf:
            - {type: number, minimum: 0, exclusiveMaximum: true, maximum: 90}
            - {type: array, minItems: 2, maxItems: 2, items: {type: number, minimum: 0, exclusiveMaximum: true, maximum: 90}}
        imperfection:
          description: Imperfection amplitude e, m, or a range [min, max].
          example: [2.0e-4, 2.0e-3]
          oneOf:
            - {type: number, minimum: -1.0e+30, maximum: 1.0e+30}
            - {type: array, minItems: 2, maxItems: 2, items: {type: number, minimum: -1.0e+30, maximum: 1.0e+30}}
    Options:
      type: object
      additionalProperties: false
      properties:
        history:
          type: integer
          default: 400
          minimum: 0
          maximum: 100000
          not: {enum: [1]}
          example: 50
          description: |
            Samples in the returned histories, uniformly spaced in tau over
            [0, tau_end]; 0 = no history. 1 is refused (0 or at least 2).
        integrator:
          type: string
          enum: [rk4, explicit, paper, adaptive]
          default: rk4
          example: rk4
          description: |
            First-order model only. `rk4` (default): classical fourth-order
            Runge-Kutta with automatic step control, the contact switch hit
            exactly, events on the step's Hermite interpolant.
            `explicit`: second-order explicit scheme
            with exact 2x2 accelerations and automatic step control.
            `paper`: the paper's recursive scheme (Eqs. 29-30) with the
            lagged u1'' predictor. `adaptive`: high-accuracy adaptive path
            with exact event location, the converged reference.
        step:
          type: number
          exclusiveMinimum: true
          minimum: 0
          maximum: 1000
          example: 0.001
          description: |
            Fixed step dtau (rk4, explicit, paper), 0 < step <= 1000; omit it for
            the automatic step. A step above the stability limit 2/omega_max
            (rk4: 2 sqrt(2)/omega_max) is refused with 422 `unstable_step` unless allow_unstable.
        tolerance:
          type: number
          minimum: 1.0e-13
          maximum: 0.5
          example: 1.0e-9
          description: |
            The range depends on the model (SolveRequest says which).
            For model `auto` and `fe`: the target |C_R error| (absolute, in
            [1e-8, 0.5]; auto's default 0.01); for `fe` without
            `fe_elements` it sets the mesh (elements per bay doubled until
            C_R moves less than it, at most 64). For `first_order` and
            `linear`: the integrator's accuracy target (rk4 and explicit
            step control, adaptive relative tolerance), in [1e-13, 0.1],
            default 3e-5.
        tau_end:
          type: number
          default: 0
          minimum: 0
          maximum: 1000000
          example: 0
          description: Integrate at least to this tau; 0 = stop once separation is proven.
        max_steps:
          type: integer
          default: 2000000
          minimum: 1
          maximum: 20000000
          example: 2000000
          description: Refuse (422 `limit_exceeded`) a solve needing more time steps.
        max_seconds:
          type: number
          default: 0
          minimum: 0
          maximum: 86400
          example: 30
          description: |
            The work budget of this request in seconds, 0 = the server's.
            Over HTTP the limit is the smaller of this and the server's
            `--max-request-seconds` (default 30): a request whose estimated
            cost exceeds it is refused before any work (422
            `limit_exceeded`), one that runs past it is stopped (503
            `deadline_exceeded`).  On the command line only the estimate is
            checked (no deadline).  Not part of the question: the cache key
            ignores it.
        allow_unstable:
          type: boolean
          default: false
          example: false
          description: Run a step above the stability limit anyway (for stability studies).
        fe_elements:
          type: integer
          default: 8
          minimum: 0
          maximum: 256
          not: {enum: [1]}
          example: 16
          description: "Finite elements per bay (model fe), [2, 256], or 0 for the default; 8 gives C_R within 0.4% of the converged value at m = 6, v = 1, e = 0.01, eps_E = 1e-3."
        fe_geometric:
          type: boolean
          default: true
          example: true
          description: "Model fe: the local geometric term N L/30 [[4,-1],[-1,4]] on the element end moments (Euler load +0.05% at 4 elements instead of +5%)."
        fe_scaled_inertia:
          type: boolean
          default: false
          example: false
          description: "Model fe: raise the rotary inertia so that the axial limit governs the step (3/(1 - 12 r^2/l0^2) times the physical rho I l0/2 at least). Fewer steps, but C_R shifts and the mass matrix changes with the mesh (measured in tests/test_fe_limits.c); the default keeps the physical inertia."
        fe_scene:
          type: integer
          enum: [0, 1, 2]
          default: 0
          example: 0
          description: "Model fe: 0 the paper's scene (the column with the mass strikes the wall); 1 a drop test (a free mass strikes the top of a column whose base is fixed, pinned); 2 the same with the base clamped. In the drop test u0 and du0 are the mass's, C_R its velocity at the first separation lasting 2l/c, P1 the contact force at the top."
        damping:
          $ref: '#/components/schemas/Damping'
        fields:
          type: array
          minItems: 1
          uniqueItems: true
          example: [cr, region, peak_load]
          description: |
            The top-level members of the answer to write (JSON answers
            only); `model`, `warnings` with `warning_codes`, and `cached`
            are always written (`warning_codes` is not a name to ask for).
            The computation is the same: to skip the history's cost, ask
            for `history: 0` (which stops the run at the proven separation).
            Output only, but part of the cache key.
          items:
            type: string
            enum: [model, model_requested, integrator, reason, error_estimate, fe_elements,
                   params, derived, cr, cr_raw, cr_by, tau_cr, region, cr_liftoff, tau_liftoff,
                   peak_load, tau_peak, peak_load_primary, tau_peak_primary, linear_peak_load,
                   tau_deformation, contacts, n_contacts, contacts_truncated, rebounds,
                   tau_separation, separated, tau_proof, final_velocity, tau_end, energy,
                   warnings, history, history_si, peak_load_N, peak_load_primary_N,
                   t_deformation_s, t_separation_s, rebound_velocity_ms, cost, cached, versions]
        history_series:
          type: array
          minItems: 1
          uniqueItems: true
          example: [tau, P]
          description: |
            The series of `history`, `history_si` and the csv columns to
            write (default all, in the order listed here). Output only, but
            part of the cache key.
          items:
            type: string
            enum: [tau, u0, du0, f, P, P1, contact]
    Damping:
      description: |
        Viscous damping C = diag(c_u, c_f) (docs/model.md, the first-order model), given
        either as coefficients {c_u, c_f} (`DampingCoefficients`) or as
        ratios {zeta_u, zeta_f} (`DampingRatios`), with c_u = 2 zeta_u v
        sqrt(m) and c_f = zeta_f v; an omitted member is 0 (`{}` is no
        damping).  Mixing the two forms is a 400 with field
        `options.damping`. The resulting coefficients must lie in [0, 1e6]
        (for ratios, a 400 naming the ratio). Default: no damping.
      oneOf:
        - $ref: '#/components/schemas/DampingCoefficients'
        - $ref: '#/components/schemas/DampingRatios'
      example: {"zeta_u": 0.05, "zeta_f": 0.05}
    DampingCoefficients:
      type: object
      additionalProperties: false
      properties:
        c_u: {type: number, minimum: 0, maximum: 1000000, example: 10, description: "Mass-end damping coefficient, nondimensional."}
        c_f: {type: number, minimum: 0, maximum: 1000000, example: 10, description: "Flexural damping coefficient, nondimensional."}
    DampingRatios:
      type: object
      additionalProperties: false
      minProperties: 1
      description: The coefficients they give (c_u = 2 zeta_u v sqrt(m), c_f = zeta_f v) must lie in [0, 1e6].
      properties:
        zeta_u: {type: number, minimum: 0, example: 0.05, description: "Damping ratio of the mass mode."}
        zeta_f: {type: number, minimum: 0, example: 0.05, description: "Damping ratio of the flexural mode."}
    SolveResponse:
      type: object
      required: [model, reason, params, cr, cr_raw, cr_by, tau_cr, region, cr_liftoff,
                 tau_liftoff, peak_load, tau_peak, peak_load_primary, tau_peak_primary,
                 linear_peak_load, tau_deformation, contacts, n_contacts, contacts_truncated,
                 rebounds, tau_separation, separated, tau_proof, final_velocity, tau_end,
                 energy, warnings, warning_codes, cost, cached, versions]
      properties:
        model:
          type: string
          enum: [linear, first_order, fe]
          description: The model that produced the result.
        model_requested:
          type: string
          enum: [auto, linear, first_order, fe]
        integrator:
          type: string
          enum: [rk4, explicit, paper, adaptive]
          description: Present only when model is first_order.
        reason: {type: string, description: "Why this model (for auto: why it suffices)."}
        error_estimate:
          type: number
          nullable: true
          description: |
            Estimated bound on |C_R error| against the converged finite
            element answer (for the first-order model on its cr_liftoff, the
            like-for-like value); null where no measured bound holds (finite
            elements at a given mesh, a first-order run with alpha f_max > 0.1
            or a fixed step).
        fe_elements:
          type: integer
          description: Finite elements per bay used (model fe only).
        params:
          allOf: [{$ref: '#/components/schemas/Params'}]
          description: The nondimensional parameters used (derived ones for physical input); eps_E only when > 0.
        derived:
          $ref: '#/components/schemas/Derived'
        cr:
          type: number
          minimum: 0
          maximum: 1
          description: Primary coefficient of restitution C_R, clipped to [0, 1].
        cr_raw:
          type: number
          description: |
            Raw C_R: the mass velocity u0' at the first moment after impact
            that the column end loses contact (P1 back to zero, or P reaching
            zero first); negative in the collapse region.
        cr_by:
          type: string
          enum: [P1, P, none]
          description: What marked the C_R moment; none if the end was never released (then cr_raw is the final u0').
        tau_cr: {type: number, description: "When C_R was taken, tau."}
        region:
          type: string
          enum: [linear, transition, collapse]
          description: linear if C_R >= 0.98, collapse if C_R <= 0, else transition.
        cr_liftoff: {type: number, description: "u0' when P first reaches zero (compare with a finite element C_R)."}
        tau_liftoff: {type: number}
        peak_load: {type: number, description: "Largest compression over the whole response, units of P_E."}
        tau_peak: {type: number}
        peak_load_primary: {type: number, description: "Largest compression before the C_R moment, units of P_E."}
        tau_peak_primary: {type: number}
        linear_peak_load: {type: number, description: "The linear model's peak load for the same parameters, units of P_E."}
        tau_deformation:
          type: number
          nullable: true
          description: Deformation phase, impact to the first zero of u0' (null if none).
        contacts:
          type: array
          maxItems: 64
          description: Contact intervals, the first 64 of n_contacts.
          items:
            type: object
            required: [start, end, peak_load, tau_peak]
            properties:
              start: {type: number}
              end: {type: number}
              peak_load: {type: number, description: "Units of P_E."}
              tau_peak: {type: number}
        n_contacts: {type: integer}
        contacts_truncated: {type: boolean, description: "n_contacts > 64."}
        rebounds: {type: integer, description: "Lift-offs (one per contact interval that ended)."}
        tau_separation: {type: number, description: "Start of the last free flight."}
        separated:
          type: boolean
          nullable: true
          description: >
            true: separation proven permanent by a bound; false: not proven;
            null: unknown, the first-order model broke down after the C_R
            moment (warning code breakdown_after_cr) and the answer stops
            there.
        tau_proof: {type: number, description: "From here on the bound excludes re-contact."}
        final_velocity: {type: number, description: "u0' at the end."}
        tau_end: {type: number, description: "Where the integration stopped."}
        energy:
          type: object
          required: [initial, rebound, final, drift, damping_work]
          description: Energy terms of H in units of E A l eps_E^2 (docs/model.md, the first-order model).
          properties:
            initial: {$ref: '#/components/schemas/Energy'}
            rebound: {$ref: '#/components/schemas/Energy'}
            final: {$ref: '#/components/schemas/Energy'}
            drift: {type: number, description: "max |H - H_ref| / H_0 over conservative phases."}
            damping_work: {type: number}
        warnings:
          type: array
          maxItems: 8
          items: {type: string, maxLength: 239}
          description: Validity checks (docs/model.md, where each model holds), with numbers.
        warning_codes:
          type: array
          maxItems: 8
          description: |
            What each warning says, as a stable name: `warning_codes[i]` is
            the code of `warnings[i]` (same length, same order), written
            right after `warnings` and, like it, whatever options.fields
            says.  Match these, not the English text, which may be
            reworded; docs/model.md (Warnings) says what each means and
            which model raises it.  The names never change; a new warning
            gets a new one.
          items:
            type: string
            enum: [linear_ignores_damping, linear_ignores_nonlinearity, alpha_not_small,
                   alpha_f_beyond_bound, axial_wave_not_small, few_axial_transits,
                   separation_not_proven, step_above_stability_limit, end_never_left_wall,
                   contacts_truncated, tolerance_not_met, no_error_bound,
                   fe_mesh_tolerance_not_met, fe_mesh_too_coarse_to_buckle,
                   fe_no_geometric_term_buckles_late, fe_element_rotation_large,
                   fe_stopped_element_rotation, fe_late_response_diverged, fe_energy_balance_off,
                   fe_column_folded, separation_not_reached, cr_separation_near_threshold,
                   short_separations_merged_near_threshold, short_separations_merged,
                   separation_judged_from_motion, breakdown_after_cr]
        history:
          $ref: '#/components/schemas/History'
        history_si:
          $ref: '#/components/schemas/HistorySI'
        peak_load_N: {type: number, description: "Physical input only: peak_load * P_E, N."}
        peak_load_primary_N: {type: number, description: "Physical input only, N."}
        t_deformation_s: {type: number, nullable: true, description: "Physical input only, s."}
        t_separation_s: {type: number, description: "Physical input only, s."}
        rebound_velocity_ms: {type: number, description: "Physical input only: cr_raw * v0, m/s."}
        cost:
          type: object
          required: [steps, step, step_limit, compute_ms]
          properties:
            steps: {type: integer, description: "Time steps (or ODE steps) taken."}
            step: {type: number, description: "The largest dtau used."}
            step_limit: {type: number, description: "Stability limit at impact: 2/omega_max (rk4: 2 sqrt(2)/omega_max)."}
            compute_ms: {type: number, description: "Wall time of the core solve (ci_solve alone, CLOCK_MONOTONIC, written exactly: sub-microsecond resolution), ms. A cached answer keeps the time of its computation."}
        worst_case:
          type: object
          description: |
            Only when the request gave e and alpha (or imperfection and
            angle_deg) as ranges: this answer is the solve at the sample of
            lowest C_R; here the ranges, the number of samples, where the
            worst is, and raw C_R's spread over all samples.
          additionalProperties: false
          properties:
            e: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
            alpha: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
            imperfection: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
            angle_deg: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
            samples: {type: integer}
            at: {type: object, additionalProperties: {type: number}}
            cr_min: {type: number}
            cr_max: {type: number}
        cached: {type: boolean, description: "true when the answer came from the cache (HTTP header X-Cache: hit)."}
        versions:
          type: object
          required: [service, model]
          properties:
            service: {type: string, example: 0.1.0}
            model: {type: string, example: fo-3, description: "Version of the numbers of the model that answered (GET /v1/version lists them: lin-1, fo-3, fe-3)."}
    Derived:
      type: object
      description: Physical input only. Derived quantities and the nondimensional -> SI factors.
      required: [r_m, c_ms, m_c_kg, eps_E, P_E_N, w, time_s, disp_m, flex_m, vel_ms, load_N]
      properties:
        r_m: {type: number, description: "Radius of gyration r, m."}
        c_ms: {type: number, description: "Wave speed sqrt(E/rho), m/s."}
        m_c_kg: {type: number, description: "Column mass rho A l, kg."}
        eps_E: {type: number, description: "Euler strain (N pi r / l)^2."}
        P_E_N: {type: number, description: "Euler load E A eps_E, N."}
        w: {type: number, description: "Axial-wave (Hoff) parameter v0 cos(alpha) / (c eps_E)."}
        time_s: {type: number, description: "Seconds per unit tau: l eps_E / (v0 cos alpha)."}
        disp_m: {type: number, description: "Metres per unit u_bar: l eps_E / cos alpha."}
        flex_m: {type: number, description: "Metres per unit f_bar: r."}
        vel_ms: {type: number, description: "m/s per unit u_bar': v0."}
        load_N: {type: number, description: "Newtons per unit P_bar: P_E."}
    Energy:
      type: object
      required: [tau, T_m, T_f, T_c, U_f, U_a, H]
      properties:
        tau: {type: number}
        T_m: {type: number, description: "Mass kinetic, m v^2 u0'^2 / 2."}
        T_f: {type: number, description: "Flexural kinetic, v^2 f'^2 / 4."}
        T_c: {type: number, description: "Inertial coupling, s alpha v^2 u0' f'."}
        U_f: {type: number, description: "Flexural strain, (f - e)^2 / 4."}
        U_a: {type: number, description: "Axial strain, P^2 / 2."}
        H: {type: number, description: "Sum."}
    History:
      type: object
      description: |
        Present when options.history > 0. Arrays of equal length, uniformly
        spaced in tau.  Every series, or only those `options.history_series`
        names (so none is required by itself).
      minProperties: 1
      properties:
        tau: {type: array, items: {type: number}, description: "Nondimensional time tau (impact at 0)."}
        u0: {type: array, items: {type: number}, description: "Mass-end axial displacement u_bar (negative: toward the wall)."}
        du0: {type: array, items: {type: number}, description: "Mass velocity u0' (units of the impact speed; -1 at impact)."}
        f: {type: array, items: {type: number}, description: "Flexural amplitude f / r: the half-sine amplitude of the first-order and linear models, the mid-bay deflection from the chord for finite elements."}
        P: {type: array, items: {type: number}, description: "Average axial load / P_E (negative = compression): the load the wall carries in the first-order and linear models, the mean element axial force for finite elements."}
        P1:
          type: array
          items: {type: number}
          description: |
            Per model (docs/model.md, what a solve reports): first-order:
            the load read off the assumed strain field at the wall end,
            P + (f^2 - e^2)/4, whose return to zero from compression marks
            the C_R moment; it is not a wall force and goes tensile while in
            contact (up to +1.34 near tau = 6.37 in the worked example, m = 6,
            v = 1, e = 0.01, with contact 1);
            linear: equal to P; finite elements: the wall's reaction on the
            wall node.  0 off the wall.
        contact: {type: array, items: {type: integer, enum: [0, 1]}, description: "1 while the column end is on the wall."}
    HistorySI:
      type: object
      description: |
        Physical input with options.history > 0. The history times the
        factors in `derived`: every series, or those `options.history_series`
        names (tau as t_s, u0 as u0_m, ...).
      minProperties: 1
      properties:
        t_s: {type: array, items: {type: number}, description: "tau * time_s."}
        u0_m: {type: array, items: {type: number}, description: "u0 * disp_m."}
        du0_ms: {type: array, items: {type: number}, description: "du0 * vel_ms."}
        f_m: {type: array, items: {type: number}, description: "f * flex_m."}
        P_N: {type: array, items: {type: number}, description: "P * load_N."}
        P1_N: {type: array, items: {type: number}, description: "P1 * load_N."}
        contact: {type: array, items: {type: integer, enum: [0, 1]}}
    JobAccepted:
      type: object
      required: [id, state, location]
      additionalProperties: false
      properties:
        id: {type: string, pattern: '^[0-9a-f]{32}$'}
        state: {type: string, enum: [queued, done]}
        location: {type: string, description: "/v1/jobs/{id}"}
    JobState:
      type: object
      required: [id, state, endpoint, created, started, finished, restarts, progress]
      additionalProperties: false
      properties:
        id: {type: string, pattern: '^[0-9a-f]{32}$'}
        state: {type: string, enum: [queued, running, done, failed, cancelled]}
        endpoint: {type: string, enum: [/v1/regions, /v1/sweep, /v1/batch]}
        created: {type: string, format: date-time, description: "RFC 3339, UTC, milliseconds."}
        started: {type: string, format: date-time, nullable: true, description: "The latest start (a restart starts again); null while queued."}
        finished: {type: string, format: date-time, nullable: true}
        restarts: {type: integer, minimum: 0, description: "Times the server died while the job ran."}
        progress:
          type: object
          required: [solves_done, solves_expected, fraction, elapsed_s, remaining_s]
          additionalProperties: false
          properties:
            solves_done: {type: integer, minimum: 0, description: "Model runs done (since the latest start)."}
            solves_expected: {type: integer, minimum: 0, nullable: true, description: "The solves the admitted work expects (at most); null before its first piece is admitted."}
            fraction: {type: number, minimum: 0, maximum: 1, description: "solves_done / solves_expected, below 1 until done; 1 when done."}
            elapsed_s: {type: number, minimum: 0}
            remaining_s: {type: number, minimum: 0, nullable: true, description: "At the rate so far; null when not known yet."}
        status: {type: integer, description: "The HTTP status of the job's answer (when it has ended)."}
        result_url: {type: string, description: "/v1/jobs/{id}/result"}
        result: {type: object, description: "The JSON answer of a job done (the schema of its endpoint's 200)."}
        error_result:
          $ref: '#/components/schemas/Error'
    Error:
      type: object
      required: [error]
      additionalProperties: false
      properties:
        error:
          $ref: '#/components/schemas/ErrorObject'
    ErrorObject:
      type: object
      description: What went wrong; the same object in a failed batch item and a failed sweep point.
      required: [code, message, field]
      additionalProperties: false
      properties:
        code:
          type: string
          enum: [bad_json, invalid_type, unknown_field, duplicate_field, missing_field,
                 invalid_value, invalid_request, io_error, too_large, unstable_step,
                 limit_exceeded, model_error, not_implemented, out_of_memory, internal,
                 not_found, method_not_allowed, overloaded, bad_request,
                 unsupported_media_type, deadline_exceeded]
        message: {type: string, description: "What is wrong, for a person."}
        field:
          type: string
          nullable: true
          description: |
            The offending field as a dotted path (`params.m`,
            `options.damping.zeta_u`, `modle` for an unknown top-level
            key), `body` for the body as a whole, or null.
