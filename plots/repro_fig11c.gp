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
f = dir . "/fig11c.csv"
g = "< paste -d, '" . dir . "/fig11c.csv' '" . dir . "/fig11c_front.csv'"
set output dir . "/fig11c.png"
set terminal pngcairo size 1300,600 font "Sans,11" enhanced
set multiplot layout 1,2 title "Fig. 11c_1-c_2: l* vs slab tensile strength and slope angle ({/Symbol r} = 150 kg/m^3, E = 4 MPa, D = 20 cm)\n(filled: slab fracture SF, l* measured; open triangle at l* = L = 2 m: END, no arrest) " . note
lstar = '(strcol("outcome") eq "END" ? L : col("propagation_distance_m"))'
set ylabel "propagation distance l* (m)"
set yrange [0:2.2]
set key below box font ",10"
# 1: l* vs sigma_t, one curve per {/Symbol y}
set xlabel "slab tensile strength {/Symbol s}_t (kPa)"
V = uvals(f, "geometry.slope_deg")
plot for [v in V] f using (col("slab.tensile_strength")*1e-3):(abs(col("geometry.slope_deg")-(v+0)) <= 1e-9*abs(v+0) ? @lstar : NaN) w lp pt 7 ps 1.3 lw 2 t sprintf("{/Symbol y} = %g degrees", (v+0)*1), \
     for [v in V] f using (col("slab.tensile_strength")*1e-3):(abs(col("geometry.slope_deg")-(v+0)) <= 1e-9*abs(v+0) && strcol("outcome") eq "END" ? L : NaN) w p pt 8 ps 2.5 lc rgb "black" notitle, \
     f using (col("slab.tensile_strength")*1e-3):(strcol("outcome") eq "ARR" ? col("arrest_distance_m") : NaN) w p pt 6 ps 2.5 lw 2 lc rgb "#7030a0" t "ARR: the crack stopped in the weak layer (at its arrest distance)", \
     f using (col("slab.tensile_strength")*1e-3):(strcol("outcome") eq "NONE" ? 0 : NaN) w p pt 3 ps 2 lw 2 lc rgb "#7030a0" t "NONE: no self-propagation (no PST result)", \
     g using (col("slab.tensile_strength")*1e-3):(col("sf_after_front_end") == 1 ? @lstar : NaN) w p pt 12 ps 3 lw 2 lc rgb "#008000" t "END: slab broke after the WL front reached the end", \
     g using (col("slab.tensile_strength")*1e-3):(col("slab_fracture_time_s") < 0 ? @lstar : NaN) w p pt 2 ps 3 lw 2 lc rgb "#e07000" t "slab broke in settling (t < 0)", \
     g using (col("slab.tensile_strength")*1e-3):(col("critical_length_m") == 0 ? @lstar : NaN) w p pt 3 ps 3 lw 2 lc rgb "black" t "WL collapsed in settling (a_c = 0)"
# 2: l* vs {/Symbol y}, one curve per sigma_t
set xlabel "{/Symbol y} (degrees)"
S = uvals(f, "slab.tensile_strength")
plot for [s in S] f using (col("geometry.slope_deg")*1):(abs(col("slab.tensile_strength")-(s+0)) <= 1e-9*abs(s+0) ? @lstar : NaN) w lp pt 7 ps 1.3 lw 2 t sprintf("{/Symbol s}_t = %g kPa", (s+0)*1e-3), \
     for [s in S] f using (col("geometry.slope_deg")*1):(abs(col("slab.tensile_strength")-(s+0)) <= 1e-9*abs(s+0) && strcol("outcome") eq "END" ? L : NaN) w p pt 8 ps 2.5 lc rgb "black" notitle, \
     f using (col("geometry.slope_deg")*1):(strcol("outcome") eq "ARR" ? col("arrest_distance_m") : NaN) w p pt 6 ps 2.5 lw 2 lc rgb "#7030a0" t "ARR: the crack stopped in the weak layer (at its arrest distance)", \
     f using (col("geometry.slope_deg")*1):(strcol("outcome") eq "NONE" ? 0 : NaN) w p pt 3 ps 2 lw 2 lc rgb "#7030a0" t "NONE: no self-propagation (no PST result)", \
     g using (col("geometry.slope_deg")*1):(col("sf_after_front_end") == 1 ? @lstar : NaN) w p pt 12 ps 3 lw 2 lc rgb "#008000" t "END: slab broke after the WL front reached the end", \
     g using (col("geometry.slope_deg")*1):(col("slab_fracture_time_s") < 0 ? @lstar : NaN) w p pt 2 ps 3 lw 2 lc rgb "#e07000" t "slab broke in settling (t < 0)", \
     g using (col("geometry.slope_deg")*1):(col("critical_length_m") == 0 ? @lstar : NaN) w p pt 3 ps 3 lw 2 lc rgb "black" t "WL collapsed in settling (a_c = 0)"
unset multiplot
