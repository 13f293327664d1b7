# doe.gp -- the design of experiments of issue 18 (docs/MODEL.md section 17):
# each calibrated design of plots/fidelity/doe1_designs.csv and doe2_designs.csv
# (weak-layer bond stiffness x softening u_f x run.damping), one point per
# design.  (a) the training plane: in-run a_c against the marker speed of the
# default scene (case #1, rho = 250), with the targets of Fig. 8 and Fig. 12b;
# (b) sigma_xx^m over Eq. 7-8 at rho = 100 and 150 (elastic slab) against u_f,
# with the band the issue asks for and the static bound of a beam on the
# measured layer; (c) the largest rebound against run.damping; (d) the marker
# speed at rho = 100 and 300 against u_f, with Fig. 12b's 15 and 45 m/s +- 30 %.
#   gnuplot plots/fidelity/doe.gp      (from the repository root)
if (!exists("dir")) dir = "plots/fidelity"
set terminal pngcairo size 1400,1000 font "DejaVu Sans,12"
set output dir."/doe.png"
set datafile separator ","
set datafile missing "nan"
set key autotitle columnhead
d1 = dir."/doe1_designs.csv"
d2 = dir."/doe2_designs.csv"
set multiplot layout 2,2 title "Issue 18: one point per calibrated design. Colour: u_f = 3 (dark blue), 10 (light blue), 30 (green), 100 (orange), 200 and 300 (red); marker: run.damping = 0 (disc), 0.15 (square), 0.3 (pentagon)" font ",11"
# colour by u_f (column 3), point type by damping (column 4)
ufc(u) = u < 5 ? 0x0072B2 : u < 20 ? 0x56B4E9 : u < 50 ? 0x009E73 : u < 150 ? 0xE69F00 : 0xD55E00
pt(dmp) = dmp < 0.05 ? 7 : dmp < 0.2 ? 5 : 15
set grid lc rgb "#dddddd"
set key off
set title "(a) training plane: default scene (rho = 250)"
set xlabel "in-run a_c (m)"
set ylabel "marker crack speed (m/s)"
set object 1 rect from 0.2,26 to 0.4,48 fc rgb "#e8e8e8" fs solid 0.6 noborder behind
set label 1 "training targets\n(Fig. 8, Fig. 12b)" at 0.30,45 center font ",10"
set xrange [0:0.55]
set yrange [0:65]
plot d1 using "ac_m":"c250_mps":(pt(column(4))):(ufc(column(3))) with points pt variable ps 1.8 lc rgb variable, \
     d2 using "ac_m":"c250_mps":(pt(column(4))):(ufc(column(3))) with points pt variable ps 1.8 lc rgb variable
unset object 1
unset label 1
set title "(b) {/Symbol s}_{xx}^m / Eq. 7-8, elastic slab (open grey: rho = 150)"
set xlabel "weak-layer softening u_f"
set ylabel "{/Symbol s}_{xx}^m / {/Symbol s}_{xx}^{m,th}"
set logscale x
set xrange [2:400]
set yrange [0:1.3]
set object 2 rect from 2,0.75 to 400,1.25 fc rgb "#e8e8e8" fs solid 0.6 noborder behind
set label 2 "issue's band" at 3,1.18 font ",10"
set arrow 1 from 2,0.64 to 400,0.64 nohead dt 2 lc rgb "black"
set label 3 "static beam on the measured layer (rho = 100)" at 3,0.68 font ",10"
plot d1 using "weak_layer.bond_softening":"sig_bt_100":(pt(column(4))):(ufc(column(3))) with points pt variable ps 1.8 lc rgb variable, \
     d1 using "weak_layer.bond_softening":"sig_bt_150" with points pt 6 ps 1.2 lc rgb "#888888", \
     d2 using "weak_layer.bond_softening":"sig_bt_100":(pt(column(4))):(ufc(column(3))) with points pt variable ps 1.8 lc rgb variable
unset object 2
unset label 2
unset label 3
unset arrow 1
unset logscale x
set title "(c) rebound after the collapse, default scene"
set xlabel "run.damping"
set ylabel "largest rebound / h_c"
set xrange [-0.05:0.35]
set yrange [0:2]
set arrow 2 from -0.05,0.2 to 0.35,0.2 nohead dt 2 lc rgb "black"
set label 4 "target <= 0.2 h_c" at 0.2,0.28 font ",10"
plot d1 using "run.damping":"rebound_hc":(pt(column(4))):(ufc(column(3))) with points pt variable ps 1.8 lc rgb variable, \
     d2 using "run.damping":"rebound_hc":(pt(column(4))):(ufc(column(3))) with points pt variable ps 1.8 lc rgb variable
unset arrow 2
unset label 4
set title "(d) marker speed at rho = 100 (filled) and 300 (open)"
set xlabel "weak-layer softening u_f"
set ylabel "marker crack speed (m/s)"
set logscale x
set xrange [2:400]
set yrange [0:70]
set object 3 rect from 2,10.5 to 400,19.5 fc rgb "#e8e8e8" fs solid 0.6 noborder behind
set object 4 rect from 2,31.5 to 400,58.5 fc rgb "#f0f0f0" fs solid 0.6 noborder behind
set label 5 "Fig. 12b, rho = 300, +-30 %" at 2.5,55 font ",10"
set label 6 "rho = 100" at 2.5,18 font ",10"
plot d1 using "weak_layer.bond_softening":"c100_mps":(ufc(column(3))) with points pt 7 ps 1.6 lc rgb variable, \
     d1 using "weak_layer.bond_softening":"c300_mps":(ufc(column(3))) with points pt 6 ps 1.6 lc rgb variable, \
     d2 using "weak_layer.bond_softening":"c100_mps":(ufc(column(3))) with points pt 7 ps 1.6 lc rgb variable, \
     d2 using "weak_layer.bond_softening":"c300_mps":(ufc(column(3))) with points pt 6 ps 1.6 lc rgb variable
unset multiplot
