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
uvals(file, key) = system("awk -F, 'NR==1{for(i=1;i<=NF;i++)if($i==\"" . key . "\")k=i;next}k{printf \"%.10f\\n\", $k}' " . file . " | sort -gu | tr \"\\n\" \" \"")
L = 2.0   # column length (m): END is drawn at l* = L
f = dir . "/fig11a.csv"
g = "< paste -d, '" . dir . "/fig11a.csv' '" . dir . "/fig11a_front.csv'"
set output dir . "/fig11a.png"
set terminal pngcairo size 1300,600 font "Sans,11" enhanced
set multiplot layout 1,2 title "Fig. 11a_1-a_2: l* vs slab tensile strength and Young's modulus ({/Symbol r} = 300 kg/m^3, D = 20 cm, D_{wl} = 4 cm, {/Symbol y} = 0)\n(filled: slab fracture SF, l* measured; open triangle at l* = L = 2 m: END, no arrest) " . note
lstar = '(strcol("outcome") eq "END" ? L : col("propagation_distance_m"))'
set ylabel "propagation distance l* (m)"
set yrange [0:2.2]
set key below box font ",10"
# 1: l* vs sigma_t, one curve per E
set xlabel "slab tensile strength {/Symbol s}_t (kPa)"
V = uvals(f, "slab.youngs_modulus")
plot for [v in V] f using (col("slab.tensile_strength")*1e-3):(abs(col("slab.youngs_modulus")-(v+0)) <= 1e-9*abs(v+0) ? @lstar : NaN) w lp pt 7 ps 1.3 lw 2 t sprintf("E = %g MPa", (v+0)*1e-6), \
     for [v in V] f using (col("slab.tensile_strength")*1e-3):(abs(col("slab.youngs_modulus")-(v+0)) <= 1e-9*abs(v+0) && strcol("outcome") eq "END" ? L : NaN) w p pt 8 ps 2.5 lc rgb "black" notitle, \
     f using (col("slab.tensile_strength")*1e-3):(strcol("outcome") eq "ARR" ? col("arrest_distance_m") : NaN) w p pt 6 ps 2.5 lw 2 lc rgb "#7030a0" t "ARR: the crack stopped in the weak layer (at its arrest distance)", \
     f using (col("slab.tensile_strength")*1e-3):(strcol("outcome") eq "NONE" ? 0 : NaN) w p pt 3 ps 2 lw 2 lc rgb "#7030a0" t "NONE: no self-propagation (no PST result)", \
     g using (col("slab.tensile_strength")*1e-3):(col("sf_after_front_end") == 1 ? @lstar : NaN) w p pt 12 ps 3 lw 2 lc rgb "#008000" t "END: slab broke after the WL front reached the end", \
     g using (col("slab.tensile_strength")*1e-3):(col("slab_fracture_time_s") < 0 ? @lstar : NaN) w p pt 2 ps 3 lw 2 lc rgb "#e07000" t "slab broke in settling (t < 0)", \
     g using (col("slab.tensile_strength")*1e-3):(col("critical_length_m") == 0 ? @lstar : NaN) w p pt 3 ps 3 lw 2 lc rgb "black" t "WL collapsed in settling (a_c = 0)"
# 2: l* vs E, one curve per sigma_t
set xlabel "E (MPa)"
S = uvals(f, "slab.tensile_strength")
plot for [s in S] f using (col("slab.youngs_modulus")*1e-6):(abs(col("slab.tensile_strength")-(s+0)) <= 1e-9*abs(s+0) ? @lstar : NaN) w lp pt 7 ps 1.3 lw 2 t sprintf("{/Symbol s}_t = %g kPa", (s+0)*1e-3), \
     for [s in S] f using (col("slab.youngs_modulus")*1e-6):(abs(col("slab.tensile_strength")-(s+0)) <= 1e-9*abs(s+0) && strcol("outcome") eq "END" ? L : NaN) w p pt 8 ps 2.5 lc rgb "black" notitle, \
     f using (col("slab.youngs_modulus")*1e-6):(strcol("outcome") eq "ARR" ? col("arrest_distance_m") : NaN) w p pt 6 ps 2.5 lw 2 lc rgb "#7030a0" t "ARR: the crack stopped in the weak layer (at its arrest distance)", \
     f using (col("slab.youngs_modulus")*1e-6):(strcol("outcome") eq "NONE" ? 0 : NaN) w p pt 3 ps 2 lw 2 lc rgb "#7030a0" t "NONE: no self-propagation (no PST result)", \
     g using (col("slab.youngs_modulus")*1e-6):(col("sf_after_front_end") == 1 ? @lstar : NaN) w p pt 12 ps 3 lw 2 lc rgb "#008000" t "END: slab broke after the WL front reached the end", \
     g using (col("slab.youngs_modulus")*1e-6):(col("slab_fracture_time_s") < 0 ? @lstar : NaN) w p pt 2 ps 3 lw 2 lc rgb "#e07000" t "slab broke in settling (t < 0)", \
     g using (col("slab.youngs_modulus")*1e-6):(col("critical_length_m") == 0 ? @lstar : NaN) w p pt 3 ps 3 lw 2 lc rgb "black" t "WL collapsed in settling (a_c = 0)", \
     f using (col("slab.youngs_modulus")*1e-6):(col("critical_length_m")) smooth unique w lp pt 4 dt 2 lw 2 lc rgb "#606060" t "a_c (mean over {/Symbol s}_t)"
unset multiplot
