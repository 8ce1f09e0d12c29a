# Energy source at infinity, d = 2 and 3: finite-N bias of the tail exponent.
# Left: (fitted exponent)/(s* + d + nu) - 1 against epsilon = V^2/(N <v^2>),
# fit windows c in [3, 12] and [5, 15], error bars from replicas.  Right: local exponents
# against c over (s* + d + nu) at the largest and smallest N, replica error bands.
# Usage: gnuplot -e "res='DIR'; out='DIR'" examples/figures/source-finite-n.gp
if (!exists("res")) res = 'doc/results'
if (!exists("out")) out = 'doc/figures'
set terminal pngcairo size 1200,480 font ",10"
set output out.'/source-finite-n.png'
set datafile separator "\t"
set key autotitle columnhead
set multiplot layout 1,2
cases = "maxwell-2d hard-2d maxwell-3d hard-3d"
unset logscale x
set xlabel "epsilon = V^2 / (N <v^2>)"
set ylabel "exponent / (s* + d + nu) - 1"
set title "fitted tail exponent (open points: shifted right by 0.008 for legibility)"
set xrange [0:0.7]
set key top left font ",9"
set grid
f = res.'/source-exponent.tsv'
plot for [i=1:4] f u ((strcol(1) eq word(cases,i) && $7 == 3) ? $5 : NaN):12:13 \
       w yerrorlines lc i pt 7 title word(cases,i).' c in [3,12]', \
     for [i=1:4] f u ((strcol(1) eq word(cases,i) && $7 == 5) ? $5+0.008 : NaN):12:13 \
       w yerrorlines lc i dt 2 pt 6 title word(cases,i).' c in [5,15]', \
     0 w l lc black dt 2 notitle
set logscale x
set xrange [1:40]
set yrange [0.9:1.15]
set xlabel "c"
set ylabel "local exponent / (s* + d + nu)"
set title "local exponents (window 1/4 decade), N = 1e5 (lines) and 5e3 (points)"
g = res.'/source-local.tsv'
plot for [i=1:4] g u ((strcol(1) eq word(cases,i) && $2 == 100000) ? $4 : NaN):($5/$8):($6/$8) \
       w yerrorlines lc i pt 7 ps 0.5 title word(cases,i).' N=1e5', \
     for [i=1:4] g u ((strcol(1) eq word(cases,i) && $2 == 5000) ? $4 : NaN):($5/$8) \
       w p lc i pt 6 title word(cases,i).' N=5e3', \
     1 w l lc black dt 2 notitle
unset multiplot
