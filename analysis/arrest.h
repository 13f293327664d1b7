/* arrest.h -- fracture arrest: the slab tensile crack and the propagation distance l*.
 *
 * Input: the slab's horizontal bonds on its square lattice, as a grid of
 * break times: t_break[iy * (nx-1) + ix] is the time (s) at which the bond
 * between columns ix and ix+1 of row iy broke (INFINITY if intact); row ny-1
 * is the top surface.  A slab fracture (outcome SF) is a column gap ix whose
 * top-row bond broke and from which a connected path of broken horizontal
 * bonds (allowing a step of one column between adjacent rows) runs down
 * through at least `depth_fraction` of the rows.  l* is the x of the top
 * bond's midpoint (distance from the left end of the column); when several
 * cracks qualify the first to open at the surface is the one reported
 * (it arrested the crack; later ones are secondary).  END: none qualifies.
 */
#ifndef SNOWDEM_ARREST_H
#define SNOWDEM_ARREST_H

enum { ARREST_END = 0, ARREST_SF = 1 };

typedef struct {
    int outcome;            /* ARREST_END or ARREST_SF */
    double l_star;          /* m, NAN for END */
    double t_fracture;      /* time the surface bond of that crack broke (s), NAN for END */
    int column;             /* ix of the crack at the surface, -1 for END */
    int n_cracks;           /* number of qualifying cracks */
} Arrest;

/* x0: x of the first slab column centre (m); pitch: column spacing 2r (m). */
Arrest arrest_detect(const double *t_break, int nx, int ny, double x0, double pitch, double depth_fraction);

#endif
