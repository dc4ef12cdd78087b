# Written by cec (cec/core/plot.cpp); edit and run `gnuplot report_main_goal_maze.gp` to restyle.
set encoding utf8
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 1144,680 font 'sans,10' noenhanced
} else {
  set terminal png truecolor size 1144,680 noenhanced
}
set output 'report_main_goal_maze.png'
set title 'Maze tasks (paper: Fig. 3 / Table A.5)' noenhanced
set ylabel 'success % (mean ± std)' noenhanced
set boxwidth 0.06133333333 absolute
set style fill solid 0.85 border lc rgb '#333333'
set grid ytics lc rgb '#dddddd' lt 1
set border 3
set ytics nomirror
set xtics nomirror scale 0
set xrange [-0.6:3.6]
set yrange [0:100]
set xtics ("Goal Maze" 0, "Watermaze" 1, "Irreversible Path" 2, "Average" 3)
set key outside below center vertical maxcols 1 Left reverse noenhanced
set bmargin 16
$bars0 << EOD
# Ours (TD, auto): x value value+error
-0.3666666667 75 87.4499
EOD
$err0 << EOD
# Ours (TD, auto): x value error (std)
-0.3666666667 75 12.4499
EOD
$ref0 << EOD
# Ours (TD, auto): x paper's number
2.633333333 51.4
EOD
$bars1 << EOD
# Ours (TD, fixed): x value value+error
-0.3 75 91.5831
EOD
$err1 << EOD
# Ours (TD, fixed): x value error (std)
-0.3 75 16.5831
EOD
$ref1 << EOD
# Ours (TD, fixed): x paper's number
2.7 54.4
EOD
$bars2 << EOD
# Ours (LP): x value value+error
-0.2333333333 10 23.4164
EOD
$err2 << EOD
# Ours (LP): x value error (std)
-0.2333333333 10 13.4164
EOD
$ref2 << EOD
# Ours (LP): x paper's number
2.766666667 32.4
EOD
$bars3 << EOD
# DT (MD): x value value+error
-0.1666666667 40.75 49.73262
EOD
$err3 << EOD
# DT (MD): x value error (std)
-0.1666666667 40.75 8.98262
EOD
$ref3 << EOD
# DT (MD): x paper's number
2.833333333 35.3
EOD
$bars4 << EOD
# DT (SD): x value value+error
-0.1 20.75 30.00675
EOD
$err4 << EOD
# DT (SD): x value error (std)
-0.1 20.75 9.25675
EOD
$ref4 << EOD
# DT (SD): x paper's number
2.9 11.7
EOD
$bars5 << EOD
# AT (MD): x value value+error
-0.03333333333 56 64.88819
EOD
$err5 << EOD
# AT (MD): x value error (std)
-0.03333333333 56 8.88819
EOD
$ref5 << EOD
# AT (MD): x paper's number
2.966666667 42.7
EOD
$bars6 << EOD
# AT (SD): x value value+error
0.03333333333 27 39.2882
EOD
$err6 << EOD
# AT (SD): x value error (std)
0.03333333333 27 12.2882
EOD
$ref6 << EOD
# AT (SD): x paper's number
3.033333333 33.4
EOD
$bars7 << EOD
# BC w/ expert data: x value value+error
0.1 77 90.0767
EOD
$err7 << EOD
# BC w/ expert data: x value error (std)
0.1 77 13.0767
EOD
$ref7 << EOD
# BC w/ expert data: x paper's number
3.1 14.2
EOD
$bars8 << EOD
# RL oracle: x value value+error
0.1666666667 37 47.5357
EOD
$err8 << EOD
# RL oracle: x value error (std)
0.1666666667 37 10.5357
EOD
$ref8 << EOD
# RL oracle: x paper's number
3.166666667 40.6
EOD
$bars9 << EOD
# Curriculum RL oracle: x value value+error
0.2333333333 52.25 63.2585
EOD
$err9 << EOD
# Curriculum RL oracle: x value error (std)
0.2333333333 52.25 11.0085
EOD
$ref9 << EOD
# Curriculum RL oracle: x paper's number
3.233333333 50.6
EOD
$bars10 << EOD
# Ours (LP) w/o cross-episodic attention (ours only): x value value+error
0.3 40 55.4919
EOD
$err10 << EOD
# Ours (LP) w/o cross-episodic attention (ours only): x value error (std)
0.3 40 15.4919
EOD
$bars11 << EOD
# Ours (TD) w/o cross-episodic attention (ours only): x value value+error
0.3666666667 88 102.6969
EOD
$err11 << EOD
# Ours (TD) w/o cross-episodic attention (ours only): x value error (std)
0.3666666667 88 14.6969
EOD
plot $bars0 using 1:2 with boxes lc rgb '#0072B2' title 'Ours (TD, auto)', \
     $err0 using 1:($2-$3):(0):(2*$3) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err0 using ($1-0.01666666667/2):($2+$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err0 using ($1-0.01666666667/2):($2-$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $bars1 using 1:2 with boxes lc rgb '#E69F00' title 'Ours (TD, fixed)', \
     $err1 using 1:($2-$3):(0):(2*$3) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err1 using ($1-0.01666666667/2):($2+$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err1 using ($1-0.01666666667/2):($2-$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $bars2 using 1:2 with boxes lc rgb '#009E73' title 'Ours (LP)', \
     $err2 using 1:($2-$3):(0):(2*$3) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err2 using ($1-0.01666666667/2):($2+$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err2 using ($1-0.01666666667/2):($2-$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $bars3 using 1:2 with boxes lc rgb '#D55E00' title 'DT (MD)', \
     $err3 using 1:($2-$3):(0):(2*$3) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err3 using ($1-0.01666666667/2):($2+$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err3 using ($1-0.01666666667/2):($2-$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $bars4 using 1:2 with boxes lc rgb '#CC79A7' title 'DT (SD)', \
     $err4 using 1:($2-$3):(0):(2*$3) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err4 using ($1-0.01666666667/2):($2+$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err4 using ($1-0.01666666667/2):($2-$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $bars5 using 1:2 with boxes lc rgb '#56B4E9' title 'AT (MD)', \
     $err5 using 1:($2-$3):(0):(2*$3) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err5 using ($1-0.01666666667/2):($2+$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err5 using ($1-0.01666666667/2):($2-$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $bars6 using 1:2 with boxes lc rgb '#F0E442' title 'AT (SD)', \
     $err6 using 1:($2-$3):(0):(2*$3) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err6 using ($1-0.01666666667/2):($2+$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err6 using ($1-0.01666666667/2):($2-$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $bars7 using 1:2 with boxes lc rgb '#000000' title 'BC w/ expert data', \
     $err7 using 1:($2-$3):(0):(2*$3) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err7 using ($1-0.01666666667/2):($2+$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err7 using ($1-0.01666666667/2):($2-$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $bars8 using 1:2 with boxes lc rgb '#8C564B' title 'RL oracle', \
     $err8 using 1:($2-$3):(0):(2*$3) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err8 using ($1-0.01666666667/2):($2+$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err8 using ($1-0.01666666667/2):($2-$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $bars9 using 1:2 with boxes lc rgb '#7F7F7F' title 'Curriculum RL oracle', \
     $err9 using 1:($2-$3):(0):(2*$3) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err9 using ($1-0.01666666667/2):($2+$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err9 using ($1-0.01666666667/2):($2-$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $bars10 using 1:2 with boxes lc rgb '#BCBD22' title 'Ours (LP) w/o cross-episodic attention (ours only)', \
     $err10 using 1:($2-$3):(0):(2*$3) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err10 using ($1-0.01666666667/2):($2+$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err10 using ($1-0.01666666667/2):($2-$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $bars11 using 1:2 with boxes lc rgb '#17BECF' title 'Ours (TD) w/o cross-episodic attention (ours only)', \
     $err11 using 1:($2-$3):(0):(2*$3) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err11 using ($1-0.01666666667/2):($2+$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $err11 using ($1-0.01666666667/2):($2-$3):(0.01666666667):(0) with vectors nohead lc rgb '#000000' lw 1.5 notitle, \
     $ref0 using 1:2 with points pt 7 ps 1.1 lc rgb '#B00000' title 'paper''s number', \
     $ref1 using 1:2 with points pt 7 ps 1.1 lc rgb '#B00000' notitle, \
     $ref2 using 1:2 with points pt 7 ps 1.1 lc rgb '#B00000' notitle, \
     $ref3 using 1:2 with points pt 7 ps 1.1 lc rgb '#B00000' notitle, \
     $ref4 using 1:2 with points pt 7 ps 1.1 lc rgb '#B00000' notitle, \
     $ref5 using 1:2 with points pt 7 ps 1.1 lc rgb '#B00000' notitle, \
     $ref6 using 1:2 with points pt 7 ps 1.1 lc rgb '#B00000' notitle, \
     $ref7 using 1:2 with points pt 7 ps 1.1 lc rgb '#B00000' notitle, \
     $ref8 using 1:2 with points pt 7 ps 1.1 lc rgb '#B00000' notitle, \
     $ref9 using 1:2 with points pt 7 ps 1.1 lc rgb '#B00000' notitle
