# generated for the reproduction of Gaume et al. (2015); run from the repository
# root (tools/reproduce.sh does): gnuplot [-e "dir='DIR'"] plots/THIS.gp
# reads DIR/NAME.csv, DIR/NAME_front.csv, DIR/provenance.csv, writes DIR/THIS.png and DIR/THIS.pdf (200 dpi and vector, one picture)
here = (strstrt(ARG0, "/") > 0) ? system("dirname '" . ARG0 . "'") . "/" : ""
load here . "style.gp"    # the house style; the figure is drawn as PNG, then as PDF
if (!exists("fmt")) fmt = "png"
style_pt = 11; style_dpi = 96.0   # the sweep figures' own layout: 1300 px wide at 11 pt (two panels of long keys)
if (!exists("dir")) dir = "plots/repro"
set datafile separator ","
set datafile columnheaders
set datafile missing NaN
fin(x) = (x == x && abs(x) < 1e30) ? x : NaN
col(n) = fin(column(n))
set grid back lc rgb "#E6E6E6" lw 0.6
set tics out nomirror scale 0.6
set border 3 lw 0.8
set key below nobox Left reverse
set offsets 0, 0, graph 0.06, 0
variant = system("awk -F, 'NR==2{v=$2} END{printf \"%s\", (v==\"\" ? \"unknown\" : v)}' '" . dir . "/provenance.csv' 2>/dev/null")
note = "(" . variant . " sweeps, see REPRODUCTION.md)"
L = 2.0   # column length (m): END is drawn at l* = L
eval terminal(fmt, 34.4, 15.9, dir . "/case1")
set multiplot layout 1,2 title "Case #1 (Figs. 12b, 13b): D = 20 cm, {/Symbol y} = 0, {/Symbol s}_c^{WL} = 750 Pa, E and {/Symbol s}_t from density " . note
$paper << EOD
x,y
100,15
300,45
EOD
$field << EOD
x,y
140,0.4
300,2.1
EOD
e = dir . "/fig15.csv"
eg = "< paste -d, '" . dir . "/fig15.csv' '" . dir . "/fig15_front.csv'"
f = dir . "/case1.csv"
fg = "< paste -d, '" . dir . "/case1.csv' '" . dir . "/case1_front.csv'"
set xlabel "slab density {/Symbol r} (kg/m^3)"
set ylabel "crack speed (m/s)"
set yrange [0:*]
set xrange [90:310]
set title "crack speed c vs density"
plot eg using (col("slab.density")):(col("crack_speed_valid") == 1 ? col("crack_speed_mps") : NaN) w lp pt 7 ps 1.3 lw 2 lc rgb c_red t "c markers, elastic slab (fig15 sweep)", \
     eg using (col("slab.density")):(col("crack_speed_wl_front_mps")) w lp pt 5 ps 1.3 lw 2 lc rgb c_blue t "c WL front, elastic slab (fig15 sweep)", \
     fg using (col("slab.density")):(col("crack_speed_valid") == 1 ? col("crack_speed_mps") : NaN) w lp pt 6 ps 1.3 lw 1 lc rgb c_red t "c markers, {/Symbol s}_t from {/Symbol r} (case1 sweep)", \
     fg using (col("slab.density")):(col("crack_speed_wl_front_mps")) w lp pt 4 ps 1.3 lw 1 lc rgb c_blue t "c WL front, {/Symbol s}_t from {/Symbol r} (case1 sweep)", \
     e using (col("slab.density")):(col("elastic_wave_speed_mps")/10) w lp pt 1 dt 2 lw 2 lc rgb c_grey t "c^e/10", \
     eg using (col("slab.density")):(col("critical_length_m") == 0 ? 0 : NaN) w p pt 3 ps 3 lw 2 lc rgb c_black t "WL collapsed in settling (a_c = 0): no speed", \
     $paper using 1:2 w lp pt 6 ps 2 dt 3 lc rgb c_black t "paper case #1 (text: 15 and 45 m/s)"
set title "propagation distance l* vs density"
set ylabel "length (m)"
set yrange [0:2.4]
lstar = '(strcol("outcome") eq "END" ? L : col("propagation_distance_m"))'
g = "< paste -d, '" . dir . "/case1.csv' '" . dir . "/case1_front.csv'"
plot f using (col("slab.density")):(@lstar) w lp pt 7 ps 1.3 lw 2 lc rgb c_red t "l*, DEM (this work)", \
     f using (col("slab.density")):(strcol("outcome") eq "END" ? L : NaN) w p pt 8 ps 2.5 lw 2 lc rgb c_black t "END (no arrest), drawn at L = 2 m", \
     f using (col("slab.density")):(strcol("outcome") eq "ARR" ? col("arrest_distance_m") : NaN) w p pt 6 ps 2.5 lw 2 lc rgb c_purple t "ARR: the crack stopped in the weak layer (at its arrest distance)", \
     f using (col("slab.density")):(strcol("outcome") eq "NONE" ? 0 : NaN) w p pt 3 ps 2 lw 2 lc rgb c_purple t "NONE: no self-propagation (no PST result)", \
     g using (col("slab.density")):(col("wl_front_max_m")) w lp pt 2 ps 1.2 lw 1 lc rgb c_green t "farthest weak-layer front (analysis.csv)", \
     g using (col("slab.density")):(col("sf_after_front_end") == 1 ? @lstar : NaN) w p pt 12 ps 3 lw 2 lc rgb c_green t "END: slab broke after the WL front reached the end", \
     f using (col("slab.density")):(col("critical_length_m")) w lp pt 4 ps 1.2 lw 2 dt 2 lc rgb c_blue t "a_c, DEM", \
     f using (col("slab.density")):(col("beam_theory.propagation_distance_m")) w lp pt 1 dt 3 lw 1 lc rgb c_grey t "l*, beam theory", \
     $field using 1:2 w lp pt 6 ps 2 dt 3 lc rgb c_black t "field PSTs (paper text: 0.4 to 2.1 m)"
unset multiplot
unset output
# the same figure once more as a PDF (an old-style if: the whole line; a file
# loaded inside braces could not hold the old-style ifs above)
if (fmt eq "png") fmt = "pdf"; load ARG0
