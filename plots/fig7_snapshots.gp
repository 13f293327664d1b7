# fig7_snapshots.gp -- grain snapshots coloured by vertical displacement, one
# panel per output time stacked vertically (after Fig. 7 of Gaume et al. 2015).
#
# Input : DIR/FILE for each FILE in `files`, snapshot CSVs with header
#         "x_m,y_m,r_m,layer,dx_m,dy_m" (dy_m = y - y_rest, m: negative when a
#         grain moved down).  `times` lists the matching times (s).
# Output: DIR/fig7_snapshots.png (1400 x (250 per panel + 60), terminal pngcairo).
# Usage : gnuplot -e "dir='runs/default'; files='snap_0.100.csv snap_0.260.csv'; times='0.1 0.26'" plots/fig7_snapshots.gp
#
# Grains are drawn at their true radius with a 1:1 aspect ratio; mobile grains
# are filled with the palette colour of dy in cm (one colour range for all the
# panels), fixed substratum grains (layer 0) in grey.

if (!exists("dir")) dir = "."
if (!exists("files") || words(files) < 1) {
    print "fig7_snapshots.gp: set files='snap_A.csv snap_B.csv ...' (and times='tA tB ...')"
    exit status 1
}
if (!exists("times")) times = ""

# Keep only the snapshots that exist (a run may end before a snapshot time).
have = ""; have_t = ""
do for [i=1:words(files)] {
    f = dir . "/" . word(files, i)
    if (system("test -r '" . f . "' && echo 1 || echo 0") eq "1") {
        have = have . " " . word(files, i)
        have_t = have_t . " " . ((strlen(word(times, i)) > 0) ? word(times, i) : "-")
    } else {
        print "fig7_snapshots.gp: skipping missing " . f
    }
}
if (words(have) < 1) { print "fig7_snapshots.gp: no snapshot file found in " . dir; exit status 1 }
files = have; times = have_t
N = words(files)
path(i) = dir . "/" . word(files, i)
outfile = dir . "/fig7_snapshots.png"

set encoding utf8
set datafile separator comma
set datafile missing NaN   # a computed NaN skips the row

# Common extent (grain edges) and colour range (mobile grains) over all files.
xlo = 1e30; xhi = -1e30; ylo = 1e30; yhi = -1e30
clo = 1e30; chi = -1e30
do for [i=1:N] {
    stats path(i) skip 1 using ($1 - $3):($2 - $3) nooutput
    xlo = (STATS_min_x < xlo) ? STATS_min_x : xlo
    ylo = (STATS_min_y < ylo) ? STATS_min_y : ylo
    stats path(i) skip 1 using ($1 + $3):($2 + $3) nooutput
    xhi = (STATS_max_x > xhi) ? STATS_max_x : xhi
    yhi = (STATS_max_y > yhi) ? STATS_max_y : yhi
    undefine STATS_*
    stats path(i) skip 1 using (($4 == 0) ? NaN : 100 * $6) nooutput
    if (exists("STATS_records") && STATS_records > 0) {
        clo = (STATS_min < clo) ? STATS_min : clo
        chi = (STATS_max > chi) ? STATS_max : chi
    }
}
if (clo > chi) { clo = 0; chi = 0 }                     # no mobile grain
if (chi - clo < 1e-6) { clo = clo - 0.01; chi = chi + 0.01 } # flat field (e.g. t = 0)
pad = 0.01 * (xhi - xlo)

set terminal pngcairo size 1400, (250 * N + 60) enhanced font "Sans,11"
set output outfile

set xrange [xlo - pad : xhi + pad]
set yrange [ylo - pad : yhi + pad]
set size ratio -1
set cbrange [clo : chi]
set cblabel "Δy (cm)"
set palette defined (0 "#00007f", 1 "#0000ff", 3 "#00ffff", 5 "#ffff00", 7 "#ff0000", 8 "#7f0000")
set style fill solid 1.0 noborder
set ylabel "y (m)"
set mxtics 5
set key off
set tics front

set multiplot layout N, 1 title "Vertical displacement of the grains (Fig. 7)"
do for [i=1:N] {
    tw = word(times, i)
    if (tw ne "-") { set title sprintf("t = %g s", tw + 0) } else { set title word(files, i) noenhanced }
    if (i == N) { set xlabel "x (m)" } else { unset xlabel }
    plot path(i) skip 1 using 1:(($4 == 0) ? $2 : NaN):3 with circles fc rgb "#a0a0a0", \
         path(i) skip 1 using 1:(($4 == 0) ? NaN : $2):3:(100 * $6) with circles fc palette
}
unset multiplot
unset output
