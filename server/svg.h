/*
 * svg.h - pictures of results: the region map (linear, transition,
 * collapse in the mass-velocity plane, log-log).
 */
#ifndef COLIMPACT_SVG_H
#define COLIMPACT_SVG_H

#include "colimpact/regions.h"

/* The map of r (computed for rq) as a standalone SVG document: malloc'd
   NUL-terminated text (caller frees), NULL if out of memory. */
char *svg_regions(const ci_regions *r, const ci_regions_req *rq);

#endif
