.. list-table::
   :header-rows: 1

   * - scene
     - contacts
     - planes
     - modes
     - apo_sym.modes
     - naive (budget 3 s)
     - ratio
     - sets agree
     - LP refinement
     - ratio
     - sets agree
   * - table
     - 4
     - cs only
     - 10
     - 2.5 ms
     - 0.0129 s
     - 5.19
     - yes
     - 0.033 s
     - 13.2
     - yes
   * - table
     - 4
     - 1
     - 46
     - 13.3 ms
     - 0.427 s
     - 32.2
     - yes
     - 0.293 s
     - 22.1
     - yes
   * - table
     - 4
     - 2
     - 196
     - 35.0 ms
     - ~18.8 s
     - ~537
     - not run
     - 1.08 s
     - 30.8
     - yes
   * - table
     - 4
     - 4
     - 708
     - 125.2 ms
     - ~8.14e+04 s
     - ~6.5e+05
     - not run
     - 11 s
     - 87.6
     - yes
   * - table+wall
     - 8
     - cs only
     - 46
     - 2.9 ms
     - 0.33 s
     - 115
     - yes
     - 0.341 s
     - 118
     - yes
   * - table+wall
     - 8
     - 1
     - 148
     - 18.4 ms
     - ~70.8 s
     - ~3.85e+03
     - not run
     - 1.08 s
     - 58.6
     - yes
   * - table+wall
     - 8
     - 2
     - 228
     - 43.0 ms
     - ~1.47e+05 s
     - ~3.41e+06
     - not run
     - 3.05 s
     - 70.9
     - yes
   * - table+wall
     - 8
     - 4
     - 780
     - 132.7 ms
     - ~4.87e+12 s
     - ~3.67e+13
     - not run
     - 22.3 s
     - 168
     - yes
   * - corner
     - 12
     - cs only
     - 136
     - 17.0 ms
     - ~3.1 s
     - ~182
     - not run
     - 0.792 s
     - 46.6
     - yes
   * - corner
     - 12
     - 1
     - 136
     - 32.8 ms
     - ~2.17e+04 s
     - ~6.6e+05
     - not run
     - 2.49 s
     - 76.1
     - yes
   * - corner
     - 12
     - 2
     - 136
     - 54.6 ms
     - ~1.79e+09 s
     - ~3.28e+10
     - not run
     - 5.14 s
     - 94.1
     - yes
   * - corner
     - 12
     - 4
     - 598
     - 128.6 ms
     - ~2.56e+20 s
     - ~1.99e+21
     - not run
     - 31.2 s
     - 243
     - yes
   * - stacked
     - 8
     - cs only
     - 100
     - 16.6 ms
     - 0.594 s
     - 35.8
     - yes
     - 0.865 s
     - 52.1
     - yes
   * - stacked
     - 8
     - 1
     - 2116
     - 219.0 ms
     - ~230 s
     - ~1.05e+03
     - not run
     - not run
     -
     -
   * - stacked
     - 8
     - 2
     - 38416
     - 4228.3 ms
     - ~3.38e+05 s
     - ~7.98e+04
     - not run
     - not run
     -
     -
