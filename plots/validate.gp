# pst validate: the confusion matrix of observed against predicted outcomes
# and the predicted l* against the observed one for SF tests.
# gnuplot -e "dir='DIR'" plots/validate.gp reads DIR/confusion.csv and
# DIR/validation.csv (src/advise/validate.c), writes DIR/validation.png.
if (!exists("dir")) dir = "."
set datafile separator ","
set terminal pngcairo size 1200,520 font "Sans,11" enhanced
set output dir . "/validation.png"
set multiplot layout 1,2 title "pst validate: the advise table's predictions against field PSTs"
# 1: counts, observed rows (END, SF, ARR) x predicted columns (END, SF, ARR, none)
set title "confusion matrix (counts)"
set xrange [-0.5:3.5]
set yrange [2.5:-0.5]
set xtics ("END" 0, "SF" 1, "ARR" 2, "no answer" 3)
set ytics ("END" 0, "SF" 1, "ARR" 2)
set xlabel "predicted"
set ylabel "observed"
set cblabel "tests"
set palette defined (0 "white", 1 "#2166ac")
unset key
idx(s) = s eq "END" ? 0 : s eq "SF" ? 1 : s eq "ARR" ? 2 : 3
plot dir . "/confusion.csv" skip 1 using (idx(strcol(2))):(idx(strcol(1))):3 with image, \
     "" skip 1 using (idx(strcol(2))):(idx(strcol(1))):(sprintf("%d", column(3))) with labels font ",14"
# 2: l*, predicted against observed, for the SF tests predicted SF
set title "l* of SF tests predicted SF (m)"
set autoscale
set xrange [0:*]
set yrange [0:*]
set xtics auto
set ytics auto
set xlabel "observed l* (m)"
set ylabel "predicted l* (m)"
set grid
set datafile missing "nan"
set key bottom right box opaque
plot dir . "/validation.csv" skip 1 using (strcol(9) eq "SF" && strcol(10) eq "SF" ? column(12) : NaN):13 \
       with points pt 7 ps 1.5 lc rgb "#b2182b" title "SF test", x with lines dt 2 lc rgb "black" title "predicted = observed"
unset multiplot
