/*
 * fuzz_regions.c - libFuzzer harness of the regions handler: the bytes as
 * a regions request to hd_regions, one thread, no cache.  A JSON answer
 * must parse; an SVG answer must be an svg element.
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
    if (!fuzz_affordable(data, size, FG_REGIONS))
        return -1;
    hd_reply r;
    hd_cache_state state = HD_CACHE_HIT;
    int svg = -1;
    fuzz_budget_begin(FUZZ_BUDGET_REGION_S);
    hd_regions((const char *)data, size, 1, NULL, &r, &state, &svg);
    fuzz_budget_end();
    fuzz_check_reply("hd_regions", &r);
    if (state != HD_CACHE_NONE)
        fuzz_fail("hd_regions without a cache: cache state %d", (int)state);
    if (svg != 0 && svg != 1)
        fuzz_fail("hd_regions: svg = %d", svg);
    if (svg && r.http_status == 200) {
        if (!strstr(r.body, "<svg") || !strstr(r.body, "</svg>"))
            fuzz_fail("hd_regions: not an SVG answer: %.300s", r.body);
    } else {
        cJSON *doc = cJSON_Parse(r.body);
        if (!doc)
            fuzz_fail("hd_regions: status %d, the answer is not JSON: %.300s", r.http_status,
                      r.body);
        cJSON_Delete(doc);
    }
    free(r.body);
    return 0;
}
