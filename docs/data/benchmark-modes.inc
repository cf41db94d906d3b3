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
     - 1.2 ms
     - 0.0237 s
     - 19.3
     - yes
     - 0.055 s
     - 44.4
     - yes
   * - table
     - 4
     - 1
     - 46
     - 2.8 ms
     - 0.48 s
     - 174
     - yes
     - 0.385 s
     - 139
     - yes
   * - table
     - 4
     - 2
     - 196
     - 53.9 ms
     - ~17.7 s
     - ~328
     - not run
     - 2.18 s
     - 40.4
     - yes
   * - table
     - 4
     - 4
     - 708
     - 202.7 ms
     - ~1.32e+05 s
     - ~6.52e+05
     - not run
     - 14.2 s
     - 69.8
     - yes
   * - table+wall
     - 8
     - cs only
     - 46
     - 2.7 ms
     - 0.608 s
     - 224
     - yes
     - 0.528 s
     - 195
     - yes
   * - table+wall
     - 8
     - 1
     - 148
     - 44.0 ms
     - ~150 s
     - ~3.42e+03
     - not run
     - 3.41 s
     - 77.7
     - yes
   * - table+wall
     - 8
     - 2
     - 228
     - 101.7 ms
     - ~2.69e+05 s
     - ~2.64e+06
     - not run
     - 5.87 s
     - 57.7
     - yes
   * - table+wall
     - 8
     - 4
     - 780
     - 159.6 ms
     - ~4.86e+12 s
     - ~3.05e+13
     - not run
     - 25.7 s
     - 161
     - yes
   * - corner
     - 12
     - cs only
     - 136
     - 8.5 ms
     - 2.45 s
     - 289
     - yes
     - 0.59 s
     - 69.6
     - yes
   * - corner
     - 12
     - 1
     - 136
     - 24.7 ms
     - ~1.31e+04 s
     - ~5.3e+05
     - not run
     - 1.37 s
     - 55.5
     - yes
   * - corner
     - 12
     - 2
     - 136
     - 27.3 ms
     - ~1.26e+09 s
     - ~4.64e+10
     - not run
     - 4.35 s
     - 160
     - yes
   * - corner
     - 12
     - 4
     - 598
     - 115.2 ms
     - ~2.06e+20 s
     - ~1.79e+21
     - not run
     - 25.8 s
     - 224
     - yes
   * - stacked
     - 8
     - cs only
     - 100
     - 7.2 ms
     - 0.51 s
     - 70.9
     - yes
     - 0.763 s
     - 106
     - yes
   * - stacked
     - 8
     - 1
     - 2116
     - 148.9 ms
     - ~212 s
     - ~1.43e+03
     - not run
     - not run
     -
     -
   * - stacked
     - 8
     - 2
     - 38416
     - 3782.4 ms
     - ~3.6e+05 s
     - ~9.51e+04
     - not run
     - not run
     -
     -
