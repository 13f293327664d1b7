/* lab.h -- the virtual laboratory: quasi-static material tests on samples of
 * the scene's own slab and weak layer, run by the PST's engine (same force
 * loop, same effects mechanism: a rig is a scene with plates instead of a saw).
 *
 * Quasi-static loading: plates move at a constant, slow velocity while local
 * non-viscous damping (run.settle_damping) removes the kinetic energy, as in
 * PFC's biaxial and shear tests; gravity is off (stresses are read from the
 * plate forces).  Stresses are forces over the plate area (length x depth).
 */
#ifndef SNOWDEM_LAB_H
#define SNOWDEM_LAB_H

#include "core/params.h"

typedef struct {
    int n, cap;
    double *strain, *stress;  /* -, Pa (slab);  or displacement m, resisting stress Pa (WL) */
    double *normal, *shear;   /* WL tests: plate normal (compression > 0) and shear stress, Pa */
} Curve;

void curve_free(Curve *c);

typedef struct {
    double youngs_target, youngs_tension, youngs_compression;   /* Pa */
    double tensile_target, tensile_measured;                     /* Pa (target inf: elastic) */
    double kbar_n;                                               /* N/m */
    double wall_s;
    long steps;
    Curve tension, compression;
} SlabTest;

/* Uniaxial tension (to failure, or to strain 1e-3 for an elastic slab) and
 * compression (to strain -1e-3) of an nx x ny sample along x. */
int lab_slab_test(const Params *p, int nx, int ny, SlabTest *out);

typedef struct {
    double angle_deg;         /* 0 compression, 90 shear, 180 tension */
    double normal_pa;         /* normal stress at peak, compression > 0 */
    double shear_pa;          /* shear stress at peak */
    double peak_pa;           /* peak stress along the loading direction */
    double disp_at_peak_m;
    double stiffness_pa_per_m;        /* slope of the resisting stress against the plate travel, 10-50 % of the peak, before it */
    double fracture_energy_j_per_m2;  /* work of the resisting stress over the whole test */
    double end_disp_m;                /* plate travel at the end of the test */
    int complete;                     /* the resistance fell below the stop fraction of the peak (else: travel limit) */
    double porosity;          /* of the sample's weak layer */
    long steps;
} EnvelopePoint;

/* Mixed-mode test of n_forms forms at one loading angle; curve optional.  The
 * plate moves along (sin a, -cos a) at rate_scale x 0.1 D_wl per second.  to_failure = 0:
 * until the resistance falls to half its peak (the strength); 1: to 1 % of it
 * or a travel of D_wl (the stress-displacement curve to complete failure, for
 * the fracture energy). */
int lab_wl_run(const Params *p, double angle_deg, int n_forms, int to_failure, double rate_scale, EnvelopePoint *out, Curve *curve);
/* lab_wl_run to the peak at the standard rate. */
int lab_wl_test(const Params *p, double angle_deg, int n_forms, EnvelopePoint *out, Curve *curve);

#endif
