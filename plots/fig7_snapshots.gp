# fig7_snapshots.gp -- the grains at the run's snapshot frames, coloured by
# their displacement toward the substratum, one panel per frame stacked on a
# shared x axis (after Fig. 7 of Gaume et al. 2015).
#
# Input : DIR/snapshots.csv (src/run/frames.c): one row per frame,
#           t_s,event,name,saw_x_m,wl_front_x_m,dy_lo_m,dy_hi_m,sxx_lo_pa,sxx_hi_pa
#         DIR/snap_NAME.csv for each row: x_m,y_m,r_m,layer,dx_m,dy_m
#         (dy_m > 0 toward the substratum: the slab dropped; layer 0 is the
#         fixed substratum); DIR/breaks.csv (optional): the slab's broken
#         bonds, drawn where they broke.
# Output: DIR/fig7_snapshots.png (200 dpi) and .pdf, 17 cm wide.
# Usage : gnuplot -e "dir='runs/default'" plots/fig7_snapshots.gp
#         optional: l_star=0.9 (SF: a dashed line at l* in the panels after
#         t_fracture=...), outcome='SF'
#
# Geometry at equal aspect (1 m across = 1 m up), x and y tight on the moving
# grains (the fixed substratum, which runs half a column beyond each end, is
# cut at the column); one colour scale for every panel, from the 5th to the
# 95th percentile of the slab grains' dy over all frames (a few debris grains
# do not set it; values beyond it take the end colours); viridis.  Marks: the
# saw tip (black triangle under the weak layer), the weak-layer crack tip
# (orange triangle), the slab's broken bonds (black dots), l*.

here = (strstrt(ARG0, "/") > 0) ? system("dirname '" . ARG0 . "'") . "/" : ""
load here . "style.gp"
if (!exists("dir")) dir = "."
list = dir . "/snapshots.csv"
breaks = dir . "/breaks.csv"
outbase = dir . "/fig7_snapshots"
set datafile separator comma
set datafile missing NaN

if (!readable(list)) { print "fig7_snapshots.gp: no " . list; exit status 1 }
stats list skip 1 using 1 nooutput
N = STATS_records
if (N < 1) { print "fig7_snapshots.gp: no frame in " . list; exit status 1 }
array T[N]; array EV[N]; array NM[N]; array SAW[N]; array TIP[N]
do for [k=1:N] {
    stats list skip 1 every ::(k-1)::(k-1) using (T[k] = $1, EV[k] = strcol(2), NM[k] = strcol(3), \
        SAW[k] = $4, TIP[k] = $5, 0) nooutput
}
path(k) = dir . "/snap_" . NM[k] . ".csv"

# extent of the moving grains over every frame, and the colour range
xlo = 1e30; xhi = -1e30; ylo = 1e30; yhi = -1e30
stats list skip 1 using (100 * $6):(100 * $7) nooutput
clo = STATS_min_x; chi = STATS_max_y
do for [k=1:N] {
    stats path(k) skip 1 using (($4 == 0) ? NaN : $1 - $3):(($4 == 0) ? NaN : $2 - $3) nooutput
    xlo = (STATS_min_x < xlo) ? STATS_min_x : xlo
    ylo = (STATS_min_y < ylo) ? STATS_min_y : ylo
    stats path(k) skip 1 using (($4 == 0) ? NaN : $1 + $3):(($4 == 0) ? NaN : $2 + $3) nooutput
    xhi = (STATS_max_x > xhi) ? STATS_max_x : xhi
    yhi = (STATS_max_y > yhi) ? STATS_max_y : yhi
}
if (!(chi > clo)) { clo = clo - 0.05; chi = chi + 0.05 }   # a still slab: any small range
pad = 0.01 * (xhi - xlo)
xlo = xlo - pad; xhi = xhi + pad
ysub = ylo - 0.012          # a sliver of the substratum under the weak layer
yhi = yhi + 0.01

event_words(e) = (e eq "before_onset") ? "before the onset" : (e eq "onset") ? "onset of self-propagation" : \
    (e eq "slab_fracture") ? "slab fracture" : (e eq "front_end") ? "weak layer failed to the far end" : \
    (e eq "arrest") ? "crack arrested in the weak layer" : (e eq "end") ? "end of the run" : ""
panel_title(k) = sprintf("(%c)  t = %.3f s", 96 + k, T[k]) . (strlen(event_words(EV[k])) ? ",  " . event_words(EV[k]) : "")
have_lstar = exists("l_star") && exists("t_fracture")
have_breaks = readable(breaks)

# page: panels of the slab's own aspect, one colour bar on the right
W = 17.0; Lm = 1.45; Rm = 2.6; Tm = 0.1; Bm = 1.5; G = 0.5
style_pt = 8
PW = W - Lm - Rm
PH = PW * (yhi - ysub) / (xhi - xlo)
H = Tm + N * (PH + G) + Bm
ytic = nice_step(yhi - ysub, 3)

do for [fmt in "png pdf"] {
    eval terminal(fmt, W, H, outbase)
    eval style_axes
    eval pal_viridis
    unset grid
    set multiplot
    set xrange [xlo:xhi]
    set yrange [ysub:yhi]
    set cbrange [clo:chi]
    set ytics ytic
    set xtics nice_step(xhi - xlo, 8)
    unset ylabel
    set label 20 "y (m)" at screen 0.22 / W, screen (Bm + 0.5 * (H - Tm - G - Bm)) / H center rotate by 90
    set style fill solid 1.0 noborder
    set key off
    set tics front
    set style textbox opaque noborder margins 1, 1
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
            set cblabel "Δy, toward the substratum (cm)" offset 0.6, 0
            set cbtics nice_step(chi - clo, 7)
        } else {
            unset colorbox
        }
        unset arrow
        if (have_lstar && T[k] >= t_fracture) {
            set arrow 1 from first l_star, graph 0 to first l_star, graph 1 nohead dt 2 lw 1.2 lc rgb c_red front
            set label 2 sprintf("l* = %.2f m", l_star) at first l_star, graph 0.5 offset 0.5, 0 left font ",7" tc rgb c_red boxed front
        } else {
            unset label 2
        }
        if (k == N) {
            # the key of the marks, under the x axis' label
            ky = 0.17 / H
            set label 11 "saw tip" at screen (Lm + 0.1) / W, screen ky left point pt 9 ps 0.8 lc rgb c_black offset 0.7, 0
            set label 12 "weak-layer crack tip" at screen (Lm + 2.2) / W, screen ky left point pt 9 ps 0.8 lc rgb c_orange offset 0.7, 0
            set label 13 "broken slab bonds (where they broke)" at screen (Lm + 6.6) / W, screen ky left point pt 7 ps 0.3 lc rgb c_black offset 0.7, 0
        }
        tri_y = ysub + 0.004
        brk = have_breaks ? sprintf("'%s' skip 1 using ((strcol(5) eq 'slab' && $1 <= %.9g) ? $7 : NaN):8 with points pt 7 ps 0.12 lc rgb c_black, ", breaks, T[k]) : ""
        eval "plot path(k) skip 1 using 1:(($4 == 0) ? $2 : NaN):3 with circles fc rgb c_light, " . \
             "path(k) skip 1 using 1:(($4 == 0) ? NaN : $2):3:(100 * $6) with circles fc palette, " . brk . \
             "'+' using (SAW[k] == SAW[k] && SAW[k] > xlo ? SAW[k] : NaN):(tri_y) every ::0::0 with points pt 9 ps 0.9 lc rgb c_black, " . \
             "'+' using (TIP[k] == TIP[k] && TIP[k] > xlo ? TIP[k] : NaN):(tri_y) every ::0::0 with points pt 9 ps 0.9 lc rgb c_orange"
    }
    unset label
    unset multiplot
    unset output
}
