# calib_envelope.gp -- the weak layer's failure envelope from the mixed-mode
# virtual tests of `pst calibrate weak-layer`, and their loading curves
# (after Fig. 6 of Gaume et al. 2015).
#
# Input : DIR/envelope.csv, header
#         "angle_deg,normal_pa,shear_pa,peak_pa,displacement_at_peak_m,...":
#         one row per loading angle (0 = compression, 90 = shear, 180 =
#         tension); the normal stress at failure is positive in compression.
#         DIR/curves.csv (optional), header
#         "angle_deg,displacement_m,resisting_pa,normal_pa,shear_pa": the
#         loading curves; (b) shows those at 0, 45, 90, 135 and 180 degrees.
# Output: DIR/calib_envelope.png (200 dpi) and .pdf: 17 x 7.5 cm with the
#         curves, 8.5 x 7.5 cm without.
# Usage : gnuplot -e "dir='/tmp/cal_w'" plots/calib_envelope.gp
#
# (a) shear against normal stress at failure, the points joined in angle
# order; every 30 degrees labelled (but 150, on top of 165 and 180), away
# from the envelope's middle;
# sigma_c^WL (0 degrees) and sigma_t^WL (180 degrees) marked.  (b) resisting
# stress against plate displacement (mm).

here = (strstrt(ARG0, "/") > 0) ? system("dirname '" . ARG0 . "'") . "/" : ""
load here . "style.gp"
if (!exists("dir")) dir = "."
infile  = dir . "/envelope.csv"
curfile = dir . "/curves.csv"
outbase = dir . "/calib_envelope"
set datafile separator comma

stats infile skip 1 using 2:3 nooutput
if (!exists("STATS_records") || STATS_records < 1) {
    print "calib_envelope.gp: no data in " . infile
    exit status 1
}
nmin = STATS_min_x; nmax = STATS_max_x
smin = STATS_min_y < 0 ? STATS_min_y : 0; smax = STATS_max_y
cx = STATS_mean_x; cy = STATS_mean_y
stats infile skip 1 using (abs($1) < 1e-6 ? $2 : NaN) nooutput
sigc = STATS_records > 0 ? STATS_max : NaN
stats infile skip 1 using (abs($1 - 180) < 1e-6 ? $2 : NaN) nooutput
sigt = STATS_records > 0 ? STATS_min : NaN
have_curves = readable(curfile)
array ang[5] = [0, 45, 90, 135, 180]
drawn(a) = (abs(a) < 1e-6 || abs(a - 45) < 1e-6 || abs(a - 90) < 1e-6 || abs(a - 135) < 1e-6 || abs(a - 180) < 1e-6)
if (have_curves) { stats curfile skip 1 using (drawn($1) ? 1e3 * $2 : NaN):3 nooutput; dmax = STATS_max_x; rmax = STATS_max_y }

# label positions a little away from the envelope's middle (data units)
nspan = nmax - nmin; sspan = smax - smin
dist(n, s) = sqrt(((n - cx) / nspan)**2 + ((s - cy) / sspan)**2 + 1e-12)
lx(n, s) = n + 0.075 * nspan * (n - cx) / nspan / dist(n, s)
ly(n, s) = s + 0.09 * sspan * (s - cy) / sspan / dist(n, s)
# every 30 degrees but 150 (which sits on 165 and 180 at sigma_t)
labelled(a) = (abs(a / 30.0 - floor(a / 30.0 + 0.5)) < 1e-6 && abs(a - 150) > 1e-6)

W = have_curves ? 17.0 : 8.5; H = 7.5
do for [fmt in "png pdf"] {
    eval terminal(fmt, W, H, outbase)
    eval style_axes
    set multiplot
    set bmargin at screen 1.15 / H
    set tmargin at screen (H - 0.5) / H
    # ---- (a) envelope ----------------------------------------------------------------
    set lmargin at screen 1.5 / W
    set rmargin at screen 8.1 / W
    if (have_curves) { set label 1 "(a)" at screen 0.15 / W, screen (H - 0.25) / H left }
    eval xtitle(2, "normal stress at failure σ_n (Pa), compression > 0", 4.8, 0.3, W, H)
    eval ytitle(3, "shear stress at failure τ (Pa)", 0.3, 0.5 * (H + 0.65), W, H)
    set xrange [nmin - 0.15 * nspan : nmax + 0.15 * nspan]
    set yrange [smin - 0.22 * sspan : smax + 0.15 * sspan]
    set xtics nice_step(1.3 * nspan, 6)
    set ytics nice_step(1.37 * sspan, 6)
    set xzeroaxis lt -1 lw 0.6
    set yzeroaxis lt -1 lw 0.6
    set key off
    if (sigc == sigc) { set label 11 sprintf("σ_c^{WL} = %.0f Pa (0°)", sigc) at graph 0.03, graph 0.13 left font ",7" tc rgb c_blue }
    if (sigt == sigt) { set label 12 sprintf("σ_t^{WL} = %.0f Pa (180°)", -sigt) at graph 0.03, graph 0.05 left font ",7" tc rgb c_red }
    plot infile skip 1 using 2:3 with linespoints lw 1.2 pt 7 ps 0.5 lc rgb c_black, \
         infile skip 1 using (labelled($1) ? lx($2, $3) : NaN):(ly($2, $3)):(sprintf("%g°", $1)) \
             with labels font ",7", \
         infile skip 1 using (abs($1) < 1e-6 ? $2 : NaN):3 with points pt 7 ps 0.9 lc rgb c_blue, \
         infile skip 1 using (abs($1 - 180) < 1e-6 ? $2 : NaN):3 with points pt 7 ps 0.9 lc rgb c_red
    unset label
    unset xzeroaxis; unset yzeroaxis
    # ---- (b) loading curves ---------------------------------------------------------------
    if (have_curves) {
        set label 1 "(b)" at screen 8.85 / W, screen (H - 0.25) / H left
        set lmargin at screen 10.2 / W
        set rmargin at screen (W - 0.35) / W
        eval xtitle(2, "plate displacement (mm)", 0.5 * (10.2 + W - 0.35), 0.3, W, H)
        eval ytitle(3, "resisting stress (Pa)", 9.1, 0.5 * (H + 0.65), W, H)
        set xrange [0 : dmax * 1.02]
        set yrange [0 : rmax * 1.3]
        set xtics nice_step(dmax, 6)
        set ytics nice_step(1.3 * rmax, 6)
        set key top right Left reverse samplen 1.5 title "loading angle" font ",7" maxrows 3
        plot for [k=1:5] curfile skip 1 using (abs($1 - ang[k]) < 1e-6 ? 1e3 * $2 : NaN):3 \
             with lines lw 1.2 lc rgb okabe[k] title sprintf("%g°", ang[k])
    }
    unset label
    unset multiplot
    unset output
}
