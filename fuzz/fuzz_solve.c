/*
 * fuzz_solve.c - libFuzzer harness of the solve handler: the bytes as a
 * request body to hd_solve (JSON answers), then to hd_solve_as with
 * HD_ACCEPT_CSV (CSV unless the request says "format": "json").  A JSON
 * answer must parse as JSON; a CSV answer must be a 200 with the CSV media
 * type; a request refused as malformed (400, 413) as JSON is not answered
 * as CSV.
 */
#include "fuzz.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_init_once();
    return 0;
}

/* A CSV answer (200, the CSV media type, a header line) or JSON. */
static void check_answer(const char *what, const hd_reply *r)
{
    if (r->content_type) {
        if (r->http_status != 200 || strcmp(r->content_type, HD_CSV_TYPE) != 0)
            fuzz_fail("%s: status %d, content type %s", what, r->http_status, r->content_type);
        if (!strchr(r->body, '\n'))
            fuzz_fail("%s: CSV without a header line: %.300s", what, r->body);
        return;
    }
    cJSON *doc = cJSON_Parse(r->body);
    if (!doc)
        fuzz_fail("%s: status %d, the answer is not JSON: %.300s", what, r->http_status, r->body);
    cJSON_Delete(doc);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!fuzz_affordable(data, size, FG_SOLVE))
        return -1;
    const char *json = (const char *)data;
    hd_reply r;
    fuzz_budget_begin(FUZZ_BUDGET_SOLVE_S);
    hd_solve(json, size, &r);
    fuzz_budget_end();
    fuzz_check_reply("hd_solve", &r);
    check_answer("hd_solve", &r);
    int json_status = r.http_status;
    free(r.body);

    hd_cache_state state = HD_CACHE_HIT;
    fuzz_budget_begin(FUZZ_BUDGET_SOLVE_S);
    hd_solve_as(json, size, NULL, HD_ACCEPT_CSV, &r, &state);
    fuzz_budget_end();
    fuzz_check_reply("hd_solve_as(csv)", &r);
    if (state != HD_CACHE_NONE)
        fuzz_fail("hd_solve_as without a cache: cache state %d", (int)state);
    check_answer("hd_solve_as(csv)", &r);
    /* A request the JSON transport refuses as malformed, the CSV one does too
       (a 503 of either run: stopped at the deadline, as may be the other). */
    if ((json_status == 400 || json_status == 413) && r.http_status == 200)
        fuzz_fail("hd_solve: %d, hd_solve_as(csv): 200", json_status);
    free(r.body);
    return 0;
}
