/* test_lane.c - the long lane (server/lane.h) and the watchdog
 * (server/watchdog.h) without a server: the lane's places, its order and its
 * drain on stop; the watchdog's deadline, its client-gone check and its
 * read deadline on real sockets. */
#include "batch.h"
#include "handler.h"
#include "lane.h"
#include "watchdog.h"

#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <pthread.h>
#include <stdatomic.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

static void sleep_ms(int ms)
{
    struct timespec t = {ms / 1000, (long)(ms % 1000) * 1000000L};
    nanosleep(&t, NULL);
}

static double mono_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

typedef struct {
    lane *l;
    atomic_int *gate; /* the job waits while *gate == 0 */
    atomic_int *done;
    int order;
    int *log;
    atomic_int *log_n;
} job_arg;

static void job(void *p)
{
    job_arg *a = p;
    while (a->gate && atomic_load(a->gate) == 0)
        sleep_ms(1);
    if (a->log)
        a->log[atomic_fetch_add(a->log_n, 1)] = a->order;
    lane_release(a->l);
    atomic_fetch_add(a->done, 1);
}

Test(lane, places_are_threads_plus_queue_and_come_back)
{
    lane *l = lane_start(2, 3, 0);
    cr_assert_not_null(l);
    atomic_int gate = 0, done = 0;
    job_arg a[5];
    for (int i = 0; i < 5; i++) {
        a[i] = (job_arg){l, &gate, &done, i, NULL, NULL};
        cr_assert_eq(lane_reserve(l), 0, "place %d of 5", i);
        lane_submit(l, job, &a[i]);
    }
    cr_assert_eq(lane_reserve(l), -1, "a sixth place in a lane of 2 + 3");
    for (int i = 0; i < 200 && lane_running(l) < 2; i++)
        sleep_ms(1);
    cr_assert_eq(lane_running(l), 2);
    cr_assert_eq(lane_waiting(l), 3);
    atomic_store(&gate, 1);
    for (int i = 0; i < 2000 && atomic_load(&done) < 5; i++)
        sleep_ms(1);
    cr_assert_eq(atomic_load(&done), 5);
    for (int i = 0; i < 5; i++)
        cr_assert_eq(lane_reserve(l), 0, "place %d again", i);
    cr_assert_eq(lane_reserve(l), -1);
    for (int i = 0; i < 5; i++)
        lane_release(l);
    lane_stop(l);
}

Test(lane, one_worker_runs_in_order_and_stop_drains)
{
    lane *l = lane_start(1, 8, LANE_NICE);
    cr_assert_not_null(l);
    atomic_int done = 0, log_n = 0;
    int log[8];
    job_arg a[8];
    for (int i = 0; i < 8; i++) {
        a[i] = (job_arg){l, NULL, &done, i, log, &log_n};
        cr_assert_eq(lane_reserve(l), 0);
        lane_submit(l, job, &a[i]);
    }
    lane_stop(l); /* runs all eight before it returns */
    cr_assert_eq(atomic_load(&done), 8);
    for (int i = 0; i < 8; i++)
        cr_assert_eq(log[i], i, "job %d ran as %d", i, log[i]);
}

Test(lane, bad_sizes_are_refused)
{
    cr_assert_null(lane_start(0, 4, 0));
    cr_assert_null(lane_start(1, -1, 0));
}

Test(watchdog, deadline_sets_cancel_within_ticks)
{
    watchdog *w = wd_start(2, 0);
    cr_assert_not_null(w);
    wd_slot *s = wd_slot_begin(w, -1, 0.05);
    cr_assert_not_null(s);
    hd_budget *b = wd_slot_budget(s);
    double t0 = mono_ms();
    while (atomic_load(&b->cancel) == 0 && mono_ms() - t0 < 2000)
        sleep_ms(1);
    double ms = mono_ms() - t0;
    cr_assert_eq(atomic_load(&b->cancel), 1, "the deadline is reason 1");
    cr_assert(ms >= 45 && ms < 50 + 20 * WD_TICK_MS, "cancelled after %.1f ms", ms);
    wd_slot_end(s, "TEST", "/deadline", 503);
    wd_stop(w);
}

Test(watchdog, slots_run_out_and_come_back)
{
    watchdog *w = wd_start(2, 0);
    wd_slot *a = wd_slot_begin(w, -1, 0), *b = wd_slot_begin(w, -1, 0);
    cr_assert(a && b && a != b);
    cr_assert_null(wd_slot_begin(w, -1, 0));
    wd_slot_end(a, "TEST", "/", 200);
    wd_slot *c = wd_slot_begin(w, -1, 0);
    cr_assert_eq(c, a);
    cr_assert_eq(atomic_load(&wd_slot_budget(c)->cancel), 0, "a reused slot starts clean");
    wd_slot_end(b, "TEST", "/", 200);
    wd_slot_end(c, "TEST", "/", 200);
    wd_stop(w);
}

Test(watchdog, client_gone_sets_cancel_2)
{
    int sv[2];
    cr_assert_eq(socketpair(AF_UNIX, SOCK_STREAM, 0, sv), 0);
    watchdog *w = wd_start(1, 0);
    wd_slot *s = wd_slot_begin(w, sv[0], 0);
    hd_budget *b = wd_slot_budget(s);
    sleep_ms(5 * WD_TICK_MS);
    cr_assert_eq(atomic_load(&b->cancel), 0, "the client is still there");
    close(sv[1]);
    double t0 = mono_ms();
    while (atomic_load(&b->cancel) == 0 && mono_ms() - t0 < 2000)
        sleep_ms(1);
    cr_assert_eq(atomic_load(&b->cancel), 2, "the client left: reason 2");
    wd_slot_end(s, "TEST", "/gone", 503);
    wd_stop(w);
    close(sv[0]);
}

/* 1 when the peer of fd has shut it down (a read gives end of stream). */
static int shut_down(int fd)
{
    struct timeval tv = {0, 1000};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    char c;
    return recv(fd, &c, 1, 0) == 0;
}

Test(watchdog, read_deadline_shuts_late_connections_only)
{
    int late[2], busy[2];
    cr_assert_eq(socketpair(AF_UNIX, SOCK_STREAM, 0, late), 0);
    cr_assert_eq(socketpair(AF_UNIX, SOCK_STREAM, 0, busy), 0);
    watchdog *w = wd_start(1, 0.5);
    wd_conn *cl = wd_conn_open(w, late[0], "late"), *cb = wd_conn_open(w, busy[0], "busy");
    cr_assert(cl && cb);
    wd_conn_begun(cl);
    wd_conn_reading(cb, 0); /* its request is in: the clock stops */
    sleep_ms(1000);
    cr_assert(shut_down(late[1]), "the late connection was not shut down");
    cr_assert_not(shut_down(busy[1]), "the computing connection was shut down");
    cr_assert_eq(wd_read_timeouts(w), 1);
    wd_conn_reading(cb, 1); /* answered: the next request's clock starts now */
    sleep_ms(100);
    cr_assert_not(shut_down(busy[1]), "shut down before its new deadline");
    sleep_ms(900);
    cr_assert(shut_down(busy[1]), "the idle connection outlived its deadline");
    cr_assert_eq(wd_read_timeouts(w), 1, "an idle keep-alive end is not counted");
    wd_conn_close(w, cl);
    wd_conn_close(w, cb);
    wd_stop(w);
    close(late[0]);
    close(late[1]);
    close(busy[0]);
    close(busy[1]);
}

/* ---- which requests the short lane hands on (hd_budget_admit) ---------- */

static void budget_init(hd_budget *b, double defer_s)
{
    memset(b, 0, sizeof *b);
    b->max_seconds = 30;
    b->defer_above_s = defer_s;
    atomic_init(&b->cancel, 0);
    atomic_init(&b->deadline_us, 0);
}

static const char cheap[] = "{\"params\":{\"m\":6,\"v\":1,\"e\":0.01},\"options\":{\"history\":0}}";
static const char fe[] = "{\"model\":\"fe\",\"params\":{\"m\":6,\"v\":1,\"e\":0.01,\"eps_E\":0.001,"
                         "\"N\":4},\"options\":{\"fe_elements\":16,\"history\":0}}";

Test(defer, cheap_solve_runs_where_it_is)
{
    hd_budget b;
    budget_init(&b, 0.020);
    hd_budget_bind(&b);
    hd_reply rep = {0, NULL, NULL};
    hd_solve_as(cheap, strlen(cheap), NULL, HD_ACCEPT_JSON, &rep, NULL);
    hd_budget_bind(NULL);
    cr_assert_eq(rep.http_status, 200, "%s", rep.body);
    cr_assert_eq(b.deferred, 0);
    free(rep.body);
}

Test(defer, long_solve_is_deferred_before_any_work)
{
    hd_budget b;
    budget_init(&b, 0.020);
    hd_budget_bind(&b);
    hd_reply rep = {0, NULL, NULL};
    double t0 = mono_ms();
    hd_solve_as(fe, strlen(fe), NULL, HD_ACCEPT_JSON, &rep, NULL);
    double ms = mono_ms() - t0;
    cr_assert_eq(hd_budget_deferred(), 1);
    hd_budget_bind(NULL);
    cr_assert_eq(b.deferred, 1);
    cr_assert_eq(b.estimated, 0.0, "nothing admitted");
    cr_assert(ms < 5.0, "deferring took %.2f ms: was the work done?", ms);
    free(rep.body);
    /* Again with no defer limit (the long lane): answered. */
    budget_init(&b, 0.0);
    hd_budget_bind(&b);
    hd_solve_as(fe, strlen(fe), NULL, HD_ACCEPT_JSON, &rep, NULL);
    hd_budget_bind(NULL);
    cr_assert_eq(rep.http_status, 200, "%s", rep.body);
    cr_assert_eq(b.deferred, 0);
    free(rep.body);
}

Test(defer, refusal_comes_before_deferral)
{
    static const char huge[] =
        "{\"model\":\"fe\",\"params\":{\"m\":6,\"v\":1,\"e\":0.01,\"eps_E\":0.001,\"N\":1000},"
        "\"options\":{\"fe_elements\":256,\"history\":0}}";
    hd_budget b;
    budget_init(&b, 0.020);
    hd_budget_bind(&b);
    hd_reply rep = {0, NULL, NULL};
    hd_solve_as(huge, strlen(huge), NULL, HD_ACCEPT_JSON, &rep, NULL);
    hd_budget_bind(NULL);
    cr_assert_eq(rep.http_status, 422, "%s", rep.body);
    cr_assert(strstr(rep.body, "limit_exceeded"));
    cr_assert_eq(b.deferred, 0, "a refused request is answered where it is");
    free(rep.body);
}

Test(defer, batch_stops_at_the_item_that_defers)
{
    /* Cheap items whose estimates add up past the limit: the batch stops
       there (deferred as a whole), it does not answer the rest. */
    char batch[4096] = "{\"requests\":[";
    for (int i = 0; i < 40; i++) {
        char item[160];
        snprintf(item, sizeof item,
                 "%s{\"params\":{\"m\":%g,\"v\":1,\"e\":0.01},\"options\":{\"history\":0}}",
                 i ? "," : "", 5.0 + 0.01 * i);
        strcat(batch, item);
    }
    strcat(batch, "]}");
    hd_budget probe;
    budget_init(&probe, 0.0);
    hd_budget_bind(&probe);
    hd_reply rep = {0, NULL, NULL};
    hd_batch(batch, strlen(batch), NULL, &rep, NULL, NULL);
    hd_budget_bind(NULL);
    cr_assert_eq(rep.http_status, 200);
    free(rep.body);
    double per_item = probe.estimated / 40;
    cr_assert(per_item > 0.0);
    hd_budget b;
    budget_init(&b, per_item * 10.5); /* the 11th item tips it */
    hd_budget_bind(&b);
    hd_batch(batch, strlen(batch), NULL, &rep, NULL, NULL);
    hd_budget_bind(NULL);
    cr_assert_eq(b.deferred, 1);
    /* Items differ a little (m): about ten admitted, never past the limit. */
    cr_assert(b.estimated <= b.defer_above_s && b.estimated > per_item * 9,
              "admitted %g s at %g s per item, limit %g s", b.estimated, per_item, b.defer_above_s);
    free(rep.body);
}
