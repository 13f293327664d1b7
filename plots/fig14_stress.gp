# fig14_stress.gp -- map of the slab's normal stress sigma_xx at one time
# (after Fig. 14 of Gaume et al. 2015).
#
# Input : DIR/FILE, a map written by love_write_map (analysis/love.c): header
#         "x_m,y_m,sxx_pa", a regular grid, one block per grid row (y outer,
#         x inner) and a blank line between blocks, as pm3d reads it.
#         sigma_xx is the Love-homogenised grain stress interpolated
#         bilinearly between the grains, tension positive (Pa).
# Output: DIR/fig14_<FILE without .csv>.png (1600 pixels wide; the height
#         follows the slab's aspect ratio; terminal pngcairo).
# Usage : gnuplot -e "dir='runs/default'; file='stress_0.280.csv'; t=0.28; xtip=0.9" plots/fig14_stress.gp
#
# Variables: dir (default "."), file (required), t (time in s, for the title;
# optional), xtip (crack-tip x in m, drawn as a dashed vertical line with an
# arrow; absent or NaN: not drawn), cbmax (optional: half-width of the colour
# range in kPa, to give several maps the same scale; default max |sigma_xx|).
# sigma_xx is drawn in kPa with a diverging palette centred on zero:
# compression blue, zero white, tension red; aspect ratio 1:1 in metres.

if (!exists("dir")) dir = "."
if (!exists("file")) {
    print "fig14_stress.gp: set file='stress_T.csv' (and dir, t, xtip)"
    exit status 1
}
infile = dir . "/" . file
base = (strlen(file) > 4 && file[strlen(file)-3:] eq ".csv") ? file[1:strlen(file)-4] : file
outfile = dir . "/fig14_" . base . ".png"
if (system("test -r '" . infile . "' && echo 1 || echo 0") ne "1") {
    print "fig14_stress.gp: cannot read " . infile
    exit status 1
}

set encoding utf8
set datafile separator comma

# extent of the grid (m) and the largest |sigma_xx| (kPa)
stats infile skip 1 using 1:2 nooutput
if (!exists("STATS_records") || STATS_records < 1) {
    print "fig14_stress.gp: no data in " . infile
    exit status 1
}
xlo = STATS_min_x; xhi = STATS_max_x; ylo = STATS_min_y; yhi = STATS_max_y
stats infile skip 1 using ($3 / 1000.0) nooutput
smax = (abs(STATS_min) > abs(STATS_max)) ? abs(STATS_min) : abs(STATS_max)
if (exists("cbmax") && cbmax > 0) smax = cbmax
if (smax <= 0) smax = 1.0   # a stress-free slab: any symmetric range
one_row = (yhi <= ylo)   # a one-row slab: no surface for pm3d, grid points instead
if (xhi <= xlo) { xlo = xlo - 0.01; xhi = xhi + 0.01 }
if (one_row) { ylo = ylo - 0.01; yhi = yhi + 0.01 }

# canvas: a panel Wp x Hp pixels with the slab's aspect ratio (1:1 in metres),
# margins in pixels for the y tics (left), the colour bar (right), the title
# and crack-tip arrow (top) and the x axis (bottom); all placed in screen
# coordinates, so labels and arrows outside the panel land where intended
ratio = (yhi - ylo) / (xhi - xlo)
W = 1600.0; Lm = 160.0; Rm = 250.0; Tm = 110.0; Bm = 90.0
Wp = W - Lm - Rm; Hp = Wp * ratio
if (Hp > 1200) { Hp = 1200.0; Wp = Hp / ratio }
if (Hp < 30) { Hp = 30.0 }   # (a slab thinner than 1/40 of its length: not 1:1)
H = int(Hp + Tm + Bm)
set terminal pngcairo size int(W),H enhanced font "Sans,14"
set output outfile
set lmargin at screen Lm / W
set rmargin at screen (Lm + Wp) / W
set bmargin at screen Bm / (1.0 * H)
set tmargin at screen (Bm + Hp) / H
sx(x) = (Lm + Wp * (x - xlo) / (xhi - xlo)) / W   # x (m) -> screen
sy(px) = px / (1.0 * H)                          # pixels from the bottom -> screen

if (exists("t")) {
    set title sprintf("σ_{xx} at t = %.3f s", t) offset 0,1.6
} else {
    esc(s) = (strlen(s) < 1) ? "" : ((s[1:1] eq "_") ? "\\_" : s[1:1]) . esc(s[2:])   # "_" is literal
    set title "σ_{xx} (" . esc(file) . ")" offset 0,1.6
}
set view map
set xrange [xlo:xhi]
set yrange [ylo:yhi]
set xlabel "x (m)"
set label 10 "y (m)" at screen sx(xlo) - 135.0 / W, screen sy(Bm + Hp / 2) rotate by 90 center
set cbrange [-smax:smax]
set cblabel "σ_{xx} (kPa)" offset 1.5,0
set colorbox user origin screen (Lm + Wp + 40) / W, screen sy(Bm) size screen 36 / W, screen sy(Hp)
set palette defined (-1 "#2166ac", -0.5 "#67a9cf", 0 "#f7f7f7", 0.5 "#ef8a62", 1 "#b2182b")
set palette maxcolors 0
set pm3d map
# about four y tics on any slab thickness (a 2 m x 0.2 m slab is a thin strip)
nice(v) = (v / 10**floor(log10(v)) < 1.5 ? 1 : (v / 10**floor(log10(v)) < 3.5 ? 2 : (v / 10**floor(log10(v)) < 7.5 ? 5 : 10))) * 10**floor(log10(v))
# splot draws each axis' tics in proportion to the other axis' length: even
# them out for thin strips
clip(v, lo, hi) = (v < lo) ? lo : ((v > hi) ? hi : v)
set tics out
set xtics nomirror scale clip(0.5 / ratio, 1, 10)
set ytics nomirror nice((yhi - ylo) / 4) scale clip(2.1 * ratio, 0.1, 1)
set key off

# crack tip: dashed line across the slab and an arrow above it
if (exists("xtip") && xtip == xtip && xtip >= xlo && xtip <= xhi) {
    set arrow 1 from first xtip, graph 0 to first xtip, graph 1 nohead dashtype 2 lw 2 lc rgb "black" front
    set arrow 2 from screen sx(xtip), screen sy(Bm + Hp + 38) to screen sx(xtip), screen sy(Bm + Hp) head filled size screen 0.008,20 lw 2 lc rgb "black" front
    set label 1 "crack tip" at screen sx(xtip) + 6.0 / W, screen sy(Bm + Hp + 28) left front
}

if (one_row) {
    splot infile skip 1 using 1:2:($3 / 1000.0) with points pt 7 ps 2 lc palette notitle
} else {
    splot infile skip 1 using 1:2:($3 / 1000.0) with pm3d notitle
}

unset output
