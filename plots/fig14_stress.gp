# fig14_stress.gp -- the slab's normal stress sigma_xx at the run's snapshot
# frames, one map per frame stacked on a shared x axis with one colour scale
# (after Fig. 14 of Gaume et al. 2015).
#
# Input : DIR/snapshots.csv (src/run/frames.c): one row per frame,
#           t_s,event,name,saw_x_m,wl_front_x_m,dy_lo_m,dy_hi_m,sxx_lo_pa,sxx_hi_pa
#         DIR/stress_NAME.csv for each row (analysis/love.c): x_m,y_m,sxx_pa on
#         a regular grid over the slab's rest lattice (Love stress per grain,
#         interpolated bilinearly; tension positive); DIR/snap_NAME.csv (the
#         slab grains' radius, for the outline); DIR/breaks.csv (optional).
# Output: DIR/fig14_stress.png (200 dpi) and .pdf, 17 cm wide.
# Usage : gnuplot -e "dir='runs/default'" plots/fig14_stress.gp
#         optional: sigma_t=1e4 (Pa: marked on the colour bar), l_star and
#         t_fracture (SF: a dashed line at l* from that time on)
#
# The maps are drawn where the slab rests (its rest lattice, equal aspect),
# outlined; the colour scale is symmetric, +-max over the frames of the 1st
# and 99th percentiles of the slab grains' sigma_xx (a few grains at a crack
# do not set it), red tension, blue compression.  Marks: saw tip (black
# triangle) and weak-layer crack tip (orange) under the slab, the slab's
# broken bonds (black dots, where they broke), l*.

here = (strstrt(ARG0, "/") > 0) ? system("dirname '" . ARG0 . "'") . "/" : ""
load here . "style.gp"
if (!exists("dir")) dir = "."
list = dir . "/snapshots.csv"
breaks = dir . "/breaks.csv"
outbase = dir . "/fig14_stress"
set datafile separator comma
set datafile missing NaN

if (!readable(list)) { print "fig14_stress.gp: no " . list; exit status 1 }
stats list skip 1 using 1 nooutput
N0 = STATS_records
array T[N0]; array EV[N0]; array NM[N0]; array SAW[N0]; array TIP[N0]; array LO[N0]; array HI[N0]
N = 0
do for [k=1:N0] {
    stats list skip 1 every ::(k-1)::(k-1) using (t = $1, e = strcol(2), nm = strcol(3), saw = $4, tip = $5, \
        lo = $8, hi = $9, 0) nooutput
    if (readable(dir . "/stress_" . nm . ".csv")) {   # frames with a map only
        N = N + 1
        T[N] = t; EV[N] = e; NM[N] = nm; SAW[N] = saw; TIP[N] = tip; LO[N] = lo; HI[N] = hi
    }
}
if (N < 1) { print "fig14_stress.gp: no stress map listed in " . list; exit status 1 }
map(k) = dir . "/stress_" . NM[k] . ".csv"

# the grid's extent (rest lattice), the slab grain radius, the colour range (kPa)
stats map(1) skip 1 using 1:2 nooutput
gx0 = STATS_min_x; gx1 = STATS_max_x; gy0 = STATS_min_y; gy1 = STATS_max_y
r = 0.01
if (readable(dir . "/snap_" . NM[1] . ".csv")) {
    stats dir . "/snap_" . NM[1] . ".csv" skip 1 using (($4 == 2) ? $3 : NaN) nooutput
    if (STATS_records > 0) { r = STATS_max }
}
S = 0
do for [k=1:N] {
    a = abs(LO[k]) > abs(HI[k]) ? abs(LO[k]) : abs(HI[k])
    S = (a == a && a > S) ? a : S
}
S = (S > 0) ? S / 1000.0 : 1.0
xlo = gx0 - r - 0.02; xhi = gx1 + r + 0.02
ylo = gy0 - r - 0.022; yhi = gy1 + r + 0.004

event_words(e) = (e eq "before_onset") ? "before the onset" : (e eq "onset") ? "onset of self-propagation" : \
    (e eq "slab_fracture") ? "slab fracture" : (e eq "front_end") ? "weak layer failed to the far end" : \
    (e eq "arrest") ? "crack arrested in the weak layer" : (e eq "end") ? "end of the run" : ""
panel_title(k) = sprintf("(%c)  t = %.3f s", 96 + k, T[k]) . (strlen(event_words(EV[k])) ? ",  " . event_words(EV[k]) : "")
have_lstar = exists("l_star") && exists("t_fracture")
have_st = exists("sigma_t") && sigma_t == sigma_t && sigma_t > 0 && sigma_t < 1e300
have_breaks = readable(breaks)

W = 17.0; Lm = 1.45; Rm = 2.6; Tm = 0.1; Bm = 1.5; G = 0.5
style_pt = 8
PW = W - Lm - Rm
PH = PW * (yhi - ylo) / (xhi - xlo)
H = Tm + N * (PH + G) + Bm

do for [fmt in "png pdf"] {
    eval terminal(fmt, W, H, outbase)
    eval style_axes
    eval pal_diverging
    unset grid
    set multiplot
    set xrange [xlo:xhi]
    set yrange [ylo:yhi]
    set cbrange [-S:S]
    set ytics nice_step(yhi - ylo, 3)
    set xtics nice_step(xhi - xlo, 8)
    unset ylabel
    set label 20 "y at rest (m)" at screen 0.22 / W, screen (Bm + 0.5 * (H - Tm - G - Bm)) / H center rotate by 90
    set key off
    set tics front
    set style textbox opaque noborder margins 1, 1
    set object 1 rectangle from first gx0 - r, first gy0 - r to first gx1 + r, first gy1 + r \
        fillstyle empty border lc rgb c_black lw 0.8 front
    do for [k=1:N] {
        top = H - Tm - (k - 1) * (PH + G) - G
        set lmargin at screen Lm / W
        set rmargin at screen (Lm + PW) / W
        set tmargin at screen top / H
        set bmargin at screen (top - PH) / H
        set label 1 panel_title(k) at screen Lm / W, screen (top + 0.2) / H left noenhanced
        if (k == N) { set xlabel "x (m)" offset 0, 0.6; set format x "%g" } else { unset xlabel; set format x "" }
        if (k == N) {
            set colorbox user origin screen (Lm + PW + 0.35) / W, screen Bm / H size screen 0.3 / W, screen (H - Tm - G - Bm) / H
            set cblabel "σ_{xx} (kPa), tension > 0" offset 0.4, 0
            set cbtics nice_step(2 * S, 8)
            if (have_st && sigma_t / 1000.0 < S) { set cbtics add ("σ_t" sigma_t / 1000.0) }
            set label 11 "saw tip" at screen (Lm + 0.1) / W, screen 0.17 / H left point pt 9 ps 0.8 lc rgb c_black offset 0.7, 0
            set label 12 "weak-layer crack tip" at screen (Lm + 2.2) / W, screen 0.17 / H left point pt 9 ps 0.8 lc rgb c_orange offset 0.7, 0
            set label 13 "broken slab bonds (where they broke)" at screen (Lm + 6.6) / W, screen 0.17 / H left point pt 7 ps 0.3 lc rgb c_black offset 0.7, 0
        } else {
            unset colorbox
        }
        unset arrow
        if (have_lstar && T[k] >= t_fracture) {
            set arrow 1 from first l_star, graph 0 to first l_star, graph 1 nohead dt 2 lw 1.2 lc rgb c_black front
            set label 2 sprintf("l* = %.2f m", l_star) at first l_star, graph 0.5 offset 0.5, 0 left font ",7" boxed front
        } else {
            unset label 2
        }
        tri_y = gy0 - r - 0.011
        brk = have_breaks ? sprintf("'%s' skip 1 using ((strcol(5) eq 'slab' && $1 <= %.9g) ? $7 : NaN):8 with points pt 7 ps 0.12 lc rgb c_black, ", breaks, T[k]) : ""
        eval "plot map(k) skip 1 using 1:2:($3 / 1000.0) with image, " . brk . \
             "'+' using (SAW[k] == SAW[k] && SAW[k] > xlo ? SAW[k] : NaN):(tri_y) every ::0::0 with points pt 9 ps 0.9 lc rgb c_black, " . \
             "'+' using (TIP[k] == TIP[k] && TIP[k] > xlo ? TIP[k] : NaN):(tri_y) every ::0::0 with points pt 9 ps 0.9 lc rgb c_orange"
    }
    unset label
    unset object
    unset multiplot
    unset output
}
