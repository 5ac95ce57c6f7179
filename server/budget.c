/*
 * budget.c - admission, deferral and the thread's bound budget (budget.h),
 * and the mapping of core failures to replies.
 */
#include "budget.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The budget of the request this thread handles (handler.h). */
static _Thread_local hd_budget *tl_budget;

/* The progress this thread reports to (budget.h), or NULL. */
static _Thread_local hd_progress *tl_progress;

void hd_budget_bind(hd_budget *b)
{
    tl_budget = b;
}

void hd_progress_bind(hd_progress *p)
{
    tl_progress = p;
}

void hd_progress_reset(hd_progress *p)
{
    ci_meter_reset(&p->meter);
    atomic_store(&p->solves_expected, 0);
}

/* Admitted work w under options opt: counted by the bound progress. */
static void progress_admit(ci_options *opt, const ci_work *w)
{
    hd_progress *p = tl_progress;
    if (!p)
        return;
    opt->meter = &p->meter;
    atomic_fetch_add(&p->solves_expected, (long long)ceil(w->solves));
}

int hd_budget_deferred(void)
{
    return tl_budget && tl_budget->deferred;
}

int hd_budget_admit(ci_options *opt, const ci_work *w, hd_reply *out)
{
    hd_budget *b = tl_budget;
    double limit = opt->max_seconds;
    if (b && b->max_seconds > 0.0 && (!(limit > 0.0) || limit > b->max_seconds))
        limit = b->max_seconds;
    ci_error err;
    if (ci_work_check(w, limit, &err) != CI_OK) {
        hd_reply_core_error(out, CI_ELIMIT, &err);
        return -1;
    }
    if (!b) {
        progress_admit(opt, w);
        return 0;
    }
    if (limit > 0.0 && b->estimated + w->seconds > limit) { /* a batch's items together */
        hd_reply_error(out, 422, "limit_exceeded", "items",
                       "the items so far and this one are estimated at %.3g s together, over "
                       "the limit of %g s per request (options.max_seconds, at most the "
                       "server's --max-request-seconds): split the batch",
                       b->estimated + w->seconds, limit);
        return -1;
    }
    if (b->defer_above_s > 0.0 && b->estimated + w->seconds > b->defer_above_s) {
        b->deferred = 1;
        hd_reply_error(out, 503, "deferred", NULL, "the request runs in the long lane");
        return -1;
    }
    b->estimated += w->seconds;
    if (limit > 0.0) { /* the request may ask for less than the server's deadline */
        long long d = b->start_us + (long long)(limit * 1e6);
        long long cur = atomic_load(&b->deadline_us);
        if (cur == 0 || d < cur)
            atomic_store(&b->deadline_us, d);
        if (b->limit_s == 0.0 || limit < b->limit_s)
            b->limit_s = limit;
    }
    opt->cancel = &b->cancel;
    progress_admit(opt, w);
    return 0;
}

void hd_core_error_of(ci_status status, const ci_error *err, hd_core_error *out)
{
    static const struct {
        ci_status status;
        int http;
        const char *code;
    } map[] = {
        {CI_EINVAL, 400, "invalid_request"},       {CI_EUNSTABLE, 422, "unstable_step"},
        {CI_ELIMIT, 422, "limit_exceeded"},        {CI_EMODEL, 422, "model_error"},
        {CI_ENOTIMPL, 422, "not_implemented"},     {CI_ENOMEM, 500, "out_of_memory"},
        {CI_ECANCELLED, 503, "deadline_exceeded"},
    };
    char message[sizeof err->message + 1];

    out->http = 500;
    out->code = "internal";
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++) {
        if (map[i].status == status) {
            out->http = map[i].http;
            out->code = map[i].code;
        }
    }
    /* The core's strings need not be NUL-terminated at full length. */
    snprintf(out->field, sizeof out->field, "%.*s", (int)sizeof err->field, err->field);
    snprintf(message, sizeof message, "%.*s", (int)sizeof err->message, err->message);
    if (!message[0])
        snprintf(message, sizeof message, "the core failed (%s)", ci_status_name(status));
    if (status == CI_ECANCELLED && tl_budget && atomic_load(&tl_budget->cancel) == 1) {
        snprintf(out->message, sizeof out->message,
                 "the computation ran past its deadline of %g s (options.max_seconds, at "
                 "most the server's --max-request-seconds %g) and was stopped: %s",
                 tl_budget->limit_s, tl_budget->max_seconds, message);
        return;
    }
    snprintf(out->message, sizeof out->message, "%s", message);
}

void hd_core_error_rename(ci_error *err, const char *from, const char *field, const char *shown)
{
    size_t n = strlen(from);
    if (strncmp(err->field, from, sizeof err->field) != 0)
        return;
    snprintf(err->field, sizeof err->field, "%s", field);
    if (strncmp(err->message, from, n) == 0) {
        char rest[sizeof err->message];
        snprintf(rest, sizeof rest, "%.*s", (int)(sizeof err->message - n), err->message + n);
        snprintf(err->message, sizeof err->message, "%s%s", shown, rest);
    }
}

void hd_reply_core_error(hd_reply *out, ci_status status, const ci_error *err)
{
    hd_core_error e;
    hd_core_error_of(status, err, &e);
    hd_reply_error(out, e.http, e.code, e.field, "%s", e.message);
}
