/*
 * fields.c - reading the members of a request object strictly: known keys
 * only, no repeats, the right JSON type, finite numbers, whole integers; each
 * failure a 400 naming the field.  Shared by every request parser.
 */
#include "fields.h"

#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
int fd_bad(hd_reply *err, const char *code, const char *field, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    hd_reply_error(err, 400, code, field, "%s", msg);
    return -1;
}

/* out = path.key ("key" at the top level); a long key is cut at a UTF-8
   character boundary and marked with "...". */
void fd_join(char *out, const char *path, const char *key)
{
    size_t n = strlen(key);
    const char *more = "";
    if (n > KEY_SHOWN) {
        n = KEY_SHOWN;
        while (n > 0 && ((unsigned char)key[n] & 0xC0) == 0x80)
            n--;
        more = "...";
    }
    snprintf(out, FIELD_LEN, "%s%s%.*s%s", path, *path ? "." : "", (int)n, key, more);
}

const char *fd_type_name(const cJSON *v)
{
    if (cJSON_IsString(v))
        return "a string";
    if (cJSON_IsBool(v))
        return "a boolean";
    if (cJSON_IsNull(v))
        return "null";
    if (cJSON_IsArray(v))
        return "an array";
    if (cJSON_IsObject(v))
        return "an object";
    if (cJSON_IsNumber(v))
        return "a number";
    return "an invalid value";
}

/* Append s to the list in buf (size bytes), cut rather than overflow. */
static void list_add(char *buf, size_t size, const char *s)
{
    size_t n = strlen(buf);
    snprintf(buf + n, size - n, "%s", s);
}

/* Refuse keys of obj not in known, and repeated keys (cJSON keeps both). */
int fd_check_keys(const cJSON *obj, const char *path, const char *const known[], hd_reply *err)
{
    for (const cJSON *c = obj->child; c; c = c->next) {
        const char *key = c->string ? c->string : "";
        char field[FIELD_LEN];
        size_t k;

        for (k = 0; known[k] && strcmp(known[k], key) != 0; k++)
            ;
        if (!known[k]) {
            char list[512] = ""; /* the solve options' 14 keys passed 160 bytes */
            fd_join(field, path, key);
            for (k = 0; known[k]; k++) {
                list_add(list, sizeof list, k ? ", " : "");
                list_add(list, sizeof list, known[k]);
            }
            return fd_bad(err, "unknown_field", field, "unknown field \"%s\"; %s accepts: %s",
                          field, *path ? path : "the request", list);
        }
        for (const cJSON *d = obj->child; d != c; d = d->next) {
            if (d->string && strcmp(d->string, key) == 0) {
                fd_join(field, path, key);
                return fd_bad(err, "duplicate_field", field, "field \"%s\" is given twice", field);
            }
        }
    }
    return 0;
}

int fd_refuse_unused(const cJSON *obj, const char *path, const fd_unused unused[], int n,
                     hd_reply *err)
{
    for (int i = 0; obj && i < n; i++) {
        if (cJSON_GetObjectItemCaseSensitive(obj, unused[i].key)) {
            char field[FIELD_LEN];
            fd_join(field, path, unused[i].key);
            return fd_bad(err, "invalid_value", field, "%s %s", field, unused[i].why);
        }
    }
    return 0;
}

/* Member key of obj, checked to be an object when present.
   Returns 1 present, 0 absent, -1 error. */
int fd_get_object(const cJSON *obj, const char *path, const char *key, const cJSON **out,
                  hd_reply *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    char field[FIELD_LEN];
    if (!v)
        return 0;
    if (!cJSON_IsObject(v)) {
        fd_join(field, path, key);
        return fd_bad(err, "invalid_type", field, "%s must be an object, not %s", field,
                      fd_type_name(v));
    }
    *out = v;
    return 1;
}

/* Member key of obj as a finite number (-0 read as 0).  required: absent is
   an error.  Returns 1 present, 0 absent, -1 error. */
int fd_get_number(const cJSON *obj, const char *path, const char *key, int required, double *out,
                  hd_reply *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    char field[FIELD_LEN];
    if (v && cJSON_IsNumber(v) && isfinite(v->valuedouble)) {
        *out = v->valuedouble == 0 ? 0.0 : v->valuedouble;
        return 1;
    }
    if (!v && !required)
        return 0;
    /* The field's name is written only for an error. */
    fd_join(field, path, key);
    if (!v) {
        if (required)
            return fd_bad(err, "missing_field", field, "%s is required", field);
        return 0;
    }
    if (!cJSON_IsNumber(v))
        return fd_bad(err, "invalid_type", field, "%s must be a number, not %s", field,
                      fd_type_name(v));
    return fd_bad(err, "invalid_value", field,
                  "%s must be a finite number (this one overflows a double)", field);
}

/* Member key as an integer that fits an int (6, 6.0 and 6e0 are all 6). */
int fd_get_int(const cJSON *obj, const char *path, const char *key, int *out, hd_reply *err)
{
    double x = 0;
    char field[FIELD_LEN];
    int rc = fd_get_number(obj, path, key, 0, &x, err);
    if (rc <= 0)
        return rc;
    if (x != floor(x) || x < INT_MIN || x > INT_MAX) {
        fd_join(field, path, key);
        return fd_bad(err, "invalid_value", field,
                      x != floor(x) ? "%s must be an integer" : "%s is out of range for an integer",
                      field);
    }
    *out = (int)x;
    return 1;
}

int fd_get_bool(const cJSON *obj, const char *path, const char *key, int *out, hd_reply *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    char field[FIELD_LEN];
    if (!v)
        return 0;
    if (!cJSON_IsBool(v)) {
        fd_join(field, path, key);
        return fd_bad(err, "invalid_type", field, "%s must be true or false, not %s", field,
                      fd_type_name(v));
    }
    *out = cJSON_IsTrue(v);
    return 1;
}

/* Member key as one of the names name(0..count-1) (the core's wire names). */
int fd_get_choice(const cJSON *obj, const char *path, const char *key, int count,
                  const char *(*name)(int), int *out, hd_reply *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    char field[FIELD_LEN], list[128] = "";
    if (!v)
        return 0;
    for (int i = 0; cJSON_IsString(v) && i < count; i++) {
        if (strcmp(v->valuestring, name(i)) == 0) {
            *out = i;
            return 1;
        }
    }
    /* The field's name and the choices are written only for an error. */
    fd_join(field, path, key);
    for (int i = 0; i < count; i++) {
        list_add(list, sizeof list, i ? "\", \"" : "\"");
        list_add(list, sizeof list, name(i));
    }
    list_add(list, sizeof list, "\"");
    if (!cJSON_IsString(v))
        return fd_bad(err, "invalid_type", field, "%s must be a string (one of %s), not %s", field,
                      list, fd_type_name(v));
    return fd_bad(err, "invalid_value", field, "%s must be one of %s", field, list);
}

int fd_get_range(const cJSON *obj, const char *key, double *lo, double *hi, hd_reply *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!v)
        return 0;
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 2 || !cJSON_IsNumber(v->child) ||
        !cJSON_IsNumber(v->child->next))
        return fd_bad(err, "invalid_type", key, "%s must be an array of two numbers [lo, hi]", key);
    *lo = v->child->valuedouble;
    *hi = v->child->next->valuedouble;
    if (!(*lo > 0 && *hi > *lo && isfinite(*hi)))
        return fd_bad(err, "invalid_value", key, "%s must be [lo, hi] with 0 < lo < hi", key);
    return 1;
}

int fd_refuse_present(const cJSON *obj, const char *const keys[], int n, const char *why,
                      hd_reply *err)
{
    for (int k = 0; k < n; k++)
        if (cJSON_GetObjectItemCaseSensitive(obj, keys[k]))
            return fd_bad(err, "invalid_value", keys[k], "%s", why);
    return 0;
}
