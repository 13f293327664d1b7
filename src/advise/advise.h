/* advise.h -- `pst advise`: will a PST with this slab arrest (SF) or run to
 * the end (END), and what column length shows it?  Answered from a table of
 * simulated PSTs (paper §4: "the chosen column length can be evaluated from
 * slab thickness and density"), or by running the point (--simulate).
 *
 * The table (default params/advise/arrest_table.csv; params/advise/README.md)
 * is CSV:
 *
 *   # free comment lines start with '#'
 *   # meta: base = params/advise/base.ini     (scene of every point)
 *   # meta: wl_strength_over_load = 2.96      (K: sigma_c^WL = K rho g D cos psi)
 *   # meta: column_length_m = 3               (column of the simulated PSTs)
 *   slope_deg,density_kg_m3,thickness_m,outcome,propagation_distance_m,...
 *   0,100,0.2,SF,0.62,0.70,12.3,0.15,3.0,580
 *
 * - Blank lines and lines starting with '#' are skipped; "# meta: key = value"
 *   lines carry the convention the table was built with.  Known keys are
 *   checked (base: a path, relative to the current directory;
 *   wl_strength_over_load and column_length_m: positive numbers); other meta
 *   keys are kept out of the answer and ignored, so a generator may record
 *   more (date, sweep file).
 * - The first other line is the header.  Columns are found by name, in any
 *   order; extra columns are ignored.  Required: slope_deg, density_kg_m3,
 *   thickness_m, outcome, propagation_distance_m, crack_speed_mps,
 *   critical_length_m, column_length_m.  Read when present:
 *   wl_front_max_m, wl_compressive_strength_pa.
 * - Every row has as many fields as the header.  Fields are trimmed; numbers
 *   are C numbers or "nan"; slope, density and thickness must be finite.
 *   outcome is SF or END.  propagation_distance_m (l*, m) is a positive
 *   number for SF and nan for END.
 * - For every slope the (density x thickness) points form one complete grid,
 *   the same densities and thicknesses for every slope: no point missing,
 *   none twice.  Slopes, densities and thicknesses need not be evenly spaced.
 *
 * A malformed table gives one message "FILE:LINE: column NAME: ..." (a
 * missing grid point has no line of its own: "FILE: grid incomplete: ...").
 */
#ifndef SNOWDEM_ADVISE_H
#define SNOWDEM_ADVISE_H

#include <stddef.h>
#include <stdio.h>

enum { ADVISE_SF = 0, ADVISE_END = 1, ADVISE_BOUNDARY = 2 };

/* One simulated PST of the table. */
typedef struct {
    double slope_deg, density_kg_m3, thickness_m;
    int outcome;                        /* ADVISE_SF or ADVISE_END */
    double l_star_m;                    /* propagation distance; NaN for END */
    double wl_front_max_m, crack_speed_mps, critical_length_m, column_length_m;
    double wl_compressive_strength_pa;  /* NaN where not given */
    int line;                           /* in the table file */
} AdvisePoint;

typedef struct {
    char path[1024];
    char base[1024];                    /* meta base; "" if not given */
    double wl_strength_over_load;       /* meta K; NaN if not given */
    double column_length_m;             /* meta; NaN if not given */
    int n_slope, n_rho, n_d;
    double *slope_deg, *density_kg_m3, *thickness_m; /* ascending, malloc'd */
    AdvisePoint *point;                 /* [slope][density][thickness], malloc'd */
} AdviseTable;

/* The answer.  Lengths in m; NaN where there is none (JSON null). */
typedef struct {
    double density_kg_m3, thickness_m, slope_deg;  /* the question */
    int regime;                         /* ADVISE_SF, _END, _BOUNDARY */
    double l_star_m;                    /* SF: interpolated l*; BOUNDARY: largest l*
                                         * of the arrested corners; END: NaN */
    double min_column_length_m;         /* a shorter column cannot show the arrest */
    double recommended_column_length_m; /* SF only */
    double longer_than_m;               /* END, BOUNDARY: the column must exceed this */
    double crack_speed_mps, critical_length_m;     /* NaN unless all corners finite */
    int n_corner, n_corner_sf;
    AdvisePoint corner[8];              /* the grid points used */
    double corner_weight[8];            /* their interpolation weights (sum 1) */
} Advice;

/* Reads and checks a table; on error writes one message to err, frees what
 * it allocated and returns nonzero. */
int advise_table_read(const char *path, AdviseTable *t, char *err, size_t errlen);
void advise_table_free(AdviseTable *t);

/* The answer at (rho kg/m^3, D m, psi deg) from t; no extrapolation: a value
 * outside the table gives a message naming the option (--density,
 * --thickness, --slope), the value and the allowed range, and nonzero. */
int advise_query(const AdviseTable *t, double rho, double D, double psi_deg, Advice *out, char *err,
                 size_t errlen);

/* Column lengths for an arrest at l* (m): minimum l*, recommended
 * l* + max(0.3 m, 0.25 l*) rounded up to 0.1 m. */
double advise_recommended_column_length(double l_star_m);

/* Where an answer came from, for printing. */
typedef struct {
    const AdviseTable *table;           /* the table answer; NULL for --simulate */
    const char *run_dir;                /* --simulate: the run whose summary.json answered */
    double column_length_m;             /* --simulate: L of that run */
    int reran_longer;                   /* --simulate: END at L/2 first, then rerun at L */
} AdviseSource;

void advise_print_text(FILE *f, const Advice *a, const AdviseSource *src);
void advise_print_json(FILE *f, const Advice *a, const AdviseSource *src);

/* Everything `pst advise` does, with the answer going to out (stdout in
 * advise_main); pst is the program started by --simulate (NULL: this
 * executable, /proc/self/exe).  Returns the exit status: 0, 2 bad input,
 * 3 run-time failure. */
int advise_run(int argc, char **argv, FILE *out, const char *pst);

/* `pst advise --density RHO --thickness D [--slope PSI] [--table FILE]
 * [--json] [--simulate [--column-length L] [--out DIR] [--threads N]]`,
 * argv[1] == "advise" (as sweep_main).  Returns the exit status. */
int advise_main(int argc, char **argv);

#endif
