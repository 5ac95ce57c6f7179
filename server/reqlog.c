/*
 * reqlog.c - the request log's lines and ids (reqlog.h).
 */
#include "reqlog.h"

#include "strbuf.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

void rl_ids_init(rl_ids *ids, uint64_t seed)
{
    ids->seed = seed;
    atomic_init(&ids->next, 0);
}

/* splitmix64's finalizer: a bijection of 64-bit words. */
static uint64_t mix(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

int rl_id_valid(const char *s)
{
    size_t n = 0;
    if (!s)
        return 0;
    for (; s[n]; n++)
        if (n >= RL_ID_MAX || s[n] <= ' ' || s[n] > '~')
            return 0;
    return n > 0;
}

void rl_request_id(rl_ids *ids, const char *given, char *out)
{
    if (rl_id_valid(given)) {
        memcpy(out, given, strlen(given) + 1);
        return;
    }
    /* seed + k * odd is distinct for every k < 2^64, and mix keeps it so */
    uint64_t k = atomic_fetch_add_explicit(&ids->next, 1, memory_order_relaxed);
    snprintf(out, RL_ID_MAX + 1, "%016llx",
             (unsigned long long)mix(ids->seed + k * 0x9e3779b97f4a7c15ull));
}

void rl_time(double time_s, char *out, size_t n)
{
    double whole = floor(time_s);
    time_t t = (time_t)whole;
    int ms = (int)((time_s - whole) * 1000.0);
    if (ms > 999)
        ms = 999;
    struct tm tm;
    gmtime_r(&t, &tm);
    char day[24];
    strftime(day, sizeof day, "%Y-%m-%dT%H:%M:%S", &tm);
    snprintf(out, n, "%s.%03dZ", day, ms);
}

static const char hex[] = "0123456789abcdef";

/* The target as the text line writes it: bytes outside '!'..'~' and the
   backslash as \xHH; at most RL_TARGET_MAX bytes, then "...". */
static void text_target(strbuf *b, const char *s)
{
    size_t i = 0;
    for (; s[i] && i < RL_TARGET_MAX; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c <= ' ' || c > '~' || c == '\\') {
            char e[4] = {'\\', 'x', hex[c >> 4], hex[c & 15]};
            sb_put(b, e, 4);
        } else {
            sb_putc(b, (char)c);
        }
    }
    if (s[i])
        sb_puts(b, "...");
}

/* A JSON string of s (at most max bytes, then "..."): quotes, backslashes
   and every byte outside printable ASCII escaped (\u00HH: a byte, not a
   character), so that any input gives valid JSON. */
static void json_string(strbuf *b, const char *s, size_t max)
{
    size_t i = 0;
    sb_putc(b, '"');
    for (; s[i] && i < max; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c == '"' || c == '\\') {
            sb_putc(b, '\\');
            sb_putc(b, (char)c);
        } else if (c < ' ' || c > '~') {
            char e[6] = {'\\', 'u', '0', '0', hex[c >> 4], hex[c & 15]};
            sb_put(b, e, 6);
        } else {
            sb_putc(b, (char)c);
        }
    }
    if (s[i])
        sb_puts(b, "...");
    sb_putc(b, '"');
}

static const char *or_dash(const char *s)
{
    return s && s[0] ? s : "-";
}

/* A member whose "-" is null. */
static void json_opt(strbuf *b, const char *name, const char *v)
{
    sb_printf(b, ",\"%s\":", name);
    if (!v || !v[0] || strcmp(v, "-") == 0)
        sb_puts(b, "null");
    else
        json_string(b, v, RL_TARGET_MAX);
}

static void json_line(strbuf *b, const rl_entry *e, const char *when)
{
    sb_printf(b, "{\"time\":\"%s\",\"client\":", when);
    json_string(b, or_dash(e->client), RL_ADDR_MAX);
    sb_puts(b, ",\"method\":");
    json_string(b, or_dash(e->method), 64);
    sb_puts(b, ",\"path\":");
    json_string(b, or_dash(e->target), RL_TARGET_MAX);
    sb_printf(b, ",\"status\":%d,\"bytes\":%lld,\"duration_ms\":%.3f", e->status, e->bytes, e->ms);
    json_opt(b, "cache", e->cache);
    json_opt(b, "model", e->model);
    sb_puts(b, ",\"request_id\":");
    json_string(b, or_dash(e->id), RL_ID_MAX);
    sb_puts(b, "}\n");
}

static void text_line(strbuf *b, const rl_entry *e, const char *when)
{
    sb_printf(b, "%s ", when);
    text_target(b, or_dash(e->client));
    sb_putc(b, ' ');
    text_target(b, or_dash(e->method));
    sb_putc(b, ' ');
    text_target(b, or_dash(e->target));
    sb_printf(b, " %d %lld %.3fms %s %s ", e->status, e->bytes, e->ms, or_dash(e->cache),
              or_dash(e->model));
    text_target(b, or_dash(e->id));
    sb_putc(b, '\n');
}

char *rl_format_line(const rl_entry *e, rl_format f)
{
    char when[40];
    rl_time(e->time_s, when, sizeof when);
    strbuf b = STRBUF_INIT;
    sb_reserve(&b, 256);
    if (f == RL_JSON)
        json_line(&b, e, when);
    else
        text_line(&b, e, when);
    return sb_finish(&b);
}

void rl_write(int fd, const rl_entry *e, rl_format f)
{
    char *line = rl_format_line(e, f);
    if (!line)
        return;
    size_t n = strlen(line);
    ssize_t w = write(fd, line, n); /* one write: the lines of two threads do not mix */
    (void)w;
    free(line);
}
