# fig8_markers.gp -- slab displacement at four surface markers versus time
# (after Fig. 8 of Gaume et al. 2015).
#
# Input : DIR/markers.csv, header "x_m,t_s,dy_m,dx_m", long format (one row per
#         marker per output time; a marker is identified by its x_m; dy_m > 0
#         when the slab drops toward the substratum, m).
# Output: DIR/fig8_markers.png (900 x 600, terminal pngcairo).
# Usage : gnuplot -e "dir='runs/default'" plots/fig8_markers.gp
#
# The four markers are those present in the file nearest to 25, 50, 75 and
# 95 % of the largest marker x (0.5, 1.0, 1.5, 1.9 m for a 2 m column).

if (!exists("dir")) dir = "."
infile  = dir . "/markers.csv"
outfile = dir . "/fig8_markers.png"

set encoding utf8
set datafile separator comma
set datafile missing NaN   # a computed NaN skips the row without breaking the line

# largest marker x
stats infile skip 1 using 1 nooutput
if (!exists("STATS_records") || STATS_records < 1) {
    print "fig8_markers.gp: no marker data in " . infile
    exit status 1
}
xmax = STATS_max

# For each target fraction, the marker x nearest to it, and a selection
# tolerance of half the distance to its nearest distinct neighbour (markers are
# ~0.05 m apart), capped at 0.02 m.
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

set terminal pngcairo size 900,600 enhanced font "Sans,12"
set output outfile
set title "Slab displacement at the surface markers (Fig. 8)"
set xlabel "t (s)"
set ylabel "Δy (cm)"
set key bottom right box opaque
set autoscale yfix
set offsets graph 0, 0, 0.05, 0.05
set grid
set mxtics
set mytics

# rows of the other markers give NaN (missing) and are skipped
plot for [k=1:4] infile skip 1 \
     using 2:((abs($1 - xm[k]) < tol[k]) ? 100 * $3 : NaN) \
     with lines lw 2 title sprintf("x = %.2f m", xm[k])

unset output
