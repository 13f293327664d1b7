/* advise.h -- `pst advise`: what will a field PST with this slab, this
 * measured critical cut length r_c and this column length L show: END (the
 * crack runs to the far end), SF (a slab fracture stops it at l*) or ARR (it
 * stops in the weak layer at the arrest distance)?  Answered from a table of
 * simulated PSTs, or by simulating the test (--simulate).
 *
 * The measured r_c fixes the weak layer's strength, as the paper's case #2
 * calibrates sigma_c^WL to a_c: the table has a strength axis, the ratio
 * K = sigma_c^WL / (rho g D cos psi) of the layer's compressive strength to
 * the slab's normal load, with the simulated critical length a_c tabulated
 * along it; r_c picks the strength at every tabulated slab around the
 * question, and the outcomes there answer it.
 *
 * The table (default params/advise/arrest_table.csv; params/advise/README.md)
 * is CSV:
 *
 *   # free comment lines start with '#'
 *   # meta: base = params/advise/base.ini     (scene of every point)
 *   # meta: column_length_m = 3               (column of the simulated PSTs)
 *   # meta: max_cut_m = 0.6                   (the saw stopped there: no run cut more)
 *   # meta: onset_gap_m = 0.1                 (analysis.onset_gap of the runs)
 *   slope_deg,density_kg_m3,thickness_m,wl_strength_over_load,outcome,critical_length_m,...
 *
 * - Blank lines and lines starting with '#' are skipped; "# meta: key = value"
 *   lines carry the convention the table was built with (base: a path; the
 *   lengths: positive numbers); other meta keys are ignored.
 * - The first other line is the header.  Columns are found by name, in any
 *   order; extra columns are ignored.  Required: slope_deg, density_kg_m3,
 *   thickness_m, wl_strength_over_load, outcome, critical_length_m,
 *   propagation_distance_m, arrest_distance_m, crack_speed_mps.  Read when
 *   present: wl_front_at_slab_fracture_m, wl_front_max_m, column_length_m,
 *   wl_compressive_strength_pa.
 * - Every row has as many fields as the header.  Numbers are C numbers or
 *   "nan"; slope, density, thickness and K must be finite, K > 0.  outcome is
 *   END, SF, ARR or NONE (docs/MODEL.md section 13); SF needs a positive l*,
 *   ARR a positive arrest distance; critical_length_m is nan where no crack
 *   ran on its own (NONE: a_c above max_cut_m).
 * - For every slope the (density x thickness) slabs form one complete grid,
 *   the same densities and thicknesses for every slope, and every slab has the
 *   same number (>= 2) of strengths, each once; their K may differ from slab
 *   to slab (they are placed where each slab's a_c spans the field's range).
 *
 * A malformed table gives one message "FILE:LINE: column NAME: ..." (a
 * missing grid point has no line of its own: "FILE: grid incomplete: ...").
 */
#ifndef SNOWDEM_ADVISE_H
#define SNOWDEM_ADVISE_H

#include <stddef.h>
#include <stdio.h>

#include "analysis/outcome.h" /* OUTCOME_END, _SF, _ARR, _NONE */

/* One simulated PST of the table. */
typedef struct {
    double slope_deg, density_kg_m3, thickness_m;
    double strength_over_load;          /* K */
    int outcome;                        /* OUTCOME_* */
    double critical_length_m;           /* NaN: no crack ran within max_cut_m */
    double l_star_m;                    /* SF: propagation distance; else NaN */
    double arrest_m;                    /* ARR: arrest distance; else NaN */
    double front_at_fracture_m;         /* WL front when the slab broke; NaN where not given */
    double front_max_m, crack_speed_mps, column_length_m, wl_compressive_strength_pa;
    int line;                           /* in the table file */
} AdvisePoint;

typedef struct {
    char path[1024];
    char base[1024];                    /* meta base; "" if not given */
    double column_length_m;             /* meta; NaN if not given */
    double max_cut_m;                   /* meta; NaN if not given */
    double onset_gap_m;                 /* meta; 0.1 (the default) if not given */
    int n_slope, n_rho, n_d, n_level;
    double *slope_deg, *density_kg_m3, *thickness_m; /* ascending, malloc'd */
    AdvisePoint *point;                 /* [slope][density][thickness][level], K ascending, malloc'd */
} AdviseTable;

/* The question: the slab (rho kg/m^3, D m, psi deg), the measured critical
 * cut length r_c (m) and the column length L (m) of the test. */
typedef struct {
    double density_kg_m3, thickness_m, slope_deg, cut_length_m, column_length_m;
} AdviseQuestion;

#define ADVISE_MAX_NODES 16 /* 8 corners x 2 strengths */

/* A tabulated PST used by an answer: its weight and its outcome in the
 * user's column. */
typedef struct {
    AdvisePoint p;
    double weight;                      /* corner weight x strength weight */
    int outcome_in_column;              /* OUTCOME_* for the column L */
    double distance_in_column_m;        /* SF: l*; ARR: arrest distance; else NaN */
} AdviseNode;

/* The answer.  Lengths in m; NaN where there is none (JSON null). */
typedef struct {
    AdviseQuestion q;
    int outcome;                        /* OUTCOME_END, _SF, _ARR (the weighted majority); _NONE: no answer */
    double certainty;                   /* weight share of that outcome among the nodes (1: unanimous) */
    double weight_of[4];                /* weight of each OUTCOME_* */
    double l_star_m;                    /* SF: weighted over the SF nodes */
    double arrest_m;                    /* ARR: weighted over the ARR nodes */
    double strength_over_load;          /* K at r_c, interpolated */
    double wl_compressive_strength_pa;  /* K rho g D cos psi */
    double crack_speed_mps;             /* weighted over the nodes with a speed; NaN if none */
    double longer_column_m;             /* an SF or ARR beyond the column: the column that would show it */
    int n_node;
    AdviseNode node[ADVISE_MAX_NODES];
} Advice;

/* Reads and checks a table; on error writes one message to err, frees what
 * it allocated and returns nonzero. */
int advise_table_read(const char *path, AdviseTable *t, char *err, size_t errlen);
void advise_table_free(AdviseTable *t);

/* The answer to q from t.  Refused (nonzero, one message naming the option,
 * the value and why) when a slab value is outside the table (no
 * extrapolation), L is longer than the simulated column, r_c leaves less
 * than the onset gap of column ahead of the cut, or no tabulated strength
 * gives a_c = r_c at one of the slabs around the question. */
int advise_query(const AdviseTable *t, const AdviseQuestion *q, Advice *out, char *err, size_t errlen);

/* A tabulated outcome as seen in a column of length L (m) with the onset
 * gap (m): an SF whose slab broke while the front was within the gap of L's
 * end, or beyond L, is END there; so is an ARR beyond L - gap; and so is an
 * SF whose front ran on to the far end of the simulated column (the model
 * calls it SF, the field End).  *distance: l* or the arrest distance, else NaN. */
int advise_outcome_in_column(const AdvisePoint *p, double L, double gap, double *distance);

/* Where an answer came from, for printing. */
typedef struct {
    const AdviseTable *table;           /* the table answer; NULL for --simulate */
    const char *run_dir;                /* --simulate: the run whose summary.json answered */
    int trials;                         /* --simulate: runs made */
    double bracket_k[2], bracket_ac[2]; /* --simulate: the strengths around r_c and their a_c */
    int bracket_outcome[2];
} AdviseSource;

void advise_print_text(FILE *f, const Advice *a, const AdviseSource *src);
void advise_print_json(FILE *f, const Advice *a, const AdviseSource *src);
/* The answer as a JSON object (advise_print_json prints it; pst validate and
 * --caaml embed it); a new reference. */
struct json_t;
struct json_t *advise_json(const Advice *a, const AdviseSource *src);

/* The default table and base scene (relative to the repository root, the
 * current directory of make advise-table). */
#define ADVISE_DEFAULT_TABLE "params/advise/arrest_table.csv"
#define ADVISE_DEFAULT_BASE "params/advise/base.ini"

/* A question with where it came from: the command line (test 0) or test N
 * of a CAAML profile with its observed result. */
typedef struct {
    AdviseQuestion q;
    int test;                           /* 1-based PST of the profile; 0: the command line */
    int observed;                       /* OUTCOME_END, _SF, _ARR from the profile; -1: none */
    double wl_thickness_m;              /* the failure layer's thickness (profile); NaN: not given */
} AdviseCase;

/* The questions of a CAAML v6 profile (src/io/caaml.h): test N (1-based), or
 * every PST with a failure when test is 0.  Slope from the profile (else
 * slope_fallback; NaN: refused), slab thickness = the failure layer's depth
 * x cos(slope) (CAAML depths are vertical), density = the layers' mean above
 * it (fill_density for layers without one; NaN: refused).  *cases is
 * malloc'd; nonzero with one message naming the file, line and element. */
int advise_cases_from_caaml(const char *path, int test, double fill_density, double slope_fallback,
                            AdviseCase **cases, int *n, char *err, size_t len);

/* `pst run --caaml PROFILE [--test N]`: the --set assignments of test N's
 * slab, slope, column and weak layer (its thickness when the profile gives
 * one, and, unless have_strength, its compressive strength for the measured
 * cut length from the default table).  set[k] holds "section.key=value";
 * returns their number, or -1 with a message. */
#define ADVISE_RUN_SETS 10
int advise_caaml_run_sets(const char *path, int test, double fill_density, int have_strength,
                          char set[ADVISE_RUN_SETS][96], char *err, size_t len);

/* The table at path (NULL: the default, with a message saying how to make it
 * when missing); nonzero with a message. */
int advise_read_default_table(const char *path, AdviseTable *t, char *err, size_t len);

/* --simulate: trial runs of the table's base scene in the question's column
 * find the weak layer whose a_c is r_c (t, when given, guesses the first
 * strength); the closest trial answers.  Trial k runs in DIR/trial-k (DIR:
 * out_dir, or runs/advise/...).  Prints its own errors; returns the exit
 * status (0, 2 a point the scene refuses, 3 run-time failure). */
int advise_simulate(const AdviseQuestion *q, const AdviseTable *t, const char *out_dir, int threads, int test,
                    Advice *a, AdviseSource *src);
/* The program --simulate starts (NULL: this executable, /proc/self/exe). */
void advise_set_program(const char *pst);

/* The observation beside the prediction: text, or members of the answer's JSON. */
void advise_print_observed(FILE *f, const AdviseCase *k, const Advice *a);
void advise_json_observed(struct json_t *o, const AdviseCase *k);

/* Everything `pst advise` does, with the answer going to out (stdout in
 * advise_main); pst is the program started by --simulate (NULL: this
 * executable, /proc/self/exe).  Returns the exit status: 0, 2 bad input,
 * 3 run-time failure. */
int advise_run(int argc, char **argv, FILE *out, const char *pst);

/* `pst advise` (argv[1] == "advise", as sweep_main).  Returns the exit status. */
int advise_main(int argc, char **argv);

/* `pst validate FIELD.csv [--table FILE] [--out DIR] [--json]` (argv[1] ==
 * "validate"; src/advise/validate.c documents the columns).  Returns the
 * exit status: 0, 2 bad input, 3 the results could not be written. */
int validate_main(int argc, char **argv);

#endif
