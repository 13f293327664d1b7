# style.gp -- the house style of snowdem's figures (not a figure itself):
# every script in plots/ loads it first, from its own directory:
#     here = (strstrt(ARG0, "/") > 0) ? system("dirname '" . ARG0 . "'") . "/" : ""
#     load here . "style.gp"
# and draws its figure twice, as PNG (200 dpi) and as PDF (vector), at one
# physical size, so that the two are the same picture:
#     do for [fmt in "png pdf"] { eval terminal(fmt, W_cm, H_cm, outbase) ... }
#
# Sizes are for a journal page: 8.5 cm (one column) or 17 cm (two columns)
# wide, fonts 8 pt at that size.  Colours: Okabe-Ito lines (readable by
# colour-blind readers and in grey scale print), viridis for magnitudes,
# a ColorBrewer red-blue diverging map for signed stress (tension red).

# ---- terminals -------------------------------------------------------------------
style_dpi = 200.0
# The cairo terminals size things differently: pngcairo fonts at 96 dpi, its
# lines at about 120 and its points at 72; pdfcairo fonts at 3/4 of the size asked.
# These factors (measured on rasterised PDFs) make the PNG the PDF's picture.
style_font = "Sans"
style_pt = 8                    # font size (pt) at the printed size
style_ps = 1.0                  # point size factor (figures with many big symbols: less)

# The command that opens the figure `base`.FMT (png or pdf), w x h cm.
terminal(fmt, w, h, base) = (fmt eq "png") \
    ? sprintf("set terminal pngcairo size %d,%d enhanced font '%s,%g' fontscale %.4f linewidth %.4f pointscale %.4f; set output '%s.png'", \
              int(w / 2.54 * style_dpi + 0.5), int(h / 2.54 * style_dpi + 0.5), style_font, style_pt, \
              style_dpi / 96.0, style_dpi / 120.0, style_ps * style_dpi / 72.0, base) \
    : sprintf("set terminal pdfcairo size %.3fcm,%.3fcm enhanced font '%s,%g' fontscale 0.75 linewidth 1 pointscale %g; set output '%s.pdf'", \
              w, h, style_font, style_pt, style_ps, base)

# ---- colours ------------------------------------------------------------------------
# Okabe-Ito
c_black = "#000000"; c_orange = "#E69F00"; c_sky = "#56B4E9"; c_green = "#009E73"
c_yellow = "#F0E442"; c_blue = "#0072B2"; c_red = "#D55E00"; c_purple = "#CC79A7"
c_grey = "#999999"; c_light = "#D9D9D9"
array okabe[7] = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"]

# The colour maps, as commands for eval.
pal_viridis = "set palette defined (0 '#440154', 1 '#482878', 2 '#3E4989', 3 '#31688E', 4 '#26828E', 5 '#1F9E89', 6 '#35B779', 7 '#6ECE58', 8 '#B5DE2B', 9 '#FDE725'); set palette maxcolors 0"
pal_cividis = "set palette defined (0 '#00224E', 1 '#123570', 2 '#3B496C', 3 '#575D6D', 4 '#707173', 5 '#8A8779', 6 '#A69D75', 7 '#C4B56C', 8 '#E4CF5B', 9 '#FEE838'); set palette maxcolors 0"
pal_diverging = "set palette defined (-5 '#053061', -4 '#2166AC', -3 '#4393C3', -2 '#92C5DE', -1 '#D1E5F0', 0 '#F7F7F7', 1 '#FDDBC7', 2 '#F4A582', 3 '#D6604D', 4 '#B2182B', 5 '#67001F'); set palette maxcolors 0"

# ---- axes ----------------------------------------------------------------------------
# The common look: outward ticks on the left and bottom only, a light grid
# behind the data, no box around the key.
style_axes = "set border 3 lw 0.8; set tics out nomirror scale 0.6; set mxtics 2; set mytics 2; set grid back lc rgb '#E6E6E6' lw 0.6; set key noopaque nobox samplen 2 spacing 1.1"

# 1 when the file can be read (the scripts' optional inputs).
readable(f) = (system("test -r '" . f . "' && echo 1 || echo 0") eq "1")

# The smallest tick step of 1, 2 or 5 times a power of 10 that gives at most
# n steps over span (readable tick labels at any data range).
nice_step(span, n) = (span <= 0) ? 1 : (_m = span / n / 10**floor(log10(span / n)), \
    (_m <= 1.0001 ? 1 : _m <= 2.0001 ? 2 : _m <= 5.0001 ? 5 : 10) * 10**floor(log10(span / n)))

# Format of a number for a label: the fewest decimals up to 3 that show it.
fmt3(x) = (abs(x - round(x)) < 5e-4) ? sprintf("%.0f", x) : (abs(10 * x - round(10 * x)) < 5e-3) ? sprintf("%.1f", x) \
    : (abs(100 * x - round(100 * x)) < 5e-2) ? sprintf("%.2f", x) : sprintf("%.3f", x)
round(x) = floor(x + 0.5)

# Axis titles placed on the page (cm from the lower left corner), centred:
# with margins set "at screen", gnuplot puts xlabel and ylabel at the edge of
# the canvas, half outside it.  For eval:
#     eval xtitle(tag, "t (s)", x_cm, y_cm, W, H)
xtitle(tag, text, x, y, w, h) = sprintf("set label %d \"%s\" at screen %.5f, screen %.5f center", tag, text, x / w, y / h)
ytitle(tag, text, x, y, w, h) = sprintf("set label %d \"%s\" at screen %.5f, screen %.5f center rotate by 90", tag, text, x / w, y / h)
