/*
 * main.c - the colimpact command line.
 *
 *   colimpact solve   [FILE|-]   solve request (stdin without FILE or with -)
 *   colimpact batch   [FILE|-]   JSON lines of solve requests (batch.h)
 *   colimpact sweep   [FILE|-]   sweep request (sweep_handler.h)
 *   colimpact regions [FILE|-]   region map request (regions_handler.h)
 *   colimpact boundary [FILE|-]  boundary points on a line (boundary_handler.h)
 *   colimpact design   [FILE|-]  allowable speed or mass in SI (design_handler.h)
 *   colimpact serve   [flags]    the HTTP server (http.h; its options serve_config.h)
 *   colimpact help [COMMAND]     the usage, or one command's
 *   colimpact --version
 *
 * The response goes to stdout with a trailing newline; exit 0 on success,
 * 2 for a bad request (the same error object as HTTP 400/413), 1 when the
 * computation failed.
 */
#include "analysis.h"
#include "batch.h"
#include "handler.h"
#include "http.h"
#include "progress_bar.h"
#include "serve_config.h"

#include <gsl/gsl_errno.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char usage_text[] =
    "usage: colimpact COMMAND [FILE|-]   answer one request (JSON from FILE, or stdin)\n"
    "       colimpact serve [OPTION VALUE]...   the HTTP service\n"
    "       colimpact help [COMMAND]   this text, or what COMMAND reads and writes\n"
    "       colimpact --version | --warning-codes\n"
    "Commands:\n"
    "  solve     solve request -> solve response (JSON, CSV or SVG)\n"
    "  batch     JSON lines of solve requests -> one answer line each\n"
    "  sweep     sweep request -> C_R and peak loads along m, v, mass or v0\n"
    "  regions   regions request -> interaction curves and regions (JSON or SVG)\n"
    "  boundary  boundary request -> the boundary points on one line of the plane\n"
    "  design    design request -> allowable impact speed or mass (SI)\n"
    "  serve     the HTTP service: colimpact serve --help lists its options\n"
    "Exit status: 0 ok, 2 bad request or usage, 1 computation failed.\n"
    "The README and man colimpact say more; api/openapi.yaml is the contract.\n";

/* What each request command reads and writes (colimpact help CMD, CMD --help). */
typedef struct {
    const char *name, *text;
} command_help;

static const command_help commands[] = {
    {"solve", "the answer of POST /v1/solve: C_R, region, peak loads, contacts, warnings and\n"
              "the histories; \"format\": \"csv\" or \"svg\" for a table or a picture.\n"
              "Example: api/examples/solve_first_order.json"},
    {"batch", "one solve request per line (at most 100000 lines), one answer line each, in\n"
              "order; a bad line is answered by its error object and the rest go on."},
    {"sweep", "the answer of POST /v1/sweep: C_R, region and primary peak at each value of\n"
              "m or v (fixed), or mass or v0 (physical); \"format\": \"csv\" or \"svg\".\n"
              "Example: api/examples/sweep_m.json"},
    {"regions", "the answer of POST /v1/regions: the interaction curves C_R = 0.98 and 0 and\n"
                "the Euler line in the m-v plane; \"format\": \"svg\" for the map.\n"
                "Example: api/examples/regions_fig10.json"},
    {"boundary", "the answer of POST /v1/boundary: every point where C_R crosses 0.98 or 0\n"
                 "along one line (v or m fixed).  Example: api/examples/boundary_v01.json"},
    {"design", "the answer of POST /v1/design: the impact speeds or masses (SI) that keep a\n"
               "column linear or out of collapse.  Example: api/examples/design_tube.json"},
};

#define N_COMMANDS (int)(sizeof commands / sizeof commands[0])

/* The help of command name to out: 0, or 2 (to err) when there is none. */
static int command_usage(const char *name, FILE *out)
{
    if (strcmp(name, "serve") == 0) {
        sc_help(out);
        return 0;
    }
    for (int i = 0; i < N_COMMANDS; i++)
        if (strcmp(commands[i].name, name) == 0) {
            fprintf(out,
                    "usage: colimpact %s [FILE|-]\nReads one JSON request from FILE (stdin "
                    "without FILE, or with -) and writes\n%s\nExit status: 0 ok, 2 bad "
                    "request (the error object of HTTP 400/413), 1 computation failed.\n",
                    name, commands[i].text);
            return 0;
        }
    fprintf(stderr, "colimpact: no command '%s' (colimpact help lists them)\n", name);
    return 2;
}

/* A request command's arguments: at most one, a file or "-"; --help or -h
   asks for its help.  Returns -1 to go on (*path set), else the exit code. */
static int request_args(int argc, char **argv, const char **path)
{
    *path = "-";
    if (argc > 3) {
        fprintf(stderr, "colimpact %s: one FILE at most (colimpact help %s)\n", argv[1], argv[1]);
        return 2;
    }
    if (argc < 3)
        return -1;
    if (strcmp(argv[2], "--help") == 0 || strcmp(argv[2], "-h") == 0)
        return command_usage(argv[1], stdout) == 0 && fflush(stdout) == 0 ? 0 : 1;
    if (argv[2][0] == '-' && argv[2][1] != '\0') {
        fprintf(stderr, "colimpact %s: unknown option %s (colimpact help %s)\n", argv[1], argv[2],
                argv[1]);
        return 2;
    }
    *path = argv[2];
    return -1;
}

/* Print the reply body and return the exit code for its status. */
static int emit(const hd_reply *r)
{
    static const char oom[] =
        "{\"error\":{\"code\":\"out_of_memory\",\"message\":\"out of memory\",\"field\":null}}";
    const char *body = r->body ? r->body : oom;
    if (fputs(body, stdout) == EOF || fputc('\n', stdout) == EOF || fflush(stdout) != 0) {
        fprintf(stderr, "colimpact: cannot write the response: %s\n", strerror(errno));
        return 1;
    }
    return hd_exit_code(r->body ? r->http_status : 500);
}

/* Read at most HD_MAX_BODY + 1 bytes of path ("-" = stdin): enough for the
   handler to refuse a larger body with its 413 reply.  Returns 0, or -1
   with *err filled. */
static int read_request(const char *path, char **buf, size_t *len, hd_reply *err)
{
    int is_stdin = strcmp(path, "-") == 0;
    FILE *f = is_stdin ? stdin : fopen(path, "rb");
    size_t cap = HD_MAX_BODY + 1, n = 0;
    char *b;

    if (!f) {
        hd_reply_error(err, 400, "io_error", "file", "cannot open %s: %s", path, strerror(errno));
        return -1;
    }
    b = malloc(cap);
    if (!b) {
        if (!is_stdin)
            fclose(f);
        hd_reply_error(err, 500, "out_of_memory", NULL, "cannot allocate the input buffer");
        return -1;
    }
    while (n < cap) {
        size_t got = fread(b + n, 1, cap - n, f);
        if (got == 0)
            break;
        n += got;
    }
    if (ferror(f)) {
        int e = errno;
        free(b);
        if (!is_stdin)
            fclose(f);
        hd_reply_error(err, 400, "io_error", "file", "cannot read %s: %s",
                       is_stdin ? "stdin" : path, strerror(e));
        return -1;
    }
    if (!is_stdin)
        fclose(f);
    *buf = b;
    *len = n;
    return 0;
}

enum { CMD_SOLVE, CMD_SWEEP, CMD_REGIONS, CMD_BOUNDARY, CMD_DESIGN };

/* Read the request (file or stdin), run its handler, print the answer. */
static int cmd_request(int argc, char **argv, int which)
{
    hd_reply reply = {0, NULL, NULL};
    char *buf = NULL;
    size_t len = 0;
    int rc;

    const char *path;
    if ((rc = request_args(argc, argv, &path)) >= 0)
        return rc;
    if (read_request(path, &buf, &len, &reply) == 0) {
        int svg = 0;
        hd_progress prog;
        hd_progress_reset(&prog);
        hd_progress_bind(&prog);
        progress_bar *bar = which == CMD_SOLVE ? NULL : pb_start(&prog, STDERR_FILENO, argv[1], 0);
        if (which == CMD_SWEEP)
            hd_sweep(buf, len, hd_threads(), &reply);
        else if (which == CMD_REGIONS)
            hd_regions(buf, len, hd_threads(), NULL, &reply, NULL, &svg);
        else if (which == CMD_BOUNDARY)
            hd_boundary(buf, len, hd_threads(), NULL, &reply, NULL);
        else if (which == CMD_DESIGN)
            hd_design(buf, len, hd_threads(), NULL, &reply, NULL);
        else
            hd_solve(buf, len, &reply);
        pb_stop(bar);
        hd_progress_bind(NULL);
        free(buf);
    }
    rc = emit(&reply);
    free(reply.body);
    return rc;
}

/* The lines of a regular file (each a solve at least), read ahead for the
   progress bar; f is rewound.  0 for anything else (a pipe or a FIFO
   cannot be read twice). */
static long lines_of(FILE *f)
{
    char buf[65536];
    long n = 0;
    size_t got;
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode))
        return 0;
    while ((got = fread(buf, 1, sizeof buf, f)) > 0)
        for (size_t i = 0; i < got; i++)
            n += buf[i] == '\n';
    if (fseek(f, 0, SEEK_SET) != 0) {
        clearerr(f);
        return 0;
    }
    clearerr(f);
    return n;
}

/* JSON lines from the file (or stdin), answered line by line. */
static int cmd_batch(int argc, char **argv)
{
    const char *path;
    int rc = request_args(argc, argv, &path);
    if (rc >= 0)
        return rc;
    int is_stdin = strcmp(path, "-") == 0;
    FILE *f = is_stdin ? stdin : fopen(path, "rb");
    if (!f) {
        hd_reply err;
        hd_reply_error(&err, 400, "io_error", "file", "cannot open %s: %s", path, strerror(errno));
        rc = emit(&err);
        free(err.body);
        return rc;
    }
    hd_progress prog;
    hd_progress_reset(&prog);
    hd_progress_bind(&prog);
    progress_bar *bar = isatty(STDERR_FILENO)
                            ? pb_start(&prog, STDERR_FILENO, "batch", is_stdin ? 0 : lines_of(f))
                            : NULL;
    rc = hd_batch_stream(f, stdout, HD_BATCH_MAX_LINES);
    pb_stop(bar);
    hd_progress_bind(NULL);
    if (!is_stdin)
        fclose(f);
    return rc;
}

static int cmd_serve(int argc, char **argv)
{
    http_config cfg;
    int rc = sc_parse(&cfg, argc - 2, argv + 2, stdout, stderr);
    if (rc == 1)
        return fflush(stdout) == 0 ? 0 : 1;
    if (rc != 0)
        return 2;
    return http_serve(&cfg);
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off(); /* GSL reports errors to the core instead of aborting */
    if (argc < 2) {
        fputs(usage_text, stderr);
        return 2;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("colimpact %s (models %s, %s, %s)\n", CI_VERSION, CI_MODEL_VERSION_LINEAR,
               CI_MODEL_VERSION_FO, CI_MODEL_VERSION_FE);
        return fflush(stdout) == 0 ? 0 : 1;
    }
    if (strcmp(argv[1], "--warning-codes") == 0) {
        for (int c = 0; c < CI_WARN_COUNT; c++)
            printf("%s\n", ci_warning_name((ci_warning_code)c));
        return fflush(stdout) == 0 ? 0 : 1;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        (strcmp(argv[1], "help") == 0 && argc == 2)) {
        fputs(usage_text, stdout);
        return fflush(stdout) == 0 ? 0 : 1;
    }
    if (strcmp(argv[1], "help") == 0)
        return argc == 3 ? command_usage(argv[2], stdout) : 2;
    if (strcmp(argv[1], "solve") == 0)
        return cmd_request(argc, argv, CMD_SOLVE);
    if (strcmp(argv[1], "batch") == 0)
        return cmd_batch(argc, argv);
    if (strcmp(argv[1], "sweep") == 0)
        return cmd_request(argc, argv, CMD_SWEEP);
    if (strcmp(argv[1], "regions") == 0)
        return cmd_request(argc, argv, CMD_REGIONS);
    if (strcmp(argv[1], "boundary") == 0)
        return cmd_request(argc, argv, CMD_BOUNDARY);
    if (strcmp(argv[1], "design") == 0)
        return cmd_request(argc, argv, CMD_DESIGN);
    if (strcmp(argv[1], "serve") == 0)
        return cmd_serve(argc, argv);
    fprintf(stderr, "colimpact: unknown command '%s'\n", argv[1]);
    fputs(usage_text, stderr);
    return 2;
}
