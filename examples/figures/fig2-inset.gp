# The seed's Fig. 2 inset: tail exponent a(alpha) at the WN threshold
# (d = 2, nu = -2, sigma = 1), TE roots against DSMC (local.py ->
# fig2-exponents.tsv, errors from the replica spread): the six-alpha campaign
# (fig2-campaign.sh: 4 replicas per alpha, N = 2000, gcut = 0.05 compensated,
# 5000 time units), fit over c = 3-8; the deep campaign at alpha = 0.2, 0.5,
# 0.8 (fig2-deep.sh), fit over c = 5-12.
# usage (source tree top): gnuplot examples/figures/fig2-inset.gp
#   reads out/figures/results (fig2-inset.sh, local.py), PNG into out/figures.
#   The tracked one:
#   gnuplot -e "res='doc/results'; out='doc/figures'" examples/figures/fig2-inset.gp
if (!exists("res")) res = "out/figures/results"
if (!exists("out")) out = "out/figures"
set terminal pngcairo size 700,500 font ",12"
set output out."/fig2-inset.png"
set datafile separator "\t"
set xlabel "{/Symbol a}"
set ylabel "a, with f(c) ∝ c^{-a}"
set title "WN at threshold, d = 2, {/Symbol n} = -2, {/Symbol s} = 1"
set key top left Left reverse font ",10"
set xrange [0:1]
set yrange [3.5:10]
main(x) = (strcol("set") eq "main" && column("N") == 2000 && column("gcut") == 0.05 && column("duration") == 5000) ? x : 1/0
deep(x) = strcol("set") eq "deep" ? x : 1/0
e = res."/fig2-exponents.tsv"
plot res."/fig2-inset.tsv" using 1:3 skip 1 with lines lw 2 lc rgb "#2c3e50" title "TE root s* + d + {/Symbol n} (theory)", \
     e using (main(column("alpha")) - 0.008):"fit_3_8":"fit_err_3_8" with yerrorbars pt 7 ps 1 lc rgb "#c0392b" \
       title "DSMC, N = 2000, 5000 time units: fit over c = 3-8", \
     e using (deep(column("alpha")) + 0.008):"fit_5_12":"fit_err_5_12" with yerrorbars pt 5 ps 1 lc rgb "#2980b9" \
       title "DSMC, deep campaign (fig2-deep.sh): fit over c = 5-12"
