# Fracture-arrest regime map (SF vs END) over slab density and thickness, from
# params/advise/arrest_table.csv (tools/advise_table.sh); run from the repository root.
set datafile separator ","
set datafile columnheaders
set datafile missing "nan"
set terminal pngcairo size 1300,560 font "Sans,11" enhanced
if (!exists("table")) table = "params/advise/arrest_table.csv"
if (!exists("png")) png = "plots/advise/regime_map.png"
set output png
t = table
L = real(system("sed -n 's/^# meta: column_length_m = //p' " . t))
K = system("sed -n 's/^# meta: wl_strength_over_load = //p' " . t)
set multiplot layout 1,2 title sprintf("Fracture arrest in a %.0f m PST: SF (slab fracture at l*, labelled in m) or END; " . \
    "E, {/Symbol s}_t from {/Symbol r}; {/Symbol s}_c^{WL} = %s {/Symbol r} g D cos{/Symbol y}", L, K)
set xlabel "slab density {/Symbol r} (kg/m^3)"
set ylabel "slab thickness D (m)"
set xrange [80:320]
set yrange [0.12:0.88]
set grid
set key below box
set cbrange [0:L]
set cblabel "l* (m)"
set palette defined (0 "#2166ac", 0.5 "#fddb92", 1 "#b2182b")
is(o, psi) = (strcol("outcome") eq o && column("slope_deg") == psi)
do for [psi in "0 23"] {
  set title sprintf("{/Symbol y} = %s{/Symbol \260}", psi)
  p = real(psi)
  plot t using (is("SF", p) ? column("density_kg_m3") : NaN):"thickness_m":"propagation_distance_m" \
         with points pt 7 ps 3 lc palette title "SF (arrest)", \
       t using (is("SF", p) ? column("density_kg_m3") : NaN):(column("thickness_m") + 0.045): \
         (sprintf("%.2f", column("propagation_distance_m"))) with labels font ",9" notitle, \
       t using (is("END", p) && strcol("slab_fracture_after_collapse") eq "false" ? column("density_kg_m3") : NaN):"thickness_m" \
         with points pt 8 ps 2.5 lw 2 lc rgb "black" title "END (no slab fracture)", \
       t using (is("END", p) && strcol("slab_fracture_after_collapse") eq "true" ? column("density_kg_m3") : NaN):"thickness_m" \
         with points pt 12 ps 2.5 lw 2 lc rgb "#555555" title "END (slab broke after the whole layer collapsed)"
}
unset multiplot
