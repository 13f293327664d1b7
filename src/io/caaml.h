/* caaml.h -- owns reading CAAML v6 snow profiles (the IACS SnowProfile schema,
 * http://caaml.org/Schemas/SnowProfileIACS/v6.0.x, as SnowPilot, niViz and
 * the warning services write it) with libxml2: the slope, the layers' depths,
 * thicknesses and densities, and every propagation saw test.
 *
 * What is read (local names; elements are matched by name *and* by the
 * document's CAAML v6 namespace, so both the prefixed form <caaml:Layer> and
 * the default-namespace form <Layer xmlns="..."> work):
 *
 *   SnowProfile                              the root; its namespace must begin with
 *                                            http://caaml.org/Schemas/SnowProfileIACS/v6
 *     locRef/validSlopeAngle/SlopeAnglePosition[@uom=deg]/position   slope (deg), optional
 *     snowProfileResultsOf/SnowProfileMeasurements[@dir]             "top down" (default) only
 *       stratProfile/Layer: depthTop, thickness, density (optional)
 *       densityProfile/Layer: depthTop, thickness, density
 *       stbTests/PropSawTest: failedOn/Layer/depthTop (+ thickness), failedOn/Results/
 *                            fracturePropagation (End, SF, Arr), cutLength, columnLength;
 *                            or noFailure
 *
 * Lengths carry uom "cm", "m" or "mm" (anything else is refused); densities
 * "kgm-3"; the slope "deg".  Depths are measured top down from the snow
 * surface, vertically (the convention of SnowPilot and niViz: a pit wall is
 * vertical), so a slope-normal slab thickness is depth * cos(slope).
 *
 * Every refusal is one message "FILE:LINE: element NAME: why" (or "FILE: ..."
 * when the file is not XML or not a CAAML v6 snow profile); the checks:
 * lengths positive (depths >= 0) and below 50 m, densities in (0, 917]
 * kg/m^3, the slope in [0, 90) deg, a cut shorter than its column.
 */
#ifndef SNOWDEM_CAAML_H
#define SNOWDEM_CAAML_H

#include <stddef.h>

typedef struct {
    double depth_top_m, thickness_m;
    double density_kg_m3;               /* NaN where the layer gives none */
    int line;
} CaamlLayer;

typedef struct {
    int line;                           /* of the PropSawTest element */
    int failed;                         /* 0: noFailure (no result to compare) */
    double depth_top_m;                 /* top of the failure layer (vertical) */
    double wl_thickness_m;              /* the failure layer's thickness; NaN if not given */
    double cut_length_m, column_length_m;
    int outcome;                        /* OUTCOME_END, _SF, _ARR (analysis/outcome.h) */
} CaamlPst;

typedef struct {
    char path[1024];
    double slope_deg;                   /* NaN when the profile gives none */
    int n_layer, n_density;
    CaamlLayer *layer;                  /* stratProfile, top down */
    CaamlLayer *density;                /* densityProfile */
    int n_pst;
    CaamlPst *pst;                      /* in document order; test N is pst[N - 1] */
} CaamlProfile;

/* Reads and checks PATH; nonzero with one message on error. */
int caaml_read(const char *path, CaamlProfile *p, char *err, size_t len);
void caaml_free(CaamlProfile *p);

/* The slab's mean density over the top `depth` m (vertical), weighted by
 * thickness: the densityProfile's layers where it has any, else the
 * stratProfile's.  A part of the slab with no density takes `fill` (kg/m^3;
 * NaN: refused with a message naming the layer, or the depths no layer
 * covers).  Nonzero with the message. */
int caaml_slab_density(const CaamlProfile *p, double depth, double fill, double *rho, char *err, size_t len);

/* The value of --test (pst advise, pst run): which PST of the profile, 1 ..
 * 1000.  Nonzero with the message in err otherwise. */
int caaml_test_option(const char *text, int *test, char *err, size_t len);

#endif
