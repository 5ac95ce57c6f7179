/* test_metrics.c - the metrics' text exposition (server/metrics.h) and the
 * request log's lines and ids (server/reqlog.h), without a server: the
 * histogram cumulative up to +Inf = count, counters by label, the escaping
 * of label values and log fields, ids kept, replaced and unique. */
#include "metrics.h"
#include "reqlog.h"

#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The value of the sample line that starts with prefix (then a space). */
static double sample(const char *text, const char *prefix)
{
    size_t n = strlen(prefix);
    for (const char *p = text; p && *p; p = strchr(p, '\n'), p = p ? p + 1 : NULL)
        if (strncmp(p, prefix, n) == 0 && p[n] == ' ')
            return strtod(p + n + 1, NULL);
    cr_assert_fail("no sample %s in:\n%s", prefix, text);
    return -1;
}

static const char *const paths[] = {"/v1/solve", "/healthz"};

Test(metrics, histogram_cumulative_and_counts)
{
    metrics *m = mx_new(paths, 2, 1700000000.5);
    cr_assert_not_null(m);
    const double secs[] = {0.0001, 0.0005, 0.0007, 0.003, 0.2, 12, 31, 1e12};
    for (size_t i = 0; i < sizeof secs / sizeof secs[0]; i++)
        mx_request(m, 0, 200, secs[i]);
    mx_request(m, 0, 400, 0.001);
    mx_request(m, 7, 404, 0.001); /* no such endpoint: "other" */
    mx_refused(m, MX_REFUSAL_BAD_REQUEST);
    mx_refused(m, MX_REFUSAL_NOT_FOUND);
    hd_note n = {{0, 2, 1}, 3, 4, 0, 0};
    mx_noted(m, &n);
    mx_gauges g;
    memset(&g, 0, sizeof g);
    g.cache_rows = 5;
    g.cache_bytes = -1; /* unknown: not written */
    g.long_queue = 16;
    char *t = mx_render(m, &g);
    cr_assert_not_null(t);
    const char *h = "colimpact_request_duration_seconds_bucket{endpoint=\"/v1/solve\",le=\"";
    const char *le[] = {"0.0005", "0.001", "0.0025", "0.005", "0.01", "0.025", "0.05", "0.1",
                        "0.25",   "0.5",   "1",      "2.5",   "5",    "10",    "30",   "+Inf"};
    const double want[] = {2, 4, 4, 5, 5, 5, 5, 5, 6, 6, 6, 6, 6, 6, 7, 9};
    for (int i = 0; i < MX_BUCKETS; i++) {
        char p[160];
        snprintf(p, sizeof p, "%s%s\"}", h, le[i]);
        cr_assert_eq(sample(t, p), want[i], "bucket le=%s: %g, want %g", le[i], sample(t, p),
                     want[i]);
    }
    cr_assert_eq(sample(t, "colimpact_request_duration_seconds_count{endpoint=\"/v1/solve\"}"), 9);
    cr_assert_eq(sample(t, "colimpact_request_duration_seconds_count{endpoint=\"other\"}"), 1);
    cr_assert_eq(sample(t, "colimpact_request_duration_seconds_count{endpoint=\"/healthz\"}"), 0);
    cr_assert_eq(sample(t, "colimpact_requests_total{endpoint=\"/v1/solve\",code=\"200\"}"), 8);
    cr_assert_eq(sample(t, "colimpact_requests_total{endpoint=\"/v1/solve\",code=\"400\"}"), 1);
    cr_assert_eq(sample(t, "colimpact_requests_total{endpoint=\"other\",code=\"404\"}"), 1);
    cr_assert_eq(sample(t, "colimpact_refusals_total{reason=\"bad_request\"}"), 1);
    cr_assert_eq(sample(t, "colimpact_refusals_total{reason=\"budget\"}"), 0);
    cr_assert_eq(sample(t, "colimpact_solves_total{model=\"first_order\"}"), 2);
    cr_assert_eq(sample(t, "colimpact_solves_total{model=\"fe\"}"), 1);
    cr_assert_eq(sample(t, "colimpact_solves_total{model=\"linear\"}"), 0);
    cr_assert_eq(sample(t, "colimpact_cache_hits_total"), 3);
    cr_assert_eq(sample(t, "colimpact_cache_misses_total"), 4);
    cr_assert_eq(sample(t, "colimpact_cache_rows"), 5);
    cr_assert_null(strstr(t, "colimpact_cache_bytes "), "an unknown gauge was written");
    cr_assert_eq(sample(t, "colimpact_lane_queue_limit{lane=\"long\"}"), 16);
    cr_assert_eq(sample(t, "process_start_time_seconds"), 1700000000.5);
    cr_assert_not_null(strstr(t, "# TYPE colimpact_request_duration_seconds histogram\n"));
    cr_assert_not_null(strstr(t, "# TYPE colimpact_requests_total counter\n"));
    cr_assert_not_null(strstr(t, "# TYPE colimpact_lane_in_flight gauge\n"));
    /* The sum: 0.0001 + ... + 31 + 1e9 (a huge value is capped) + 0.001. */
    double sum = sample(t, "colimpact_request_duration_seconds_sum{endpoint=\"/v1/solve\"}");
    cr_assert_float_eq(sum, 1e9 + 43.2053, 1e-3, "sum %.9g", sum);
    cr_assert_eq(t[strlen(t) - 1], '\n');
    free(t);
    mx_free(m);
}

Test(metrics, label_values_escaped)
{
    static const char *const odd[] = {"/a\"b\\c\nd"};
    metrics *m = mx_new(odd, 1, 0);
    mx_request(m, 0, 200, 0.0);
    mx_gauges g;
    memset(&g, 0, sizeof g);
    char *t = mx_render(m, &g);
    cr_assert_not_null(
        strstr(t, "colimpact_requests_total{endpoint=\"/a\\\"b\\\\c\\nd\",code=\"200\"} 1\n"), "%s",
        t);
    free(t);
    mx_free(m);
    cr_assert_str_eq(mx_refusal_name(MX_REFUSAL_LONG_LANE_FULL), "long_lane_full");
    cr_assert_str_eq(mx_refusal_name(MX_REFUSALS), "other");
}

Test(reqlog, ids_kept_replaced_unique)
{
    rl_ids ids;
    rl_ids_init(&ids, 12345);
    char id[RL_ID_MAX + 1], prev[RL_ID_MAX + 1] = "";
    rl_request_id(&ids, "abc-123", id);
    cr_assert_str_eq(id, "abc-123");
    char long_id[RL_ID_MAX + 2];
    memset(long_id, 'x', sizeof long_id);
    long_id[RL_ID_MAX] = '\0';
    rl_request_id(&ids, long_id, id);
    cr_assert_str_eq(id, long_id);
    long_id[RL_ID_MAX] = 'x';
    long_id[RL_ID_MAX + 1] = '\0';
    const char *bad[] = {NULL, "", "a b", "tab\t", "caf\xc3\xa9", long_id, "del\x7f"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        cr_assert(!rl_id_valid(bad[i]), "%zu kept", i);
        rl_request_id(&ids, bad[i], id);
        cr_assert_eq(strlen(id), 16, "%s", id);
        cr_assert_eq(strspn(id, "0123456789abcdef"), 16, "%s", id);
        cr_assert_str_neq(id, prev);
        memcpy(prev, id, sizeof id);
    }
    /* 10000 made ids, all different. */
    enum { N = 10000 };
    unsigned long long *v = malloc(N * sizeof *v);
    for (int i = 0; i < N; i++) {
        rl_request_id(&ids, NULL, id);
        v[i] = strtoull(id, NULL, 16);
        for (int j = i - 1; j >= 0 && j > i - 64; j--)
            cr_assert_neq(v[i], v[j]);
    }
    free(v);
}

Test(reqlog, time_rfc3339_ms)
{
    char t[40];
    rl_time(1797939197.1239, t, sizeof t);
    cr_assert_str_eq(t, "2026-12-22T11:33:17.123Z");
    rl_time(0.9999, t, sizeof t);
    cr_assert_str_eq(t, "1970-01-01T00:00:00.999Z");
}

Test(reqlog, text_and_json_lines)
{
    rl_entry e = {1797939197.5, "::1", "GET",  "/v1/classify?m=6&q=\"x\\y z\x01", 400, 213, 0.1234,
                  NULL,         "-",   "id\"1"};
    char *t = rl_format_line(&e, RL_TEXT);
    cr_assert_str_eq(t,
                     "2026-12-22T11:33:17.500Z ::1 GET /v1/classify?m=6&q=\"x\\x5cy\\x20z\\x01 400 "
                     "213 0.123ms - - id\"1\n");
    free(t);
    e.cache = "miss";
    e.model = "first_order";
    char *j = rl_format_line(&e, RL_JSON);
    cr_assert_str_eq(j,
                     "{\"time\":\"2026-12-22T11:33:17.500Z\",\"client\":\"::1\",\"method\":\"GET\","
                     "\"path\":\"/v1/classify?m=6&q=\\\"x\\\\y z\\u0001\",\"status\":400,"
                     "\"bytes\":213,\"duration_ms\":0.123,\"cache\":\"miss\",\"model\":"
                     "\"first_order\",\"request_id\":\"id\\\"1\"}\n");
    free(j);
    e.cache = NULL;
    e.model = NULL;
    e.client = "";
    j = rl_format_line(&e, RL_JSON);
    cr_assert_not_null(strstr(j, "\"cache\":null,\"model\":null"), "%s", j);
    cr_assert_not_null(strstr(j, "\"client\":\"-\""), "%s", j);
    free(j);
    /* A target past RL_TARGET_MAX is cut, marked. */
    char *big = malloc(RL_TARGET_MAX + 100);
    memset(big, 'a', RL_TARGET_MAX + 99);
    big[0] = '/';
    big[RL_TARGET_MAX + 99] = '\0';
    e.target = big;
    t = rl_format_line(&e, RL_TEXT);
    cr_assert_not_null(strstr(t, "aaa... 400 "), "%.80s", t + strlen(t) - 80);
    free(t);
    free(big);
}
