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
f = dir . "/fig10d.csv"
fg = "< paste -d, '" . dir . "/fig10d.csv' '" . dir . "/fig10d_front.csv'"
eval terminal(fmt, 23.8, 15.9, dir . "/fig10d")
set title "Fig. 10d: crack speed vs slope angle ({/Symbol r} = 100 kg/m^3, E = 4 MPa, {/Symbol s}_t = inf)\n" . note
set xlabel "slope angle {/Symbol y} (degrees)"
set ylabel "crack speed (m/s)"

set yrange [0:*]
plot fg using (col("geometry.slope_deg")*1):(col("crack_speed_valid") == 1 ? col("crack_speed_mps") : NaN) w lp pt 7 ps 1.3 lw 2 lc rgb c_red t "c, surface markers (crack\\_speed\\_mps; drawn only where crack\\_speed\\_valid)", \
     fg using (col("geometry.slope_deg")*1):(col("crack_speed_wl_front_mps")) w lp pt 5 ps 1.3 lw 2 lc rgb c_blue t "c, weak-layer front (crack\\_speed\\_wl\\_front\\_mps)", \
     f using (col("geometry.slope_deg")*1):(col("elastic_wave_speed_mps")/10) w lp pt 1 dt 2 lw 2 lc rgb c_grey t "c^e/10", \
     fg using (col("geometry.slope_deg")*1):(col("critical_length_m") == 0 ? 0 : NaN) w p pt 3 ps 3 lw 2 lc rgb c_black t "WL collapsed in settling (a_c = 0): no speed"
unset output
# the same figure once more as a PDF (an old-style if: the whole line; a file
# loaded inside braces could not hold the old-style ifs above)
if (fmt eq "png") fmt = "pdf"; load ARG0
