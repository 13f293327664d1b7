/* beam.h -- beam theory beside the simulation (paper Sect. 3.4, Eqs. 7, 8).
 *
 * The slab (density rho, thickness D, Young's modulus E) cantilevers over a
 * crack of length l on a slope psi:
 *   sigma_xx^th(l) = rho g l sin(psi) + 3 rho g cos(psi) l^2 / D         (Eq. 7)
 *   l_0 = (2 E D^2 h_c / (3 rho g cos psi))^(1/4)                          (Eq. 8)
 * l_0 is the crack length at which the slab touches the collapsed WL (collapse
 * height h_c); sigma_xx^m,th = sigma_xx^th(l_0); the beam-theory propagation
 * distance solves sigma_xx^th(l*) = sigma_t (GSL Brent root).
 */
#ifndef SNOWDEM_BEAM_H
#define SNOWDEM_BEAM_H

double beam_sigma_xx(double rho, double D, double psi_rad, double l);             /* Pa */
double beam_touchdown_length(double E, double D, double hc, double rho, double psi_rad); /* l_0, m */
/* Root of sigma_xx^th(l) = sigma_t on [0, l_max]; returns 0 and sets *l,
 * or 1 when sigma_xx^th(l_max) < sigma_t (no fracture within l_max; *l = INFINITY). */
int beam_propagation_distance(double rho, double D, double psi_rad, double sigma_t, double l_max, double *l);
double elastic_wave_speed(double E, double rho);
/* Eq. 7-8 on a compliant layer: the slab on a Winkler foundation of stiffness
 * k (Pa/m) touches down (free-end drop h_c) at a cut *l_touch (m, may be
 * NULL); returns the largest surface tension then (Pa), NAN for bad input. */
double beam_compliant_sigma_xx(double rho, double D, double psi_rad, double E, double k, double hc, double *l_touch);                                   /* m/s */

#endif
