# Seed Table 5-1 (Figs. 5-1..5-6): the soft sphere's volume and height over time in the wine
# glass, cases A-F, exact glass collider; dashed: the seed's point collider.
#   gnuplot -e "dir='results/experiments/table5-1'" tools/plots/table5-1.gp  -> DIR/table5-1.png
if (!exists("dir")) dir = "results/experiments/table5-1"
set terminal pngcairo size 1200,800 font "sans,11" noenhanced
set output dir."/table5-1.png"
set datafile separator ","
set key outside right top
set grid
run(c, mode) = system(sprintf("ls %s/run*_case-%s_collider_mode-%s.csv 2>/dev/null | head -1", dir, c, mode))
cases = "A B C D E F"
stats run("A", "triangles") every ::1::1 using 5 nooutput  # the rest volume, frame 0
v0 = STATS_min
set multiplot layout 2,1 title "Table 5-1: soft sphere (1,986 points) poured into a wine glass"
set ylabel "enclosed volume / rest volume"
set xlabel ""
plot for [i=1:6] run(word(cases,i), "triangles") using 2:($5/v0) every 10 with lines lw 2 lc i title word(cases,i)." (exact glass)", \
     for [i=1:6] run(word(cases,i), "points") using 2:($5/v0) every 10 with lines lw 1 dt 2 lc i title word(cases,i)." (point glass)"
set ylabel "centre of mass height (m)"
set xlabel "time (s)"
plot for [i=1:6] run(word(cases,i), "triangles") using 2:8 every 10 with lines lw 2 lc i title word(cases,i)." (exact)", \
     for [i=1:6] run(word(cases,i), "points") using 2:8 every 10 with lines lw 1 dt 2 lc i title word(cases,i)." (points)", \
     0.2 with lines lc rgb "gray" dt 3 title "inner floor of the glass"
unset multiplot
