/*
 * watchdog.c - deadlines of computations and of arriving requests
 * (watchdog.h).
 */
#include "watchdog.h"

#include "clock.h"

#include <errno.h>
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>

#define WD_CONN_SCAN_TICKS 10 /* connections are scanned every 10th tick (100 ms) */

struct wd_slot {
    pthread_mutex_t mu; /* in_use and fd against the watchdog */
    int in_use;
    int fd; /* the client's socket, -1 unknown */
    hd_budget b;
};

struct wd_conn {
    wd_conn *prev, *next;
    int fd;
    atomic_llong since_us; /* the read clock's start, 0 = stopped */
    int shut;              /* shut down by the watchdog (once) */
    atomic_int begun;      /* part of a request has arrived since the last answer */
    char addr[48];
};

struct watchdog {
    wd_slot *slots;
    int n_slots;
    long long read_us; /* 0: no read deadline */
    pthread_mutex_t conns_mu;
    wd_conn *conns; /* every open connection */
    atomic_long read_timeouts;
    atomic_int stop;
    pthread_t thread;
};

/* 1 when the peer has closed the connection (EOF or an error on it).  The
   request body is read in full before the computation starts, so there is
   nothing to read unless the client has gone or pipelines (then not gone). */
static int client_gone(int fd)
{
    struct pollfd p = {fd, POLLIN, 0};
    if (poll(&p, 1, 0) <= 0)
        return 0;
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL))
        return 1;
    char c;
    ssize_t n = recv(fd, &c, 1, MSG_PEEK | MSG_DONTWAIT);
    return n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR);
}

static void check_slots(watchdog *w, long long now)
{
    for (int i = 0; i < w->n_slots; i++) {
        wd_slot *s = &w->slots[i];
        pthread_mutex_lock(&s->mu);
        if (s->in_use && atomic_load(&s->b.cancel) == 0) {
            long long d = atomic_load(&s->b.deadline_us);
            if (d > 0 && now >= d)
                atomic_store(&s->b.cancel, 1);
            else if (s->fd >= 0 && client_gone(s->fd))
                atomic_store(&s->b.cancel, 2);
        }
        pthread_mutex_unlock(&s->mu);
    }
}

/* Shut down the connections whose request is late.  Under conns_mu: the
   library unregisters a connection (wd_conn_close) before it closes the
   socket, so fd is still this connection's. */
static void check_conns(watchdog *w, long long now)
{
    pthread_mutex_lock(&w->conns_mu);
    for (wd_conn *c = w->conns; c; c = c->next) {
        long long since = atomic_load(&c->since_us);
        if (since > 0 && !c->shut && now - since > w->read_us) {
            c->shut = 1;
            shutdown(c->fd, SHUT_RDWR);
            if (atomic_load(&c->begun)) { /* idle keep-alive ones end silently */
                atomic_fetch_add(&w->read_timeouts, 1);
                fprintf(stderr, "connection from %s closed: no whole request within %g s\n",
                        c->addr[0] ? c->addr : "?", (double)w->read_us / 1e6);
            }
        }
    }
    pthread_mutex_unlock(&w->conns_mu);
}

/* Every WD_TICK_MS the budgets; every WD_CONN_SCAN_TICKS ticks the
   connections.  The handler runs in its own thread, which cannot see the
   disconnect itself until it answers. */
static void *watch(void *arg)
{
    watchdog *w = arg;
    struct timespec tick = {0, WD_TICK_MS * 1000000L};
    for (unsigned t = 0; !atomic_load(&w->stop); t++) {
        long long now = clock_us();
        check_slots(w, now);
        if (w->read_us > 0 && t % WD_CONN_SCAN_TICKS == 0)
            check_conns(w, now);
        nanosleep(&tick, NULL);
    }
    return NULL;
}

watchdog *wd_start(int n_slots, double read_s)
{
    watchdog *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->slots = calloc((size_t)(n_slots > 0 ? n_slots : 1), sizeof *w->slots);
    if (!w->slots) {
        free(w);
        return NULL;
    }
    w->n_slots = n_slots;
    w->read_us = read_s > 0 ? (long long)(read_s * 1e6) : 0;
    for (int i = 0; i < n_slots; i++) {
        pthread_mutex_init(&w->slots[i].mu, NULL);
        w->slots[i].fd = -1;
        atomic_init(&w->slots[i].b.cancel, 0);
        atomic_init(&w->slots[i].b.deadline_us, 0);
    }
    pthread_mutex_init(&w->conns_mu, NULL);
    atomic_init(&w->read_timeouts, 0);
    atomic_init(&w->stop, 0);
    if (pthread_create(&w->thread, NULL, watch, w) != 0) {
        for (int i = 0; i < n_slots; i++)
            pthread_mutex_destroy(&w->slots[i].mu);
        pthread_mutex_destroy(&w->conns_mu);
        free(w->slots);
        free(w);
        return NULL;
    }
    return w;
}

void wd_stop(watchdog *w)
{
    if (!w)
        return;
    atomic_store(&w->stop, 1);
    pthread_join(w->thread, NULL);
    for (int i = 0; i < w->n_slots; i++)
        pthread_mutex_destroy(&w->slots[i].mu);
    pthread_mutex_lock(&w->conns_mu);
    while (w->conns) { /* none left when the library stopped first */
        wd_conn *c = w->conns;
        w->conns = c->next;
        free(c);
    }
    pthread_mutex_unlock(&w->conns_mu);
    pthread_mutex_destroy(&w->conns_mu);
    free(w->slots);
    free(w);
}

wd_slot *wd_slot_begin(watchdog *w, int fd, double max_s)
{
    for (int i = 0; i < w->n_slots; i++) {
        wd_slot *s = &w->slots[i];
        pthread_mutex_lock(&s->mu);
        if (!s->in_use) {
            s->in_use = 1;
            s->fd = fd;
            s->b.max_seconds = max_s;
            s->b.limit_s = max_s;
            s->b.estimated = 0.0;
            s->b.defer_above_s = 0.0;
            s->b.deferred = 0;
            s->b.start_us = clock_us();
            atomic_store(&s->b.cancel, 0);
            atomic_store(&s->b.deadline_us,
                         max_s > 0 ? s->b.start_us + (long long)(max_s * 1e6) : 0);
            pthread_mutex_unlock(&s->mu);
            return s;
        }
        pthread_mutex_unlock(&s->mu);
    }
    return NULL;
}

hd_budget *wd_slot_budget(wd_slot *s)
{
    return s ? &s->b : NULL;
}

void wd_slot_end(wd_slot *s, const char *method, const char *url, int status)
{
    if (!s)
        return;
    pthread_mutex_lock(&s->mu);
    int why = atomic_load(&s->b.cancel);
    double ms = (double)(clock_us() - s->b.start_us) / 1e3;
    double limit = s->b.limit_s;
    s->in_use = 0;
    s->fd = -1;
    pthread_mutex_unlock(&s->mu);
    if (why == 2)
        fprintf(stderr, "%s %s: client disconnected: computation cancelled after %.1f ms (%d)\n",
                method, url, ms, status);
    else if (why == 1 && status == 503)
        fprintf(stderr, "%s %s: deadline of %g s passed: computation cancelled after %.1f ms\n",
                method, url, limit, ms);
}

void wd_cancel_all(watchdog *w)
{
    for (int i = 0; i < w->n_slots; i++) {
        wd_slot *s = &w->slots[i];
        pthread_mutex_lock(&s->mu);
        if (s->in_use && atomic_load(&s->b.cancel) == 0)
            atomic_store(&s->b.cancel, 1);
        pthread_mutex_unlock(&s->mu);
    }
}

wd_conn *wd_conn_open(watchdog *w, int fd, const char *addr)
{
    wd_conn *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->fd = fd;
    atomic_init(&c->since_us, clock_us());
    atomic_init(&c->begun, 0);
    if (addr)
        snprintf(c->addr, sizeof c->addr, "%s", addr);
    pthread_mutex_lock(&w->conns_mu);
    c->next = w->conns;
    if (w->conns)
        w->conns->prev = c;
    w->conns = c;
    pthread_mutex_unlock(&w->conns_mu);
    return c;
}

void wd_conn_reading(wd_conn *c, int reading)
{
    if (!c)
        return;
    if (!reading) {
        atomic_store(&c->since_us, 0);
        atomic_store(&c->begun, 0);
    } else if (atomic_load(&c->since_us) == 0)
        atomic_store(&c->since_us, clock_us());
}

void wd_conn_begun(wd_conn *c)
{
    if (c)
        atomic_store(&c->begun, 1);
}

void wd_conn_close(watchdog *w, wd_conn *c)
{
    if (!c)
        return;
    pthread_mutex_lock(&w->conns_mu);
    if (c->prev)
        c->prev->next = c->next;
    else
        w->conns = c->next;
    if (c->next)
        c->next->prev = c->prev;
    pthread_mutex_unlock(&w->conns_mu);
    free(c);
}

long wd_read_timeouts(watchdog *w)
{
    return atomic_load(&w->read_timeouts);
}
