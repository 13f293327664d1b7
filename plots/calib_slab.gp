# calib_slab.gp -- stress-strain curves of the virtual uniaxial test of the slab
# (`pst calibrate slab`), with the line of the target Young's modulus; and,
# when the calibration ran the fracture test, a second panel: the stress on
# the notched sample's ligament against the plate's travel and against the
# opening across the notch, to complete separation, with the measured G_f.
#
# Input : DIR/stress_strain.csv, header "test,strain,stress_pa", the rows of
#         test=tension first, then test=compression (strain -, stress Pa,
#         tension positive).
#         Target E (Pa) for the reference line sigma = E eps: the variable E if
#         given (-e "E=7.8e6"), else the key youngs_modulus_target_pa of
#         DIR/calibration.json if that file has it, else no line is drawn.
#         Likewise the target tensile strength (variable sigt, else the key
#         tensile_strength_target_pa; "inf" or missing: no line).
#         DIR/fracture.csv (optional), header "plate_travel_m,stress_pa,
#         gauge_opening_m"; the keys fracture_energy_measured_j_m2 and
#         fracture_energy_target_j_m2 of DIR/calibration.json for its label.
# Output: DIR/calib_slab.png (200 dpi) and .pdf, 8.5 x 7 cm (one column), or
#         17 x 7 cm (two columns) with the fracture panel.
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

# E eps in kPa with eps in per mille: E (x / 1e3) / 1e3
eline(x) = (x >= emin && x <= emax) ? E * x * 1e-6 : NaN
has_E = exists("E") && E == E && E > 0
has_st = exists("sigt") && sigt == sigt && sigt > 0 && sigt < 1e30
is(name) = strcol(1) eq name
stats infile skip 1 using ($3 / 1e3) nooutput
smin = STATS_min; smax = STATS_max
if (has_st && sigt / 1e3 > smax) { smax = sigt / 1e3 }
sspan = smax - smin

# the fracture panel's data: travel and opening in micrometres, stress in kPa
fracfile = dir . "/fracture.csv"
has_frac = readable(fracfile)
if (has_frac) {
    stats fracfile skip 1 using ($1 * 1e6) nooutput
    has_frac = STATS_records > 1
}
if (has_frac) {
    umax = STATS_max
    stats fracfile skip 1 using ($3 * 1e6) nooutput
    umax = (STATS_max > umax) ? STATS_max : umax
    stats fracfile skip 1 using ($2 / 1e3) nooutput
    fmin = (STATS_min < 0) ? STATS_min : 0; fmax = STATS_max
    Gs = json_num("fracture_energy_measured_j_m2"); Gt = json_num("fracture_energy_target_j_m2")
    Gl = json_num("fracture_energy_lattice_j_m2")
}

P = 8.5; H = 7.0
W = has_frac ? 2 * P : P
do for [fmt in "png pdf"] {
    eval terminal(fmt, W, H, outbase)
    if (has_frac) { set multiplot }
    eval style_axes
    set lmargin at screen 1.35 / W
    set rmargin at screen (P - 0.3) / W
    set bmargin at screen 1.1 / H
    set tmargin at screen (H - 0.2) / H
    eval xtitle(1, "strain ε (‰), tension > 0", 0.5 * (1.35 + P - 0.3), 0.28, W, H)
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
    unset key
    if (has_frac) {
        # (b) the fracture test: work of the plate = area under the first curve
        set lmargin at screen (P + 1.35) / W
        set rmargin at screen (W - 0.3) / W
        eval xtitle(4, "plate travel, opening across the notch (µm)", P + 0.5 * (1.35 + P - 0.3), 0.28, W, H)
        eval ytitle(5, "stress on the ligament (kPa)", P + 0.3, 0.5 * (H + 0.9), W, H)
        set xrange [0 : 1.05 * umax]
        set yrange [fmin - 0.06 * (fmax - fmin) : fmax + 0.35 * (fmax - fmin)]   # room for the key and G_f above the peak
        set xtics nice_step(umax, 6)
        set ytics nice_step(fmax - fmin, 7)
        set key at graph 0.97, graph 0.97 right top Right samplen 2
        # the lattice's floor 2 r σ_t^2/E, when above l σ_t^2/E (l < 2 r)
        if (strlen(Gs) > 0 && strlen(Gt) > 0) {
            Gtext = sprintf("G_f = %.3g J/m^2 (l σ_t^2/E = %.3g", Gs + 0.0, Gt + 0.0)
            if (strlen(Gl) > 0 && Gl + 0.0 > 1.001 * (Gt + 0.0)) { Gtext = Gtext . sprintf("; 2 r σ_t^2/E = %.3g", Gl + 0.0) }
            set label 6 Gtext . ")" at graph 0.97, graph 0.80 right font ",7"
        }
        plot fracfile skip 1 using ($1 * 1e6):($2 / 1e3) with lines lw 2 lc rgb c_red title "against the plate's travel", \
             fracfile skip 1 using ($3 * 1e6):($2 / 1e3) with lines lw 1.2 lc rgb c_blue title "against the opening"
        unset label
        unset key
        unset multiplot
    }
    unset output
}
