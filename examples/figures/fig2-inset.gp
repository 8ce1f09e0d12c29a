# The seed's Fig. 2 inset: tail exponent a(alpha) at the WN threshold
# (d = 2, nu = -2, sigma = 1), TE roots against DSMC fits.
# usage (source tree top): gnuplot examples/figures/fig2-inset.gp
#   reads out/figures/results (fig2-inset.sh, analyze.py), PNG into out/figures.
#   The tracked one:
#   gnuplot -e "res='doc/results'; out='doc/figures'" examples/figures/fig2-inset.gp
if (!exists("res")) res = "out/figures/results"
if (!exists("out")) out = "out/figures"
set terminal pngcairo size 700,500 font ",12"
set output out."/fig2-inset.png"
set datafile separator "\t"
set xlabel "{/Symbol a}"
set ylabel "a, with f(c) ~ c^{-a}"
set title "WN at threshold, d = 2, {/Symbol n} = -2, {/Symbol s} = 1"
set key top left
set xrange [0:1]
set yrange [3.5:10]
plot res."/fig2-inset.tsv" using 1:3 skip 1 with lines lw 2 lc rgb "#2c3e50" title "TE root s* + d + {/Symbol n} (theory)", \
     res."/fig2-wn-threshold.tsv" using ($2 == 0.05 ? $1 : 1/0):4:5 skip 1 with yerrorbars pt 7 ps 1 lc rgb "#c0392b" title "DSMC fit c > 3, gcut = 0.05", \
     "-" using 1:2:3 with yerrorbars pt 5 ps 1 lc rgb "#2980b9" title "DSMC, gcut -> 0 (linear extrapolation)"
0.5	4.60	0.23
e
