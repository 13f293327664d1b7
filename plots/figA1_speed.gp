# figA1_speed.gp -- crack propagation speed versus displacement threshold, with
# the crack-tip position x(t) in an inset (after Fig. A1 of Gaume et al. 2015;
# method of van Herwijnen and Jamieson 2005, see analysis/crack_speed.c).
#
# Input : DIR/crack_speed.csv, one row per threshold, ascending thresholds:
#             threshold_m,speed_mps,r2,n_fit,plateau
#         threshold_m  displacement threshold s (m, > 0)
#         speed_mps    c(s), slope of the fit of x_s(t) (m/s); "nan" when the
#                      threshold gives no usable fit
#         r2           coefficient of determination of that fit ("nan" if none)
#         n_fit        number of points in the fit (0 if none)
#         plateau      1 if the threshold belongs to the plateau (the
#                      thresholds averaged into the reported speed), else 0
#         e.g.  0.0018,19.98,0.99991,25,1
#
#         DIR/crack_tip.csv, long format, one row per threshold per sample time:
#             t_s,threshold_m,x_m
#         t_s          sample time (s)
#         threshold_m  the threshold s (m), written exactly as in crack_speed.csv
#                      (same printf format), so rows can be matched to it
#         x_m          crack-tip position x_s(t) (m): the furthest marker whose
#                      displacement exceeds s; "nan" while no marker does
#                      (such rows may also be left out)
#         e.g.  0.215,0.0018,0.65
#
#         Both files: comma-separated, one header line exactly as above, no
#         comment lines, numbers in C printf %g/%.6g style.
# Output: DIR/figA1_speed.png (900 x 650, terminal pngcairo).
# Usage : gnuplot -e "dir='runs/default'" plots/figA1_speed.gp
#
# Main panel: c(s) in m/s versus s in mm; open circles for every threshold
# with a fit, filled circles for the plateau thresholds, a horizontal line at
# their mean (value and standard deviation in the key).  Inset: x(t) for the
# lowest (s1), middle (s2) and highest (s3) plateau thresholds, drawn as steps
# from the first exceedance to shortly after the highest one reaches its
# furthest marker.  Without any plateau row the main panel is drawn alone
# (with a note when no threshold has a fit).

if (!exists("dir")) dir = "."
fspeed  = dir . "/crack_speed.csv"
ftip    = dir . "/crack_tip.csv"
outfile = dir . "/figA1_speed.png"

set encoding utf8
set datafile separator comma

# ---- thresholds and plateau -------------------------------------------------
stats fspeed skip 1 using (1e3 * $1) nooutput
if (!exists("STATS_records") || STATS_records < 1) {
    print "figA1_speed.gp: no threshold rows in " . fspeed
    exit status 1
}
smax_mm = STATS_max

n_fit = 0
stats fspeed skip 1 using (n_fit = n_fit + ($4 > 0 && $2 == $2), 0) nooutput
cmax = 1.0
if (n_fit > 0) {
    stats fspeed skip 1 using (($4 > 0) ? $2 : NaN) nooutput
    cmax = STATS_max
}

n_plat = 0
stats fspeed skip 1 using (n_plat = n_plat + ($5 == 1 && $2 == $2), 0) nooutput
if (n_plat > 0) {
    stats fspeed skip 1 using (($5 == 1 && $2 == $2) ? $2 : NaN) nooutput
    c_mean = STATS_mean
    c_std  = (STATS_records > 1) ? STATS_ssd : 0.0
    # s1, s2, s3: lowest, middle and highest plateau thresholds (m)
    k_mid = int((n_plat + 1) / 2)
    cnt = 0
    s1 = NaN; s2 = NaN; s3 = NaN
    stats fspeed skip 1 using (($5 == 1 && $2 == $2) ? \
        (cnt = cnt + 1, s1 = (cnt == 1) ? $1 : s1, s2 = (cnt == k_mid) ? $1 : s2, s3 = $1, 0) : 0) nooutput
} else {
    print "figA1_speed.gp: no plateau in " . fspeed . "; drawing c(s) only"
}

# ---- inset time range from the tip series ------------------------------------
same(a, b) = abs(a - b) <= 1e-6 * abs(b) + 1e-12
have_tips = 0
if (n_plat > 0) {
    stats ftip skip 1 using ((same($2, s1) && $3 == $3) ? $1 : NaN) nooutput
    if (STATS_records > 0) {
        have_tips = 1
        t_first = STATS_min
        stats ftip skip 1 using ((same($2, s3) && $3 == $3) ? $3 : NaN) nooutput
        x_far = STATS_max
        stats ftip skip 1 using ((same($2, s3) && $3 >= x_far - 1e-9) ? $1 : NaN) nooutput
        t_reach = STATS_min
        t_span = (t_reach > t_first) ? t_reach - t_first : 0.01
        t_lo = t_first - 0.15 * t_span
        t_hi = t_reach + 0.25 * t_span
    } else {
        print "figA1_speed.gp: no tip positions for the plateau thresholds in " . ftip
    }
}

# ---- drawing ---------------------------------------------------------------------
set terminal pngcairo size 900,650 enhanced font "Sans,12"
set output outfile
set multiplot

set title "Crack propagation speed versus displacement threshold (Fig. A1)"
set xlabel "displacement threshold s (mm)"
set ylabel "c (m/s)"
set xrange [0 : 1.1 * smax_mm]
set yrange [0 : 2.1 * cmax]
set grid
set mxtics
set mytics
set key top left box opaque width -3 font ",11"
set datafile missing NaN

if (n_plat > 0) {
    set label 1 "s_1" at first 1e3 * s1, first c_mean center offset 0, 1.6 front
    set label 2 "s_2" at first 1e3 * s2, first c_mean center offset 0, 1.6 front
    set label 3 "s_3" at first 1e3 * s3, first c_mean center offset 0, 1.6 front
    plot c_mean with lines lw 2 lc rgb "#d62728" dt 2 \
             title sprintf("plateau mean c = %.1f ± %.2f m/s", c_mean, c_std), \
         fspeed skip 1 using (1e3 * $1):(($4 > 0) ? $2 : NaN) \
             with points pt 6 ps 1.6 lc rgb "#1f77b4" title "c(s)", \
         fspeed skip 1 using (1e3 * $1):(($5 == 1 && $4 > 0) ? $2 : NaN) \
             with points pt 7 ps 1.6 lc rgb "#d62728" title "plateau thresholds"
} else {
    if (n_fit == 0) {
        set label 4 "no threshold gave a usable fit" at graph 0.5, 0.5 center front
        unset key
    }
    plot fspeed skip 1 using (1e3 * $1):(($4 > 0) ? $2 : NaN) \
             with points pt 6 ps 1.6 lc rgb "#1f77b4" title "c(s) (no plateau)"
}
unset label

# ---- inset: x(t) for s1, s2, s3 ------------------------------------------------------
if (have_tips) {
    set origin 0.56, 0.50
    set size 0.41, 0.39
    set object 1 rectangle from screen 0.56, 0.50 to screen 0.97, 0.89 \
        behind fillcolor rgb "white" fillstyle solid 1.0 border lc rgb "gray40"
    unset title
    set xlabel "t (s)" offset 0, 0.5
    set ylabel "x (m)" offset 1.5, 0
    set xrange [t_lo : t_hi]
    set yrange [*:*]
    set autoscale y
    set xtics font ",10"
    set ytics font ",10"
    unset mxtics
    unset mytics
    set key at graph 0.03, 0.97 left top Left reverse font ",10" nobox noopaque samplen 2
    array sk[3] = [s1, s2, s3]
    array col[3] = ["#2ca02c", "#9467bd", "#ff7f0e"]
    plot for [k=1:3] ftip skip 1 using 1:(same($2, sk[k]) ? $3 : NaN) \
        with steps lw 2 lc rgb col[k] title sprintf("s_%d = %.1f mm", k, 1e3 * sk[k])
    unset object 1
}

unset multiplot
unset output
