# Plots the demo's scaled speed distribution against the Maxwellian.
# usage: gnuplot -e "outdir='out/demo'" examples/plot-demo.gp
if (!exists("outdir")) outdir = "out/demo"
set terminal pngcairo size 900,600 font ",12"
set output outdir."/demo.png"
set datafile separator "\t"
set key top right
set logscale y
set format y "10^{%L}"
set xlabel "c = v / v_0"
set ylabel "f(c)  (d-dimensional density)"
set title "Free cooling of inelastic hard disks (d = 2, {/Symbol a} = 0.8): scaled state vs Maxwellian"
set yrange [1e-9:2]
set xrange [0:5]
maxwell(c) = exp(-c**2) / pi
plot outdir."/histogram.tsv" using 3:($4 > 0 ? $4 : 1/0):5 skip 1 with yerrorbars pt 7 ps 0.6 lc rgb "#c0392b" title "DSMC, N = 2x10^5", \
     maxwell(x) with lines lw 2 lc rgb "#2c3e50" title "Maxwellian {/Symbol p}^{-1} exp(-c^2)"
