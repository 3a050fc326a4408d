# Impulse wave (cases/lab/impulse_wave): the water surface at the four gauges against time, and
# when the crest seen at the second gauge would reach the third and the fourth at the
# solitary-wave speed sqrt(g (d + a)). Called by the verification test with folder='...',
# t3=..., t4=...; writes folder/gauges.png.
set terminal pngcairo size 900,600 font ",11"
set output folder."/gauges.png"
set datafile separator ","
set xlabel "t (s)"
set ylabel "water surface above still level (m)"
set key at graph 0.36, graph 0.97
set grid
set xrange [0:1.5]
set arrow from t3, graph 0 to t3, graph 1 nohead dt 2 lc rgb "dark-green"
set arrow from t4, graph 0 to t4, graph 1 nohead dt 2 lc rgb "purple"
set label "crest of gauge 2 at sqrt(g(d+a))" at t4, graph 0.6 right offset -0.5,0
plot folder."/probes.csv" every ::1 using 1:($2-0.3) with lines lw 2 title "gauge 1, 0.5 m", \
     "" every ::1 using 1:($3-0.3) with lines lw 2 title "gauge 2, 1.0 m", \
     "" every ::1 using 1:($4-0.3) with lines lw 2 lc rgb "dark-green" title "gauge 3, 1.5 m", \
     "" every ::1 using 1:($5-0.3) with lines lw 2 lc rgb "purple" title "gauge 4, 2.0 m"
