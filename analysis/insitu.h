/* insitu.h -- the in-situ sampler: the analyses of a PST run, sampled every
 * analysis.interval steps inside the time-step loop (docs/MODEL.md section 13); their
 * results at the end are analysis/summary.h's.
 *
 * Reads the live grain, bond and contact arrays (never writes them):
 *  - crack: the weak-layer front (furthest x up to which every form has a
 *    broken bond, counted from the saw's end), the critical cut length
 *    a_c (see below), and at the end the crack speed c(s) of the Appendix-A
 *    method from the surface markers (analysis/crack_speed.c, the same code as
 *    `pst speed`) and the speed of the WL front;
 *  - stress: Love stress per grain, sigma_xx^m = the largest sigma_xx of the
 *    slab's top row ahead of the WL front, and sigma_xx maps at the snapshot
 *    times (analysis/love.c);
 *  - arrest: at the end, the slab tensile crack from the break times of the
 *    slab's horizontal bonds (analysis/arrest.c), and the outcome
 *    (analysis/outcome.h): END (the WL front reached the far end), SF (a slab
 *    crack opened first: l*), ARR (the front stopped in the weak layer, slab
 *    intact: where and when), NONE (no self-propagation);
 *  - beam: Eqs. 7, 8 with the measured collapse height (analysis/beam.c).
 * Critical length: self-propagation starts when the WL front first leads the
 * saw tip by more than analysis.onset_gap; a_c is the saw travel (tip x) at
 * the last sample before that when the front was within one form pitch of
 * the tip (the crack was still attached to the saw).
 */
#ifndef SNOWDEM_INSITU_H
#define SNOWDEM_INSITU_H

#include "analysis/arrest.h"
#include "analysis/outcome.h"
#include "analysis/series.h"
#include "core/sim.h"

typedef struct Insitu {
    int any;                /* at least one analysis named */
    int crack, stress, arrest, beam, interval;
    double onset_gap_m;
    /* WL front */
    int n_forms;
    double pitch;           /* spacing of the weak layer's forms (m) */
    int *bond_form;         /* form of each WL bond, -1 for others */
    uint8_t *form_failed;   /* the form has a broken bond */
    int n_contig, log_seen;
    /* critical length */
    int onset_found;
    double t_attached, saw_attached, t_onset, a_c;
    /* stress */
    double *sxx, *syy, *sxy;
    /* grains thrown up: the greatest height of a mobile grain's top above the
     * slab's surface at rest (m), where and when */
    double rise_max, rise_x, rise_t, surface_y;
    Series ser;             /* analysis.csv, streamed, and what the results need of it */
} Insitu;

void insitu_init(Insitu *a, const Sim *s);
/* Stream the analysis series to DIR/analysis.csv (a run; a trial keeps none). */
void insitu_open(Insitu *a, const char *dir);
void insitu_free(Insitu *a);
/* Every thread of the team calls it at analysis steps (Love stress is a
 * work-shared loop, the rest runs in one thread). */
void insitu_sample(Insitu *a, const Sim *s);
/* sigma_xx map at a snapshot time (stress analysis), DIR/stress_T.csv, from
 * the stresses of the last sample (the run samples at every snapshot step). */
void insitu_stress_map(Insitu *a, const Sim *s, const char *dir, double t_snap);
/* 1 once the run's outcome (END, SF, ARR) is settled (outcome.h): what
 * run.stop_at_outcome stops on.  Needs the crack and arrest analyses (else 0);
 * reads the bond table, so call it at analysis samples only. */
int insitu_settled(const Insitu *a, const Sim *s);
/* The slab's tensile crack now (arrest.h), from the break times of the
 * slab's horizontal bonds: a pass over them. */
Arrest insitu_slab_crack(const Sim *s);

/* The slab crack, the outcome's inputs and the outcome they decide, now. */
typedef struct {
    Arrest r;
    OutcomeInput in;
    Outcome o;
} Decision;

Decision insitu_decide(const Insitu *a, const Sim *s);

/* The weak layer's stiffness under the slab at rest (Pa/m): the slab's load
 * rho g D cos psi over how far its bottom row sank in settling (built lattice
 * row 0 against the rest positions), the foundation a beam theory on a
 * compliant layer needs.  The slab's own shortening under its weight is above
 * row 0 and so not counted.  NAN when the scene has no lattice or the row did
 * not sink. */
double insitu_foundation_stiffness(const Sim *s);

#endif
