/* caaml.h -- owns reading CAAML v6 snow profiles (the IACS SnowProfile schema,
 * http://caaml.org/Schemas/SnowProfileIACS/v6.0.x, as SnowPilot, niViz and
 * the warning services write it) with libxml2: the slope, the layers' depths,
 * thicknesses and densities, and every propagation saw test; and the slab's
 * density above a failure layer, interpolated between the samples.
 *
 * What is read (local names; elements are matched by name *and* by the
 * document's CAAML v6 namespace, so both the prefixed form <caaml:Layer> and
 * the default-namespace form <Layer xmlns="..."> work, and the form of some
 * SnowPilot exports, <SnowProfile xmlns:caaml="..."> with unprefixed elements
 * in no namespace):
 *
 *   SnowProfile                              the root; its namespace exactly
 *                                            http://caaml.org/Schemas/SnowProfileIACS/v6.0.N
 *     locRef/validSlopeAngle/SlopeAnglePosition[@uom=deg]/position   slope (deg), optional
 *     snowProfileResultsOf/SnowProfileMeasurements[@dir]             "top down" (default) only
 *       stratProfile/Layer: depthTop, thickness, density (optional)
 *       densityProfile/Layer: depthTop, thickness (optional: a sample at one depth), density
 *       stbTests/PropSawTest: failedOn/Layer/depthTop (+ thickness), failedOn/Results/
 *                            fracturePropagation (End, SF, Arr), cutLength, columnLength;
 *                            or noFailure
 *
 * Lengths carry uom "cm", "m" or "mm" (anything else is refused); densities
 * "kgm-3"; the slope "deg".  Depths are measured top down from the snow
 * surface, vertically (the convention of SnowPilot and niViz: a pit wall is
 * vertical), so a slope-normal slab thickness is depth * cos(slope).
 *
 * Hostile files: the file is read whole if it is a regular file of at most
 * CAAML_MAX_BYTES and not compressed (gzip, xz, bzip2, zstd, zip: refused;
 * libxml2 would inflate a gzip file without bound), parsed from memory with
 * no network and no entity substitution, and refused if it has a DOCTYPE
 * (no CAAML profile has one; its entities are never expanded); libxml2's
 * messages are collected, the first one reported, none printed.  A value's
 * text is read whole (at most CAAML_MAX_TEXT characters, else refused: never
 * cut) and must be only text; numbers are plain decimals >= 0 ("25", "0.45",
 * "4.5e1": no sign, no hexadecimal, no inf or nan, nothing after them, no
 * subnormal); results are exactly End, SF or Arr.  Layers must not overlap;
 * the stratProfile's must not leave a gap between two layers (the density
 * samples may).
 *
 * Every refusal is one message "FILE:LINE: element NAME: why" (or "FILE: ..."
 * when the file is not XML or not a CAAML v6 snow profile); the checks:
 * lengths positive (depths >= 0) and at most 50 m, densities in (0, 917]
 * kg/m^3, the slope in [0, 90) deg, a cut shorter than its column.
 */
#ifndef SNOWDEM_CAAML_H
#define SNOWDEM_CAAML_H

#include <stddef.h>

#define CAAML_MAX_BYTES (1 << 20)   /* a profile is kilobytes; a file above 1 MiB is refused (its tree
                                     * could take 50 times its size) */
#define CAAML_MAX_TEXT 1024         /* characters of one value's text, at most */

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

/* The slab's density above a failure layer at `depth` m (vertical), and
 * where it came from.  The samples are the densityProfile's layers where it
 * has any, else the stratProfile's layers that give a density.  Between two
 * samples the density is linear in depth (from the bottom of the upper to
 * the top of the lower); above the first and below the last it is theirs;
 * within a sample it is the sample's.  `fill` (kg/m^3) is used only when
 * the profile gives no density at all (NaN: then refused with a message).
 * Nonzero with the message. */
typedef struct {
    double rho;                 /* mean over [0, depth] (kg/m^3) */
    const char *source;         /* "densityProfile", "stratProfile" or "--density" */
    int n_samples;              /* density values of the profile used */
    double measured_m;          /* of the depth: inside samples, */
    double interpolated_m;      /* between two samples, */
    double extrapolated_m;      /* above the first or below the last (or all of it, --density) */
} CaamlDensity;
int caaml_slab_density_info(const CaamlProfile *p, double depth, double fill, CaamlDensity *d, char *err, size_t len);
/* Its rho alone (the interface src/advise uses). */
int caaml_slab_density(const CaamlProfile *p, double depth, double fill, double *rho, char *err, size_t len);

/* The value of --test (pst advise, pst run): which PST of the profile, 1 ..
 * 1000.  Nonzero with the message in err otherwise. */
int caaml_test_option(const char *text, int *test, char *err, size_t len);

#endif
