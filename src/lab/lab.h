/* lab.h -- the virtual laboratory: quasi-static material tests on samples of
 * the scene's own slab and weak layer, run by the PST's engine (same force
 * loop, same effects mechanism: a rig is a scene with plates instead of a saw).
 *
 * Quasi-static loading: plates move at a constant, slow velocity while local
 * non-viscous damping (run.settle_damping) removes the kinetic energy, as in
 * PFC's biaxial and shear tests; gravity is off (stresses are read from the
 * plate forces).  Stresses are forces over the plate area (length x depth),
 * or, in the slab's fracture test, over the notched section's ligament.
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

/* Fracture of a notched slab sample in tension (the specific fracture energy
 * G_f, J/m^2), pulled by its right plate under closed-loop control of the
 * opening across the notch (the gauge), as a laboratory controls a softening
 * test on the crack-mouth opening: the gauge opens at a constant rate while
 * the plate goes wherever that needs, back as well (docs/MODEL.md section 12). */
typedef struct {
    double rate_scale;        /* gauge opening rate x (1 = the standard rate) */
    double loop_transits;     /* the controller's time constant on a cracked section, in transit times */
    int record;               /* keep the curve (the calibration draws it) */
} FractureOptions;

typedef struct {
    int nx, ny, notch_rows;
    double ligament_m, area_m2;       /* section left by the notch (m), x depth (m^2) */
    double peak_pa;                   /* largest force on the plate over the ligament area */
    double peak_stretch_m;            /* a bond pair's stretch at its peak, 2 r sigma_t / E */
    double softening;                 /* u_f of the slab bonds */
    double work_j;                    /* work of the plate on the sample, start to end (J) */
    double elastic_end_j;             /* elastic energy left in the sample at the end (J) */
    double kinetic_end_j;             /* kinetic energy at the end (J) */
    double bonds_j;                   /* energy the bonds took: damage, let go at breaking, their dashpots (J) */
    double fracture_energy_j_m2;      /* (work - elastic_end - kinetic_end) / area */
    double gauge_energy_j_m2;         /* work of the plate force over the gauge opening, / area */
    double expected_j_m2;             /* what the lattice should give, micro_slab_fracture_energy: max(l, 2 r) sigma_t^2 / E */
    double end_force_ratio;           /* force at the end / peak force */
    double gauge_end_m;               /* gauge opening at the end */
    double gauge_lag_max_m;           /* largest |target - gauge| after the peak */
    int complete;                     /* the force fell below FRACTURE_END_RATIO of its peak */
    /* the crack: broken slab bonds by direction and where */
    int broken_notch;                 /* horizontal bonds of the notch column */
    int broken_horizontal_off;        /* horizontal bonds of other columns */
    int broken_vertical;              /* vertical bonds (a step in the crack path) */
    int damaged_intact;               /* intact bonds past their peak (damage off the crack) */
    double crack_length_m;            /* 2 r per broken bond: the crack's faces in the plane */
    long steps;
    double wall_s;
    Curve curve;                      /* strain: plate travel (m), stress: force / area (Pa), normal: gauge (m) */
} SlabFracture;

#define FRACTURE_END_RATIO 1e-3

void fracture_defaults(FractureOptions *o);
/* The notch of an ny-row sample: a fifth of its height (at least one row). */
int lab_notch_rows(int ny);
/* The notched nx x ny sample (notch_rows cut in the top rows) pulled to
 * complete separation. */
int lab_slab_fracture(const Params *p, int nx, int ny, int notch_rows, const FractureOptions *o, SlabFracture *out);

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
