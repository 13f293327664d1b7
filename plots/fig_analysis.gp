# fig_analysis.gp -- the in-situ analysis of a run over time: the crack's
# run (saw, weak-layer front, onset, slab fracture) and the slab's surface
# stress against beam theory (analysis/insitu.c, docs/MODEL.md section 13).
#
# Input : DIR/analysis.csv, header
#         "t_s,saw_x_m,wl_front_x_m,sigma_xx_max_pa,sigma_xx_max_x_m,sigma_xx_beam_pa",
#         one row per analysis sample; the stress columns may hold "nan" (no
#         intact weak layer ahead of the front, or analysis.stress / beam off).
# Output: DIR/fig_analysis.png (200 dpi) and .pdf, 17 x 11 cm, two panels
#         sharing the time axis:
#           top    -- saw tip and weak-layer front x (m) versus t (s), the
#                     onset (a_c) and the slab fracture (l*) marked;
#           bottom -- sigma_xx^m (the largest sigma_xx of the slab's top row
#                     ahead of the front, Love stress) and sigma_xx^th(l) of
#                     beam theory (Eq. 7) at the crack length l = front x, kPa
#                     on a log axis, with the tensile strength sigma_t.
# Variables (gnuplot -e, all optional but dir): dir; sigma_t (Pa; absent or
#   inf: no line); t_onset, a_c; t_fracture, x_fracture (the first slab
#   crack); l_star (set when the outcome is SF); outcome.
# Usage : gnuplot -e "dir='runs/default'; sigma_t=1e4" plots/fig_analysis.gp

here = (strstrt(ARG0, "/") > 0) ? system("dirname '" . ARG0 . "'") . "/" : ""
load here . "style.gp"
if (!exists("dir")) dir = "."
infile  = dir . "/analysis.csv"
outbase = dir . "/fig_analysis"
set datafile separator comma
set datafile missing "nan"

stats infile skip 1 using 1 nooutput
if (!exists("STATS_records") || STATS_records < 1) {
    print "fig_analysis.gp: no analysis samples in " . infile
    exit status 1
}
tmin = 0; tmax = STATS_max
if (tmax <= tmin) tmax = tmin + 1e-3
stats infile skip 1 using 2:3 nooutput
xmin = (STATS_min_x < STATS_min_y) ? STATS_min_x : STATS_min_y
xmax = (STATS_max_x > STATS_max_y) ? STATS_max_x : STATS_max_y

# drawable stresses (kPa, > 0 for the log axis)
pos(v) = (v == v && v > 0 && v < 1e300) ? v / 1000.0 : NaN
undefine STATS_*
stats infile skip 1 using (pos($4)) nooutput
n_sim = exists("STATS_records") ? STATS_records : 0
smax = (n_sim > 0) ? STATS_max : 0
undefine STATS_*
stats infile skip 1 using (pos($6)) nooutput
n_beam = exists("STATS_records") ? STATS_records : 0
bmax = (n_beam > 0) ? STATS_max : 0
have_st = exists("sigma_t") && sigma_t == sigma_t && sigma_t > 0 && sigma_t < 1e300
st = have_st ? sigma_t / 1000.0 : 0
top = smax > bmax ? smax : bmax
top = st > top ? st : top
top = top > 0 ? 10**ceil(log10(top * 1.3)) : 1e3
bottom = 10**floor(log10(0.03 * (smax > 0 ? smax : (top / 100))))   # the bending before the onset, not the rest noise
have_onset = exists("t_onset")
have_frac = exists("t_fracture") && exists("x_fracture")
is_sf = exists("l_star")

W = 17.0; H = 11.0
style_pt = 8.5
Lm = 1.7; Rm = 0.5
Pt = 0.9      # room above each panel for its key
P1 = 3.5; Bm = 1.3; Gp = 0.2
do for [fmt in "png pdf"] {
    eval terminal(fmt, W, H, outbase)
    eval style_axes
    set multiplot
    set lmargin at screen Lm / W
    set rmargin at screen 1 - Rm / W
    set xrange [tmin:tmax]
    set xtics nice_step(tmax - tmin, 8)

    # ---- top: the crack's run -------------------------------------------------
    y1 = H - Pt
    set tmargin at screen y1 / H
    set bmargin at screen (y1 - P1) / H
    set format x ""
    unset xlabel
    unset ylabel
    set label 9 "x (m)" at screen 0.35 / W, screen (y1 - 0.5 * P1) / H center rotate by 90
    set yrange [xmin - 0.05 * (xmax - xmin) : xmax + 0.08 * (xmax - xmin)]
    set ytics nice_step(xmax - xmin, 5)
    set key at screen Lm / W, screen (y1 + 0.55) / H left top horizontal Left reverse samplen 2 width 2
    unset arrow
    if (have_onset) {
        set arrow 1 from first t_onset, graph 0 to first t_onset, graph 1 nohead dt 3 lw 1 lc rgb c_grey back
        # in the key's row, where no curve can run under it
        set label 1 sprintf("dotted: the onset at %.3f s, a_c = %.3f m", t_onset, exists("a_c") ? a_c : NaN) \
            at screen (W - Rm) / W, screen (y1 + 0.45) / H right font ",8"
    }
    fr_words = !have_frac ? "" : is_sf ? sprintf("slab fracture, l* = %.2f m", l_star) : sprintf("slab crack at %.2f m (after the collapse)", x_fracture)
    fr_right = have_frac && t_fracture > tmin + 0.55 * (tmax - tmin)
    if (have_frac && !fr_right) { set label 2 fr_words at first t_fracture, first x_fracture left offset 0.8, 0.9 font ",8" tc rgb c_red }
    if (have_frac && fr_right) { set label 2 fr_words at first t_fracture, first x_fracture right offset -0.8, 0.9 font ",8" tc rgb c_red }
    plot infile skip 1 using 1:2 with lines lw 1.5 lc rgb c_black title "saw tip", \
         ''     skip 1 using 1:3 with steps lw 1.5 lc rgb c_blue title "weak-layer front", \
         '+' using (have_frac ? t_fracture : NaN):(have_frac ? x_fracture : NaN) every ::0::0 \
             with points pt 7 ps 0.8 lc rgb c_red notitle

    # ---- bottom: surface stress against beam theory ---------------------------
    unset arrow; unset label
    y2 = y1 - P1 - Gp - Pt - 0.4
    set tmargin at screen y2 / H
    set bmargin at screen Bm / H
    set format x "%g"
    unset xlabel
    eval xtitle(8, "t (s)", 0.5 * (Lm + W - Rm), 0.3, W, H)
    set label 9 "σ_{xx} (kPa)" at screen 0.35 / W, screen (0.5 * (y2 + Bm)) / H center rotate by 90
    set logscale y
    set yrange [bottom:top]
    set ytics auto
    set format y "10^{%L}"
    set mytics 10
    set key at screen Lm / W, screen (y2 + 0.75) / H left top horizontal Left reverse samplen 2 width 2
    if (have_onset) { set arrow 1 from first t_onset, graph 0 to first t_onset, graph 1 nohead dt 3 lw 1 lc rgb c_grey back }
    if (have_frac) { set arrow 2 from first t_fracture, graph 0 to first t_fracture, graph 1 nohead dt 3 lw 1 lc rgb c_red back }
    if (have_st) { set label 3 sprintf("σ_t = %g kPa", st) at graph 0.99, first st right offset 0, 0.5 font ",8" }
    if (n_sim == 0) { set label 4 "no σ_{xx}^m: no intact weak layer ahead of the front at any sample" at graph 0.5, graph 0.5 center font ",8" }
    cmd = "plot "
    sep = ""
    if (n_sim > 0) { cmd = cmd . "infile skip 1 using 1:(pos($4)) with lines lw 1.5 lc rgb c_red title 'σ_{xx}^{m}, simulation (largest ahead of the front)'"; sep = ", " }
    if (n_beam > 0) { cmd = cmd . sep . "infile skip 1 using 1:(pos($6)) with steps lw 1.5 lc rgb c_green title 'σ_{xx}^{th}(l), beam theory (Eq. 7), l = front x'"; sep = ", " }
    if (have_st) { cmd = cmd . sep . sprintf("%.17g with lines lw 1 dt 2 lc rgb c_black notitle", st); sep = ", " }
    if (sep eq "") { cmd = cmd . "NaN notitle" }
    eval cmd
    unset logscale y
    set format y "%g"
    unset multiplot
    unset output
}
