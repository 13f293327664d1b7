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
uvals(file, key) = system("awk -F, 'NR==1{for(i=1;i<=NF;i++)if($i==\"" . key . "\")k=i;next}k{printf \"%.10f\\n\", $k}' " . file . " | sort -gu | tr \"\\n\" \" \"")
L = 2.0   # column length (m): END is drawn at l* = L
f = dir . "/fig11a.csv"
g = "< paste -d, '" . dir . "/fig11a.csv' '" . dir . "/fig11a_front.csv'"
eval terminal(fmt, 34.4, 15.9, dir . "/fig11a")
set multiplot layout 1,2 title "Fig. 11a_1-a_2: l* vs slab tensile strength and Young's modulus ({/Symbol r} = 300 kg/m^3, D = 20 cm, D_{wl} = 4 cm, {/Symbol y} = 0)\n(filled: slab fracture SF, l* measured; open triangle at l* = L = 2 m: END, no arrest) " . note
lstar = '(strcol("outcome") eq "END" ? L : col("propagation_distance_m"))'
set ylabel "propagation distance l* (m)"
set yrange [0:2.2]
set key below nobox Left reverse font ",10"
# 1: l* vs sigma_t, one curve per E
set xlabel "slab tensile strength {/Symbol s}_t (kPa)"
V = uvals(f, "slab.youngs_modulus")
plot for [v in V] f using (col("slab.tensile_strength")*1e-3):(abs(col("slab.youngs_modulus")-(v+0)) <= 1e-9*abs(v+0) ? @lstar : NaN) w lp pt 7 ps 1.3 lw 2 t sprintf("E = %g MPa", (v+0)*1e-6), \
     for [v in V] f using (col("slab.tensile_strength")*1e-3):(abs(col("slab.youngs_modulus")-(v+0)) <= 1e-9*abs(v+0) && strcol("outcome") eq "END" ? L : NaN) w p pt 8 ps 2.5 lc rgb c_black notitle, \
     f using (col("slab.tensile_strength")*1e-3):(strcol("outcome") eq "ARR" ? col("arrest_distance_m") : NaN) w p pt 6 ps 2.5 lw 2 lc rgb c_purple t "ARR: the crack stopped in the weak layer (at its arrest distance)", \
     f using (col("slab.tensile_strength")*1e-3):(strcol("outcome") eq "NONE" ? 0 : NaN) w p pt 3 ps 2 lw 2 lc rgb c_purple t "NONE: no self-propagation (no PST result)", \
     g using (col("slab.tensile_strength")*1e-3):(col("sf_after_front_end") == 1 ? @lstar : NaN) w p pt 12 ps 3 lw 2 lc rgb c_green t "END: slab broke after the WL front reached the end", \
     g using (col("slab.tensile_strength")*1e-3):(col("slab_fracture_time_s") < 0 ? @lstar : NaN) w p pt 2 ps 3 lw 2 lc rgb "#e07000" t "slab broke in settling (t < 0)", \
     g using (col("slab.tensile_strength")*1e-3):(col("critical_length_m") == 0 ? @lstar : NaN) w p pt 3 ps 3 lw 2 lc rgb c_black t "WL collapsed in settling (a_c = 0)"
# 2: l* vs E, one curve per sigma_t
set xlabel "E (MPa)"
S = uvals(f, "slab.tensile_strength")
plot for [s in S] f using (col("slab.youngs_modulus")*1e-6):(abs(col("slab.tensile_strength")-(s+0)) <= 1e-9*abs(s+0) ? @lstar : NaN) w lp pt 7 ps 1.3 lw 2 t sprintf("{/Symbol s}_t = %g kPa", (s+0)*1e-3), \
     for [s in S] f using (col("slab.youngs_modulus")*1e-6):(abs(col("slab.tensile_strength")-(s+0)) <= 1e-9*abs(s+0) && strcol("outcome") eq "END" ? L : NaN) w p pt 8 ps 2.5 lc rgb c_black notitle, \
     f using (col("slab.youngs_modulus")*1e-6):(strcol("outcome") eq "ARR" ? col("arrest_distance_m") : NaN) w p pt 6 ps 2.5 lw 2 lc rgb c_purple t "ARR: the crack stopped in the weak layer (at its arrest distance)", \
     f using (col("slab.youngs_modulus")*1e-6):(strcol("outcome") eq "NONE" ? 0 : NaN) w p pt 3 ps 2 lw 2 lc rgb c_purple t "NONE: no self-propagation (no PST result)", \
     g using (col("slab.youngs_modulus")*1e-6):(col("sf_after_front_end") == 1 ? @lstar : NaN) w p pt 12 ps 3 lw 2 lc rgb c_green t "END: slab broke after the WL front reached the end", \
     g using (col("slab.youngs_modulus")*1e-6):(col("slab_fracture_time_s") < 0 ? @lstar : NaN) w p pt 2 ps 3 lw 2 lc rgb "#e07000" t "slab broke in settling (t < 0)", \
     g using (col("slab.youngs_modulus")*1e-6):(col("critical_length_m") == 0 ? @lstar : NaN) w p pt 3 ps 3 lw 2 lc rgb c_black t "WL collapsed in settling (a_c = 0)", \
     f using (col("slab.youngs_modulus")*1e-6):(col("critical_length_m")) smooth unique w lp pt 4 dt 2 lw 2 lc rgb c_grey t "a_c (mean over {/Symbol s}_t)"
unset multiplot
unset output
# the same figure once more as a PDF (an old-style if: the whole line; a file
# loaded inside braces could not hold the old-style ifs above)
if (fmt eq "png") fmt = "pdf"; load ARG0
