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
eval terminal(fmt, 34.4, 15.9, dir . "/fig10b")
set multiplot layout 1,2 title "Fig. 10b: crack speed vs slab thickness D (D_{wl} = 4 cm) and WL thickness D_{wl} (D = 20 cm); {/Symbol r} = 100 kg/m^3, E = 4 MPa, {/Symbol s}_t = inf\nD_{wl} sweep: WL NOT calibrated to a_c = 15 cm (paper: *), {/Symbol s}_c^{WL} = 750 Pa " . note
set ylabel "crack speed (m/s)"
set yrange [0:*]
$paper << EOD
x,y
0.1,0
0.8,60
EOD
f = dir . "/fig10b_D.csv"
fg = "< paste -d, '" . dir . "/fig10b_D.csv' '" . dir . "/fig10b_D_front.csv'"
set xlabel "slab thickness D (m)"
plot fg using (col("slab.thickness")):(col("crack_speed_valid") == 1 ? col("crack_speed_mps") : NaN) w lp pt 7 ps 1.3 lw 2 lc rgb c_red t "c, surface markers (only where crack\\_speed\\_valid)", \
     fg using (col("slab.thickness")):(col("crack_speed_wl_front_mps")) w lp pt 5 ps 1.3 lw 2 lc rgb c_blue t "c, weak-layer front", \
     f using (col("slab.thickness")):(col("elastic_wave_speed_mps")/10) w lp pt 1 dt 2 lw 2 lc rgb c_grey t "c^e/10", \
     fg using (col("slab.thickness")):(col("critical_length_m") == 0 ? 0 : NaN) w p pt 3 ps 3 lw 2 lc rgb c_black t "WL collapsed in settling (a_c = 0): no speed", \
     $paper using 1:2 w lp pt 6 ps 2 dt 3 lc rgb c_black t "paper (numbers from its text)"
f = dir . "/fig10b_Dwl.csv"
fg = "< paste -d, '" . dir . "/fig10b_Dwl.csv' '" . dir . "/fig10b_Dwl_front.csv'"
set xlabel "weak-layer thickness D_{wl} (m)"
plot fg using (col("weak_layer.thickness")):(col("crack_speed_valid") == 1 ? col("crack_speed_mps") : NaN) w lp pt 7 ps 1.3 lw 2 lc rgb c_red t "c, surface markers (only where crack\\_speed\\_valid)", \
     fg using (col("weak_layer.thickness")):(col("crack_speed_wl_front_mps")) w lp pt 5 ps 1.3 lw 2 lc rgb c_blue t "c, weak-layer front", \
     f using (col("weak_layer.thickness")):(col("elastic_wave_speed_mps")/10) w lp pt 1 dt 2 lw 2 lc rgb c_grey t "c^e/10", \
     fg using (col("weak_layer.thickness")):(col("critical_length_m") == 0 ? 0 : NaN) w p pt 3 ps 3 lw 2 lc rgb c_black t "WL collapsed in settling (a_c = 0): no speed"
unset multiplot
unset output
# the same figure once more as a PDF (an old-style if: the whole line; a file
# loaded inside braces could not hold the old-style ifs above)
if (fmt eq "png") fmt = "pdf"; load ARG0
