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
L = 2.0
eval terminal(fmt, 34.4, 15.9, dir . "/fig15")
set multiplot layout 1,2 title "Fig. 15b-c: case #1 (D = 20 cm, {/Symbol y} = 0, E from density); dotted verticals: paper's {/Symbol r}' = 180 and {/Symbol r}^{END} = 280 kg/m^3 " . note
sigt(r) = 2.4e5*(r/917.)**2.44      # Eq. 6 (Sigrist), Pa; core/snow.h
e = dir . "/fig15.csv"
f = dir . "/case1.csv"
set xlabel "slab density {/Symbol r} (kg/m^3)"
set xrange [90:310]
set arrow 1 from 180, graph 0 to 180, graph 1 nohead dt 3 lc rgb c_black
set arrow 2 from 280, graph 0 to 280, graph 1 nohead dt 3 lc rgb c_black
set title "15b: maximum tensile stress at the slab surface (elastic slab)"
set ylabel "{/Symbol s}_{xx}^m (kPa)"
set logscale y
set yrange [*:*]
set key below nobox Left reverse font ",10"
plot e using (col("slab.density")):(col("sigma_xx_max_pa")*1e-3) w lp pt 7 ps 1.3 lw 2 lc rgb c_red t "{/Symbol s}_{xx}^m, DEM (this work)", \
     e using (col("slab.density")):(col("beam_theory.sigma_xx_max_pa")*1e-3) w lp pt 4 ps 1.2 lw 2 dt 2 lc rgb c_blue t "{/Symbol s}_{xx}^{m,th}, beam theory (Eq. 8, measured h_c)", \
     [100:300] sigt(x)*1e-3 w l lw 2 dt 4 lc rgb c_green t "{/Symbol s}_t({/Symbol r}) (Eq. 4)"
unset logscale y
set title "15c: propagation distance (case1 sweep, {/Symbol s}_t from density)"
set ylabel "length (m)"
set yrange [0:2.4]
lstar = '(strcol("outcome") eq "END" ? L : col("propagation_distance_m"))'
$paper << EOD
x,y
280,2.3
EOD
g = "< paste -d, '" . dir . "/case1.csv' '" . dir . "/case1_front.csv'"
plot f using (col("slab.density")):(@lstar) w lp pt 7 ps 1.3 lw 2 lc rgb c_red t "l*, DEM", \
     f using (col("slab.density")):(strcol("outcome") eq "END" ? L : NaN) w p pt 8 ps 2.5 lw 2 lc rgb c_black t "END (no arrest), drawn at L = 2 m", \
     f using (col("slab.density")):(strcol("outcome") eq "ARR" ? col("arrest_distance_m") : NaN) w p pt 6 ps 2.5 lw 2 lc rgb c_purple t "ARR: the crack stopped in the weak layer (at its arrest distance)", \
     f using (col("slab.density")):(strcol("outcome") eq "NONE" ? 0 : NaN) w p pt 3 ps 2 lw 2 lc rgb c_purple t "NONE: no self-propagation (no PST result)", \
     g using (col("slab.density")):(col("wl_front_max_m")) w lp pt 2 ps 1.2 lw 1 lc rgb c_green t "farthest weak-layer front (analysis.csv)", \
     g using (col("slab.density")):(col("sf_after_front_end") == 1 ? @lstar : NaN) w p pt 12 ps 3 lw 2 lc rgb c_green t "END: slab broke after the WL front reached the end", \
     f using (col("slab.density")):(col("beam_theory.propagation_distance_m")) w lp pt 4 dt 2 lw 2 lc rgb c_blue t "l*_{bt}, beam theory", \
     $paper using 1:2 w p pt 6 ps 2.5 lw 2 lc rgb c_black t "paper: max. l* = 2.3 m at {/Symbol r}^{END}"
unset multiplot
unset output
# the same figure once more as a PDF (an old-style if: the whole line; a file
# loaded inside braces could not hold the old-style ifs above)
if (fmt eq "png") fmt = "pdf"; load ARG0
