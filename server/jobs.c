/*
 * jobs.c - the queue, the workers and the answers of long jobs (jobs.h).
 */
#define _GNU_SOURCE /* memmem */
#include "jobs.h"

#include "budget.h"
#include "clock.h"
#include "jsonw.h"
#include "lane.h"
#include "reqlog.h"
#include "strbuf.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>

/* Why a job's computation was stopped: its budget's cancel flag (budget.h
   uses 1 and 2 for a deadline and a client gone). */
enum { JOB_CANCELLED = 3, JOB_STOPPING = 4 };

/* A worker and the job it runs. */
typedef struct {
    struct jobs *j;
    int busy;
    char id[JS_ID_LEN + 1];
    hd_budget budget; /* its cancel flag stops the job */
    hd_progress progress;
    pthread_t thread;
} job_worker;

struct jobs {
    jobs_config cfg;
    job_store *st;
    jobs_run_fn run;
    void *ctx;
    pthread_mutex_t mu; /* everything below and every store call */
    pthread_cond_t wake;
    char (*queue)[JS_ID_LEN + 1]; /* queued ids, oldest first */
    int n_queued, cap;
    job_worker *workers;
    int n_workers;
    int stopping;
};

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_REALTIME, &t);
    return (double)t.tv_sec + (double)t.tv_nsec / 1e9;
}

/* Append id to the queue (under mu): 0, or -1 when out of memory. */
static int enqueue(jobs *j, const char *id)
{
    if (j->n_queued == j->cap) {
        int cap = j->cap ? 2 * j->cap : 16;
        void *q = realloc(j->queue, (size_t)cap * sizeof j->queue[0]);
        if (!q)
            return -1;
        j->queue = q;
        j->cap = cap;
    }
    snprintf(j->queue[j->n_queued++], JS_ID_LEN + 1, "%s", id);
    return 0;
}

/* Remove id from the queue (under mu): 1 when it was there. */
static int dequeue(jobs *j, const char *id)
{
    for (int i = 0; i < j->n_queued; i++)
        if (strcmp(j->queue[i], id) == 0) {
            memmove(j->queue + i, j->queue + i + 1,
                    (size_t)(j->n_queued - i - 1) * sizeof j->queue[0]);
            j->n_queued--;
            return 1;
        }
    return 0;
}

static int running(const jobs *j)
{
    int n = 0;
    for (int i = 0; i < j->n_workers; i++)
        n += j->workers[i].busy;
    return n;
}

/* The worker running id (under mu), or NULL. */
static job_worker *worker_of(jobs *j, const char *id)
{
    for (int i = 0; i < j->n_workers; i++)
        if (j->workers[i].busy && strcmp(j->workers[i].id, id) == 0)
            return &j->workers[i];
    return NULL;
}

/* The stored answer of a run: done (200), failed or cancelled. */
static void finish(jobs *j, job_worker *w, const hd_reply *out)
{
    int why = atomic_load(&w->budget.cancel);
    pthread_mutex_lock(&j->mu);
    if (why == JOB_STOPPING && out->http_status / 100 != 2) {
        js_requeue(j->st, w->id); /* the next start runs it again */
    } else {
        js_row r;
        memset(&r, 0, sizeof r);
        snprintf(r.id, sizeof r.id, "%s", w->id);
        snprintf(r.state, sizeof r.state, "%s",
                 why == JOB_CANCELLED          ? "cancelled"
                 : out->http_status / 100 == 2 ? "done"
                                               : "failed");
        r.status = out->http_status;
        r.ctype = (char *)out->content_type;
        r.result = out->body;
        r.result_len = out->body ? strlen(out->body) : 0;
        r.finished = now_s();
        r.solves = (long)atomic_load(&w->progress.meter.runs);
        if (js_finish(j->st, &r) < 0)
            fprintf(stderr, "colimpact: job %s: its answer could not be stored: %s\n", w->id,
                    js_error(j->st));
        js_trim(j->st, j->cfg.keep);
    }
    w->busy = 0;
    pthread_mutex_unlock(&j->mu);
}

/* Run the job w->id (taken off the queue): its request from the store,
   the route's handler under the job's budget and progress. */
static void run_one(jobs *j, job_worker *w)
{
    js_row r;
    pthread_mutex_lock(&j->mu);
    int found = js_get(j->st, w->id, 1, 0, &r);
    int go = found == 1 && strcmp(r.state, "queued") == 0 && js_start(j->st, w->id, now_s()) == 0;
    if (!go)
        w->busy = 0;
    pthread_mutex_unlock(&j->mu);
    if (go) {
        hd_reply out = {500, NULL, NULL};
        hd_budget_bind(&w->budget);
        hd_progress_bind(&w->progress);
        j->run(j->ctx, r.path, r.body ? r.body : "", r.body_len, r.accept, &out);
        hd_progress_bind(NULL);
        hd_budget_bind(NULL);
        finish(j, w, &out);
        free(out.body);
    }
    if (found == 1)
        js_row_free(&r);
}

static void *work(void *arg)
{
    job_worker *w = arg;
    jobs *j = w->j;
    lane_nice_self(LANE_NICE); /* background work: requests get the cores first */
    pthread_mutex_lock(&j->mu);
    for (;;) {
        while (!j->stopping && j->n_queued == 0)
            pthread_cond_wait(&j->wake, &j->mu);
        if (j->stopping)
            break;
        snprintf(w->id, sizeof w->id, "%s", j->queue[0]);
        dequeue(j, w->id);
        w->busy = 1;
        memset(&w->budget, 0, sizeof w->budget);
        w->budget.max_seconds = j->cfg.max_seconds;
        w->budget.start_us = clock_us();
        hd_progress_reset(&w->progress);
        pthread_mutex_unlock(&j->mu);
        run_one(j, w);
        pthread_mutex_lock(&j->mu);
    }
    pthread_mutex_unlock(&j->mu);
    return NULL;
}

static void recovered(void *ctx, const char *id)
{
    if (enqueue(ctx, id) != 0)
        fprintf(stderr, "colimpact: job %s cannot be queued again (out of memory)\n", id);
}

jobs *jobs_start(const jobs_config *cfg, jobs_run_fn run, void *ctx, char *why, size_t whylen)
{
    jobs *j = calloc(1, sizeof *j);
    if (!j || !(j->workers = calloc((size_t)cfg->threads, sizeof *j->workers))) {
        free(j);
        snprintf(why, whylen, "out of memory");
        return NULL;
    }
    j->cfg = *cfg;
    j->run = run;
    j->ctx = ctx;
    pthread_mutex_init(&j->mu, NULL);
    pthread_cond_init(&j->wake, NULL);
    if (!(j->st = js_open(cfg->db, why, whylen)) ||
        js_recover(j->st, JOBS_MAX_RESTARTS, now_s(), recovered, j) < 0) {
        if (j->st)
            snprintf(why, whylen, "%s: %s", cfg->db, js_error(j->st));
        jobs_stop(j);
        return NULL;
    }
    for (int i = 0; i < cfg->threads; i++) {
        j->workers[i].j = j;
        if (pthread_create(&j->workers[i].thread, NULL, work, &j->workers[i]) != 0) {
            snprintf(why, whylen, "cannot start a job worker");
            jobs_stop(j);
            return NULL;
        }
        j->n_workers++;
    }
    return j;
}

void jobs_stop(jobs *j)
{
    if (!j)
        return;
    pthread_mutex_lock(&j->mu);
    j->stopping = 1;
    for (int i = 0; i < j->n_workers; i++)
        if (j->workers[i].busy)
            atomic_store(&j->workers[i].budget.cancel, JOB_STOPPING);
    pthread_cond_broadcast(&j->wake);
    pthread_mutex_unlock(&j->mu);
    for (int i = 0; i < j->n_workers; i++)
        pthread_join(j->workers[i].thread, NULL);
    js_close(j->st);
    pthread_cond_destroy(&j->wake);
    pthread_mutex_destroy(&j->mu);
    free(j->queue);
    free(j->workers);
    free(j);
}

/* 128 random bits in hex: 0, or -1. */
static int new_id(char id[JS_ID_LEN + 1])
{
    unsigned char r[JS_ID_LEN / 2];
    if (getrandom(r, sizeof r, 0) != (ssize_t)sizeof r)
        return -1;
    for (size_t i = 0; i < sizeof r; i++)
        snprintf(id + 2 * i, 3, "%02x", r[i]);
    return 0;
}

/* {"id", "state", "location"}: the 202 of a submission. */
static char *accepted_body(const char *id, const char *state)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    char loc[sizeof "/v1/jobs/" + JS_ID_LEN];
    snprintf(loc, sizeof loc, "/v1/jobs/%s", id);
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_str(&w, "id", id, JS_ID_LEN);
    jw_str(&w, "state", state, JS_STATE_MAX);
    jw_str(&w, "location", loc, sizeof loc);
    jw_end_obj(&w);
    return b.fail ? (sb_free(&b), NULL) : b.s;
}

int jobs_submit(jobs *j, const jobs_request *rq, const hd_reply *final, char id[JS_ID_LEN + 1],
                hd_reply *out)
{
    js_row r;
    memset(&r, 0, sizeof r);
    if (new_id(id) != 0) {
        hd_reply_error(out, 500, "internal", NULL, "no random bytes for a job id");
        return -1;
    }
    snprintf(r.id, sizeof r.id, "%s", id);
    snprintf(r.path, sizeof r.path, "%s", rq->path);
    snprintf(r.state, sizeof r.state, "%s", final ? "done" : "queued");
    r.accept = rq->accept;
    r.created = now_s();
    r.body = (char *)rq->body;
    r.body_len = rq->len;
    if (final) {
        r.started = r.finished = r.created;
        r.status = final->http_status;
        r.ctype = (char *) final->content_type;
        r.result = final->body;
        r.result_len = final->body ? strlen(final->body) : 0;
    }
    pthread_mutex_lock(&j->mu);
    int active = j->n_queued + running(j), rc = -1;
    if (!final && active >= j->cfg.max_active)
        hd_reply_error(out, 503, "overloaded", NULL,
                       "%d jobs are queued or running, the most this server takes (--max-jobs); "
                       "retry later",
                       active);
    else if (js_insert(j->st, &r) != 0 || (!final && enqueue(j, id) != 0))
        hd_reply_error(out, 500, "internal", NULL, "the job could not be stored: %s",
                       js_error(j->st));
    else
        rc = 0;
    if (rc == 0 && !final)
        pthread_cond_signal(&j->wake);
    pthread_mutex_unlock(&j->mu);
    if (rc == 0)
        *out = (hd_reply){202, accepted_body(id, r.state), NULL};
    return rc;
}

/* How far the job is: runs done against the solves expected. */
typedef struct {
    long done, expected;                 /* expected 0: not known yet */
    double fraction, elapsed, remaining; /* remaining < 0: not known */
} job_progress;

static void progress_of(const js_row *r, const job_worker *w, double now, job_progress *p)
{
    memset(p, 0, sizeof *p);
    p->remaining = -1.0;
    if (strcmp(r->state, "queued") == 0)
        return;
    if (!w) { /* finished */
        p->done = p->expected = r->solves;
        p->fraction = strcmp(r->state, "done") == 0 ? 1.0 : 0.0;
        p->elapsed = r->finished > r->started ? r->finished - r->started : 0.0;
        p->remaining = 0.0;
        return;
    }
    p->done = (long)atomic_load(&w->progress.meter.runs);
    p->expected = (long)atomic_load(&w->progress.solves_expected);
    p->elapsed = now > r->started ? now - r->started : 0.0;
    if (p->expected > 0) /* the estimate is an upper bound: never 1 before the end */
        p->fraction = fmin((double)p->done / (double)p->expected, 0.99);
    if (p->fraction > 0.0)
        p->remaining = p->elapsed * (1.0 - p->fraction) / p->fraction;
}

static void put_time(jwriter *w, const char *key, double t)
{
    char s[40];
    if (t > 0.0) {
        rl_time(t, s, sizeof s);
        jw_str(w, key, s, sizeof s);
    } else {
        jw_null(w, key);
    }
}

/* x to 1/per (seconds to the millisecond, a fraction to 1e-4): what a
   poll needs. */
static double rounded(double x, double per)
{
    return floor(x * per + 0.5) / per;
}

static void put_progress(jwriter *w, const job_progress *p)
{
    jw_obj(w, "progress");
    jw_long(w, "solves_done", p->done);
    if (p->expected > 0)
        jw_long(w, "solves_expected", p->expected);
    else
        jw_null(w, "solves_expected");
    jw_num(w, "fraction", rounded(p->fraction, 1e4));
    jw_num(w, "elapsed_s", rounded(p->elapsed, 1e3));
    if (p->remaining >= 0.0)
        jw_num(w, "remaining_s", rounded(p->remaining, 1e3));
    else
        jw_null(w, "remaining_s");
    jw_end_obj(w);
}

/* The state document of job r (its result embedded when it is JSON). */
static char *state_body(const js_row *r, const job_progress *p)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    char loc[sizeof "/v1/jobs//result" + JS_ID_LEN];
    int finished = r->finished > 0.0;
    jw_init(&w, &b);
    jw_obj(&w, NULL);
    jw_str(&w, "id", r->id, JS_ID_LEN);
    jw_str(&w, "state", r->state, JS_STATE_MAX);
    jw_str(&w, "endpoint", r->path, JS_PATH_MAX);
    put_time(&w, "created", r->created);
    put_time(&w, "started", r->started);
    put_time(&w, "finished", r->finished);
    jw_long(&w, "restarts", r->restarts);
    put_progress(&w, p);
    if (finished && r->status) {
        snprintf(loc, sizeof loc, "/v1/jobs/%s/result", r->id);
        jw_long(&w, "status", r->status);
        jw_str(&w, "result_url", loc, sizeof loc);
        if (!r->ctype && r->result)
            jw_raw(&w, r->status / 100 == 2 ? "result" : "error_result", r->result, r->result_len);
    }
    jw_end_obj(&w);
    return b.fail ? (sb_free(&b), NULL) : b.s;
}

/* A job id as the path gives it: 32 lower-case hex digits. */
static int id_ok(const char *id)
{
    size_t n = strspn(id, "0123456789abcdef");
    return n == JS_ID_LEN && id[n] == 0;
}

/* Job id into *r (with its result when asked): 1, or 0 with *out the 404
   (or a 500). */
static int lookup(jobs *j, const char *id, int with_result, js_row *r, hd_reply *out)
{
    int rc = id_ok(id) ? js_get(j->st, id, 0, with_result, r) : 0;
    if (rc == 0)
        hd_reply_error(out, 404, "not_found", "id",
                       "no job %.40s%s here (jobs are kept by the instance that took them, "
                       "until deleted or past the newest kept)",
                       id, strlen(id) > 40 ? "..." : "");
    else if (rc < 0)
        hd_reply_error(out, 500, "internal", NULL, "the job store failed: %s", js_error(j->st));
    return rc == 1;
}

void jobs_get(jobs *j, const char *id, hd_reply *out)
{
    js_row r;
    job_progress p;
    pthread_mutex_lock(&j->mu);
    int ok = lookup(j, id, 1, &r, out);
    if (ok)
        progress_of(&r, worker_of(j, id), now_s(), &p);
    pthread_mutex_unlock(&j->mu);
    if (!ok)
        return;
    *out = (hd_reply){200, state_body(&r, &p), NULL};
    js_row_free(&r);
}

/* The static media type a stored answer had (the reply does not own it). */
static const char *media_of(const char *stored)
{
    if (stored && strcmp(stored, HD_CSV_TYPE) == 0)
        return HD_CSV_TYPE;
    if (stored && strcmp(stored, HD_SVG_TYPE) == 0)
        return HD_SVG_TYPE;
    return NULL;
}

void jobs_result(jobs *j, const char *id, hd_reply *out)
{
    js_row r;
    pthread_mutex_lock(&j->mu);
    int ok = lookup(j, id, 1, &r, out);
    pthread_mutex_unlock(&j->mu);
    if (!ok)
        return;
    if (!r.status || !r.result)
        hd_reply_error(out, 409, "not_ready", "id", "job %s is %s: no result %s", id, r.state,
                       strcmp(r.state, "cancelled") == 0 ? "(cancelled)" : "yet");
    else
        *out = (hd_reply){r.status, r.result, media_of(r.ctype)};
    if (out->body == r.result)
        r.result = NULL; /* handed over */
    js_row_free(&r);
}

void jobs_cancel(jobs *j, const char *id, hd_reply *out)
{
    js_row r;
    pthread_mutex_lock(&j->mu);
    int ok = lookup(j, id, 0, &r, out);
    if (ok && r.finished > 0.0) {
        if (js_delete(j->st, id) < 0)
            hd_reply_error(out, 500, "internal", NULL, "the job store failed: %s", js_error(j->st));
        else
            *out = (hd_reply){204, strdup(""), NULL};
    } else if (ok) {
        job_worker *w = worker_of(j, id);
        if (w)
            atomic_store(&w->budget.cancel, JOB_CANCELLED);
        dequeue(j, id);
        js_row c;
        memset(&c, 0, sizeof c);
        snprintf(c.id, sizeof c.id, "%s", id);
        snprintf(c.state, sizeof c.state, "cancelled");
        c.finished = now_s();
        js_finish(j->st, &c);
        js_row_free(&r);
        ok = js_get(j->st, id, 0, 0, &r) == 1;
        job_progress p;
        if (ok)
            progress_of(&r, NULL, c.finished, &p);
        *out = (hd_reply){200, ok ? state_body(&r, &p) : NULL, NULL};
    }
    pthread_mutex_unlock(&j->mu);
    if (ok)
        js_row_free(&r);
}

int jobs_wanted(const char *body, size_t len)
{
    if (!body || len < 7 || !memmem(body, len, "\"async\"", 7))
        return 0; /* the common case, without a parse */
    cJSON *root = cJSON_ParseWithLength(body, len);
    int yes = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(root, "async"));
    cJSON_Delete(root);
    return yes;
}

void jobs_counts(jobs *j, int *queued, int *run)
{
    pthread_mutex_lock(&j->mu);
    *queued = j->n_queued;
    *run = running(j);
    pthread_mutex_unlock(&j->mu);
}
