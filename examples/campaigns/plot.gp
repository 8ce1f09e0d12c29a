# a2 against alpha from a `dsmc ensemble` campaign, with the exact curve.
# usage (from the source tree top): gnuplot examples/campaigns/plot.gp
if (!exists("res")) res = "doc/results"
if (!exists("out")) out = "doc/figures"
set terminal pngcairo size 800,540 font ",11"
set output out."/campaign-a2-maxwell-3d.png"
set datafile separator "\t"
set datafile missing "NA"
set title "3D Maxwell molecules under white noise: dsmc ensemble, 9 points x 4 replicas"
set xlabel "coefficient of restitution alpha"
set ylabel "Sonine coefficient a_2"
set key top right
set xrange [0:1]
set grid
# columns of summary.tsv: 2 kernel.alpha, 7 a2, 8 a2_se
plot res."/campaign-a2-maxwell-3d-exact.tsv" using 1:2 with lines lw 2 lc rgb "#2980b9" \
       title "exact (closed moment equations)", \
     res."/campaign-a2-maxwell-3d.tsv" using 2:7:(2*$8) with yerrorbars pt 7 lc rgb "#c0392b" \
       title "mean of 4 replicas, +- 2 standard errors"
