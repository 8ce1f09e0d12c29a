# Local tail exponents against c (examples/figures/local.py), divided by
# their asymptotic value: the approach to the asymptote, with error bands.
# usage (source tree top): gnuplot examples/figures/local.gp
#   optional: -e "res='doc/results'; out='doc/figures'"
if (!exists("res")) res = "doc/results"
if (!exists("out")) out = "doc/figures"
set terminal pngcairo size 1200,1300 font ",11"
set output out."/local-exponents.png"
set datafile separator "\t"
f = res."/local-exponents.tsv"
# error: replicas where there are several, else Poisson (column 6)
err(r) = (column(7) > 1 ? column(5) : column(6)) / column(8)
set multiplot layout 3,2
set logscale x
set grid
set key bottom right font ",10"
set xlabel "c"

set title "Fig. 1 right (NF, d = 1, {/Symbol a} = 0, {/Symbol n} = 1/2): local {/Symbol b} / theory"
set ylabel "local {/Symbol b}(c) / {/Symbol b}_{theory}"
set xrange [1:8]
set yrange [0.3:1.2]
plot for [th in "0 0.5 1"] f using (strcol(1) eq "fig1r_beta" && column(2) == real(th) ? $3 : 1/0):($4/$8):(err(0)) \
       with yerrorlines pt 7 ps 0.6 title "{/Symbol q} = ".th, 1 with lines lc rgb "black" dt 2 notitle

set title "WN hard disks, d = 2, {/Symbol a} = 0: local {/Symbol b} / theory, and local {/Symbol c}"
set ylabel "local {/Symbol b}(c) / {/Symbol b}_{theory}    or    local {/Symbol c}(c)"
set xrange [1:5]
set yrange [-0.6:1.2]
plot f using (strcol(1) eq "chi_beta_pred" ? $3 : 1/0):($4/$8):(err(0)) with yerrorlines pt 7 ps 0.6 \
       title "{/Symbol b} with {/Symbol c} = -1/12 (prediction)", \
     f using (strcol(1) eq "chi_beta_seed" ? $3 : 1/0):($4/$8):(err(0)) with yerrorlines pt 6 ps 0.6 \
       title "{/Symbol b} with {/Symbol c} = -5/12 (seed)", \
     f using (strcol(1) eq "chi_local" ? $3 : 1/0):4:(column(7) > 1 ? $5 : $6) with yerrorlines pt 5 ps 0.6 \
       title "local {/Symbol c}, {/Symbol b} = theory", \
     1 with lines lc rgb "black" dt 2 notitle, -1./12 with lines lc rgb "#27ae60" dt 2 title "{/Symbol c} = -1/12", \
     -5./12 with lines lc rgb "#8e44ad" dt 2 title "{/Symbol c} = -5/12"

set title "WN hard spheres, d = 3, {/Symbol a} = 0: local {/Symbol b} / theory, and local {/Symbol c}"
set xrange [1:5]
set yrange [-0.8:1.2]
plot f using (strcol(1) eq "chi3d_beta_pred" ? $3 : 1/0):($4/$8):(err(0)) with yerrorlines pt 7 ps 0.6 \
       title "{/Symbol b} with {/Symbol c} = +1/12 (prediction)", \
     f using (strcol(1) eq "chi3d_beta_seed" ? $3 : 1/0):($4/$8):(err(0)) with yerrorlines pt 6 ps 0.6 \
       title "{/Symbol b} with {/Symbol c} = -7/12 (seed)", \
     f using (strcol(1) eq "chi3d_local" ? $3 : 1/0):4:(column(7) > 1 ? $5 : $6) with yerrorlines pt 5 ps 0.6 \
       title "local {/Symbol c}, {/Symbol b} = theory", \
     1 with lines lc rgb "black" dt 2 notitle, 1./12 with lines lc rgb "#27ae60" dt 2 title "{/Symbol c} = +1/12", \
     -7./12 with lines lc rgb "#8e44ad" dt 2 title "{/Symbol c} = -7/12"

set title "Fig. 2 main (WN, {/Symbol n} = -2, N = 2000, 5000 time units): local a / TE root"
set ylabel "local a(c) / a_{TE}"
set xrange [1:20]
set yrange [0.7:1.3]
plot for [al in "0.1 0.2 0.35 0.5 0.65 0.8"] f using (strcol(1) eq "fig2_a" && column(2) == real(al) ? $3 : 1/0):($4/$8):(err(0)) \
       with yerrorlines pt 7 ps 0.6 title "{/Symbol a} = ".al, 1 with lines lc rgb "black" dt 2 notitle, \
     0.98 with lines lc rgb "gray" dt 3 notitle, 1.02 with lines lc rgb "gray" dt 3 notitle

set title "Energy source, d = 1 Maxwell: local slope / 2"
set ylabel "local a(c) / 2"
set xrange [0.01:30]
set yrange [0.5:1.5]
plot f using (strcol(1) eq "source_a" ? $3 : 1/0):($4/$8):(err(0)) with yerrorlines pt 7 ps 0.6 title "local slope of h(c)", \
     1 with lines lc rgb "black" dt 2 notitle

set title "Fig. 2 deep (N = 8000-12000, 12000-24000 time units): local a / TE root"
set ylabel "local a(c) / a_{TE}"
set xrange [1:30]
set yrange [0.7:1.3]
plot for [al in "0.2 0.5 0.8"] f using (strcol(1) eq "fig2deep_a" && column(2) == real(al) ? $3 : 1/0):($4/$8):(err(0)) \
       with yerrorlines pt 7 ps 0.6 title "{/Symbol a} = ".al, 1 with lines lc rgb "black" dt 2 notitle, \
     0.98 with lines lc rgb "gray" dt 3 title "+-2 %", 1.02 with lines lc rgb "gray" dt 3 notitle
unset multiplot
