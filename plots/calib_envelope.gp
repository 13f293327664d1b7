# calib_envelope.gp -- failure envelope of the weak layer from the mixed-mode
# virtual tests of `pst calibrate weak-layer` (after Fig. 6 of Gaume et al. 2015).
#
# Input : DIR/envelope.csv, header
#         "angle_deg,normal_pa,shear_pa,peak_pa,displacement_at_peak_m": one row
#         per loading angle (0 = compression, 90 = shear, 180 = tension); the
#         normal stress at failure is positive in compression.
#         DIR/curves.csv (optional), header
#         "angle_deg,displacement_m,resisting_pa,normal_pa,shear_pa": the loading
#         curves; if present, a second panel shows the resisting stress against
#         the plate displacement at 0, 45, 90, 135 and 180 degrees (those of
#         them that the file holds).
# Output: DIR/calib_envelope.png (terminal pngcairo; 900 x 650 with the
#         envelope alone, 1600 x 650 with the second panel).
# Usage : gnuplot -e "dir='/tmp/cal_w'" plots/calib_envelope.gp
#
# Left panel: shear stress at failure versus normal stress at failure, each
# point labelled with its loading angle, the points joined in angle order,
# axes through zero; sigma_c^WL (angle 0) and sigma_t^WL (angle 180) are
# marked on the normal axis.

if (!exists("dir")) dir = "."
infile  = dir . "/envelope.csv"
curfile = dir . "/curves.csv"
outfile = dir . "/calib_envelope.png"

set encoding utf8
set datafile separator comma

stats infile skip 1 using 2:3 nooutput
if (!exists("STATS_records") || STATS_records < 1) {
    print "calib_envelope.gp: no data in " . infile
    exit status 1
}
nmin = STATS_min_x
nmax = STATS_max_x
smax = STATS_max_y

# the end points of the envelope: normal stress at angle 0 and at 180 degrees
stats infile skip 1 using (abs($1) < 1e-6 ? $2 : NaN) nooutput
sigc = STATS_records > 0 ? STATS_max : NaN
stats infile skip 1 using (abs($1 - 180) < 1e-6 ? $2 : NaN) nooutput
sigt = STATS_records > 0 ? STATS_min : NaN

have_curves = system('test -r "' . curfile . '" && echo 1 || echo 0') + 0

if (have_curves) {
    set terminal pngcairo size 1600,650 enhanced font "Sans,11"
} else {
    set terminal pngcairo size 900,650 enhanced font "Sans,11"
}
set output outfile
if (have_curves) {
    set multiplot layout 1,2 title "Weak-layer failure envelope (mixed-mode tests)" font "Sans,13"
    set title "failure envelope"
} else {
    set title "Weak-layer failure envelope (mixed-mode tests)"
}

# ---- panel 1: envelope --------------------------------------------------------
span = nmax - nmin
set xrange [nmin - 0.12 * span : nmax + 0.12 * span]
set yrange [-0.25 * smax : 1.3 * smax]
set xlabel "normal stress at failure σ_n (Pa; compression > 0, tension < 0)"
set ylabel "shear stress at failure τ (Pa)"
set xzeroaxis lt -1 lw 1.2
set yzeroaxis lt -1 lw 1.2
set grid lc rgb "#e0e0e0"
set key top left box opaque reverse Left width 1

if (sigc == sigc) {
    set label 11 sprintf("σ_c^{WL} = %.0f Pa", sigc) at first sigc, first 0 center offset 0, -1.6 tc rgb "#2e6da4"
}
if (sigt == sigt) {
    set label 12 sprintf("σ_t^{WL} = %.0f Pa", -sigt) at first sigt, first 0 center offset 0, -1.6 tc rgb "#c0392b"
}

plot infile skip 1 using 2:3 with linespoints lw 2 pt 7 ps 1.2 lc rgb "#333333" title "peak stress at each loading angle", \
     infile skip 1 using 2:3:(sprintf("%g°", $1)) with labels offset 0, 1.1 font "Sans,10" notitle, \
     infile skip 1 using (abs($1) < 1e-6 ? $2 : NaN):3 with points pt 7 ps 2.2 lc rgb "#2e6da4" notitle, \
     infile skip 1 using (abs($1 - 180) < 1e-6 ? $2 : NaN):3 with points pt 7 ps 2.2 lc rgb "#c0392b" notitle

# ---- panel 2: loading curves ----------------------------------------------------
if (have_curves) {
    unset label 11
    unset label 12
    set title "loading curves"
    set autoscale xy
    set xrange [0:*]
    set yrange [*:*]
    set offsets 0, 0, graph 0.05, 0
    set xlabel "plate displacement along the loading direction (µm)"
    set ylabel "resisting stress (Pa)"
    set key top left box opaque reverse Left width 1 title "loading angle"
    array ang[5] = [0, 45, 90, 135, 180]
    array col[5] = ["#2e6da4", "#27ae60", "#8e44ad", "#e67e22", "#c0392b"]
    plot for [k=1:5] curfile skip 1 using (abs($1 - ang[k]) < 1e-6 ? $2 * 1e6 : NaN):3 \
             with lines lw 2 lc rgb col[k] title sprintf("%g°", ang[k])
    unset multiplot
}
unset output
