/*
 * progress_bar.c - the command line's progress bar (progress_bar.h).
 */
#include "progress_bar.h"

#include "clock.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#define BAR_CELLS 24

struct progress_bar {
    hd_progress *p;
    int fd;
    const char *what;
    long total;
    double t0; /* ms, clock_ms */
    int stop, drawn;
    pthread_mutex_t mu;
    pthread_cond_t wake;
    pthread_t thread;
};

void pb_format(const char *what, long done, long expected, double elapsed, int width, char *out,
               size_t cap)
{
    char bar[BAR_CELLS + 1], tail[96];
    double f = expected > 0 ? (double)done / (double)expected : 0.0;
    f = f > 0.99 ? 0.99 : f < 0.0 ? 0.0 : f; /* expected is at most: never full before the end */
    int cells = (int)(f * BAR_CELLS);
    memset(bar, '#', (size_t)cells);
    memset(bar + cells, '.', (size_t)(BAR_CELLS - cells));
    bar[BAR_CELLS] = 0;
    if (f > 0.0 && elapsed > 0.0)
        snprintf(tail, sizeof tail, ", %.1f s, ~%.0f s left", elapsed,
                 elapsed * (1.0 - f) / f + 0.5);
    else
        snprintf(tail, sizeof tail, ", %.1f s", elapsed);
    int n = snprintf(out, cap, "%s [%s] %2d%% %ld/%ld solves%s", what, bar, (int)(f * 100.0), done,
                     expected, tail);
    if (width > 0 && n >= width && (size_t)width < cap)
        out[width - 1] = 0; /* one column free: no wrap on terminals that wrap early */
}

static int columns(int fd)
{
    struct winsize ws;
    return ioctl(fd, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 ? ws.ws_col : 80;
}

static void draw(progress_bar *b)
{
    char line[256], out[300];
    long done = (long)atomic_load(&b->p->meter.runs);
    long expected = (long)atomic_load(&b->p->solves_expected);
    if (b->total > expected)
        expected = b->total;
    pb_format(b->what, done, expected, (clock_ms() - b->t0) / 1e3, columns(b->fd), line,
              sizeof line);
    int n = snprintf(out, sizeof out, "\r%s\033[K", line);
    if (n > 0 && write(b->fd, out, (size_t)n) == n)
        b->drawn = 1;
}

static void *run(void *arg)
{
    progress_bar *b = arg;
    pthread_mutex_lock(&b->mu);
    for (int first = 1; !b->stop; first = 0) {
        struct timespec t;
        clock_gettime(CLOCK_REALTIME, &t);
        long ms = first ? PB_FIRST_MS : PB_EVERY_MS;
        t.tv_nsec += ms * 1000000L;
        t.tv_sec += t.tv_nsec / 1000000000L;
        t.tv_nsec %= 1000000000L;
        while (!b->stop && pthread_cond_timedwait(&b->wake, &b->mu, &t) == 0)
            ;
        if (!b->stop)
            draw(b);
    }
    pthread_mutex_unlock(&b->mu);
    return NULL;
}

progress_bar *pb_start(hd_progress *p, int fd, const char *what, long total)
{
    if (!isatty(fd))
        return NULL;
    progress_bar *b = calloc(1, sizeof *b);
    if (!b)
        return NULL;
    *b = (progress_bar){.p = p, .fd = fd, .what = what, .total = total, .t0 = clock_ms()};
    pthread_mutex_init(&b->mu, NULL);
    pthread_cond_init(&b->wake, NULL);
    if (pthread_create(&b->thread, NULL, run, b) != 0) {
        pthread_cond_destroy(&b->wake);
        pthread_mutex_destroy(&b->mu);
        free(b);
        return NULL;
    }
    return b;
}

void pb_stop(progress_bar *b)
{
    if (!b)
        return;
    pthread_mutex_lock(&b->mu);
    b->stop = 1;
    pthread_cond_signal(&b->wake);
    pthread_mutex_unlock(&b->mu);
    pthread_join(b->thread, NULL);
    if (b->drawn && write(b->fd, "\r\033[K", 4) != 4) {
        /* the terminal went away: nothing to clear */
    }
    pthread_cond_destroy(&b->wake);
    pthread_mutex_destroy(&b->mu);
    free(b);
}
