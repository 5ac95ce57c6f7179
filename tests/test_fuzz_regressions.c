/*
 * test_fuzz_regressions.c - every input the fuzzers of fuzz/ found a bug
 * with (fuzz/regressions/<target>/), replayed through its handler in
 * process: under `make sanitize` a return of the bug is a sanitizer
 * report, in any build a broken answer fails here.  The targets whose
 * bytes are a request body: solve (hd_solve), batch (hd_batch), sweep
 * (hd_sweep), regions (hd_regions, no cache).
 */
#include <criterion/criterion.h>

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "batch.h"
#include "handler.h"
#include "test_proc.h"

#define PATH_LEN 4096

static void check_reply(const char *file, const hd_reply *r)
{
    int s = r->http_status;
    cr_expect(s == 200 || s == 400 || s == 413 || s == 422, "%s: status %d", file, s);
    cr_assert_not_null(r->body, "%s: no body", file);
    if (s != 200)
        cr_expect(strstr(r->body, "\"error\"") != NULL, "%s: %d without an error: %.300s", file, s,
                  r->body);
}

/* Replays every file of fuzz/regressions/<target>; returns how many. */
static int replay(const char *target)
{
    char rel[256], dir[PATH_LEN];
    snprintf(rel, sizeof rel, "fuzz/regressions/%s", target);
    tp_path(dir, sizeof dir, rel);
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (e->d_name[0] == '.')
            continue;
        char path[PATH_LEN + 256];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        size_t len = 0;
        char *text = tp_read_file(path, &len);
        cr_assert_not_null(text, "cannot read %s", path);
        hd_reply r;
        int svg = 0;
        if (strcmp(target, "solve") == 0)
            hd_solve(text, len, &r);
        else if (strcmp(target, "batch") == 0)
            hd_batch(text, len, NULL, &r, NULL, NULL);
        else if (strcmp(target, "sweep") == 0)
            hd_sweep(text, len, 1, &r);
        else
            hd_regions(text, len, 1, NULL, &r, NULL, &svg);
        check_reply(e->d_name, &r);
        free(r.body);
        free(text);
        n++;
    }
    closedir(d);
    return n;
}

Test(fuzz_regressions, replayed)
{
    int n = replay("solve") + replay("batch") + replay("sweep") + replay("regions");
    cr_expect_geq(n, 1, "no reproducer found under fuzz/regressions/");
}

/* fuzz/regressions/solve/unknown_option_list_overflow.json: the message of
   an unknown options key lists all 14 solve options (161 bytes; the list
   was built by strcat into 160, a stack overflow). */
Test(fuzz_regressions, unknown_option_lists_every_option)
{
    const char *req = "{\"params\":{\"m\":6,\"v\":1,\"e\":0.01},\"options\":{\"histroy\":10}}";
    hd_reply r;
    hd_solve(req, strlen(req), &r);
    cr_assert_eq(r.http_status, 400);
    cr_assert_not_null(r.body);
    cr_expect(strstr(r.body, "\"unknown_field\"") != NULL, "%s", r.body);
    cr_expect(strstr(r.body, "history, integrator, step, tolerance, tau_end, max_steps, "
                             "allow_unstable, damping, fe_elements, fe_geometric, fe_scene, "
                             "fe_scaled_inertia, fields, history_series") != NULL,
              "%s", r.body);
    free(r.body);
}
