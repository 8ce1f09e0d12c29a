# chi fitted over windows c_lo .. c_hi against the prediction and the seed.
set terminal pngcairo size 760,500 font ",11"
set output out."/fig1l-chi.png"
set xlabel "window start c_{lo}"
set ylabel "{/Symbol c} fitted over c_{lo} .. c_{hi}"
set key top right
set xrange [1.5:7.5]
set grid
th = real(system("awk -F'\t' 'NR > 2 { print $6; exit }' ".res."/fig1l-series.tsv"))
plot res."/fig1l-series.tsv" skip 2 u ($2 == 10 ? $1 - 0.05 : 1/0):4:5 w yerrorbars pt 7 \
       t "c_{hi} = 10 (replica mean +- SE)", \
     "" skip 2 u ($2 == 8 ? $1 + 0.05 : 1/0):4:5 w yerrorbars pt 5 t "c_{hi} = 8", \
     "" skip 2 u ($2 == 12 ? $1 + 0.15 : 1/0):4:5 w yerrorbars pt 9 t "c_{hi} = 12", \
     th w l lw 2 dt 2 t sprintf("large-c series {/Symbol c} = %.3f", th), \
     0 w l lw 2 dt 3 t "seed: {/Symbol c} = 0"
