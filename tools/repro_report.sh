#!/bin/sh
# repro_report.sh [DIR] -- the measured half of REPRODUCTION.md.
#   tools/repro_report.sh        rewrite REPRODUCTION.md's measured section from plots/repro/
#   tools/repro_report.sh DIR    print the section for the tables in DIR
#
# Reads the tables tools/reproduce.sh leaves in DIR (default plots/repro:
# NAME.csv = a sweep's results.csv, NAME_front.csv, provenance.csv) and rewrites
# the part of REPRODUCTION.md between the lines
#   <!-- BEGIN MEASURED (tools/repro_report.sh) -->  and  <!-- END MEASURED -->
# with the numbers of the last call: per sweep the swept values and the
# answers, the trend (last vs first finite value: rising / falling beyond
# +-10 %, else flat), and the paper's headline numbers.  The prose
# around it (causes, tests) is written by hand.  No simulation is run.
# With DIR given, prints the section to stdout instead (REPRODUCTION.md untouched).
set -eu
cd "$(dirname "$0")/.."
dir=${1:-plots/repro}
doc=REPRODUCTION.md
begin='<!-- BEGIN MEASURED (tools/repro_report.sh) -->'
end='<!-- END MEASURED -->'

# series FILE XCOL YCOL [SCALE]: "x: y, x: y, ...; trend" over the rows of a
# sweep table; y "END"/"SF" outcomes are kept as words; SCALE divides x.
series() {
  [ -f "$1" ] || { printf 'not run'; return; }
  awk -F, -v xc="$2" -v yc="$3" -v sc="${4:-1}" '
    NR == 1 { for (i = 1; i <= NF; i++) { if ($i == xc) X = i; if ($i == yc) Y = i }; next }
    !X || !Y { next }
    {
      x = $X / sc; y = $Y
      out = out (out == "" ? "" : ", ") sprintf("%g: %s", x, (y ~ /^[-+0-9.]/ ? sprintf("%.3g", y) : y))
      if (y ~ /^[-+0-9.]/ && y + 0 == y + 0 && y != "nan") { if (!nf++) first = y + 0; last = y + 0 }
    }
    END {
      if (!X || !Y) { printf "column %s or %s missing", xc, yc; exit }
      t = "n/a"
      if (nf >= 2 && first != 0) t = (last > 1.1 * first) ? "rising" : (last < 0.9 * first ? "falling" : "flat")
      else if (nf >= 2) t = (last > first) ? "rising" : (last < first ? "falling" : "flat")
      printf "%s; **%s**", out, t
    }' "$1"
}

# lstar FILE XCOL: l* per x, other outcomes by name (END, NONE; ARR with its arrest distance)
lstar() {
  [ -f "$1" ] || { printf 'not run'; return; }
  awk -F, -v xc="$2" '
    NR == 1 { for (i = 1; i <= NF; i++) { if ($i == xc) X = i; if ($i == "outcome") O = i; if ($i == "propagation_distance_m") P = i; if ($i == "arrest_distance_m") R = i }; next }
    {
      v = ($O == "SF") ? sprintf("%.2f m", $P) : ($O == "ARR" && R) ? sprintf("ARR %.2f m", $R) : $O
      out = out (out == "" ? "" : ", ") sprintf("%g: %s", $X, v)
      if ($O == "END" && fe == "") fe = $X
    }
    END { printf "%s; first END at %s", out, (fe == "" ? "none" : fe) }' "$1"
}

# grid FILE K1 K2: l* over a two-key grid, one "k1 = v:" group per first-key value
grid() {
  [ -f "$1" ] || { printf 'not run'; return; }
  awk -F, -v a="$2" -v b="$3" '
    NR == 1 { for (i = 1; i <= NF; i++) { if ($i == a) A = i; if ($i == b) B = i; if ($i == "outcome") O = i; if ($i == "propagation_distance_m") P = i; if ($i == "arrest_distance_m") R = i }; next }
    {
      v = ($O == "SF") ? sprintf("%.2f", $P) : ($O == "ARR" && R) ? sprintf("ARR %.2f", $R) : $O
      if ($A != last) { out = out (out == "" ? "" : "; ") sprintf("%s = %g: ", a, $A); sep = ""; last = $A }
      out = out sep sprintf("%g → %s", $B, v); sep = ", "
    }
    END { printf "%s", out }' "$1"
}

# pick FILE XCOL X YCOL: the y of the row whose x equals X ("n/a" if none)
pick() {
  [ -f "$1" ] || { printf 'n/a'; return; }
  awk -F, -v xc="$2" -v xv="$3" -v yc="$4" '
    NR == 1 { for (i = 1; i <= NF; i++) { if ($i == xc) X = i; if ($i == yc) Y = i }; next }
    X && Y && $X + 0 == xv + 0 { v = $Y }
    END { printf "%s", (v == "" ? "n/a" : (v ~ /^[-+0-9.]/ ? sprintf("%.3g", v) : v)) }' "$1"
}

# range FILES... COL: "min–max (n runs)" of a column over tables, runs with a_c > 0 only
range() {
  col=$1; shift
  awk -F, -v c="$col" '
    FNR == 1 { Y = 0; A = 0; for (i = 1; i <= NF; i++) { if ($i == c) Y = i; if ($i == "critical_length_m") A = i }; next }
    Y && A && $A + 0 > 0 && $Y != "nan" && $Y + 0 == $Y + 0 {
      v = $Y + 0; if (!n++ || v < lo) lo = v; if (n == 1 || v > hi) hi = v
    }
    END { if (n) printf "%.3g–%.3g m/s (%d runs)", lo, hi, n; else printf "n/a" }' "$@"
}

# argmax FILE XCOL YCOL: the x of the largest y
argmax() {
  [ -f "$1" ] || { printf 'n/a'; return; }
  awk -F, -v xc="$2" -v yc="$3" '
    NR == 1 { for (i = 1; i <= NF; i++) { if ($i == xc) X = i; if ($i == yc) Y = i }; next }
    $Y != "nan" && (best == "" || $Y + 0 > best + 0) { best = $Y; bx = $X }
    END { printf "%s", (bx == "" ? "n/a" : bx) }' "$1"
}

# below_st FILE: first density at which sigma_xx^m < sigma_t(rho) (Sigrist, Eq. 6)
below_st() {
  [ -f "$1" ] || { printf 'n/a'; return; }
  awk -F, '
    NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "slab.density") X = i; if ($i == "sigma_xx_max_pa") Y = i }; next }
    r == "" && $Y + 0 < 2.4e5 * exp(2.44 * log($X / 917)) { r = $X }
    END { printf "%s", (r == "" ? "none" : r) }' "$1"
}

# ratio FILE: sigma_xx^m / beam theory per density
ratio() {
  [ -f "$1" ] || { printf 'n/a'; return; }
  awk -F, '
    NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "slab.density") X = i; if ($i == "sigma_xx_max_pa") Y = i; if ($i == "beam_theory.sigma_xx_max_pa") B = i }; next }
    { out = out (out == "" ? "" : ", ") sprintf("%g: %.2f / %.1f kPa", $X, $Y / 1e3, $B / 1e3) }
    END { printf "%s", out }' "$1"
}

# dnum OURS PAPER: "ours - paper (relative)", or a dash when ours is not a number
dnum() {
  awk -v a="$1" -v b="$2" 'BEGIN {
    if (a ~ /^[-+0-9.]/ && a != "nan") printf "%+.3g (%+.0f %%)", a - b, 100 * (a / b - 1); else printf "—" }'
}
# drange OURS LO HI: ours against a range given by the paper
drange() {
  awk -v a="$1" -v lo="$2" -v hi="$3" 'BEGIN {
    if (!(a ~ /^[-+0-9.]/)) { printf "—"; exit }
    if (a < lo) printf "%+g below the range", a - lo; else if (a > hi) printf "%+g above the range", a - hi; else printf "within" }'
}
# ratio2 A1 P1 A2 P2: "x r1 / x r2"
ratio2() {
  awk -v a="$1" -v p="$2" -v b="$3" -v q="$4" 'BEGIN {
    if (a ~ /^[0-9.]/ && b ~ /^[0-9.]/) printf "×%.2f / ×%.2f", a / p, b / q; else printf "—" }'
}

f=$dir
variant=$(awk -F, 'NR == 2 { print $2 }' "$f/provenance.csv" 2>/dev/null || echo unknown)
binary=$(awk -F, 'NR == 2 { print $6 }' "$f/provenance.csv" 2>/dev/null || echo unknown)
walls=$(awk -F, 'NR > 1 { s += $4; n++ } END { printf "%d sweeps; the last call took %.0f s, up-to-date runs skipped", n, s }' "$f/provenance.csv" 2>/dev/null || echo "?")
t250="$(pick "$f/case1_front.csv" id case1-006 onset_time_s)"

gen() {
  echo "$begin"
  echo "_Generated by \`tools/repro_report.sh\` from \`$f/\` (variant: **$variant**; $walls; binary $binary)._"
  echo
  c100=$(pick "$f/fig15.csv" slab.density 100 crack_speed_mps); c300=$(pick "$f/fig15.csv" slab.density 300 crack_speed_mps)
  f100=$(pick "$f/fig15.csv" slab.density 100 crack_speed_wl_front_mps); f300=$(pick "$f/fig15.csv" slab.density 300 crack_speed_wl_front_mps)
  tcol=$(pick "$f/case1.csv" slab.density 250 wl_front_end_time_s)
  hc=$(pick "$f/case1.csv" slab.density 250 collapse_height_m)
  ac=$(pick "$f/case1.csv" slab.density 250 critical_length_m)
  e1=$(lstar "$f/case1.csv" slab.density | sed 's/.*first END at //')
  e2=$(lstar "$f/case2.csv" slab.density | sed 's/.*first END at //')
  rp=$(argmax "$f/fig15.csv" slab.density sigma_xx_max_pa)
  re=$(below_st "$f/fig15.csv")
  echo "| quantity | paper | ours (this call) | difference |"
  echo "|---|---|---|---|"
  echo "| crack speed, all speed sweeps (WL front) | 5–60 m/s | $(range crack_speed_wl_front_mps "$f"/fig10[a-e]*.csv "$f/fig15.csv" 2>/dev/null) | |"
  echo "| crack speed, all speed sweeps (markers, App. A) | 5–60 m/s | $(range crack_speed_mps "$f"/fig10[a-e]*.csv "$f/fig15.csv" 2>/dev/null) | |"
  echo "| case #1 c at ρ = 100 / 300, markers | ≈ 15 / ≈ 45 m/s | $c100 / $c300 m/s | $(ratio2 "$c100" 15 "$c300" 45) |"
  echo "| case #1 c at ρ = 100 / 300, WL front | ≈ 15 / ≈ 45 m/s | $f100 / $f300 m/s | $(ratio2 "$f100" 15 "$f300" 45) |"
  echo "| Fig. 8 (case #1, ρ = 250): onset | ≈ 0.25 s | $t250 s | $(dnum "$t250" 0.25) |"
  echo "| Fig. 8: WL fully collapsed (front at the far end) | ≈ 0.32 s | $tcol s | $(dnum "$tcol" 0.32) |"
  echo "| Fig. 8: plateau Δy (h_c) | ≈ 0.018 m | $hc m | $(dnum "$hc" 0.018) |"
  echo "| a_c, case #1 at ρ = 250 | ≈ 0.3 m | $ac m | $(dnum "$ac" 0.3) |"
  echo "| case #1: first END density | ≈ 280–300 kg/m³ | $e1 kg/m³ | $(drange "$e1" 280 300) |"
  echo "| case #2: first END density | ≈ 200 kg/m³ | $e2 kg/m³ | $(dnum "$e2" 200) |"
  echo "| Fig. 15: ρ' (largest σxx^m) | ≈ 180 kg/m³ | $rp kg/m³ | $(dnum "$rp" 180) |"
  echo "| Fig. 15: ρ_END (σxx^m < σ_t) | ≈ 280 kg/m³ | $re kg/m³ | $(dnum "$re" 280) |"
  echo
  echo "| figure | swept → answer (values; trend) | paper |"
  echo "|---|---|---|"
  echo "| 10a c (front) vs E (MPa) | $(series "$f/fig10a.csv" slab.youngs_modulus crack_speed_wl_front_mps 1e6) | rises < 5 → ≈ 40 m/s, levels off |"
  echo "| 10a c (markers) vs E (MPa) | $(series "$f/fig10a.csv" slab.youngs_modulus crack_speed_mps 1e6) | idem |"
  echo "| 10b c (front) vs D (m) | $(series "$f/fig10b_D.csv" slab.thickness crack_speed_wl_front_mps) | ≈ 0 at 0.1 m → 60 m/s at 0.8 m |"
  echo "| 10b c (front) vs D_wl (m), a_c = 15 cm | $(series "$f/fig10b_Dwl.csv" weak_layer.thickness crack_speed_wl_front_mps) | nearly flat |"
  echo "| 10b a_c vs D_wl (calibrated) | $(series "$f/fig10b_Dwl.csv" weak_layer.thickness critical_length_m) | 0.15 m |"
  echo "| 10c c (front) vs ρ | $(series "$f/fig10c.csv" slab.density crack_speed_wl_front_mps) | rising |"
  echo "| 10c c (markers) vs ρ | $(series "$f/fig10c.csv" slab.density crack_speed_mps) | rising |"
  echo "| 10d c (front) vs ψ (°) | $(series "$f/fig10d.csv" geometry.slope_deg crack_speed_wl_front_mps) | rising |"
  echo "| 10e c (front) vs σ_c^WL (Pa) | $(series "$f/fig10e.csv" weak_layer.compressive_strength crack_speed_wl_front_mps) | falling |"
  echo "| 11a l* (m) over σ_t × E | $(grid "$f/fig11a.csv" slab.tensile_strength slab.youngs_modulus) | rises with σ_t, falls with E |"
  echo "| 11b l* (m) over σ_t × D_wl | $(grid "$f/fig11b.csv" slab.tensile_strength weak_layer.thickness) | falls with D_wl |"
  echo "| 11c l* (m) over σ_t × ψ | $(grid "$f/fig11c.csv" slab.tensile_strength geometry.slope_deg) | rises with ψ for σ_t > 4 kPa |"
  echo "| 11d l* vs ρ | $(lstar "$f/fig11d.csv" slab.density) | falls, settles ≈ 0.4 m |"
  echo "| 11e l* vs D (m) | $(lstar "$f/fig11e.csv" slab.thickness) | rises |"
  echo "| 11f l* vs σ_c^WL (Pa) | $(lstar "$f/fig11f.csv" weak_layer.compressive_strength) | falls, then flat |"
  echo "| 12b/13b case #1 l* vs ρ | $(lstar "$f/case1.csv" slab.density) | rises, END from 280–300 |"
  echo "| 12b/13b case #2 l* vs ρ | $(lstar "$f/case2.csv" slab.density) | END from ≈ 200 |"
  echo "| case #2 calibrated σ_c^WL (Pa) vs ρ | $(series "$f/case2.csv" slab.density wl_compressive_strength_pa) | (a_c = 15 cm) |"
  echo "| 15 σxx^m / beam theory vs ρ | $(ratio "$f/fig15.csv") | equal below 175 kg/m³ |"
  echo "$end"
}

if [ $# -ge 1 ]; then gen; exit 0; fi   # another DIR: print, leave the page alone
grep -qF "$begin" "$doc" || { echo "repro_report.sh: $doc has no '$begin' line" >&2; exit 2; }
gen > "$doc.gen"
awk -v b="$begin" -v e="$end" -v g="$doc.gen" '
  $0 == b { while ((getline l < g) > 0) print l; skip = 1; next }
  $0 == e { skip = 0; next }
  !skip' "$doc" > "$doc.tmp"
mv "$doc.tmp" "$doc"
rm -f "$doc.gen"
echo "repro_report.sh: measured tables of $doc rewritten from $f/"
