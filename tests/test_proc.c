/*
 * test_proc.c - helpers of the CLI and handler tests (see test_proc.h).
 * Named test_*.c so that the Makefile links it into build/test_all.
 */
#include "test_proc.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

const char *tp_bin(void)
{
    const char *b = getenv("COLIMPACT_BIN");
    return b && *b ? b : "build/colimpact";
}

const char *tp_top(void)
{
    const char *t = getenv("COLIMPACT_TOP");
    return t && *t ? t : ".";
}

void tp_path(char *out, size_t size, const char *rel)
{
    snprintf(out, size, "%s/%s", tp_top(), rel);
}

/* Everything from fd's current position, NUL-terminated. */
static char *read_fd(int fd, size_t *len)
{
    size_t cap = 4096, n = 0;
    char *b = malloc(cap);
    if (!b)
        return NULL;
    for (;;) {
        if (n + 1 >= cap) {
            char *nb = realloc(b, cap *= 2);
            if (!nb) {
                free(b);
                return NULL;
            }
            b = nb;
        }
        ssize_t got = read(fd, b + n, cap - n - 1);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0) {
            free(b);
            return NULL;
        }
        if (got == 0)
            break;
        n += (size_t)got;
    }
    b[n] = '\0';
    if (len)
        *len = n;
    return b;
}

char *tp_read_file(const char *path, size_t *len)
{
    int fd = open(path, O_RDONLY);
    char *b;
    if (fd < 0)
        return NULL;
    b = read_fd(fd, len);
    close(fd);
    return b;
}

static int temp_file(void)
{
    char name[] = "/tmp/colimpact-test-XXXXXX";
    int fd = mkstemp(name);
    if (fd >= 0)
        unlink(name);
    return fd;
}

static int write_all(int fd, const char *s, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, s, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        s += w;
        n -= (size_t)w;
    }
    return 0;
}

int tp_run(const char *const *args, const char *in, size_t in_len, tp_run_result *r)
{
    const char *argv[16];
    int fin = temp_file(), fout = temp_file(), ferr = temp_file();
    int n = 0, ws = 0;
    pid_t pid;

    memset(r, 0, sizeof *r);
    r->status = -1;
    argv[n++] = tp_bin();
    while (args && *args && n < 15)
        argv[n++] = *args++;
    argv[n] = NULL;

    if (fin < 0 || fout < 0 || ferr < 0 || write_all(fin, in ? in : "", in ? in_len : 0) ||
        lseek(fin, 0, SEEK_SET) != 0)
        goto done;
    fflush(NULL);
    pid = fork();
    if (pid < 0)
        goto done;
    if (pid == 0) {
        if (dup2(fin, 0) < 0 || dup2(fout, 1) < 0 || dup2(ferr, 2) < 0)
            _exit(126);
        execv(argv[0], (char *const *)argv);
        _exit(127);
    }
    while (waitpid(pid, &ws, 0) < 0) {
        if (errno != EINTR)
            goto done;
    }
    if (WIFEXITED(ws))
        r->status = WEXITSTATUS(ws);
    else if (WIFSIGNALED(ws))
        r->status = 128 + WTERMSIG(ws);
    lseek(fout, 0, SEEK_SET);
    lseek(ferr, 0, SEEK_SET);
    r->out = read_fd(fout, &r->out_len);
    r->err = read_fd(ferr, NULL);
done:
    if (fin >= 0)
        close(fin);
    if (fout >= 0)
        close(fout);
    if (ferr >= 0)
        close(ferr);
    if (!r->out)
        r->out = calloc(1, 1);
    if (!r->err)
        r->err = calloc(1, 1);
    return r->status;
}

void tp_run_free(tp_run_result *r)
{
    free(r->out);
    free(r->err);
    r->out = r->err = NULL;
}

int tp_close(double a, double b, double rel)
{
    double scale = fmax(fabs(a), fabs(b));
    return fabs(a - b) <= rel * scale;
}

const cJSON *tp_get(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key);
}
