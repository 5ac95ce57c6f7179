/*
 * note.c - the thread's bound note (note.h).
 */
#include "note.h"

#include <stddef.h>
#include <stdint.h>
#include <string.h>

static _Thread_local hd_note *tl_note;

void hd_note_bind(hd_note *n)
{
    tl_note = n;
}

void hd_note_solves(ci_model m, long long count)
{
    int i = (int)m - (int)CI_MODEL_LINEAR;
    if (tl_note && i >= 0 && i < HD_NOTE_MODELS && count > 0)
        tl_note->solves[i] += count;
}

void hd_note_cache_hit(void)
{
    if (tl_note)
        tl_note->cache_hits++;
}

void hd_note_cache_miss(void)
{
    if (tl_note)
        tl_note->cache_misses++;
}

/* Eight bytes at p as a little-endian number (the same on every machine,
   so that a tag does not depend on where it was made). */
static uint64_t le64(const unsigned char *p)
{
    uint64_t w;
    memcpy(&w, p, sizeof w);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    w = __builtin_bswap64(w);
#endif
    return w;
}

static uint64_t mix(uint64_t h, uint64_t w)
{
    h ^= w;
    h *= 0x9e3779b97f4a7c15ull;
    return h ^ (h >> 29);
}

void hd_note_answer(const char *body, size_t len)
{
    if (!tl_note || !body)
        return;
    /* Four independent lanes of 8 bytes: every cached answer is tagged on
       the request path, and a byte-at-a-time hash (FNV-1a) cost 51 us for a
       47 KB answer, as much as the rest of a cache hit.  Stable across
       builds and restarts; a tag needs no resistance to a client that
       wants to collide with itself. */
    const unsigned char *p = (const unsigned char *)body;
    uint64_t lane[4] = {0x243f6a8885a308d3ull, 0x13198a2e03707344ull, 0xa4093822299f31d0ull,
                        0x082efa98ec4e6c89ull};
    size_t i = 0;
    for (; i + 32 <= len; i += 32)
        for (int k = 0; k < 4; k++)
            lane[k] = mix(lane[k], le64(p + i + 8 * k));
    unsigned char tail[32] = {0};
    memcpy(tail, p + i, len - i);
    for (int k = 0; k < 4; k++)
        lane[k] = mix(lane[k], le64(tail + 8 * k));
    uint64_t h = mix(mix(mix(mix((uint64_t)len, lane[0]), lane[1]), lane[2]), lane[3]);
    tl_note->answer_hash = h;
    tl_note->has_answer = 1;
}

const char *hd_note_model(const hd_note *n)
{
    const char *name = "-";
    for (int i = 0; i < HD_NOTE_MODELS; i++) {
        if (n->solves[i] <= 0)
            continue;
        if (name[0] != '-')
            return "mixed";
        name = ci_model_name((ci_model)(i + (int)CI_MODEL_LINEAR));
    }
    return name;
}
