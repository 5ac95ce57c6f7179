/* regions_grid.c - the grid of the region map: its nodes, its edges and
 * the contoured levels. */
#include "regions_int.h"

double rg_grid_level(int l)
{
    return l == 0 ? CI_CR_LINEAR : 0.0;
}

int rg_grid_node(const rg_grid *g, int i, int j)
{
    return j * g->gm + i;
}

int rg_grid_edge_h(const rg_grid *g, int i, int j) /* (i,j)-(i+1,j), fixed v */
{
    return j * (g->gm - 1) + i;
}

int rg_grid_edge_v(const rg_grid *g, int i, int j) /* (i,j)-(i,j+1), fixed m */
{
    return g->nh + j * g->gm + i;
}

/* The edge's two nodes (a at the smaller parameter) and whether it is at fixed v. */
int rg_grid_edge_nodes(const rg_grid *g, int id, int *a, int *b)
{
    if (id < g->nh) {
        int j = id / (g->gm - 1), i = id % (g->gm - 1);
        *a = rg_grid_node(g, i, j);
        *b = rg_grid_node(g, i + 1, j);
        return 1;
    }
    int k = id - g->nh, j = k / g->gm, i = k % g->gm;
    *a = rg_grid_node(g, i, j);
    *b = rg_grid_node(g, i, j + 1);
    return 0;
}
