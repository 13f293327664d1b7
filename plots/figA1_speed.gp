# figA1_speed.gp -- the crack speed of the Appendix-A method: the crack-tip
# position x_s(t) for the plateau thresholds, and the speed c(s) against the
# displacement threshold s (after Fig. A1 of Gaume et al. 2015; method of van
# Herwijnen and Jamieson 2005, analysis/crack_speed.c).
#
# Input : DIR/crack_speed.csv, one row per threshold, ascending:
#             threshold_m,speed_mps,r2,n_fit,plateau
#         (speed "nan" and n_fit 0 when a threshold gives no fit; plateau 1
#         for the thresholds averaged into the reported speed);
#         DIR/crack_tip.csv, one row per threshold per marker time:
#             t_s,threshold_m,x_m
#         (x_m: the furthest marker whose displacement exceeds s, "nan" while
#         none does; the threshold printed exactly as in crack_speed.csv).
# Output: DIR/figA1_speed.png (200 dpi) and .pdf, 17 x 7 cm:
#   (a) x_s(t) of the lowest, middle and highest plateau thresholds, from the
#       first exceedance to the front's arrival, each with its c(s);
#   (b) c(s) for every threshold with a fit (plateau filled), the plateau mean
#       as a dashed line with its standard deviation as a band.
#   Without a plateau (b) alone is drawn, with a note; without any fit, the
#   note alone: the figure is always written.
# Usage : gnuplot -e "dir='runs/default'" plots/figA1_speed.gp

here = (strstrt(ARG0, "/") > 0) ? system("dirname '" . ARG0 . "'") . "/" : ""
load here . "style.gp"
if (!exists("dir")) dir = "."
fspeed  = dir . "/crack_speed.csv"
ftip    = dir . "/crack_tip.csv"
outbase = dir . "/figA1_speed"
set datafile separator comma
set datafile missing NaN

if (!readable(fspeed)) { print "figA1_speed.gp: no " . fspeed; exit status 1 }
stats fspeed skip 1 using (1e3 * $1) nooutput
n_thr = STATS_records
smax_mm = (n_thr > 0) ? STATS_max : 1.0
ok(c, n) = (n > 0 && c == c && abs(c) < 1e300) ? c : NaN
n_fit = 0; n_plat = 0
stats fspeed skip 1 using (n_fit = n_fit + (ok($2, $4) == ok($2, $4)), n_plat = n_plat + ($5 == 1 && ok($2, $4) == ok($2, $4)), 0) nooutput
cmax = 1.0; c_mean = NaN; c_std = 0.0
if (n_fit > 0) { stats fspeed skip 1 using (ok($2, $4)) nooutput; cmax = STATS_max }
array SK[3]; array CK[3]
have_tips = 0
if (n_plat > 0) {
    stats fspeed skip 1 using (($5 == 1) ? ok($2, $4) : NaN) nooutput
    c_mean = STATS_mean; c_std = (STATS_records > 1) ? STATS_ssd : 0.0
    k_mid = int((n_plat + 1) / 2); cnt = 0
    stats fspeed skip 1 using (($5 == 1 && ok($2, $4) == ok($2, $4)) ? (cnt = cnt + 1, \
        SK[1] = (cnt == 1) ? $1 : SK[1], CK[1] = (cnt == 1) ? $2 : CK[1], \
        SK[2] = (cnt == k_mid) ? $1 : SK[2], CK[2] = (cnt == k_mid) ? $2 : CK[2], SK[3] = $1, CK[3] = $2, 0) : 0) nooutput
    same(a, b) = abs(a - b) <= 1e-6 * abs(b) + 1e-12
    if (readable(ftip)) {
        undefine STATS_*
        stats ftip skip 1 using ((same($2, SK[1]) && $3 == $3) ? $1 : NaN) nooutput
        if (exists("STATS_records") && STATS_records > 0) {
            have_tips = 1
            t_first = STATS_min
            stats ftip skip 1 using ((same($2, SK[3]) && $3 == $3) ? $3 : NaN) nooutput
            x_far = STATS_max
            stats ftip skip 1 using ((same($2, SK[3]) && $3 >= x_far - 1e-9) ? $1 : NaN) nooutput
            t_reach = STATS_min
            stats ftip skip 1 using ((same($2, SK[1]) || same($2, SK[3])) && $3 == $3 ? $3 : NaN) nooutput
            x_lo = STATS_min; x_hi = STATS_max
            t_span = (t_reach > t_first) ? t_reach - t_first : 0.01
            t_lo = t_first - 0.08 * t_span; t_hi = t_reach + 0.12 * t_span
        }
    }
}

W = 17.0; H = 7.0
do for [fmt in "png pdf"] {
    eval terminal(fmt, W, H, outbase)
    eval style_axes
    set multiplot
    set bmargin at screen 1.35 / H
    set tmargin at screen (H - 0.8) / H
    # ---- (a) the crack tip's run --------------------------------------------------
    if (have_tips) {
        set lmargin at screen 1.6 / W
        set rmargin at screen 8.0 / W
        set label 1 "(a)" at screen 0.2 / W, screen (H - 0.35) / H left
        set xrange [t_lo:t_hi]
        set xtics nice_step(t_hi - t_lo, 5)
        set yrange [x_lo - 0.05 * (x_hi - x_lo) : x_hi + 0.4 * (x_hi - x_lo)]   # room for the key above the curves
        set ytics nice_step(x_hi - x_lo, 5)
        unset xlabel; unset ylabel
        eval xtitle(4, "t (s)", 4.8, 0.3, W, H)
        eval ytitle(5, "crack tip x_s (m)", 0.3, 0.5 * (H + 0.45), W, H)
        set key top left Left reverse samplen 1.5
        plot for [k=1:3] ftip skip 1 using 1:(same($2, SK[k]) ? $3 : NaN) with steps lw 1.4 lc rgb okabe[k] \
            title sprintf("s_%d = %.1f mm: c = %.1f m/s", k, 1e3 * SK[k], CK[k])
        unset label
        set lmargin at screen 9.9 / W
        set label 2 "(b)" at screen 8.7 / W, screen (H - 0.35) / H left
        x0b = 9.9
    } else {
        set lmargin at screen 1.5 / W
        x0b = 1.5
    }
    # ---- (b) c(s) -----------------------------------------------------------------------
    set rmargin at screen (W - 0.3) / W
    set xrange [0 : 1.08 * smax_mm]
    set xtics nice_step(smax_mm, 6)
    set yrange [0 : 1.2 * cmax]
    set ytics nice_step(1.2 * cmax, 6)
    unset xlabel; unset ylabel
    eval xtitle(6, "displacement threshold s (mm)", 0.5 * (x0b + W - 0.3), 0.3, W, H)
    eval ytitle(7, "c(s) (m/s)", x0b - 1.1, 0.5 * (H + 0.45), W, H)
    set key bottom right Left reverse samplen 1.5
    if (n_fit == 0) { set label 3 "no threshold gave a usable fit (no collapse to time)" at graph 0.5, graph 0.5 center }
    if (n_plat == 0 && n_fit > 0) { set label 3 "no plateau of c(s): no reported speed" at graph 0.5, graph 0.9 center font ",8" }
    if (n_plat > 0) {
        set object 1 rectangle from graph 0, first c_mean - c_std to graph 1, first c_mean + c_std \
            fillcolor rgb "#FBE3D6" fillstyle solid 1.0 noborder behind
    }
    plot (n_plat > 0 ? c_mean : NaN) with lines dt 2 lw 1.2 lc rgb c_red \
             title sprintf("plateau mean %.1f ± %.1f m/s", c_mean, c_std), \
         fspeed skip 1 using (1e3 * $1):(($5 == 1) ? NaN : ok($2, $4)) with points pt 6 ps 0.9 lc rgb c_blue \
             title "c(s)", \
         fspeed skip 1 using (1e3 * $1):(($5 == 1) ? ok($2, $4) : NaN) with points pt 7 ps 0.9 lc rgb c_red \
             title "c(s), plateau"
    unset object 1
    unset label
    unset multiplot
    unset output
}
