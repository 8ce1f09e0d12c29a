# Seed figures from the TSVs written by examples/figures/analyze.py.
# usage (from the source tree top): gnuplot examples/figures/plots.gp
#   reads out/figures/results, writes PNGs into out/figures; the tracked ones:
#   gnuplot -e "res='doc/results'; out='doc/figures'" examples/figures/plots.gp
if (!exists("res")) res = "out/figures/results"
if (!exists("out")) out = "out/figures"
set terminal pngcairo size 900,600 font ",12"
set datafile separator "\t"
set key top right
set logscale y
set format y "10^{%L}"

# ---- Fig. 1 right: NF, d = 1, alpha = 0, nu = 1/2 ----
set output out."/fig1r-nf-1d.png"
set title "NF forcing, d = 1, {/Symbol a} = 0, {/Symbol n} = 1/2: f(c) vs c^b, b = 1 + {/Symbol n} - {/Symbol q}"
set xlabel "c^b"
set ylabel "f(c)"
set xrange [0:*]
set yrange [1e-8:2]
f1 = res."/fig1r-curves.tsv"
plot f1 using ($1==0 ? $3 : 1/0):4:5 skip 1 with yerrorbars pt 7 ps 0.5 lc rgb "#c0392b" title "DSMC {/Symbol q} = 0 (b = 3/2)", \
     f1 using ($1==0 ? $3 : 1/0):6 skip 1 with lines dt 2 lw 2 lc rgb "#c0392b" notitle, \
     f1 using ($1==0.5 ? $3 : 1/0):4:5 skip 1 with yerrorbars pt 5 ps 0.5 lc rgb "#2980b9" title "DSMC {/Symbol q} = 1/2 (b = 1)", \
     f1 using ($1==0.5 ? $3 : 1/0):6 skip 1 with lines dt 2 lw 2 lc rgb "#2980b9" notitle, \
     f1 using ($1==1 ? $3 : 1/0):4:5 skip 1 with yerrorbars pt 9 ps 0.5 lc rgb "#27ae60" title "DSMC {/Symbol q} = 1 (b = 1/2)", \
     f1 using ($1==1 ? $3 : 1/0):6 skip 1 with lines dt 2 lw 2 lc rgb "#27ae60" notitle, \
     1/0 with lines dt 2 lw 2 lc rgb "black" title "A c^{-{/Symbol q}} exp(-{/Symbol b} c^b), {/Symbol b} from measured moments"

# ---- Fig. 1 left: WN, d = 2, alpha = 1/2, sigma = nu = -1/2 ----
set output out."/fig1l-wn-soft-2d.png"
set title "WN, d = 2, {/Symbol a} = 1/2, {/Symbol s} = {/Symbol n} = -1/2: b = 3/4, b' = 9/16 (f divided by fitted A)"
set xlabel "x = {/Symbol b} c^b"
set ylabel "f(c)/A,  exp(-{/Symbol b}' c^{b'}) f(c)/A"
set xrange [0:*]
set yrange [1e-8:1]
f2 = res."/fig1l-curves.tsv"
plot f2 using ($1==0.05 ? $3 : 1/0):4 skip 1 with linespoints pt 6 ps 0.5 dt 4 lc rgb "#8e44ad" title "f(c)/A, gcut = 0.05", \
     f2 using ($1==0.05 ? $3 : 1/0):5 skip 1 with linespoints pt 7 ps 0.5 lc rgb "#c0392b" title "exp(-{/Symbol b}'c^{b'}) f/A, gcut = 0.05", \
     f2 using ($1==0.02 ? $3 : 1/0):5 skip 1 with points pt 4 ps 0.7 lc rgb "#2980b9" title "exp(-{/Symbol b}'c^{b'}) f/A, gcut = 0.02", \
     exp(-x) with lines dt 2 lw 2 lc rgb "black" title "e^{-x}"

# ---- chi_WN: hard disks, WN, d = 2, alpha = 0 ----
set output out."/chi-wn-hard-2d.png"
unset logscale y
set format y "% g"
set title "Hard disks, WN, d = 2, {/Symbol a} = 0: ln f + {/Symbol b} c^{3/2} vs ln c (slope = {/Symbol c})"
set xlabel "ln c"
set ylabel "ln f(c) + {/Symbol b} c^{3/2}"
set xrange [0:1.8]
set yrange [-0.8:-0.1]
set key bottom left
f4 = res."/chi-curves.tsv"
plot f4 using (log($1)):($4):5 skip 1 with yerrorbars pt 7 ps 0.6 lc rgb "#c0392b" title "DSMC, N = 4x10^4, 1200 time units", \
     f4 using (log($1) >= log(2) ? log($1) : 1/0):6 skip 1 with lines lw 2 lc rgb "#c0392b" title "fit c >= 2: {/Symbol c} = +0.080(7)", \
     f4 using (log($1) >= log(1.5) ? log($1) : 1/0):7 skip 1 with lines dt 2 lw 2 lc rgb "#2c3e50" title "seed slope {/Symbol c} = -0.417 (through fit at c = 3)", \
     f4 using (log($1) >= log(1.5) ? log($1) : 1/0):8 skip 1 with lines dt 4 lw 2 lc rgb "#27ae60" title "alternative slope {/Symbol c} = -0.083"

# ---- energy source, d = 1 ----
set output out."/source-1d.png"
set yrange [*:*]
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set title "Energy source at infinity, d = 1 Maxwell, {/Symbol a} = 0.5: h(c) ∝ c^{-2}"
set xlabel "c"
set ylabel "f(c)"
set xrange [1e-3:1e3]
set yrange [*:*]
set key top right
f5 = res."/source-curves.tsv"
plot f5 using 1:2:3 skip 1 with yerrorbars pt 7 ps 0.5 lc rgb "#c0392b" title "DSMC, N = 2x10^4", \
     f5 using 1:4 skip 1 with lines dt 2 lw 2 lc rgb "#2c3e50" title "c^{-2} (fitted amplitude)"
