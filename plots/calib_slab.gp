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
# Output: DIR/calib_slab.png (200 dpi) and .pdf, 8.5 x 7 cm (one column).
# Usage : gnuplot -e "dir='/tmp/cal_s'" plots/calib_slab.gp
#         gnuplot -e "dir='/tmp/cal_s'; E=7.8e6" plots/calib_slab.gp

here = (strstrt(ARG0, "/") > 0) ? system("dirname '" . ARG0 . "'") . "/" : ""
load here . "style.gp"
if (!exists("dir")) dir = "."
infile  = dir . "/stress_strain.csv"
jsonfile = dir . "/calibration.json"
outbase = dir . "/calib_slab"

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

# data range (strain in per mille), for the reference lines
stats infile skip 1 using ($2 * 1e3) nooutput
if (!exists("STATS_records") || STATS_records < 1) {
    print "calib_slab.gp: no data in " . infile
    exit status 1
}
emin = STATS_min
emax = STATS_max

# E eps in kPa with eps in per mille: E (x / 1e3) / 1e3
eline(x) = (x >= emin && x <= emax) ? E * x * 1e-6 : NaN
has_E = exists("E") && E == E && E > 0
has_st = exists("sigt") && sigt == sigt && sigt > 0 && sigt < 1e30
is(name) = strcol(1) eq name
stats infile skip 1 using ($3 / 1e3) nooutput
smin = STATS_min; smax = STATS_max
if (has_st && sigt / 1e3 > smax) { smax = sigt / 1e3 }
sspan = smax - smin

W = 8.5; H = 7.0
do for [fmt in "png pdf"] {
    eval terminal(fmt, W, H, outbase)
    eval style_axes
    set lmargin at screen 1.35 / W
    set rmargin at screen (W - 0.3) / W
    set bmargin at screen 1.1 / H
    set tmargin at screen (H - 0.2) / H
    eval xtitle(1, "strain ε (‰), tension > 0", 0.5 * (1.35 + W - 0.3), 0.28, W, H)
    eval ytitle(2, "stress σ_{xx} (kPa)", 0.3, 0.5 * (H + 0.9), W, H)
    set xzeroaxis lt -1 lw 0.6
    set yzeroaxis lt -1 lw 0.6
    set xrange [emin - 0.05 * (emax - emin) : emax + 0.05 * (emax - emin)]
    set yrange [smin - 0.06 * sspan : smax + 0.12 * sspan]
    set xtics nice_step(emax - emin, 6)
    set ytics nice_step(sspan, 7)
    set samples 500
    set key at graph 0.36, graph 0.25 left top Left reverse samplen 2   # (anchored left: the PNG's key width estimate is wide)
    if (has_st) {
        set arrow 1 from graph 0, first sigt / 1e3 to graph 1, first sigt / 1e3 nohead dt 3 lc rgb c_grey lw 1
        set label 3 sprintf("target σ_t = %.3g kPa", sigt / 1e3) at graph 0.03, first sigt / 1e3 left offset 0, 0.6 font ",7" tc rgb "#555555"
    }
    # the target line last, thin and dashed over the wide measured curves
    plot infile skip 1 using (is("tension") ? $2 * 1e3 : NaN):($3 / 1e3) with lines lw 3 lc rgb c_red title "tension", \
         infile skip 1 using (is("compression") ? $2 * 1e3 : NaN):($3 / 1e3) with lines lw 3 lc rgb c_blue title "compression", \
         (has_E ? eline(x) : NaN) with lines dt 2 lw 1 lc rgb c_black \
             title (has_E ? sprintf("target E, %.3g MPa (Eq. 4)", E / 1e6) : "")
    unset label
    unset arrow
    unset output
}
