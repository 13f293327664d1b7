# fig8_markers.gp -- the slab's displacement at four surface markers against
# time (after Fig. 8 of Gaume et al. 2015).
#
# Input : DIR/markers.csv, header "x_m,t_s,dy_m,dx_m", one row per marker per
#         output time (a marker is known by its rest x_m; dy_m > 0 when the
#         slab drops toward the substratum, m, the field convention).
# Output: DIR/fig8_markers.png (200 dpi) and .pdf, 8.5 x 6.5 cm (one column).
# Usage : gnuplot -e "dir='runs/default'" plots/fig8_markers.gp
#         optional: t_onset (s: a dotted line at the onset), h_c (m: the
#         collapse height as a dashed line)
#
# The markers are those nearest to 25, 50, 75 and 95 % of the largest marker
# x (0.5, 1.0, 1.5, 1.9 m on a 2 m column), the key gives their x.

here = (strstrt(ARG0, "/") > 0) ? system("dirname '" . ARG0 . "'") . "/" : ""
load here . "style.gp"
if (!exists("dir")) dir = "."
infile  = dir . "/markers.csv"
outbase = dir . "/fig8_markers"
set datafile separator comma
set datafile missing NaN

stats infile skip 1 using 1:2 nooutput
if (!exists("STATS_records") || STATS_records < 1) {
    print "fig8_markers.gp: no marker data in " . infile
    exit status 1
}
xmax = STATS_max_x
tmax = STATS_max_y

# for each target fraction the marker x nearest to it, and a selection
# tolerance of half the distance to its nearest other marker (at most 2 cm)
array frac[4] = [0.25, 0.50, 0.75, 0.95]
array xm[4]
array tol[4]
do for [k=1:4] {
    target = frac[k] * xmax
    best = 1e30
    stats infile skip 1 using (best = (abs($1 - target) < abs(best - target)) ? $1 : best) nooutput
    xm[k] = best
    gap = 1e30
    stats infile skip 1 using (d = abs($1 - best), gap = (d > 1e-9 && d < gap) ? d : gap) nooutput
    tol[k] = (gap / 2 < 0.02) ? gap / 2 : 0.02
}
# the displacement range of the four markers drawn
sel(x) = (abs(x - xm[1]) < tol[1] || abs(x - xm[2]) < tol[2] || abs(x - xm[3]) < tol[3] || abs(x - xm[4]) < tol[4])
stats infile skip 1 using (sel($1) ? 100 * $3 : NaN) nooutput
ylo = STATS_min; yhi = STATS_max
have_hc = exists("h_c") && h_c == h_c && h_c > 0
if (have_hc && 100 * h_c > yhi) { yhi = 100 * h_c }
span = yhi - ylo
span = span > 0 ? span : 1

W = 8.5; H = 6.5
do for [fmt in "png pdf"] {
    eval terminal(fmt, W, H, outbase)
    eval style_axes
    set lmargin at screen 1.35 / W
    set rmargin at screen (W - 0.45) / W
    set bmargin at screen 1.1 / H
    set tmargin at screen (H - 0.2) / H
    eval xtitle(1, "t (s)", 0.5 * (1.35 + W - 0.45), 0.28, W, H)
    eval ytitle(2, "Δy, toward the substratum (cm)", 0.3, 0.5 * (H + 0.9), W, H)
    set xrange [0:tmax]
    set xtics nice_step(tmax, 6)
    set yrange [ylo - 0.04 * span : yhi + 0.06 * span]
    set ytics nice_step(span, 6)
    set key bottom right Left reverse samplen 1.5 spacing 1.0
    unset arrow
    if (exists("t_onset")) {
        set arrow 1 from first t_onset, graph 0 to first t_onset, graph 1 nohead dt 3 lw 1 lc rgb c_grey back
        set label 3 "onset" at first t_onset, graph 0.96 right offset -0.3, 0 font ",7" tc rgb "#555555"
    }
    if (have_hc) {
        set arrow 2 from graph 0, first 100 * h_c to graph 1, first 100 * h_c nohead dt 2 lw 1 lc rgb c_grey back
        set label 4 sprintf("h_c = %.2f cm", 100 * h_c) at graph 0.02, first 100 * h_c left offset 0, 0.45 font ",7" tc rgb "#555555"
    }
    plot for [k=1:4] infile skip 1 using 2:((abs($1 - xm[k]) < tol[k]) ? 100 * $3 : NaN) \
         with lines lw 1.4 lc rgb okabe[k] title sprintf("x = %.2f m", xm[k])
    unset label
    unset output
}
