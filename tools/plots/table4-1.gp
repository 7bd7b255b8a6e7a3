# Seed Table 4-1 / Figs. 4-8..4-11: collision-grid frames per second against density (points
# per cell) for 1,000 / 3,000 / 5,000 / 7,000 moving points, this machine beside the seed.
# Left: absolute FPS (log scale); the crosses mark the NP = cbrt(Nn) rule. Right: FPS relative
# to each series' best cell size, to compare where the optimum lies.
#   gnuplot -e "dir='results/baseline'" tools/plots/table4-1.gp   ->  DIR/table4-1.png
if (!exists("dir")) dir = "results/baseline"
set terminal pngcairo size 1400,600 font "sans,11" noenhanced
set output dir."/table4-1.png"
set datafile separator ","
ours(n, rule) = sprintf("< grep -v '^#' %s/table4-1.csv | awk -F, '$1==%d && $2==\"%s\"'", dir, n, rule)
seed(n) = sprintf("< grep -v '^#' results/seed/table4-1.csv | awk -F, '$1==%d'", n)
counts = "1000 3000 5000 7000"
set multiplot layout 1,2
set xlabel "density (points per grid cell)"
set logscale x
set grid
set key top right
set logscale y
set ylabel "frames per second"
set title "Collision grid: absolute (crosses: NP = cbrt(Nn))"
plot for [i=1:4] ours(word(counts,i)+0, "fixed") using 5:7 with linespoints lw 2 lc i title word(counts,i)." points", \
     for [i=1:4] seed(word(counts,i)+0) using 4:5 with lines dt 2 lw 2 lc i title "seed ".word(counts,i), \
     for [i=1:4] ours(word(counts,i)+0, "np_rule") using 5:7 with points pt 2 ps 3 lw 3 lc i notitle
unset logscale y
set ylabel "FPS / best FPS of the series"
set title "Collision grid: where the optimum lies"
set yrange [0:1.05]
plot for [i=1:4] ours(word(counts,i)+0, "fixed") using 5:10 with linespoints lw 2 lc i title word(counts,i)." points", \
     for [i=1:4] seed(word(counts,i)+0) using 4:6 with lines dt 2 lw 2 lc i title "seed ".word(counts,i)
unset multiplot
