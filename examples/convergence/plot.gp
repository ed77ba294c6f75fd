# plot.gp - errors against mesh size, log-log, one panel per shape and
# degree.  gnuplot -e "dat='out/errors.dat'; out='x.png'" plot.gp
set terminal pngcairo size 1400,1000 font ",11" noenhanced
set output out
set logscale xy
set format y "%.0e"
set xrange [0.06:0.4]
set yrange [0.01:1]
set xlabel "mean edge length h"
set ylabel "|part - exact|_S / |exact|_S"
set key bottom right font ",10"
set grid
parts = "d_alpha delta_beta h_t h_n eta"
# a part absent from a case (h_n on the torus as a 1-form...) gets one
# point far off the axes, so that gnuplot has something to skip silently
sel(c, k, p) = sprintf("< awk '$1==\"%s\" && $2==%d && $4==\"%s\" {print; n++} END {if (!n) print \"- 0 1e9 - 0 1e9\"}' %s", c, k, p, dat)
set multiplot layout 2,2 title "Five-part Hodge decomposition: relative S_k error of each part against the exact one"
do for [c in "torus shell"] {
  do for [k = 1:2] {
    set title sprintf("%s, %d-form", c, k)
    plot for [i = 1:5] sel(c, k, word(parts, i)) using 3:6 with linespoints lw 2 pt 7 lc i title word(parts, i), \
         0.5*x with lines dt 2 lc rgb "gray40" title "h^1 (reference)", \
         2*x**2 with lines dt 3 lc rgb "gray20" title "h^2 (reference)"
  }
}
unset multiplot
