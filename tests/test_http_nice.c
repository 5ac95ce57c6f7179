/* test_http_nice.c - the rules of server/http_nice.h without a server:
 * which Accept-Encoding values accept gzip, that the gzip body inflates to
 * the answer, the entity tags and If-None-Match, the CORS origins. */
#include "http_nice.h"

#include <criterion/criterion.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

Test(http_nice, accept_encoding_with_q_values)
{
    cr_assert(hn_accepts_gzip("gzip"));
    cr_assert(hn_accepts_gzip("GZip"));
    cr_assert(hn_accepts_gzip("x-gzip"));
    cr_assert(hn_accepts_gzip("gzip, deflate, br"));
    cr_assert(hn_accepts_gzip("br;q=1.0, gzip;q=0.8, *;q=0.1"));
    cr_assert(hn_accepts_gzip("gzip ; q=0.001"));
    cr_assert(hn_accepts_gzip("*"));
    cr_assert(hn_accepts_gzip("identity, *;q=0.5"));
    cr_assert_not(hn_accepts_gzip(NULL));
    cr_assert_not(hn_accepts_gzip(""));
    cr_assert_not(hn_accepts_gzip("identity"));
    cr_assert_not(hn_accepts_gzip("deflate, br"));
    cr_assert_not(hn_accepts_gzip("gzip;q=0"));
    cr_assert_not(hn_accepts_gzip("gzip;q=0.000"));
    cr_assert_not(hn_accepts_gzip("gzip;q=0, *")); /* named: its own q wins */
    cr_assert_not(hn_accepts_gzip("*;q=0"));
    cr_assert_not(hn_accepts_gzip("gzip;q=2")); /* malformed q: not accepted */
    cr_assert_not(hn_accepts_gzip("gzip;q=0.5x"));
    cr_assert_not(hn_accepts_gzip("gzipx, xgzip"));
}

Test(http_nice, gzip_inflates_to_the_answer)
{
    size_t n = 50000;
    char *in = malloc(n);
    cr_assert_not_null(in);
    for (size_t i = 0; i < n; i++)
        in[i] = "{\"tau\":[0.125,1.5e-3],"[i % 22];
    char *z = NULL;
    size_t zn = 0;
    cr_assert_eq(hn_gzip(in, n, &z, &zn), 0);
    cr_assert(zn > 18 && zn < n / 4);
    cr_assert_eq((unsigned char)z[0], 0x1f); /* the gzip magic */
    cr_assert_eq((unsigned char)z[1], 0x8b);
    z_stream s;
    memset(&s, 0, sizeof s);
    cr_assert_eq(inflateInit2(&s, 15 + 16), Z_OK);
    char *back = malloc(n + 1);
    s.next_in = (Bytef *)z;
    s.avail_in = (uInt)zn;
    s.next_out = (Bytef *)back;
    s.avail_out = (uInt)(n + 1);
    cr_assert_eq(inflate(&s, Z_FINISH), Z_STREAM_END);
    cr_assert_eq(s.total_out, n);
    cr_assert_eq(memcmp(back, in, n), 0);
    inflateEnd(&s);
    free(back);
    free(z);
    free(in);
    /* an empty body is a valid gzip stream too */
    cr_assert_eq(hn_gzip("", 0, &z, &zn), 0);
    cr_assert(zn >= 18);
    free(z);
}

Test(http_nice, entity_tags_and_if_none_match)
{
    char t[HN_ETAG_MAX], g[HN_ETAG_MAX];
    hn_etag(0x0123456789abcdefull, 0, t);
    hn_etag(0x0123456789abcdefull, 1, g);
    cr_assert_str_eq(t, "\"0123456789abcdef\"");
    cr_assert_str_eq(g, "\"0123456789abcdef-gzip\"");
    cr_assert(hn_none_match(t, t));
    cr_assert(hn_none_match("W/\"0123456789abcdef\"", t)); /* weak comparison */
    cr_assert(hn_none_match("\"x\", W/\"0123456789abcdef\" ,\"y\"", t));
    cr_assert(hn_none_match("*", t));
    cr_assert(hn_none_match("  * ", t));
    cr_assert_not(hn_none_match(g, t)); /* the gzip form is another representation */
    cr_assert_not(hn_none_match(t, g));
    cr_assert_not(hn_none_match("\"0123456789abcde\"", t));
    cr_assert_not(hn_none_match("0123456789abcdef", t)); /* unquoted: malformed */
    cr_assert_not(hn_none_match("\"x\" \"0123456789abcdef\"", t));
    cr_assert_not(hn_none_match("*, \"x\"", t));
    cr_assert_not(hn_none_match("", t));
    cr_assert_not(hn_none_match(NULL, t));
}

Test(http_nice, cors_origins)
{
    const char *list = "http://a.test, https://b.test:8443";
    cr_assert_eq(hn_origin_match(list, "http://a.test"), 1);
    cr_assert_eq(hn_origin_match(list, "HTTP://A.test"), 1);
    cr_assert_eq(hn_origin_match(list, "https://b.test:8443"), 1);
    cr_assert_eq(hn_origin_match(list, "https://b.test"), 0);
    cr_assert_eq(hn_origin_match(list, "http://a.test.evil"), 0);
    cr_assert_eq(hn_origin_match(list, "null"), 0);
    cr_assert_eq(hn_origin_match(list, NULL), 0);
    cr_assert_eq(hn_origin_match(list, ""), 0);
    cr_assert_eq(hn_origin_match("*", "http://any.test"), 2);
    cr_assert_eq(hn_origin_match("http://a.test,*", "http://a.test"), 1);
    cr_assert_eq(hn_origin_match("*", NULL), 0); /* no Origin: not a CORS request */
    cr_assert(hn_origin_list_ok("*"));
    cr_assert(hn_origin_list_ok(list));
    cr_assert(hn_origin_list_ok("http://127.0.0.1:3000,http://[::1]:3000"));
    cr_assert_not(hn_origin_list_ok(""));
    cr_assert_not(hn_origin_list_ok("a.test"));
    cr_assert_not(hn_origin_list_ok("http://a.test/"));
    cr_assert_not(hn_origin_list_ok("http://a.test/app"));
    cr_assert_not(hn_origin_list_ok("null"));
    cr_assert_not(hn_origin_list_ok("http://a.test,,http://b.test"));
    cr_assert_not(hn_origin_list_ok("http://"));
    cr_assert_not(hn_origin_list_ok("://a.test"));
    cr_assert_not(hn_origin_list_ok("http://a b"));
}
