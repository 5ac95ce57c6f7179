/* chart_svg.c - log-log scatter panels with a legend and a Pareto staircase. */
#include "chart_svg.h"

#include <math.h>

#define PANEL_W  470.0
#define PANEL_H  380.0
#define MARGIN_L 70.0
#define MARGIN_T 50.0
#define LEGEND_H 18.0

static const char *const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                      "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
#define N_COLOURS (int)(sizeof colours / sizeof colours[0])

typedef struct {
    double x0, y0, w, h;       /* plot area, px (y0 top) */
    double lx0, lx1, ly0, ly1; /* log10 of the box */
} frame;

static double px(const frame *f, double x)
{
    return f->x0 + (log10(x) - f->lx0) / (f->lx1 - f->lx0) * f->w;
}

static double py(const frame *f, double y)
{
    return f->y0 + f->h - (log10(y) - f->ly0) / (f->ly1 - f->ly0) * f->h;
}

static void text_escaped(FILE *out, const char *s)
{
    for (; *s; s++) {
        if (*s == '<')
            fputs("&lt;", out);
        else if (*s == '>')
            fputs("&gt;", out);
        else if (*s == '&')
            fputs("&amp;", out);
        else
            fputc(*s, out);
    }
}

/* Marker k of a series: circle, square, triangle, diamond, cross, filled
   square, in turn (six series, six shapes: no two alike). */
static void marker(FILE *out, int k, double x, double y, const char *c)
{
    switch (k % 6) {
    case 4:
        fprintf(out, "<path d=\"M%.1f %.1fl7 7m0 -7l-7 7\" fill=\"none\" stroke=\"%s\"/>\n",
                x - 3.5, y - 3.5, c);
        return;
    case 5:
        fprintf(out, "<rect x=\"%.1f\" y=\"%.1f\" width=\"6\" height=\"6\" fill=\"%s\"/>\n",
                x - 3.0, y - 3.0, c);
        return;
    default:
        break;
    }
    switch (k % 4) {
    case 0:
        fprintf(out, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.5\" fill=\"none\" stroke=\"%s\"/>\n", x,
                y, c);
        break;
    case 1:
        fprintf(out,
                "<rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" fill=\"none\" "
                "stroke=\"%s\"/>\n",
                x - 3.5, y - 3.5, c);
        break;
    case 2:
        fprintf(out, "<path d=\"M%.1f %.1fl4 7h-8z\" fill=\"none\" stroke=\"%s\"/>\n", x, y - 4.5,
                c);
        break;
    default:
        fprintf(out, "<path d=\"M%.1f %.1fl4 4l-4 4l-4 -4z\" fill=\"none\" stroke=\"%s\"/>\n", x,
                y - 4, c);
        break;
    }
}

static double clampy(const chart_panel *p, double y)
{
    return y < p->y_floor ? p->y_floor : y;
}

/* Decade box around every finite point of the panel. */
static void bounds(const chart_panel *p, frame *f)
{
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    for (int s = 0; s < p->n_series; s++)
        for (int i = 0; i < p->series[s].n; i++) {
            double x = p->series[s].x[i], y = p->series[s].y[i];
            if (!isfinite(x) || !isfinite(y) || x <= 0)
                continue;
            y = clampy(p, y);
            xmin = fmin(xmin, x);
            xmax = fmax(xmax, x);
            ymin = fmin(ymin, y);
            ymax = fmax(ymax, y);
        }
    if (!isfinite(xmin)) {
        xmin = ymin = 1;
        xmax = ymax = 10;
    }
    f->lx0 = floor(log10(xmin));
    f->lx1 = fmax(ceil(log10(xmax)), f->lx0 + 1);
    f->ly0 = floor(log10(ymin));
    f->ly1 = fmax(ceil(log10(ymax)), f->ly0 + 1);
}

static void axes(FILE *out, const frame *f, const chart_panel *p)
{
    fprintf(out,
            "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
            "stroke=\"black\"/>\n",
            f->x0, f->y0, f->w, f->h);
    int ystep = f->ly1 - f->ly0 > 8 ? 2 : 1;
    for (int e = (int)f->lx0; e <= (int)f->lx1; e++) {
        double x = px(f, pow(10.0, e));
        fprintf(out,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#dddddd\"/>\n"
                "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">10<tspan dy=\"-6\" "
                "font-size=\"9\">%d</tspan></text>\n",
                x, f->y0, x, f->y0 + f->h, x, f->y0 + f->h + 18, e);
    }
    for (int e = (int)f->ly0; e <= (int)f->ly1; e += ystep) {
        double y = py(f, pow(10.0, e));
        fprintf(out,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#dddddd\"/>\n"
                "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">10<tspan dy=\"-6\" "
                "font-size=\"9\">%d</tspan></text>\n",
                f->x0, y, f->x0 + f->w, y, f->x0 - 6, y + 4, e);
    }
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", f->x0 + f->w / 2,
            f->y0 + f->h + 38);
    text_escaped(out, p->xlabel);
    fprintf(out,
            "</text>\n<text transform=\"translate(%.1f %.1f) rotate(-90)\" "
            "text-anchor=\"middle\">",
            f->x0 - 44, f->y0 + f->h / 2);
    text_escaped(out, p->ylabel);
    fprintf(out,
            "</text>\n<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" "
            "font-size=\"13\">",
            f->x0 + f->w / 2, f->y0 - 10);
    text_escaped(out, p->title);
    fputs("</text>\n", out);
}

static void panel(FILE *out, const chart_panel *p, double ox)
{
    frame f = {
        ox + MARGIN_L, MARGIN_T, PANEL_W - MARGIN_L - 20, PANEL_H - MARGIN_T - 60, 0, 0, 0, 0};
    bounds(p, &f);
    axes(out, &f, p);
    if (p->n_front > 0) { /* staircase: the best error reachable at each cost */
        fputs("<polyline fill=\"none\" stroke=\"black\" stroke-width=\"1.5\" "
              "stroke-dasharray=\"5 3\" points=\"",
              out);
        for (int i = 0; i < p->n_front; i++) {
            double x = px(&f, p->front_x[i]), y = py(&f, clampy(p, p->front_y[i]));
            if (i > 0)
                fprintf(out, "%.1f,%.1f ", x, py(&f, clampy(p, p->front_y[i - 1])));
            fprintf(out, "%.1f,%.1f ", x, y);
        }
        fprintf(out, "%.1f,%.1f\"/>\n", f.x0 + f.w, py(&f, clampy(p, p->front_y[p->n_front - 1])));
    }
    for (int s = 0; s < p->n_series; s++) {
        const char *c = colours[s % N_COLOURS];
        for (int i = 0; i < p->series[s].n; i++) {
            double x = p->series[s].x[i], y = p->series[s].y[i];
            if (isfinite(x) && isfinite(y) && x > 0)
                marker(out, s, px(&f, x), py(&f, clampy(p, y)), c);
        }
    }
}

int chart_svg_write(FILE *out, const char *title, const chart_panel *panels, int n_panels,
                    const char *const *caption, int n_caption)
{
    int n_leg = n_panels > 0 ? panels[0].n_series : 0;
    double W = PANEL_W * n_panels + 20,
           H = PANEL_H + LEGEND_H * (n_leg / 4 + 2) + 16.0 * n_caption + 20;
    fprintf(out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
            "viewBox=\"0 0 %.0f %.0f\" font-family=\"Helvetica, Arial, sans-serif\" "
            "font-size=\"12\">\n<title>",
            W, H, W, H);
    text_escaped(out, title);
    fprintf(out,
            "</title>\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n"
            "<text x=\"%.1f\" y=\"20\" text-anchor=\"middle\" font-size=\"15\">",
            W / 2);
    text_escaped(out, title);
    fputs("</text>\n", out);
    for (int k = 0; k < n_panels; k++)
        panel(out, &panels[k], 10 + PANEL_W * k);
    /* Legend (the first panel's series; every panel has the same ones). */
    double ly = PANEL_H + 4;
    for (int s = 0; s < n_leg; s++) {
        double x = 80 + 230.0 * (s % 4), y = ly + LEGEND_H * (s / 4);
        marker(out, s, x, y - 4, colours[s % N_COLOURS]);
        fprintf(out, "<text x=\"%.1f\" y=\"%.1f\">", x + 10, y);
        text_escaped(out, panels[0].series[s].name);
        fputs("</text>\n", out);
    }
    double fy = ly + LEGEND_H * ((n_leg + 3) / 4);
    fprintf(out,
            "<polyline fill=\"none\" stroke=\"black\" stroke-width=\"1.5\" "
            "stroke-dasharray=\"5 3\" points=\"72,%.1f 88,%.1f\"/>\n<text x=\"%.1f\" "
            "y=\"%.1f\">Pareto front (cheapest setting for each error level)</text>\n",
            fy - 4, fy - 4, 90.0, fy);
    for (int k = 0; k < n_caption; k++) {
        fprintf(out, "<text x=\"20\" y=\"%.1f\" font-size=\"11\" fill=\"#333333\">",
                fy + 20 + 16.0 * k);
        text_escaped(out, caption[k]);
        fputs("</text>\n", out);
    }
    fputs("</svg>\n", out);
    return ferror(out) ? -1 : 0;
}
