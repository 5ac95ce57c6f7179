/* list.c - the figures in the paper's order (figures.h). */
#include "figures.h"

#include "fig.h"

const fig_entry fig_list[] = {
    {"fig02", "the linear response: u0, u0' and P against tau (m = 4, v = 1)", fig_02},
    {"fig03",
     "the drop test on the clamped column (finite elements): the mean and struck-end axial strain "
     "while the mass is in contact (the paper plots the midpoint strain against test data, which "
     "is not available)",
     fig_03},
    {"fig04",
     "transition region, m = 4.5, v = 1, e = 0.01, alpha = 0: first-order solid, linear dashed",
     fig_04},
    {"fig05", "transition region, m = 6: first-order solid, linear dashed", fig_05},
    {"fig06", "transition region, m = 8: first-order solid, linear dashed", fig_06},
    {"fig07", "transition region, m = 10.1: first-order solid, linear dashed", fig_07},
    {"fig08",
     "C_R against m for several v, alpha = 0, e = 0.01: first-order curves, finite element points",
     fig_08},
    {"fig09",
     "C_R against m for several v, alpha = 0.05, e = 0.01: first-order curves, finite element "
     "points",
     fig_09},
    {"fig10", "interaction curves and regions, e = 0.01, alpha = 0, with the Euler line", fig_10},
    {"fig11", "interaction curves and regions, e = 0.01, alpha = 0.05, with the Euler line",
     fig_11},
    {"fig12", "C_R against v for alpha from 0 to 0.05, m = 10, e = 0", fig_12},
    {"fig13",
     "first-order against finite elements in the transition region, m = 6, v = 1, e = 0.01",
     fig_13},
    {"fig14",
     "the primary peak load against m for low and high v: linear, first-order, finite elements, "
     "Hoff's ultimate load",
     fig_14},
    {"fig15", "first-order against finite elements in the collapse region, m = 15, v = 1, e = 0.01",
     fig_15},
};
const int fig_count = (int)(sizeof fig_list / sizeof fig_list[0]);
