/*
 * reply.h - what every handler answers: an HTTP status with a JSON text,
 * and the error objects {"error":{"code","message","field"}}.  A leaf: it
 * knows no request, no model and no budget.
 */
#ifndef COLIMPACT_REPLY_H
#define COLIMPACT_REPLY_H

/* A reply: HTTP status and a malloc'd JSON text (no trailing newline) that
   the caller releases with free().  body is NULL only when even the error
   text could not be allocated (then http_status is 500). */
typedef struct hd_reply_s {
    int http_status;
    char *body;
    /* A media type other than application/json (a static string), or NULL
       for JSON.  Set by a handler on a CSV or SVG answer. */
    const char *content_type;
} hd_reply;

/* Error JSON text {"error":{"code":code,"message":message,"field":field}};
   field NULL or "" gives null.  malloc'd; NULL if out of memory. */
char *hd_error_body(const char *code, const char *message, const char *field);

/* Fill *out with an error reply (printf-style message). */
#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
void hd_reply_error(hd_reply *out, int http_status, const char *code,
                    const char *field, const char *fmt, ...);

/* Exit code of the command line for an HTTP status: 2xx -> 0; 400, 413 and
   other 4xx -> 2 (bad request); 422, 5xx and anything else -> 1 (the
   computation failed). */
int hd_exit_code(int http_status);

#endif
