/*
 * fuzz_classify.c - libFuzzer harness of GET /v1/classify: the bytes split
 * at '&' into the five query values m, v, e, alpha, N (fewer pieces: the
 * rest absent, NULL; an empty piece is an empty value), to hd_classify with
 * one thread and no cache.  The answer must be JSON.
 *
 * Without a cache every input inside the mapped box computes the region
 * map of its (e, alpha, N): the slowest of the harnesses per input.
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
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    const char *query[5] = {NULL, NULL, NULL, NULL, NULL};
    char *p = text;
    for (int i = 0; i < 5 && p; i++) {
        query[i] = p;
        char *amp = strchr(p, '&');
        if (amp)
            *amp++ = '\0';
        p = amp;
    }
    hd_reply r;
    hd_cache_state state = HD_CACHE_HIT;
    fuzz_budget_begin(FUZZ_BUDGET_REGION_S); /* the map, then maybe a solve */
    hd_classify(query, 1, NULL, &r, &state);
    fuzz_budget_end();
    fuzz_check_reply("hd_classify", &r);
    if (state != HD_CACHE_NONE)
        fuzz_fail("hd_classify without a cache: cache state %d", (int)state);
    cJSON *doc = cJSON_Parse(r.body);
    if (!doc)
        fuzz_fail("hd_classify: status %d, the answer is not JSON: %.300s", r.http_status, r.body);
    cJSON_Delete(doc);
    free(r.body);
    free(text);
    return 0;
}
