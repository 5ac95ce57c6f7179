/* test_svg.c - what plot.h gained for the pictures (groups, a wrapped
 * title, a box cut to its area, a document sized after its parts, legend
 * keys without a line) and the picture of a run that stopped at its start.
 * The pictures themselves are rendered and checked as a reader sees them
 * in tests/integration/test_svg.py. */
#include <criterion/criterion.h>

#include <stdlib.h>
#include <string.h>

#include "plot.h"
#include "strbuf.h"
#include "svg_history.h"

static int occurrences(const char *s, const char *what)
{
    int n = 0;
    for (const char *p = strstr(s, what); p; p = strstr(p + 1, what))
        n++;
    return n;
}

Test(svg, title_is_a_group_broken_to_its_width)
{
    strbuf b = STRBUF_INIT;
    double h = plot_title(&b, 10, 5, 120, 10, "a title of several words to break & escape");
    char *s = sb_finish(&b);
    cr_assert_not_null(s);
    cr_assert(strncmp(s, "<g class=\"title\">\n", 18) == 0, "%s", s);
    int lines = occurrences(s, "<text ");
    cr_assert(lines >= 2, "one line: %s", s);
    cr_assert_float_eq(h, lines * 14.0, 1e-9);
    cr_assert(strstr(s, "text-anchor=\"middle\"") && strstr(s, "&amp;"), "%s", s);
    cr_assert(strstr(s, "x=\"70.0\""), "not centred on [10, 130]: %s", s);
    free(s);
}

Test(svg, box_is_cut_to_the_area_and_nothing_outside)
{
    plot_area a = {100, 50, 200, 100, 1, 100, 1, 10, PLOT_LOG, PLOT_LOG, 0};
    plot_style st = {"#555", 1, "3 3"};
    strbuf b = STRBUF_INIT;
    plot_box(&b, &a, 10, 1000, 0.5, 2, st); /* m 10..beyond, v below..2 */
    char *s = sb_finish(&b);
    cr_assert_str_eq(s, "<rect x=\"200.00\" y=\"119.90\" width=\"100.00\" height=\"30.10\" "
                        "fill=\"none\" stroke=\"#555\" stroke-width=\"1\" "
                        "stroke-dasharray=\"3 3\"/>\n");
    free(s);
    strbuf o = STRBUF_INIT;
    plot_box(&o, &a, 200, 300, 2, 3, st); /* right of the area */
    cr_assert_eq(o.len, 0);
    sb_free(&o);
}

Test(svg, document_is_sized_around_its_body)
{
    strbuf b = STRBUF_INIT;
    plot_group_begin(&b, "plot");
    plot_group_end(&b);
    char *s = plot_document(&b, 300, 123.4, "t<1>");
    cr_assert_not_null(s);
    cr_assert(strstr(s, "width=\"300\" height=\"123\" viewBox=\"0 0 300 123\""), "%s", s);
    cr_assert(strstr(s, "<title>t&lt;1&gt;</title>"), "%s", s);
    cr_assert(strstr(s, "<g class=\"plot\">\n</g>\n</svg>\n"), "%s", s);
    cr_assert_eq(b.s, NULL, "the body is not emptied");
    free(s);
    strbuf e = STRBUF_INIT; /* an empty body: a document all the same */
    s = plot_document(&e, 10, 10, "");
    cr_assert(s && strstr(s, "</svg>"));
    free(s);
    strbuf f = STRBUF_INIT; /* a failed body: no document */
    sb_puts(&f, "x");
    f.fail = 1;
    cr_assert_null(plot_document(&f, 10, 10, ""));
}

Test(svg, a_key_without_line_is_its_marker_alone)
{
    plot_key k[2] = {{"peak", {"#a3231a", PLOT_NO_LINE, NULL}, PLOT_MARK_CIRCLE, NULL},
                     {"series", {"#1f4e9c", 1.6, NULL}, PLOT_MARK_NONE, NULL}};
    strbuf b = STRBUF_INIT;
    plot_legend(&b, 0, 0, 500, 11, k, 2);
    char *s = sb_finish(&b);
    cr_assert_eq(occurrences(s, "<line "), 1, "%s", s);
    cr_assert(strstr(s, "<circle") && strstr(strstr(s, "<circle"), "stroke=\"#a3231a\""), "%s", s);
    free(s);
}

Test(svg, a_run_stopped_at_its_start_is_a_title_alone)
{
    hd_solve_req req;
    ci_result r;
    memset(&req, 0, sizeof req);
    memset(&r, 0, sizeof r);
    r.model = CI_MODEL_FIRST_ORDER;
    char *s = svg_history(&req, &r);
    cr_assert_not_null(s);
    cr_assert(strncmp(s, "<svg", 4) == 0 && strstr(s, "</svg>\n"), "%s", s);
    cr_assert(strstr(s, "<g class=\"title\">") && strstr(s, "no history to draw"), "%s", s);
    cr_assert_null(strstr(s, "class=\"plot\""), "%s", s);
    free(s);
}
