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
eval terminal(fmt, 34.4, 15.9, dir . "/case2")
set multiplot layout 1,2 title "Case #2 (Figs. 12b, 13b): {/Symbol y} = 23 deg, D from Table 4, E and {/Symbol s}_t from density; WL NOT calibrated to a_c = 15 cm ({/Symbol s}_c^{WL} = 750 Pa) " . note
f = dir . "/case2.csv"
fg = "< paste -d, '" . dir . "/case2.csv' '" . dir . "/case2_front.csv'"
set xlabel "slab density {/Symbol r} (kg/m^3)"
set xrange [90:310]
set title "crack speed c vs density"
set ylabel "crack speed (m/s)"
set yrange [0:*]
$field << EOD
x,y
140,10
300,50
EOD
plot fg using (col("slab.density")):(col("crack_speed_valid") == 1 ? col("crack_speed_mps") : NaN) w lp pt 7 ps 1.3 lw 2 lc rgb c_red t "c, surface markers (only where crack\\_speed\\_valid)", \
     fg using (col("slab.density")):(col("crack_speed_wl_front_mps")) w lp pt 5 ps 1.3 lw 2 lc rgb c_blue t "c, weak-layer front", \
     f using (col("slab.density")):(col("elastic_wave_speed_mps")/10) w lp pt 1 dt 2 lw 2 lc rgb c_grey t "c^e/10", \
     fg using (col("slab.density")):(col("critical_length_m") == 0 ? 0 : NaN) w p pt 3 ps 3 lw 2 lc rgb c_black t "WL collapsed in settling (a_c = 0): no speed", \
     $field using 1:2 w lp pt 6 ps 2 dt 3 lc rgb c_black t "field PSTs (paper text: 10 to 50 m/s)"
set title "propagation distance l* vs density (paper: END from about 200 kg/m^3)"
set ylabel "length (m)"
set yrange [0:2.4]
lstar = '(strcol("outcome") eq "END" ? L : col("propagation_distance_m"))'
set arrow 1 from 200, graph 0 to 200, graph 1 nohead dt 3 lc rgb c_black
g = "< paste -d, '" . dir . "/case2.csv' '" . dir . "/case2_front.csv'"
plot f using (col("slab.density")):(@lstar) w lp pt 7 ps 1.3 lw 2 lc rgb c_red t "l*, DEM (this work)", \
     f using (col("slab.density")):(strcol("outcome") eq "END" ? L : NaN) w p pt 8 ps 2.5 lw 2 lc rgb c_black t "END (no arrest), drawn at L = 2 m", \
     f using (col("slab.density")):(strcol("outcome") eq "ARR" ? col("arrest_distance_m") : NaN) w p pt 6 ps 2.5 lw 2 lc rgb c_purple t "ARR: the crack stopped in the weak layer (at its arrest distance)", \
     f using (col("slab.density")):(strcol("outcome") eq "NONE" ? 0 : NaN) w p pt 3 ps 2 lw 2 lc rgb c_purple t "NONE: no self-propagation (no PST result)", \
     g using (col("slab.density")):(col("wl_front_max_m")) w lp pt 2 ps 1.2 lw 1 lc rgb c_green t "farthest weak-layer front (analysis.csv)", \
     g using (col("slab.density")):(col("sf_after_front_end") == 1 ? @lstar : NaN) w p pt 12 ps 3 lw 2 lc rgb c_green t "END: slab broke after the WL front reached the end", \
     f using (col("slab.density")):(col("critical_length_m")) w lp pt 4 ps 1.2 lw 2 dt 2 lc rgb c_blue t "a_c, DEM (paper: 0.15 m)", \
     f using (col("slab.density")):(col("beam_theory.propagation_distance_m")) w lp pt 1 dt 3 lw 1 lc rgb c_grey t "l*, beam theory"
unset multiplot
unset output
# the same figure once more as a PDF (an old-style if: the whole line; a file
# loaded inside braces could not hold the old-style ifs above)
if (fmt eq "png") fmt = "pdf"; load ARG0
