# generated for the reproduction of Gaume et al. (2015); run from the repository
# root (tools/reproduce.sh does): gnuplot [-e "dir='DIR'"] plots/THIS.gp
# reads DIR/NAME.csv, DIR/NAME_front.csv, DIR/provenance.csv, writes DIR/THIS.png
if (!exists("dir")) dir = "plots/repro"
set datafile separator ","
set datafile columnheaders
set datafile missing NaN
set terminal pngcairo size 900,600 font "Sans,11" enhanced
fin(x) = (x == x && abs(x) < 1e30) ? x : NaN
col(n) = fin(column(n))
set grid
set key below box
set offsets 0, 0, graph 0.06, 0
variant = system("awk -F, 'NR==2{v=$2} END{printf \"%s\", (v==\"\" ? \"unknown\" : v)}' '" . dir . "/provenance.csv' 2>/dev/null")
note = "(" . variant . " sweeps, see REPRODUCTION.md)"
L = 2.0   # column length (m): END is drawn at l* = L
f = dir . "/fig11f.csv"
set output dir . "/fig11f.png"
set title "Fig. 11f: l* and a_c vs WL strength ({/Symbol r} = 300 kg/m^3, E = 4 MPa, {/Symbol s}_t = 2 kPa, D = 20 cm)\n(filled: SF, measured l*; open triangle at L = 2 m: END, no arrest) " . note
set xlabel "weak-layer compressive strength {/Symbol s}_c^{WL} (kPa)"
set ylabel "length (m)"
set yrange [0:2.4]
lstar = '(strcol("outcome") eq "END" ? L : col("propagation_distance_m"))'
g = "< paste -d, '" . dir . "/fig11f.csv' '" . dir . "/fig11f_front.csv'"
plot f using (col("weak_layer.compressive_strength")*1e-3):(@lstar) w lp pt 7 ps 1.3 lw 2 lc rgb "#c00000" t "l*, DEM (this work)", \
     f using (col("weak_layer.compressive_strength")*1e-3):(strcol("outcome") eq "END" ? L : NaN) w p pt 8 ps 2.5 lw 2 lc rgb "black" t "END (no arrest)", \
     f using (col("weak_layer.compressive_strength")*1e-3):(strcol("outcome") eq "ARR" ? col("arrest_distance_m") : NaN) w p pt 6 ps 2.5 lw 2 lc rgb "#7030a0" t "ARR: the crack stopped in the weak layer (at its arrest distance)", \
     f using (col("weak_layer.compressive_strength")*1e-3):(strcol("outcome") eq "NONE" ? 0 : NaN) w p pt 3 ps 2 lw 2 lc rgb "#7030a0" t "NONE: no self-propagation (no PST result)", \
     g using (col("weak_layer.compressive_strength")*1e-3):(col("wl_front_max_m")) w lp pt 2 ps 1.2 lw 1 lc rgb "#008000" t "farthest weak-layer front (analysis.csv)", \
     g using (col("weak_layer.compressive_strength")*1e-3):(col("sf_after_front_end") == 1 ? @lstar : NaN) w p pt 12 ps 3 lw 2 lc rgb "#008000" t "END: slab broke after the WL front reached the end", \
     f using (col("weak_layer.compressive_strength")*1e-3):(col("critical_length_m")) w lp pt 4 ps 1.2 lw 2 dt 2 lc rgb "#0050c0" t "a_c, DEM (this work)", \
     f using (col("weak_layer.compressive_strength")*1e-3):(col("beam_theory.propagation_distance_m")) w lp pt 1 lw 1 dt 3 lc rgb "#606060" t "l*, beam theory (Eqs. 7-8)"
