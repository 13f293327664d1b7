# calib_slab.gp -- stress-strain curves of the virtual uniaxial test of the slab
# (`pst calibrate slab`), with the line of the target Young's modulus.
#
# Input : DIR/stress_strain.csv, header "test,strain,stress_pa", the rows of
#         test=tension first, then test=compression (strain -, stress Pa,
#         tension positive).
#         Target E (Pa) for the reference line sigma = E eps: the variable E if
#         given (-e "E=7.8e6"), else the key youngs_modulus_target_pa of
#         DIR/calibration.json if that file has it, else no line is drawn.
#         Likewise the target tensile strength (variable sigt, else the key
#         tensile_strength_target_pa; "inf" or missing: no line).
# Output: DIR/calib_slab.png (900 x 650, terminal pngcairo).
# Usage : gnuplot -e "dir='/tmp/cal_s'" plots/calib_slab.gp
#         gnuplot -e "dir='/tmp/cal_s'; E=7.8e6" plots/calib_slab.gp

if (!exists("dir")) dir = "."
infile  = dir . "/stress_strain.csv"
jsonfile = dir . "/calibration.json"
outfile = dir . "/calib_slab.png"

set encoding utf8
set datafile separator comma

# Number after "key": in the JSON file, as a string ("" if absent or not a number).
json_num(key) = system('sed -nE ''s/.*"' . key . '": *([-+0-9.eE]+).*/\1/p'' "' . jsonfile . '" 2>/dev/null | head -n 1')

if (!exists("E")) { Es = json_num("youngs_modulus_target_pa"); if (strlen(Es) > 0) { E = Es + 0.0 } }
if (exists("E")) { E = E + 0.0 }
if (!exists("sigt")) { Ss = json_num("tensile_strength_target_pa"); if (strlen(Ss) > 0) { sigt = Ss + 0.0 } }
if (exists("sigt")) { sigt = sigt + 0.0 }

# data range (strain in per mille), for the reference lines
stats infile skip 1 using ($2 * 1e3) nooutput
if (!exists("STATS_records") || STATS_records < 1) {
    print "calib_slab.gp: no data in " . infile
    exit status 1
}
emin = STATS_min
emax = STATS_max

set terminal pngcairo size 900,650 enhanced font "Sans,11"
set output outfile
set title "Virtual uniaxial test of the slab"
set xlabel "strain ε (‰)"
set ylabel "stress σ_{xx} (kPa)"
set xzeroaxis lt -1 lw 1
set yzeroaxis lt -1 lw 1
set grid lc rgb "#dddddd"
set key bottom right box opaque reverse Left spacing 1.2 width 1
set samples 500

is(name) = strcol(1) eq name

# E eps in kPa with eps in per mille: E (x / 1e3) / 1e3
eline(x) = (x >= emin && x <= emax) ? E * x * 1e-6 : NaN
has_E = exists("E") && E == E && E > 0
has_st = exists("sigt") && sigt == sigt && sigt > 0 && sigt < 1e30
if (has_st) {
    set arrow 1 from graph 0, first sigt / 1e3 to graph 1, first sigt / 1e3 nohead dt 3 lc rgb "#555555" lw 1.2
    set label 1 sprintf("target σ_t = %.3g kPa", sigt / 1e3) at graph 0.98, first sigt / 1e3 right offset 0, 0.7 tc rgb "#555555"
}

set offsets 0, 0, graph 0.05, graph 0.05
set xrange [emin - 0.05 * (emax - emin) : emax + 0.05 * (emax - emin)]

if (has_E) {
    # the target line last, thin and dashed over the wide measured curves
    plot infile skip 1 using (is("tension") ? $2 * 1e3 : NaN):($3 / 1e3) with lines lw 4 lc rgb "#e08070" title "tension", \
         infile skip 1 using (is("compression") ? $2 * 1e3 : NaN):($3 / 1e3) with lines lw 4 lc rgb "#7fa8d0" title "compression", \
         eline(x) with lines dt (6, 6) lw 1.2 lc rgb "black" \
             title sprintf("target E = (k_n + kbar_n)/(π r) = %.3g MPa", E / 1e6)
} else {
    plot infile skip 1 using (is("tension") ? $2 * 1e3 : NaN):($3 / 1e3) with lines lw 2 lc rgb "#c0392b" title "tension", \
         infile skip 1 using (is("compression") ? $2 * 1e3 : NaN):($3 / 1e3) with lines lw 2 lc rgb "#2e6da4" title "compression"
}
unset output
