# generated for the reproduction of Gaume et al. (2015); run from the repository
# root (tools/reproduce.sh does): gnuplot [-e "dir='DIR'"] plots/THIS.gp
# reads DIR/NAME.csv, DIR/NAME_front.csv, DIR/provenance.csv, writes DIR/THIS.png and DIR/THIS.pdf (200 dpi and vector, one picture)
here = (strstrt(ARG0, "/") > 0) ? system("dirname '" . ARG0 . "'") . "/" : ""
load here . "style.gp"    # the house style; the figure is drawn as PNG, then as PDF
if (!exists("fmt")) fmt = "png"
style_pt = 11; style_dpi = 96.0   # the sweep figures' own layout: 900 px wide at 11 pt (two panels of long keys)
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
f = dir . "/fig11f.csv"
eval terminal(fmt, 23.8, 15.9, dir . "/fig11f")
set title "Fig. 11f: l* and a_c vs WL strength ({/Symbol r} = 300 kg/m^3, E = 4 MPa, {/Symbol s}_t = 2 kPa, D = 20 cm)\n(filled: SF, measured l*; open triangle at L = 2 m: END, no arrest) " . note
set xlabel "weak-layer compressive strength {/Symbol s}_c^{WL} (kPa)"
set ylabel "length (m)"
set yrange [0:2.4]
lstar = '(strcol("outcome") eq "END" ? L : col("propagation_distance_m"))'
g = "< paste -d, '" . dir . "/fig11f.csv' '" . dir . "/fig11f_front.csv'"
plot f using (col("weak_layer.compressive_strength")*1e-3):(@lstar) w lp pt 7 ps 1.3 lw 2 lc rgb c_red t "l*, DEM (this work)", \
     f using (col("weak_layer.compressive_strength")*1e-3):(strcol("outcome") eq "END" ? L : NaN) w p pt 8 ps 2.5 lw 2 lc rgb c_black t "END (no arrest)", \
     f using (col("weak_layer.compressive_strength")*1e-3):(strcol("outcome") eq "ARR" ? col("arrest_distance_m") : NaN) w p pt 6 ps 2.5 lw 2 lc rgb c_purple t "ARR: the crack stopped in the weak layer (at its arrest distance)", \
     f using (col("weak_layer.compressive_strength")*1e-3):(strcol("outcome") eq "NONE" ? 0 : NaN) w p pt 3 ps 2 lw 2 lc rgb c_purple t "NONE: no self-propagation (no PST result)", \
     g using (col("weak_layer.compressive_strength")*1e-3):(col("wl_front_max_m")) w lp pt 2 ps 1.2 lw 1 lc rgb c_green t "farthest weak-layer front (analysis.csv)", \
     g using (col("weak_layer.compressive_strength")*1e-3):(col("sf_after_front_end") == 1 ? @lstar : NaN) w p pt 12 ps 3 lw 2 lc rgb c_green t "END: slab broke after the WL front reached the end", \
     f using (col("weak_layer.compressive_strength")*1e-3):(col("critical_length_m")) w lp pt 4 ps 1.2 lw 2 dt 2 lc rgb c_blue t "a_c, DEM (this work)", \
     f using (col("weak_layer.compressive_strength")*1e-3):(col("beam_theory.propagation_distance_m")) w lp pt 1 lw 1 dt 3 lc rgb c_grey t "l*, beam theory (Eqs. 7-8)"
unset output
# the same figure once more as a PDF (an old-style if: the whole line; a file
# loaded inside braces could not hold the old-style ifs above)
if (fmt eq "png") fmt = "pdf"; load ARG0
