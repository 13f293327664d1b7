# accuracy_cost.gp -- what accuracy costs in time (docs/ACCURACY.md, tools/accuracy.sh).
#
# Input : infile (plots/accuracy_cost.csv), header
#         scene,choice,value,a_c_m,c_mps,l_star_m,sigma_xx_max_pa,wall_s,
#         dev_a_c,dev_c,dev_l_star,dev_sigma,front_mps,h_c_m,dev_front,dev_h_c
#         one row per run; dev_* are relative deviations from the most accurate
#         setting of the same choice (NaN where not measured); the rows of one
#         scene and choice are contiguous.
# Output: outfile (plots/accuracy_cost.png) and the same picture as a PDF beside it
#         (outfile with .pdf), 37 x 30.4 cm at 10 pt (the old 1400 x 1150 px layout).
# Usage : gnuplot -e "infile='plots/accuracy_cost.csv'; outfile='plots/accuracy_cost.png'" plots/accuracy_cost.gp
#
# One panel per scene (default, stiff), top row.  y: the largest |dev| of the four
# answers (a_c, c, l*, sigma_xx^m) in %, log scale; x: wall time in s, log scale.
# Bottom row, same axes: the largest |dev| of a_c, the weak-layer front's speed
# and h_c, the answers that 1-3 um shifts of the saw move by < 2 % (the noise
# rows show that the marker speed c, l* and sigma_xx^m move more).  One
# curve per choice, each point labelled with its setting.  A reference setting
# (deviation 0) is drawn at the floor `floor_pct` (0.01 %).  The rows of choice
# "noise" (the default run with the saw's start shifted by 1-3 micrometres) are
# drawn as unconnected grey points: the noise floor of a chaotic run.

here = (strstrt(ARG0, "/") > 0) ? system("dirname '" . ARG0 . "'") . "/" : ""
load here . "style.gp"    # the house style; the figure is drawn as PNG, then as PDF
if (!exists("fmt")) fmt = "png"
style_pt = 10; style_dpi = 96.0   # the figure's own layout: 1400 px wide at 10 pt
if (!exists("infile"))  infile  = "plots/accuracy_cost.csv"
if (!exists("outfile")) outfile = "plots/accuracy_cost.png"
floor_pct = 0.01

set encoding utf8
set datafile separator comma
set datafile missing NaN
outbase = (strlen(outfile) > 4 && outfile[strlen(outfile)-3:] eq ".png") ? outfile[1:strlen(outfile)-4] : outfile
eval terminal(fmt, 37.04, 30.43, outbase)

isnan(x) = (x != x)
absv(x)  = (x < 0 ? -x : x)
mx(a, b) = isnan(a) ? absv(b) : (isnan(b) ? absv(a) : (absv(a) > absv(b) ? absv(a) : absv(b)))
clip(m) = isnan(m) ? NaN : (m < floor_pct ? floor_pct : m)
# which = 4: a_c, c, l*, sigma;  which = 2: a_c, front speed and h_c
pct(which) = clip(100.0 * (which == 4 ? mx(mx(mx(column(9), column(10)), column(11)), column(12)) \
                                      : mx(mx(column(9), column(15)), column(16))))
sel(sc, ch) = (strcol(1) eq sc && strcol(2) eq ch)
lab(s) = (s eq "0.0076923" ? "0.0077" : s)
Y(sc, ch, which) = sel(sc, ch) ? pct(which) : NaN
X(sc, ch) = sel(sc, ch) ? column(8) : NaN

set logscale xy
set xlabel "wall time per run (s, 1 thread)"
set grid xtics ytics mxtics mytics lc rgb "#dddddd"
set yrange [floor_pct / 2 : 3000]
set ytics ("0 (ref.)" floor_pct, "0.1" 0.1, "1" 1, "2" 2, "10" 10, "100" 100, "1000" 1000)
set style line 1 lc rgb "#1f77b4" lw 2 pt 7 ps 1.2
set style line 2 lc rgb "#d62728" lw 2 pt 5 ps 1.2
set style line 3 lc rgb "#2ca02c" lw 2 pt 9 ps 1.4
set style line 4 lc rgb "#9467bd" lw 2 pt 13 ps 1.4
set style line 5 lc rgb "#ff7f0e" lw 2 pt 11 ps 1.4
set style line 6 lc rgb "#777777" lw 1 pt 6 ps 1.6
set arrow 1 from graph 0, first 2 to graph 1, first 2 nohead dt 2 lc rgb "#555555"
set label 1 "2 %" at graph 0.01, first 2.4 tc rgb "#555555" font ",8"

choices = "dt_factor grain_radius interval saw a_c"
titles  = "'run.dt\\_factor' 'slab.grain\\_radius (m)' 'analysis.interval (steps)' 'saw.mode (blade = ref.)' 'a_c: in-run vs bisection (ref.)'"

set multiplot layout 2,2 title "snowdem: accuracy against cost (deviation from the most accurate setting of each choice)" font ",12"
do for [which in "4 2"] {
    w = int(which)
    if (w == 4) { set ylabel "largest deviation of a_c, c, l*, σ_{xx}^m (%)"; unset key }
    if (w == 2) { set ylabel "largest deviation of a_c, front speed, h_c (%)"; set key below horizontal maxcols 3 font ",9" }
    do for [sc in "default stiff"] {
        set title (sc eq "default" ? "default scene (ρ = 250 kg/m^3, E = 7.8 MPa)" : "stiff scene (ρ = 300 kg/m^3, E = 50 MPa)") . \
                  (w == 4 ? ": a_c, c, l*, σ_{xx}^m" : ": a_c, front speed, h_c")
        plot for [k = 1:5] infile using (X(sc, word(choices, k))):(Y(sc, word(choices, k), w)) \
                 with linespoints ls k title word(titles, k), \
             for [k = 1:5] infile using (X(sc, word(choices, k))):(Y(sc, word(choices, k), w)):(lab(strcol(3))) \
                 with labels offset 0,0.9 font ",8" tc ls k notitle, \
             infile using (X(sc, "noise")):(Y(sc, "noise", w)) with points ls 6 \
                 title "noise floor: saw start shifted by 1-3 µm"
    }
}
unset multiplot
unset output
# the same figure once more as a PDF (an old-style if: the whole line; a file
# loaded inside braces could not hold the old-style ifs above)
if (fmt eq "png") fmt = "pdf"; load ARG0
