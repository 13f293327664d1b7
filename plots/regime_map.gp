# The outcome map behind `pst advise`: END / SF / ARR of every simulated field PST of
# params/advise/arrest_table.csv (tools/advise_table.sh) over the critical cut length it
# ran at (the r_c axis: a_c of the run, the saw pulled out at the onset) and the slab
# density, one panel per slab thickness (columns) and slope (rows).  SF points carry
# l* (m), ARR points the arrest distance; an SF whose weak-layer front ran on to the
# far end after the slab broke (the field's End: pst advise answers END for it) is an
# open circle; run from the repository root.
set datafile separator ","
set datafile columnheaders
set datafile missing "nan"
set terminal pngcairo size 1800,900 font "Sans,10" enhanced
if (!exists("table")) table = "params/advise/arrest_table.csv"
if (!exists("png")) png = "plots/advise/regime_map.png"
set output png
t = table
L = real(system("sed -n 's/^# meta: column_length_m = //p' " . t))
cut = real(system("sed -n 's/^# meta: max_cut_m = //p' " . t))
gap = real(system("sed -n 's/^# meta: onset_gap_m = //p' " . t))
v = system("sed -n 's/^# meta: saw_speed_mps = //p' " . t)
D = system("awk -F, '!/^#/ && NR > 1 && $3 + 0 > 0 { print $3 }' " . t . " | sort -gu | tr '\\n' ' '")
P = system("awk -F, '!/^#/ && NR > 1 && $1 != \"slope_deg\" { print $1 }' " . t . " | sort -gu | tr '\\n' ' '")
set multiplot layout words(P), words(D) title sprintf("Outcome of a %.0f m PST against the critical cut length r_c (a_c of the run, saw at %s m/s " . \
    "pulled out at the onset) and slab density: SF (l* in m), ARR (arrest distance), END;\nE, {/Symbol s}_t from {/Symbol r}, " . \
    "D_{wl} = 4 cm; no point at r_c > %.1f m (no crack within the cut): the table does not answer there", L, v, cut)
set xrange [0:cut]
set yrange [70:330]
set grid
set key below box font ",9"
is(psi, d) = (column("slope_deg") == psi && abs(column("thickness_m") - d) < 1e-9)
oc(o, psi, d) = (strcol("outcome") eq o && is(psi, d))
ranon(psi, d) = (oc("SF", p, d) && column("wl_front_max_m") >= L - gap)
do for [ps in P] {
  do for [dd in D] {
    p = real(ps); d = real(dd)
    set title sprintf("{/Symbol y} = %g{/Symbol \260}, D = %g m", p, d)
    set xlabel "r_c = a_c (m)"
    set ylabel "slab density (kg/m^3)"
    plot t using (oc("SF", p, d) && !ranon(p, d) ? column("critical_length_m") : NaN):"density_kg_m3" with points pt 7 ps 1.8 lc rgb "#b2182b" title "SF", \
         t using (ranon(p, d) ? column("critical_length_m") : NaN):"density_kg_m3" with points pt 6 ps 1.8 lw 2 lc rgb "#b2182b" \
           title "SF, ran on (END)", \
         t using (oc("SF", p, d) ? column("critical_length_m") : NaN):(column("density_kg_m3") + 12):(sprintf("%.2f", column("propagation_distance_m"))) \
           with labels font ",7" notitle, \
         t using (oc("ARR", p, d) ? column("critical_length_m") : NaN):"density_kg_m3" with points pt 9 ps 1.8 lc rgb "#7030a0" title "ARR", \
         t using (oc("ARR", p, d) ? column("critical_length_m") : NaN):(column("density_kg_m3") - 12):(sprintf("%.2f", column("arrest_distance_m"))) \
           with labels font ",7" notitle, \
         t using (oc("END", p, d) ? column("critical_length_m") : NaN):"density_kg_m3" with points pt 4 ps 1.8 lw 2 lc rgb "#2166ac" title "END", \
         t using (oc("NONE", p, d) && column("critical_length_m") == column("critical_length_m") ? column("critical_length_m") : NaN):"density_kg_m3" \
           with points pt 2 ps 1.5 lc rgb "#777777" title "NONE (unsettled)"
  }
}
unset multiplot
