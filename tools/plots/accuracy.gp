# The accuracy lab's maps (softlab accuracy): one error-against-cost plot (Pareto front) per
# case, the largest stable step against spring stiffness, energy and volume drift.
#   gnuplot -e "dir='results/accuracy'" tools/plots/accuracy.gp
#   -> DIR/pareto_<case>.png, DIR/stability.png, DIR/drift.png
if (!exists("dir")) dir = "results/accuracy"
set terminal pngcairo size 1000,650 font "sans,11" noenhanced
set datafile separator ","
set grid xtics ytics mxtics mytics
set key outside right top
set logscale xy
set format x "%.0e"
set format y "%.0e"

# Rows of one integrator that completed (blown-up runs have no error to plot).
rows(file, label) = sprintf("< grep -v '^#' %s/%s | awk -F, '$2==\"%s\" && $6==\"completed\"'", dir, file, label)
labels = "forward_euler symplectic_euler kang_desbrun simplified_implicit backward_euler_cg1e-02 backward_euler_cg1e-04 backward_euler_cg1e-06 backward_euler_cg1e-08 rk4 xpbd fast_mass_spring"
cases = "spring_chain pressurised_sphere falling_sphere"
colours = "#9400d3 #009e73 #56b4e9 #e69f00 #bcbd22 #0072b2 #e51e10 #000000 #ff1493 #8c564b #7f7f7f"
do for [c=1:3] {
  case = word(cases, c)
  set output sprintf("%s/pareto_%s.png", dir, case)
  set title sprintf("%s: error against cost (each point one time step; lower left is better)", case)
  set xlabel "cost: wall ms per simulated second (2 threads)"
  set ylabel "RMS position error against RK4 at dt/64 (m)"
  plot for [i=1:11] rows("error_".case.".csv", word(labels, i)) using 10:7 with linespoints lw 2 pt 7 lc rgb word(colours, i) title word(labels, i)
}

set output dir."/stability.png"
set title "Largest stable time step against spring stiffness (162-point blob on a floor)"
set xlabel "spring stiffness k_s (N/m)"
set ylabel "largest stable dt (s); 0.1 = stable at the largest step tried"
stab(k) = sprintf("< grep -v '^#' %s/stability.csv | awk -F, '$1==\"%s\"'", dir, k)
kinds = "forward_euler symplectic_euler kang_desbrun simplified_implicit backward_euler rk4 xpbd fast_mass_spring"
plot for [i=1:8] stab(word(kinds, i)) using 2:3 with linespoints lw 2 pt 7 lc i title word(kinds, i), \
     stab("symplectic_euler") using 2:7 with lines dt 2 lw 1 lc rgb "black" title "2/omega_max (undamped explicit limit)"

set output dir."/drift.png"
unset title
set multiplot layout 2,1 title "Undamped breathing blob, dt = 1 ms, 100,000 steps"
unset logscale
set format x "%g"
set format y "%g"
set logscale y
set format y "%.0e"
set xlabel "step"
set ylabel "|E - E0| / E0"
series(k) = sprintf("< grep -v '^#' %s/drift_series.csv | awk -F, '$1==\"%s\" && $2>0'", dir, k)
plot for [i=1:8] series(word(kinds, i)) using 2:(abs($5) > 0 ? abs($5) : 1e-16) with lines lw 2 lc i title word(kinds, i)
unset logscale y
set format y "%g"
set ylabel "V / V0"
plot for [i=1:8] series(word(kinds, i)) using 2:7 with lines lw 1 lc i title word(kinds, i)
unset multiplot
