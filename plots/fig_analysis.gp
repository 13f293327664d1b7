# fig_analysis.gp -- the in-situ analysis of a run over time: crack front and
# slab stress (analysis/insitu.c, docs/MODEL.md section 13).
#
# Input : DIR/analysis.csv, header
#         "t_s,saw_x_m,wl_front_x_m,sigma_xx_max_pa,sigma_xx_max_x_m,sigma_xx_beam_pa",
#         one row per analysis sample; the stress columns may hold "nan" (no
#         slab left ahead of the front, or analysis.stress / analysis.beam off).
# Output: DIR/fig_analysis.png (900 x 800, terminal pngcairo), two stacked
#         panels sharing the time axis:
#           top    -- saw tip x and weak-layer front x (m) versus t (s);
#           bottom -- sigma_xx^m, the largest sigma_xx of the slab's top row
#                     ahead of the front (simulation, Love stress), and
#                     sigma_xx^th(l) of beam theory (Eq. 7) at the current
#                     crack length l = WL front x, in kPa, versus t; with the
#                     slab tensile strength as a dashed horizontal line when
#                     sigma_t is given.
# Variables (gnuplot -e):
#   dir     output directory of the run (default ".");
#   sigma_t slab tensile strength in Pa, a number (e.g. sigma_t=1e4); absent,
#           sigma_t='inf' or sigma_t=1e400 draw no strength line;
#   logy    1 (default): logarithmic stress axis (beam theory and simulation
#           differ by orders of magnitude; values <= 0 are then not drawn);
#           0: linear axis.
# Usage : gnuplot -e "dir='runs/default'; sigma_t=1e4" plots/fig_analysis.gp

if (!exists("dir")) dir = "."
if (!exists("logy")) logy = 1
infile  = dir . "/analysis.csv"
outfile = dir . "/fig_analysis.png"

set encoding utf8
set datafile separator comma
set datafile missing "nan"

# time range (and a check that there is data at all)
stats infile skip 1 using 1 nooutput
if (!exists("STATS_records") || STATS_records < 1) {
    print "fig_analysis.gp: no analysis samples in " . infile
    exit status 1
}
tmin = STATS_min > 0 ? 0 : STATS_min   # samples start just after t = 0
tmax = STATS_max
if (tmax <= tmin) tmax = tmin + 1e-3

# number of drawable stress values per column (finite, and > 0 on a log axis)
ok(v) = (v == v && abs(v) < 1e300 && (!logy || v > 0)) ? v : NaN
undefine STATS_*
stats infile skip 1 using (ok($4)) nooutput
n_sim = exists("STATS_records") ? STATS_records : 0
undefine STATS_*
stats infile skip 1 using (ok($6)) nooutput
n_beam = exists("STATS_records") ? STATS_records : 0

# the tensile strength line: a finite positive number only
have_st = 0
if (exists("sigma_t")) {
    st_pa = sigma_t + 0
    have_st = (st_pa == st_pa && st_pa > 0 && st_pa < 1e300)
}

set terminal pngcairo size 900,800 enhanced font "Sans,12"
set output outfile
set multiplot title "In-situ analysis: crack front and slab stress" font ",14"

set lmargin at screen 0.12
set rmargin at screen 0.96
set xrange [tmin:tmax]
set grid
set mxtics
set mytics

# ---- top: saw tip and WL front -----------------------------------------------
set tmargin at screen 0.90
set bmargin at screen 0.54
set format x ""
unset xlabel
set ylabel "x (m)"
set key bottom right box opaque
set autoscale yfix
set offsets 0, 0, graph 0.05, graph 0.05
plot infile skip 1 using 1:2 with lines lw 2 lc rgb "#555555" title "saw tip", \
     ''     skip 1 using 1:3 with lines lw 2 lc rgb "#1f77b4" title "weak-layer front"

# ---- bottom: slab stress -------------------------------------------------------
set tmargin at screen 0.50
set bmargin at screen 0.09
set format x "%g"
set xlabel "t (s)"
set ylabel "σ_{xx} (kPa)"
# the key where the curves usually are not: low right on a log axis (stresses
# grow once the crack runs), high left on a linear one
if (logy) { set key bottom right box opaque } else { set key top left box opaque }
set offsets 0, 0, 0, 0
if (logy) {
    set logscale y
    set format y "10^{%L}"
} else {
    unset logscale y
    set format y "%g"
    set offsets 0, 0, graph 0.25, 0   # head room for the key
}
set autoscale y
if (n_sim + n_beam == 0) {
    # nothing to draw but the strength: keep the axes and say so
    set label 1 "no stress samples in analysis.csv" at graph 0.5, graph 0.5 center
    if (logy) { set yrange [1e-3:1e3] } else { set yrange [0:1] }
}
# the plot command from the curves that have data (a curve without any valid
# point would stop gnuplot)
sep = ""
cmd = "plot "
if (n_sim > 0) {
    cmd = cmd . "infile skip 1 using 1:(ok($4) / 1000) with lines lw 2 lc rgb '#d62728' " \
              . "title 'σ_{xx}^{m}, simulation (top row ahead of the front)'"
    sep = ", "
}
if (n_beam > 0) {
    cmd = cmd . sep . "infile skip 1 using 1:(ok($6) / 1000) with lines lw 2 lc rgb '#2ca02c' " \
              . "title 'σ_{xx}^{th}(l), beam theory, l = front x'"
    sep = ", "
}
if (have_st) {
    cmd = cmd . sep . sprintf("%.17g with lines lw 1.5 dt 2 lc rgb 'black' ", st_pa / 1000) \
              . sprintf("title 'slab tensile strength σ_t = %g kPa'", st_pa / 1000)
    sep = ", "
}
if (sep eq "") {
    cmd = cmd . "NaN notitle"
}
eval cmd

unset multiplot
unset output
