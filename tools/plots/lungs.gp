# Seed Figs. 6-2 and 6-11: lung volume over five breathing cycles, for Table 6-1 (alpha) and
# Table 6-2 (gamma); thin grey: the pressure-volume curve's target.
#   gnuplot -e "dir='results/experiments'" tools/plots/lungs.gp  -> DIR/table6-1.png, DIR/table6-2.png
if (!exists("dir")) dir = "results/experiments"
set terminal pngcairo size 1100,500 font "sans,11" noenhanced
set datafile separator ","
set key outside right top
set grid
set xlabel "frame (200 per phase: inhale, exhale)"
set ylabel "lung volume / rest volume (both lobes)"
run(t, c) = system(sprintf("ls %s/%s/run*_case-%s.csv 2>/dev/null | head -1", dir, t, c))
# Both lobes at rest (m^3): frame 0 of the first run.
stats run("table6-1", "t61A") every ::1::1 using 5 nooutput
v0 = STATS_min
set output dir."/table6-1.png"
set title "Table 6-1 (Fig. 6-2): body control alpha = 0.25, 1, 3, 4 (beta = gamma = 1, delta = 0.1)"
labels1 = "t61A t61B t61C t61D"
names1 = "alpha=0.25 alpha=1 alpha=3 alpha=4"
plot for [i=1:4] run("table6-1", word(labels1,i)) using 1:($5/v0) with lines lw 2 lc i title word(names1,i), \
     run("table6-1", "t61C") using 1:($24/v0) with lines lw 1 lc rgb "gray" title "curve target"
set output dir."/table6-2.png"
set title "Table 6-2 (Fig. 6-11): volume control gamma = 1, 1.5, 2 (alpha = 3, beta = 1, delta = 0.1)"
labels2 = "t62A t62B t62C"
names2 = "gamma=1 gamma=1.5 gamma=2"
plot for [i=1:3] run("table6-2", word(labels2,i)) using 1:($5/v0) with lines lw 2 lc i title word(names2,i), \
     run("table6-2", "t62A") using 1:($24/v0) with lines lw 1 lc rgb "gray" title "curve target"
