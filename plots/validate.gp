# validate.gp -- `pst validate`: the confusion matrix of observed against
# predicted outcomes, and the predicted l* against the observed one for the
# SF tests predicted SF.
#
# Input : DIR/confusion.csv (observed,predicted,count: one row per pair) and
#         DIR/validation.csv (a row per field test; columns 9 observed, 10
#         predicted, 12 observed l*, 13 predicted l*), src/advise/validate.c.
# Output: DIR/validation.png (200 dpi) and .pdf, 17 x 7.5 cm.
# Usage : gnuplot -e "dir='DIR'" plots/validate.gp
#
# (a) counts as a blue scale with whole-number ticks, each cell's count
# written in it (white on the dark cells); (b) l* predicted against
# observed on equal axes from 0 with room around the points, and the line
# predicted = observed.

here = (strstrt(ARG0, "/") > 0) ? system("dirname '" . ARG0 . "'") . "/" : ""
load here . "style.gp"
if (!exists("dir")) dir = "."
conf = dir . "/confusion.csv"
rows = dir . "/validation.csv"
outbase = dir . "/validation"
set datafile separator ","
set datafile missing "nan"

idx(s) = s eq "END" ? 0 : s eq "SF" ? 1 : s eq "ARR" ? 2 : 3
stats conf skip 1 using 3 nooutput
cmax = (STATS_records > 0 && STATS_max > 0) ? STATS_max : 1
sf(c9, c10, v) = (c9 eq "SF" && c10 eq "SF") ? v : NaN
undefine STATS_*
stats rows skip 1 using (sf(strcol(9), strcol(10), column(12))):(sf(strcol(9), strcol(10), column(13))) nooutput
n_sf = exists("STATS_records") ? STATS_records : 0
lmax = (n_sf > 0) ? (STATS_max_x > STATS_max_y ? STATS_max_x : STATS_max_y) : 1
lmax = 1.12 * lmax

W = 17.0; H = 7.5
do for [fmt in "png pdf"] {
    eval terminal(fmt, W, H, outbase)
    eval style_axes
    unset grid
    set multiplot
    set bmargin at screen 1.15 / H
    set tmargin at screen (H - 0.5) / H
    # ---- (a) confusion matrix ---------------------------------------------------------
    set label 1 "(a)" at screen 0.15 / W, screen (H - 0.25) / H left
    set lmargin at screen 1.6 / W
    set rmargin at screen 8.0 / W
    eval xtitle(2, "predicted", 4.8, 0.3, W, H)
    eval ytitle(3, "observed", 0.3, 0.5 * (H + 0.65), W, H)
    set xrange [-0.5:3.5]
    set yrange [2.5:-0.5]
    set xtics ("END" 0, "SF" 1, "ARR" 2, "no answer" 3) scale 0
    set ytics ("END" 0, "SF" 1, "ARR" 2) scale 0
    unset mxtics; unset mytics
    set border 15 lw 0.8
    set cbrange [0:cmax]
    set cbtics 0, (cmax > 8 ? nice_step(cmax, 6) : 1) scale 0.6
    set colorbox user origin screen 8.25 / W, screen 1.15 / H size screen 0.3 / W, screen (H - 1.65) / H
    set label 4 "tests" at screen 9.2 / W, screen 0.5 * (H + 0.65) / H center rotate by 90
    set palette defined (0 "#F7FBFF", 1 "#C6DBEF", 2 "#6BAED6", 3 "#2171B5", 4 "#08306B")
    set key off
    plot conf skip 1 using (idx(strcol(2))):(idx(strcol(1))):3 with image, \
         "" skip 1 using (idx(strcol(2))):(idx(strcol(1))):(sprintf("%d", column(3))):($3 > 0.55 * cmax ? 0xFFFFFF : 0x000000) \
             with labels tc rgb variable font ",9"
    unset label
    unset colorbox
    # ---- (b) l* -------------------------------------------------------------------------------
    set label 1 "(b)" at screen 10.0 / W, screen (H - 0.25) / H left
    side = (H - 1.65 < W - 0.5 - 11.4) ? H - 1.65 : W - 0.5 - 11.4
    set lmargin at screen 11.4 / W
    set rmargin at screen (11.4 + side) / W    # square: equal axes
    set bmargin at screen (H - 0.5 - side) / H
    eval xtitle(2, "observed l* (m)", 11.4 + 0.5 * side, (H - 0.5 - side) - 0.85, W, H)
    eval ytitle(3, "predicted l* (m)", 10.2, H - 0.5 - 0.5 * side, W, H)
    set border 3 lw 0.8
    set grid back lc rgb '#E6E6E6' lw 0.6
    set xrange [0:lmax]
    set yrange [0:lmax]
    set xtics nice_step(lmax, 5) scale 0.6
    set ytics nice_step(lmax, 5) scale 0.6
    set mxtics 2; set mytics 2
    set key at graph 0.42, graph 0.2 left top Left reverse samplen 2
    if (n_sf == 0) { set label 5 "no SF test predicted SF" at graph 0.5, graph 0.5 center }
    plot x with lines dt 2 lw 1 lc rgb c_black title "predicted = observed", \
         rows skip 1 using (sf(strcol(9), strcol(10), column(12))):(sf(strcol(9), strcol(10), column(13))) \
             with points pt 7 ps 0.8 lc rgb c_red title "SF test"
    unset label
    unset multiplot
    unset output
}
