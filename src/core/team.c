/* team.c -- result cells and share cuts of the team.  See team.h. */
#include "core/team.h"

/* One cache line per thread: cells written by different threads never share a line. */
typedef struct {
    _Alignas(64) double v[N_TEAM_CELLS];
} Cells64;
static Cells64 cells[TEAM_MAX];

void team_put(int cell, double v)
{
    const int r = team_rank();
    if (r < TEAM_MAX) cells[r].v[cell] = v;
}

double team_sum(int cell)
{
    const int t = team_size() < TEAM_MAX ? team_size() : TEAM_MAX;
    double s = 0.0;
    for (int r = 0; r < t; r++) s += cells[r].v[cell];
    return s;
}

double team_max(int cell)
{
    const int t = team_size() < TEAM_MAX ? team_size() : TEAM_MAX;
    double m = cells[0].v[cell];
    for (int r = 1; r < t; r++) m = cells[r].v[cell] > m ? cells[r].v[cell] : m;
    return m;
}

double team_get0(int cell) { return cells[0].v[cell]; }

int team_cut_size = 0;
double team_cut[TEAM_MAX + 1];

void team_set_cuts(int t, const double *cut)
{
    team_cut_size = cut && t > 1 && t <= TEAM_MAX ? t : 0;
    for (int r = 0; team_cut_size && r <= t; r++) team_cut[r] = cut[r];
}
