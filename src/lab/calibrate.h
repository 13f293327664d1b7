/* calibrate.h -- `pst calibrate slab|weak-layer`: virtual tests, root finding, outputs.
 *
 * slab: uniaxial tension and compression of a sample of the scene's slab;
 *   measured E and sigma_t against the micro->macro relation the scene uses
 *   (docs/MODEL.md section 4), at the scene's E and across the paper's range
 *   of bond stiffness kbar_n = 1e3 ... 1.5e6 N/m; and, for a breakable slab,
 *   the fracture test of the notched sample (lab_slab_fracture): its G_f
 *   against l sigma_t^2 / E (slab.fracture_length l).
 * weak-layer: GSL Brent root finding of the WL bond strength such that the
 *   compressive strength (loading angle 0) equals weak_layer.compressive_strength,
 *   and of the interface strength factor such that the tensile strength
 *   (angle 180) equals weak_layer.tensile_strength; then the failure envelope
 *   at angles 0..180 and a check that it scales linearly with the strengths.
 * Both write calibration.json, CSV curves and a gnuplot PNG into DIR.
 */
#ifndef SNOWDEM_CALIBRATE_H
#define SNOWDEM_CALIBRATE_H

#include "core/params.h"

typedef struct {
    int slab_nx, slab_ny;   /* slab sample size in grains */
    int wl_forms;           /* forms in the weak-layer sample */
    double angle_step_deg;  /* envelope sampling (<= 15) */
    int range;              /* slab: also test across the kbar_n range */
    const char *scene_path;
} CalibrateOptions;

void calibrate_defaults(CalibrateOptions *o);

/* The GSL search of the calibrations: the root of an increasing f(x) on
 * x > 0.  The bracket [0.7, 1.4] x_guess is grown geometrically (x 0.6 down
 * or x 1.6 up, at most 12 times) until f changes sign, then Brent's method
 * narrows it to a relative width rel_tol, so that *x_out lies within rel_tol
 * of the root.  Returns 0, or 1 when no sign change was found or Brent did
 * not converge.  The weak-layer constants are solved to
 * CALIBRATE_ROOT_REL_TOL, one after the other until neither moves by more;
 * the strength each one sets then lies within that tolerance of its target,
 * the other one (moved by the last solve) within twice it. */
#define CALIBRATE_ROOT_REL_TOL 5e-4
int calibrate_root(double (*f)(double x, void *ctx), void *ctx, double x_guess, double rel_tol, double *x_out);
int calibrate_slab(const Params *p, const CalibrateOptions *o, const char *dir);
int calibrate_weak_layer(const Params *p, const CalibrateOptions *o, const char *dir);

#endif
