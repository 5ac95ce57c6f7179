/*
 * reply.c - replies and error objects (reply.h).
 */
#include "reply.h"

#include "jsonw.h"

#include <stdarg.h>
#include <stdio.h>

int hd_exit_code(int http_status)
{
    if (http_status >= 200 && http_status < 300)
        return 0;
    /* 422: a valid request the model cannot answer is a failed computation. */
    if (http_status >= 400 && http_status < 500 && http_status != 422)
        return 2;
    return 1;
}

void hd_reply_error(hd_reply *out, int http_status, const char *code, const char *field,
                    const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    out->body = hd_error_body(code, msg, field);
    out->http_status = out->body ? http_status : 500;
    out->content_type = NULL;
}

char *hd_error_body(const char *code, const char *message, const char *field)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_obj(&w, "error");
    jw_str(&w, "code", code, 64);
    jw_str(&w, "message", message ? message : "", 1024);
    jw_str_or_null(&w, "field", field, 160);
    jw_end_obj(&w);
    jw_end_obj(&w);
    return sb_finish(&b);
}
