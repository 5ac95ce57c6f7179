/*
 * analysis.h - the handlers of the requests built on many solves, for the
 * transports that serve them all: sweeps (sweep_handler.h), region maps
 * (regions_handler.h), the classification of a point (classify_handler.h)
 * the boundary points on a line (boundary_handler.h) and design answers in
 * SI (design_handler.h).
 */
#ifndef COLIMPACT_ANALYSIS_H
#define COLIMPACT_ANALYSIS_H

#include "boundary_handler.h"
#include "classify_handler.h"
#include "design_handler.h"
#include "regions_handler.h"
#include "sweep_handler.h"

#endif
