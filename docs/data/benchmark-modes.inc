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
   * - table
     - 4
     - cs only
     - 10
     - 0.9 ms
     - 0.0272 s
     - 30.7
     - yes
   * - table
     - 4
     - 1
     - 46
     - 3.2 ms
     - 0.419 s
     - 131
     - yes
   * - table
     - 4
     - 2
     - 196
     - 48.2 ms
     - ~13.5 s
     - ~280
     - not run
   * - table
     - 4
     - 4
     - 708
     - 181.5 ms
     - ~9.73e+04 s
     - ~5.36e+05
     - not run
   * - table+wall
     - 8
     - cs only
     - 46
     - 3.0 ms
     - 0.451 s
     - 152
     - yes
   * - table+wall
     - 8
     - 1
     - 148
     - 44.3 ms
     - ~103 s
     - ~2.32e+03
     - not run
   * - table+wall
     - 8
     - 2
     - 228
     - 68.2 ms
     - ~2.19e+05 s
     - ~3.21e+06
     - not run
   * - table+wall
     - 8
     - 4
     - 780
     - 298.2 ms
     - ~4.2e+12 s
     - ~1.41e+13
     - not run
   * - corner
     - 12
     - cs only
     - 136
     - 14.8 ms
     - ~3.39 s
     - ~229
     - not run
   * - corner
     - 12
     - 1
     - 136
     - 49.9 ms
     - ~3.74e+04 s
     - ~7.49e+05
     - not run
   * - corner
     - 12
     - 2
     - 136
     - 45.8 ms
     - ~1.75e+09 s
     - ~3.82e+10
     - not run
   * - corner
     - 12
     - 4
     - 598
     - 243.1 ms
     - ~3.29e+20 s
     - ~1.35e+21
     - not run
   * - stacked
     - 8
     - cs only
     - 100
     - 18.8 ms
     - 0.801 s
     - 42.5
     - yes
   * - stacked
     - 8
     - 1
     - 2116
     - 251.7 ms
     - ~162 s
     - ~643
     - not run
   * - stacked
     - 8
     - 2
     - 38416
     - 3400.9 ms
     - ~2.65e+05 s
     - ~7.79e+04
     - not run
