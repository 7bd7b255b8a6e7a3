# Seed Fig. 4-7: neighbour-search frames per second against the number of moving points, per
# backend, beside the values the seed's text gives (2.0 GHz Core 2 Duo).
#   gnuplot -e "dir='results/baseline'" tools/plots/fig4-7.gp   ->  DIR/fig4-7.png
if (!exists("dir")) dir = "results/baseline"
set terminal pngcairo size 1100,700 font "sans,11" noenhanced
set output dir."/fig4-7.png"
set datafile separator ","
set title "Neighbour search, points moving every frame (about 30 neighbours each)"
set xlabel "points"
set ylabel "frames per second (build + all-points query)"
set logscale y
set grid ytics mytics xtics
set key outside right top
data(b, t) = sprintf("< grep -v '^#' %s/fig4-7.csv | awk -F, '$2==\"%s\" && $3==%d && $4==\"backend\"'", dir, b, t)
seed(b) = sprintf("< grep -v '^#' results/seed/fig4-7.csv | awk -F, '$2==\"%s\"'", b)
backends = "brute octree octomap hash grid kdtree dynamic_grid"
plot for [i=1:7] data(word(backends,i), 2) using 1:6 with linespoints lw 2 lc i title word(backends,i)." (2 threads)", \
     for [i=1:7] data(word(backends,i), 1) using 1:6 with lines dt 2 lw 1 lc i title word(backends,i)." (1 thread)", \
     seed("brute") using 1:3 with points pt 7 ps 2 lc rgb "black" title "seed: AABB", \
     seed("octree") using 1:3 with points pt 5 ps 2 lc rgb "black" title "seed: octree", \
     seed("hash") using 1:3 with points pt 9 ps 2 lc rgb "black" title "seed: hashing"
