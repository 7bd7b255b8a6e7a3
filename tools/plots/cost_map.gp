# The cost map (softlab_costmap): what a simulated second costs against the error it is simulated
# with, per case. Each point is one run at one time step; each line joins one scheme's steps.
# The grey staircase is the case's Pareto front over softlab's runs: nothing softlab ran is both
# cheaper and more accurate than a point on it. Bullet's runs are measured against Bullet's own
# converged run, softlab's against softlab's.
#   gnuplot -e "dir='results/accuracy'" tools/plots/cost_map.gp   -> DIR/cost_map.png
if (!exists("dir")) dir = "results/accuracy"
set terminal pngcairo size 1500,900 font "sans,10" noenhanced
set output dir."/cost_map.png"
set datafile separator ","
set grid xtics ytics mxtics mytics
set logscale xy
set format x "%.0e"
set format y "%.0e"

floor = 1e-6  # errors below this are drawn on it: the reference run itself sits there
csv = dir."/cost_map.csv"
rows(c, s) = sprintf("< grep -v '^#' %s | awk -F, '$2==\"%s\" && $3==\"%s\" && $6==\"completed\"'", csv, c, s)
# The front: completed softlab runs of a case by rising cost, kept while their error falls.
front(c, col) = sprintf("< grep -v '^#' %s | awk -F, '$1==\"softlab\" && $2==\"%s\" && $6==\"completed\" && $%d!=\"\" {print $10\",\"$%d}' | sort -t, -g -k1 | awk -F, 'BEGIN{m=1e300} {e=($2<%g)?%g:$2; if (e<m) {m=e; print $1\",\"e}}'", csv, c, col, col, floor, floor)

schemes = "forward_euler symplectic_euler kang_desbrun simplified_implicit backward_euler rk4 xpbd_it1 xpbd_it4 xpbd_it16 xpbd_it64 fast_mass_spring_it1 fast_mass_spring_it4 fast_mass_spring_it16 fast_mass_spring_it64 bullet_softbody"
colours = "#9400d3 #009e73 #56b4e9 #e69f00 #0072b2 #ff1493 #ff7f0e #d62728 #e377c2 #8c2d04 #c7c7c7 #7f7f7f #17becf #bcbd22 #000000"
cases = system(sprintf("grep -v '^#' %s | awk -F, 'NR > 1 && !seen[$2]++ {printf \"%%s \", $2}'", csv))
measures = "15 18"
n = words(schemes)
nc = words(cases)

set multiplot layout 2,nc title "Cost per simulated second (wall ms, 1 thread) against error from the engine's own converged run; lower left is better"
do for [m=1:2] {
  col = int(word(measures, m))
  do for [c=1:nc] {
    case = word(cases, c)
    set title sprintf("%s: %s", case, m == 1 ? "settled volume error" : "RMS shape error")
    set xlabel "ms per simulated second"
    set ylabel (m == 1 ? "|V - V_ref| / V_ref" : "RMS shape difference / RMS radius")
    if (c == nc && m == 1) { set key outside right top font ",9" } else { unset key }
    # The key (on one panel) names every scheme, whether or not this case has its rows.
    keyed = (c == nc && m == 1)
    plot front(case, col) using 1:2 with steps lw 6 lc rgb "#d0d0d0" title "softlab Pareto front", \
         for [i=1:n] rows(case, word(schemes, i)) using 10:(column(col) < floor ? floor : column(col)) \
           with linespoints lw 1.5 pt 7 ps 0.7 lc rgb word(colours, i) notitle, \
         for [i=1:(keyed ? n : 0)] keyentry with linespoints lw 1.5 pt 7 ps 0.7 lc rgb word(colours, i) title word(schemes, i)
  }
}
unset multiplot
