/*
 * plot.h - the one small plotting module every picture of the project is
 * drawn with (the region map, the speed-accuracy chart, solve histories,
 * sweeps and the paper's figures): an SVG document, plot areas with linear
 * or log axes and round ticks, series, markers, bands, a legend laid out
 * in rows, captions, and text escaping.
 *
 * Coordinates are SVG pixels (y down); data values are whatever the caller
 * plots.  Everything appends to a strbuf (a failed allocation is sticky
 * there: check once at sb_finish).  No global state.
 */
#ifndef COLIMPACT_PLOT_H
#define COLIMPACT_PLOT_H

#include "strbuf.h"

typedef enum { PLOT_LINEAR = 0, PLOT_LOG = 1 } plot_scale;

/* A plot area: its box in px and the data range it shows. */
typedef struct {
    double x, y, w, h;             /* left, top, width, height (px) */
    double x_lo, x_hi, y_lo, y_hi; /* data range (> 0 on a log scale) */
    plot_scale xs, ys;
    int id; /* distinct per area of a document: names its clip path */
} plot_area;

/* How a line or marker is drawn.  colour: an SVG colour; width: px;
   dash: an SVG dash array ("6 4") or NULL for solid. */
typedef struct {
    const char *colour;
    double width;
    const char *dash;
} plot_style;

typedef enum {
    PLOT_MARK_NONE = 0,
    PLOT_MARK_CIRCLE,
    PLOT_MARK_SQUARE,
    PLOT_MARK_TRIANGLE,
    PLOT_MARK_DIAMOND,
    PLOT_MARK_CROSS,
    PLOT_MARK_DOT /* filled circle */
} plot_marker;

/* One legend entry: a line sample in style (none when style.colour is
   NULL), a marker (PLOT_MARK_NONE: none) or a filled swatch (fill not
   NULL), then the label. */
typedef struct {
    const char *label;
    plot_style style;
    plot_marker marker;
    const char *fill;
} plot_key;

/* Ten colours that stay apart for most readers (matplotlib's tab10). */
const char *plot_colour(int k);

/* The pixel of data value x (y) in area a. */
double plot_px(const plot_area *a, double x);
double plot_py(const plot_area *a, double y);

/* A round step (1, 2 or 5 times a power of ten) for about n ticks over span. */
double plot_tick_step(double span, int n);

/* The range [*lo, *hi] widened by frac of its span on each side, or to a
   unit span when empty; on a log scale widened to whole decades. */
void plot_pad_range(double *lo, double *hi, double frac, plot_scale s);

/* The document head (size W x H px, white background, title escaped) and
   its end. */
void plot_begin(strbuf *b, double W, double H, const char *title);
void plot_end(strbuf *b);

/* Text at (x, y): size px, anchor "start", "middle" or "end", colour (NULL:
   black); the text is escaped here. */
void plot_text(strbuf *b, double x, double y, double size, const char *anchor, const char *colour,
               const char *text);
/* The same, rotated -90 degrees about (x, y) (a y-axis title). */
void plot_text_up(strbuf *b, double x, double y, double size, const char *text);
/* Append s with &, < and > escaped. */
void plot_escape(strbuf *b, const char *s);
/* The width in px that text of this size takes (DejaVu Sans, the font
   Debian's renderers draw sans-serif text in). */
double plot_text_width(const char *text, double size);

/* The area's frame; its clip path is defined by the first plot_clip_begin. */
void plot_frame(strbuf *b, const plot_area *a);
/* Ticks, tick labels and the title under the area (x) or left of it (y):
   round linear ticks, or decades labelled 10^k with minor ticks between
   (and 2 and 5 labelled when the range spans under two decades). */
void plot_x_axis(strbuf *b, const plot_area *a, const char *title);
void plot_y_axis(strbuf *b, const plot_area *a, const char *title);
/* A faint line at y = 0 (x = 0) when the range crosses it. */
void plot_zero_lines(strbuf *b, const plot_area *a);

/* Drawing clipped to the area, between these two. */
void plot_clip_begin(strbuf *b, const plot_area *a);
void plot_clip_end(strbuf *b);

/* A polyline through the n points; a non-finite point (or one <= 0 on a
   log axis) breaks the line. */
void plot_line(strbuf *b, const plot_area *a, const double *x, const double *y, int n,
               plot_style s);
/* A marker at each finite point. */
void plot_markers(strbuf *b, const plot_area *a, const double *x, const double *y, int n,
                  plot_marker m, const char *colour);
/* One marker at pixel (px, py). */
void plot_marker_at(strbuf *b, double px, double py, plot_marker m, const char *colour);
/* A vertical band x0..x1 across the area, filled. */
void plot_band_x(strbuf *b, const plot_area *a, double x0, double x1, const char *fill);
/* A horizontal band y0..y1 across the area, filled. */
void plot_band_y(strbuf *b, const plot_area *a, double y0, double y1, const char *fill);
/* A vertical (horizontal) line across the area at data x (y). */
void plot_vline(strbuf *b, const plot_area *a, double x, plot_style s);
void plot_hline(strbuf *b, const plot_area *a, double y, plot_style s);

/* The n keys laid out in rows from (x, top) within width px, font size
   px: returns the height used (px), so that what follows goes below it. */
double plot_legend(strbuf *b, double x, double top, double width, double size, const plot_key *k,
                   int n);
/* Lines of text (escaped) from (x, top) down, size px, each broken at
   spaces to fit width px: returns the height used. */
double plot_caption(strbuf *b, double x, double top, double width, double size,
                    const char *const *lines, int n);

/* Added for the pictures built on this module (all general): */

/* A legend key's style.width of PLOT_NO_LINE: no line sample, the marker
   alone, in style.colour. */
#define PLOT_NO_LINE (-1.0)

/* <g class="cls"> and its end: the parts of a picture ("plot", "legend",
   "caption", "title") as groups a reader or a test can pick out. */
void plot_group_begin(strbuf *b, const char *cls);
void plot_group_end(strbuf *b);
/* A title centred over [x, x + width] from top down, size px, in
   <g class="title">, broken at spaces to fit width: returns the height
   used. */
double plot_title(strbuf *b, double x, double top, double width, double size, const char *text);
/* The outline of the data box [x0, x1] x [y0, y1] in style s, cut to the
   area (nothing when it lies outside). */
void plot_box(strbuf *b, const plot_area *a, double x0, double x1, double y0, double y1,
              plot_style s);
/* The W x H document (plot_begin, title escaped) around what body holds,
   and plot_end: malloc'd text (caller frees), or NULL when out of memory.
   body is emptied.  Lets a picture lay out its parts first and size the
   document from the heights they return. */
char *plot_document(strbuf *body, double W, double H, const char *title);

#endif
