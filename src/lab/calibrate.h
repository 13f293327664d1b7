/* calibrate.h -- `pst calibrate slab|weak-layer`: virtual tests, root finding, outputs.
 *
 * slab: uniaxial tension and compression of a sample of the scene's slab;
 *   measured E and sigma_t against the micro->macro relation the scene uses
 *   (docs/MODEL.md section 4), at the scene's E and across the paper's range
 *   of bond stiffness kbar_n = 1e3 ... 1.5e6 N/m.
 * weak-layer: GSL Brent root finding of the WL bond strength such that the
 *   compressive strength (loading angle 0) equals weak_layer.compressive_strength,
 *   and of the interface strength factor such that the tensile strength
 *   (angle 180) equals weak_layer.tensile_strength; then the failure envelope
 *   at angles 0..180 and a check that it scales linearly with the strengths.
 * Both write calibration.json, CSV curves and a gnuplot PNG into DIR.
 */
#ifndef SNOWDEM_CALIBRATE_H
#define SNOWDEM_CALIBRATE_H

#include "params.h"

typedef struct {
    int slab_nx, slab_ny;   /* slab sample size in grains */
    int wl_triangles;       /* triangles in the weak-layer sample */
    double angle_step_deg;  /* envelope sampling (<= 15) */
    int range;              /* slab: also test across the kbar_n range */
    const char *scene_path;
} CalibrateOptions;

void calibrate_defaults(CalibrateOptions *o);
int calibrate_slab(const Params *p, const CalibrateOptions *o, const char *dir);
int calibrate_weak_layer(const Params *p, const CalibrateOptions *o, const char *dir);

#endif
