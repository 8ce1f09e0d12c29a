# Accuracy vs cost for R = <c^4>/<c^2>^2 (WN, d = 3 Maxwell, alpha = 0.5).
# usage (from the source tree top): gnuplot examples/accuracy-cost/plot.gp
#   reads and writes out/accuracy-cost; the tracked files:
#   gnuplot -e "res='doc/results'; out='doc/figures'" examples/accuracy-cost/plot.gp
if (!exists("res")) res = "out/accuracy-cost"
if (!exists("out")) out = "out/accuracy-cost"
set terminal pngcairo size 1100,500 font ",11"
set output out."/accuracy-cost.png"
set datafile separator "\t"
f = res."/accuracy-cost.tsv"
s = res."/accuracy-cost-summary.tsv"
set multiplot layout 1,2
set logscale xy
set format y "10^{%L}"
set xlabel "CPU seconds per run"
set ylabel "|R - R_{exact}|"
set title "error vs CPU time (R_{exact} = 1.78812)"
set key top right font ",9"
set xrange [0.15:10]
set yrange [1e-5:0.2]
plot f using (strcol(1) eq "dt" ? $5 : 1/0):(abs($8)):7 with yerrorbars pt 7 lc rgb "#c0392b" title "dt = 0.25..8 (N = 10^4, T = 1000)", \
     f using (strcol(1) eq "dt" ? $5 : 1/0):(abs($9)) with linespoints pt 6 dt 2 lc rgb "#c0392b" title "splitting bias, exact map", \
     f using (strcol(1) eq "T" ? $5 : 1/0):(abs($8)) with points pt 5 ps 0.7 lc rgb "#2980b9" title "T = 30..3000 (N = 10^4, dt = 0.5), single runs", \
     s using (strcol(1) eq "T" && $5 > 1 ? $6 : 1/0):11 with linespoints pt 4 ps 1.2 lc rgb "#1b4f72" title "T <= 300: rms deviation over 4 seeds", \
     s using (strcol(1) eq "T" ? $6 : 1/0):12 with linespoints pt 1 dt 3 lc rgb "#1b4f72" title "T: batch-means error of one run", \
     0.0016/sqrt(x) with lines lc rgb "gray" title "0.0016 CPU^{-1/2}: stat. error model (dt = 0.5)", \
     1e-3 with lines dt 4 lc rgb "black" title "target 10^{-3}"
set xlabel "N (particles)"
set ylabel "-(R - R_{exact})"
set title "finite-N bias (N T = 10^7, about 2 CPU s per run)"
set xrange [20:2e4]
set yrange [1e-4:0.2]
plot s using (strcol(1) eq "N" ? $2 : 1/0):(-$9):8 with yerrorbars pt 7 lc rgb "#27ae60" title "DSMC (mean over seeds)", \
     2/x with lines dt 2 lc rgb "black" title "2/N", \
     s using (strcol(1) eq "T" && $4 == 3000 ? $2 : 1/0):(abs($9)):8 with yerrorbars pt 5 lc rgb "#2980b9" title "N = 10^4 (T = 3000, |R-R_{ex}|)"
unset multiplot
