/*
 * test_proc.h - helpers of the command-line and handler tests (no tests in
 * here; the core tests have theirs in testutil.h): where the binary and the
 * repository are, reading files, running the binary.
 */
#ifndef COLIMPACT_TEST_PROC_H
#define COLIMPACT_TEST_PROC_H

#include <stddef.h>
#include <cjson/cJSON.h>

/* $COLIMPACT_BIN (default build/colimpact) and $COLIMPACT_TOP (default "."),
   as `make check` sets them. */
const char *tp_bin(void);
const char *tp_top(void);

/* out = $COLIMPACT_TOP/rel. */
void tp_path(char *out, size_t size, const char *rel);

/* The whole file, NUL-terminated, malloc'd (free()); NULL on failure.
   len may be NULL. */
char *tp_read_file(const char *path, size_t *len);

/* One run of the binary. */
typedef struct {
    int status; /* exit code; 128 + signal if killed; -1 if it could not run */
    char *out;  /* stdout, NUL-terminated, malloc'd */
    size_t out_len;
    char *err; /* stderr, NUL-terminated, malloc'd */
} tp_run_result;

/* Run tp_bin() with the NULL-terminated args (argv[1..]), stdin read from a
   temporary file holding in[0..in_len).  Returns r->status. */
int tp_run(const char *const *args, const char *in, size_t in_len, tp_run_result *r);
void tp_run_free(tp_run_result *r);

/* |a - b| <= rel * max(|a|, |b|) (so equal values, zeros included, pass). */
int tp_close(double a, double b, double rel);

/* Member of an object (case-sensitive), or NULL. */
const cJSON *tp_get(const cJSON *obj, const char *key);

#endif
