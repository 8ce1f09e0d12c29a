# Accuracy vs cost for the a2 of white-noise-driven hard spheres
# (hard-analyze.py -> accuracy-cost-hard.tsv).
# usage (source tree top): gnuplot -e "res='DIR'; out='DIR'" examples/accuracy-cost/hard-plot.gp
if (!exists("res")) res = "out/accuracy-cost"
if (!exists("out")) out = "out/accuracy-cost"
set terminal pngcairo size 1500,450 font ",11"
set output out."/accuracy-cost-hard.png"
set datafile separator "\t"
f = res."/accuracy-cost-hard.tsv"
set multiplot layout 1,3
set grid
set key top right
set title "splitting step (N = 5000)"
set xlabel "dt (mean free times), run.flows = split"
set ylabel "a2 - a2(exact flows)"
set logscale x
set xrange [0.15:6]
plot f using (strcol(1) eq "dt" ? $4 : 1/0):10:9 with yerrorbars pt 7 title "DSMC", \
     0 with lines lc rgb "black" dt 2 notitle
set title "particle number N (exact flows)"
set xlabel "N"
set ylabel "N (a2 - a2_{ref})"
set xrange [30:2000]
plot f using (strcol(1) eq "N" ? $2 : 1/0):($2*$10):($2*sqrt($9**2 + $11**2)) with yerrorbars pt 7 title "DSMC", \
     0 with lines lc rgb "black" dt 2 notitle
set title "run length (N = 5000, exact flows): error of one run"
set xlabel "CPU seconds per run"
set ylabel "rms error of one run's a2"
set logscale xy
set xrange [*:*]
plot f using (strcol(1) eq "T" ? $7 : 1/0):9 with linespoints pt 7 title "replica spread", \
     f using (strcol(1) eq "T" ? $7 : 1/0):9:(sprintf("T = %d", $5)) with labels offset 0,1 notitle
unset multiplot
