/*
 * note.c - the thread's bound note (note.h).
 */
#include "note.h"

#include <stddef.h>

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

void hd_note_answer(const char *body, size_t len)
{
    if (!tl_note || !body)
        return;
    /* FNV-1a, 64 bits: fast, stable across builds and restarts; a tag
       needs no resistance to a client that wants to collide with itself */
    unsigned long long h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < len; i++) {
        h ^= (unsigned char)body[i];
        h *= 0x100000001b3ull;
    }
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
