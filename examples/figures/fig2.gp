# Seed Fig. 2: WN at the stability threshold (d = 2, nu = -2, sigma = 1),
# the tail f(c) ~ c^-a against the TE root a, from the compensated campaigns
# (fig2-campaign.sh, fig2-deep.sh): the replicas' mean f(c) and its standard
# error, as local.py writes them to fig2-curves.tsv (bins that every replica
# fills with 20 counts or more).  Left: f(c); right: f(c) c^a_TE, flat where
# the tail has the TE exponent, divided by its mean over c = 5-12 (plateau_5_12).
# usage (source tree top): gnuplot examples/figures/fig2.gp
#   reads out/figures/results, PNG into out/figures; the tracked one:
#   gnuplot -e "res='doc/results'; out='doc/figures'" examples/figures/fig2.gp
if (!exists("res")) res = "out/figures/results"
if (!exists("out")) out = "out/figures"
set terminal pngcairo size 1300,560 font ",11"
set output out."/fig2-wn-threshold.png"
set datafile separator "\t"
f = res."/fig2-curves.tsv"
is(s, a) = strcol("set") eq s && abs(column("alpha") - a) < 1e-9
scale(a) = a < 0.35 ? 1 : (a < 0.65 ? 1e-2 : 1e-4)
set multiplot layout 1,2 title "WN at threshold, d = 2, {/Symbol n} = -2, {/Symbol s} = 1, gcut = 0.05 compensated: " . \
  "N = 8000-12000, 12000-24000 time units (fig2-deep.sh), 4-9 replicas, histogram over the later half"
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set grid
set xlabel "c"
set ylabel "f(c)"
set title "f(c), replicas' mean and its standard error"
set xrange [0.1:40]
set yrange [1e-14:10]
set key bottom left font ",10"
plot for [al in "0.2 0.5 0.8"] f using (is("deep", real(al)) ? column("c") : 1/0):(column("f") * scale(real(al))):(column("f_err") * scale(real(al))) \
       with yerrorbars pt 7 ps 0.5 title sprintf("{/Symbol a} = %s%s", al, al eq "0.2" ? "" : (al eq "0.5" ? " (x 10^{-2})" : " (x 10^{-4})")), \
     for [al in "0.2 0.5 0.8"] f using (is("deep", real(al)) && column("c") >= 2 ? column("c") : 1/0):(column("f") / column("plateau_5_12") * scale(real(al))) \
       with lines dt 2 lc rgb "black" title (al eq "0.2" ? "c^{-a_{TE}} through the mean over c = 5-12" : "")
set title "f(c) c^{a_{TE}} / its mean over c = 5-12 (flat = the TE exponent)"
set ylabel "f(c) c^{a_{TE}} (normalised)"
set format y "%g"
set yrange [0.2:3]
set key top left font ",10"
plot for [al in "0.2 0.5 0.8"] f using (is("deep", real(al)) ? column("c") : 1/0):"plateau_5_12":"plateau_5_12_err" \
       with yerrorlines pt 7 ps 0.6 title "{/Symbol a} = ".al, \
     1 with lines lc rgb "black" dt 2 notitle, 1.1 with lines lc rgb "gray" dt 3 notitle, 0.9 with lines lc rgb "gray" dt 3 notitle
unset multiplot
