/*
 * output.c - names of the answer's members and series, and the Accept
 * header (see output.h).
 */
#include "output.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define HD_FIELD_NAME(name) #name,
static const char *const field_names[HD_F_COUNT] = {HD_ANSWER_FIELDS(HD_FIELD_NAME)};
#undef HD_FIELD_NAME

static const char *const series_names[HD_S_COUNT] = {"tau", "u0", "du0", "f", "P", "P1", "contact"};
static const char *const series_si_names[HD_S_COUNT] = {"t_s", "u0_m", "du0_ms", "f_m",
                                                        "P_N", "P1_N", "contact"};

void hd_output_default(hd_output *o)
{
    memset(o, 0, sizeof *o);
    o->format = HD_FORMAT_JSON;
    o->fields = HD_FIELDS_ALL;
    o->series = HD_SERIES_ALL;
}

const char *hd_field_name(hd_field f)
{
    return (unsigned)f < HD_F_COUNT ? field_names[f] : "";
}

const char *hd_series_name(hd_series s)
{
    return (unsigned)s < HD_S_COUNT ? series_names[s] : "";
}

const char *hd_series_si_name(hd_series s)
{
    return (unsigned)s < HD_S_COUNT ? series_si_names[s] : "";
}

/* Specificity of range [r, r+n) for type/sub: 3 exact, 2 type/ *, 1 * / *,
   0 no match. */
static int match(const char *r, size_t n, const char *type, const char *sub)
{
    size_t t = strlen(type), s = strlen(sub);
    if (n == 3 && memcmp(r, "*/*", 3) == 0)
        return 1;
    if (n < t + 2 || strncasecmp(r, type, t) != 0 || r[t] != '/')
        return 0;
    if (n == t + 2 && r[t + 1] == '*')
        return 2;
    return n == t + 1 + s && strncasecmp(r + t + 1, sub, s) == 0 ? 3 : 0;
}

/* q of one media range's parameters [p, end) (1 when absent, 0 when bad). */
static double qvalue(const char *p, const char *end)
{
    while (p < end) {
        while (p < end && (*p == ';' || isspace((unsigned char)*p)))
            p++;
        if (end - p >= 2 && (p[0] == 'q' || p[0] == 'Q') && p[1] == '=') {
            char num[8] = "";
            size_t k = 0;
            p += 2;
            while (p < end && k < sizeof num - 1 && (isdigit((unsigned char)*p) || *p == '.'))
                num[k++] = *p++;
            double q = strtod(num, NULL);
            return q >= 0 && q <= 1 ? q : 0;
        }
        while (p < end && *p != ';')
            p++;
    }
    return 1;
}

hd_format hd_format_from_accept(const char *accept)
{
    /* per format: the most specific range that matches it and its q
       (RFC 9110, 12.5.1) */
    static const char *const types[3][2] = {
        {"application", "json"}, {"text", "csv"}, {"image", "svg+xml"}};
    double q[3] = {0, 0, 0};
    int best[3] = {0, 0, 0};
    const char *p = accept;
    while (p && *p) {
        const char *end = strchr(p, ','), *semi;
        if (!end)
            end = p + strlen(p);
        while (p < end && isspace((unsigned char)*p))
            p++;
        semi = p;
        while (semi < end && *semi != ';')
            semi++;
        const char *rend = semi;
        while (rend > p && isspace((unsigned char)rend[-1]))
            rend--;
        double qv = qvalue(semi, end);
        for (int k = 0; k < 3; k++) {
            int mk = match(p, (size_t)(rend - p), types[k][0], types[k][1]);
            if (mk > best[k]) {
                best[k] = mk;
                q[k] = qv;
            }
        }
        p = *end ? end + 1 : end;
    }
    /* csv or svg only when asked for by name above json's q */
    if (best[1] && q[1] > 0 && q[1] > q[0] && q[1] >= q[2])
        return HD_FORMAT_CSV;
    if (best[2] && q[2] > 0 && q[2] > q[0])
        return HD_FORMAT_SVG;
    return HD_FORMAT_JSON;
}
