# The fluid map (tools/fluid_map.py): undulation, shape change, volume and the largest stable
# step against the fluid strength S, one line per beta; solid: symmetric pressure form, dashed:
# the seed's printed difference form; grey: beta = 0 (no fluid).
#   gnuplot -e "dir='results/experiments/fluid_map'" tools/plots/fluid_map.gp  -> DIR/fluid_map.png
if (!exists("dir")) dir = "results/experiments/fluid_map"
set terminal pngcairo size 1600,800 font "sans,10" noenhanced
set output dir."/fluid_map.png"
set datafile separator ","
set datafile missing NaN
set logscale x
set grid
set key top left font ",8"
f = dir."/fluid_map.csv"
betas = "0.5 1 2 5"
scenes = "wine_glass face"
# columns: 1 scene, 2 beta, 3 strength, 5 pressure_form, 7 volume_end_rel, 9 shape_change_end,
# 10 undulation_end, 15 max_stable_factor
# a blown-up run has no end state: only its stable step is drawn
pick(sc, b, form, col) = (strcol(1) eq sc && strcol(2) eq b && strcol(5) eq form && (col == 15 || strcol(6) eq "completed")) ? column(col) : NaN
base(sc, col) = (strcol(1) eq sc && strcol(2) eq "0") ? column(col) : NaN
set multiplot layout 2,4 title "Fluid map: SPH weight beta x fluid strength S (solid: symmetric form, dashed: seed_difference)"
do for [s=1:2] {
  sc = word(scenes, s)
  do for [c=1:4] {
    col = (c == 1 ? 10 : c == 2 ? 9 : c == 3 ? 7 : 15)
    set title sc.": ".(c == 1 ? "undulation at the end" : c == 2 ? "shape change at the end" : c == 3 ? "volume / rest volume at the end" : "largest stable step / 0.5 ms")
    set xlabel "fluid strength S"
    stats f using (base(sc, col)) nooutput
    b0 = STATS_mean
    plot for [i=1:4] f using 3:(pick(sc, word(betas, i), "symmetric", col)) with linespoints lw 2 lc i pt 7 title "beta ".word(betas, i), \
         for [i=1:4] f using 3:(pick(sc, word(betas, i), "seed_difference", col)) with linespoints lw 1 dt 2 lc i pt 6 notitle, \
         b0 with lines lc rgb "gray" lw 2 title "beta 0"
  }
}
unset multiplot
