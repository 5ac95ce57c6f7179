/*
 * lane.c - the long lane's workers and queue (lane.h).
 */
#define _GNU_SOURCE /* gettid */
#include "lane.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <unistd.h>

typedef struct {
    void (*fn)(void *);
    void *arg;
} job;

struct lane {
    pthread_mutex_t mu;
    pthread_cond_t more; /* a job queued, or stop */
    job *ring;           /* threads + queue places */
    int cap, head, count;
    int reserved; /* places taken (reserved, queued or running), <= cap */
    int running;
    int stop;
    int nice_incr;
    int n_threads;
    pthread_t *threads;
};

void lane_nice_self(int incr)
{
    if (incr > 0)
        setpriority(PRIO_PROCESS, (id_t)gettid(), getpriority(PRIO_PROCESS, (id_t)gettid()) + incr);
}

static void *worker(void *arg)
{
    lane *l = arg;
    lane_nice_self(l->nice_incr);
    pthread_mutex_lock(&l->mu);
    for (;;) {
        while (l->count == 0 && !l->stop)
            pthread_cond_wait(&l->more, &l->mu);
        if (l->count == 0)
            break; /* stopped and drained */
        job j = l->ring[l->head];
        l->head = (l->head + 1) % l->cap;
        l->count--;
        l->running++;
        pthread_mutex_unlock(&l->mu);
        j.fn(j.arg);
        pthread_mutex_lock(&l->mu);
        l->running--;
    }
    pthread_mutex_unlock(&l->mu);
    return NULL;
}

lane *lane_start(int threads, int queue, int nice_incr)
{
    if (threads < 1 || queue < 0)
        return NULL;
    lane *l = calloc(1, sizeof *l);
    if (!l)
        return NULL;
    l->cap = threads + queue;
    l->ring = calloc((size_t)l->cap, sizeof *l->ring);
    l->threads = calloc((size_t)threads, sizeof *l->threads);
    if (!l->ring || !l->threads) {
        free(l->ring);
        free(l->threads);
        free(l);
        return NULL;
    }
    l->nice_incr = nice_incr;
    pthread_mutex_init(&l->mu, NULL);
    pthread_cond_init(&l->more, NULL);
    for (int i = 0; i < threads; i++) {
        if (pthread_create(&l->threads[i], NULL, worker, l) != 0) {
            l->n_threads = i;
            lane_stop(l);
            return NULL;
        }
        l->n_threads = i + 1;
    }
    return l;
}

int lane_reserve(lane *l)
{
    pthread_mutex_lock(&l->mu);
    int ok = !l->stop && l->reserved < l->cap;
    if (ok)
        l->reserved++;
    pthread_mutex_unlock(&l->mu);
    return ok ? 0 : -1;
}

void lane_release(lane *l)
{
    pthread_mutex_lock(&l->mu);
    l->reserved--;
    pthread_mutex_unlock(&l->mu);
}

void lane_submit(lane *l, void (*fn)(void *), void *arg)
{
    pthread_mutex_lock(&l->mu);
    /* reserved <= cap and count + running <= reserved: there is room */
    l->ring[(l->head + l->count) % l->cap] = (job){fn, arg};
    l->count++;
    pthread_cond_signal(&l->more);
    pthread_mutex_unlock(&l->mu);
}

int lane_waiting(lane *l)
{
    pthread_mutex_lock(&l->mu);
    int n = l->count;
    pthread_mutex_unlock(&l->mu);
    return n;
}

int lane_running(lane *l)
{
    pthread_mutex_lock(&l->mu);
    /* places taken and not waiting: a job counts until its lane_release,
       which comes before its answer is handed on */
    int n = l->reserved - l->count;
    pthread_mutex_unlock(&l->mu);
    return n > 0 ? n : 0;
}

void lane_stop(lane *l)
{
    if (!l)
        return;
    pthread_mutex_lock(&l->mu);
    l->stop = 1;
    pthread_cond_broadcast(&l->more);
    pthread_mutex_unlock(&l->mu);
    for (int i = 0; i < l->n_threads; i++)
        pthread_join(l->threads[i], NULL);
    pthread_cond_destroy(&l->more);
    pthread_mutex_destroy(&l->mu);
    free(l->ring);
    free(l->threads);
    free(l);
}
