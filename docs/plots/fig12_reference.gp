# Closed-loop reference like Chamraz Fig. 12. Regenerate:
#   ./build/bin/psctl design loop --csv /tmp/loop.csv && gnuplot -e "csv='/tmp/loop.csv'" docs/plots/fig12_reference.gp
if (!exists("csv")) csv = '/tmp/loop.csv'
set terminal pngcairo size 900,500 noenhanced font ",10"
set output 'docs/img/fig12_reference.png'
set datafile separator ","
set key autotitle columnhead
set title 'PS on the ideal RC (T = 0.5 s): K_R = 1, T_I = 0.5 s, T_v = 0.11 s, step 0 -> 3 V'
set xlabel 't [s]'
set ylabel 'y [V]'
set grid
set key bottom right
set xrange [0:4]
set yrange [0:3.3]
plot csv using (strcol(1) eq "forward" && $2 == 0 ? $3 : 1/0):4 with lines dt 2 lc 'black' title 'w', \
     csv using (strcol(1) eq "forward" && $2 == 0 ? $3 : 1/0):5 with lines lw 2 lc 'blue' title 'eps = 0', \
     csv using (strcol(1) eq "forward" && $2 == 1 ? $3 : 1/0):5 with lines lw 2 lc 'dark-green' title 'eps = 1', \
     csv using (strcol(1) eq "backward" && $2 == 1 ? $3 : 1/0):5 with lines lw 1 dt 3 lc 'red' title 'eps = 1, backward-rectangle variant'
