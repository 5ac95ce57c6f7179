/*
 * fuzz_sweep.c - libFuzzer harness of the sweep handler: the bytes as a
 * sweep request to hd_sweep_as, one thread, accepting CSV (so both the CSV
 * table, the default then, and the JSON answer, "format": "json", are
 * reached, and the picture with "format": "svg").  A JSON answer must
 * parse; a CSV answer must have the CSV media type and its header; a
 * picture the SVG media type and be one whole SVG document.
 */
#include "fuzz.h"
#include "analysis.h"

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

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!fuzz_affordable(data, size, FG_SWEEP))
        return -1;
    hd_reply r;
    fuzz_budget_begin(FUZZ_BUDGET_SWEEP_S);
    hd_sweep_as((const char *)data, size, 1, HD_ACCEPT_CSV, &r);
    fuzz_budget_end();
    fuzz_check_reply("hd_sweep_as", &r);
    if (r.content_type && strcmp(r.content_type, HD_SVG_TYPE) == 0) {
        size_t n = strlen(r.body);
        if (r.http_status != 200 || strncmp(r.body, "<svg", 4) != 0 || n < 7 ||
            strcmp(r.body + n - 7, "</svg>\n") != 0)
            fuzz_fail("hd_sweep_as: status %d, not one SVG document: %.300s", r.http_status,
                      r.body);
    } else if (r.content_type) {
        if (r.http_status != 200 || strcmp(r.content_type, HD_CSV_TYPE) != 0)
            fuzz_fail("hd_sweep_as: status %d, content type %s", r.http_status, r.content_type);
        if (strncmp(r.body, "m,v,", 4) != 0)
            fuzz_fail("hd_sweep_as: CSV without its header: %.300s", r.body);
    } else {
        cJSON *doc = cJSON_Parse(r.body);
        if (!doc)
            fuzz_fail("hd_sweep_as: status %d, the answer is not JSON: %.300s", r.http_status,
                      r.body);
        cJSON_Delete(doc);
    }
    free(r.body);
    return 0;
}
