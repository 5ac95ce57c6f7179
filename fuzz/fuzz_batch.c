/*
 * fuzz_batch.c - libFuzzer harness of the batch handlers: the bytes as a
 * POST /v1/batch body (hd_batch), then as the JSON lines of `colimpact
 * batch` (hd_batch_stream, through fmemopen, at most FUZZ_BATCH_LINES
 * request lines).  The /v1/batch answer must be JSON; every answer line of
 * the stream must be a JSON object, and the exit code 0, 1 or 2.
 */
#include "fuzz.h"
#include "batch.h"

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FUZZ_BATCH_LINES 16

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_init_once();
    return 0;
}

/* The guard on each line of a stream (a line is one request). */
static int lines_affordable(const uint8_t *data, size_t size)
{
    size_t start = 0;
    for (size_t i = 0; i <= size; i++)
        if (i == size || data[i] == '\n') {
            if (!fuzz_affordable(data + start, i - start, FG_SOLVE))
                return 0;
            start = i + 1;
        }
    return 1;
}

static void check_lines(const char *out, size_t n)
{
    size_t start = 0;
    int lines = 0;
    for (size_t i = 0; i < n; i++)
        if (out[i] == '\n') {
            cJSON *doc = cJSON_ParseWithLength(out + start, i - start);
            if (!cJSON_IsObject(doc))
                fuzz_fail("hd_batch_stream: answer line %d is not a JSON object: %.300s", lines + 1,
                          out + start);
            cJSON_Delete(doc);
            lines++;
            start = i + 1;
        }
    if (start != n)
        fuzz_fail("hd_batch_stream: the answer does not end with a newline");
    if (lines > FUZZ_BATCH_LINES + 1)
        fuzz_fail("hd_batch_stream: %d answer lines for at most %d request lines", lines,
                  FUZZ_BATCH_LINES);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!fuzz_affordable(data, size, FG_BATCH) || !lines_affordable(data, size))
        return -1;
    hd_reply r;
    int hits = -1, misses = -1;
    fuzz_budget_begin(FUZZ_BUDGET_BATCH_S);
    hd_batch((const char *)data, size, NULL, &r, &hits, &misses);
    fuzz_budget_end();
    fuzz_check_reply("hd_batch", &r);
    cJSON *doc = cJSON_Parse(r.body);
    if (!doc)
        fuzz_fail("hd_batch: status %d, the answer is not JSON: %.300s", r.http_status, r.body);
    if (r.http_status == 200 && !cJSON_IsArray(cJSON_GetObjectItemCaseSensitive(doc, "results")))
        fuzz_fail("hd_batch: 200 without results: %.300s", r.body);
    cJSON_Delete(doc);
    if (hits != 0 || misses != 0)
        fuzz_fail("hd_batch without a cache: %d hits, %d misses", hits, misses);
    free(r.body);

    if (size == 0)
        return 0; /* fmemopen refuses an empty buffer */
    FILE *in = fmemopen((void *)data, size, "r");
    char *out = NULL;
    size_t out_len = 0;
    FILE *o = open_memstream(&out, &out_len);
    if (!in || !o)
        fuzz_fail("fmemopen / open_memstream failed");
    fuzz_budget_begin(FUZZ_BUDGET_BATCH_S);
    int rc = hd_batch_stream(in, o, FUZZ_BATCH_LINES);
    fuzz_budget_end();
    fclose(in);
    fclose(o);
    if (rc < 0 || rc > 2)
        fuzz_fail("hd_batch_stream: exit code %d", rc);
    check_lines(out, out_len);
    free(out);
    return 0;
}
