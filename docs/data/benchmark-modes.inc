Measured with ``python benchmarks/modes.py --quick`` (one run per section; load average 6.8, 6.8 and 7.8).

**Standard scenes** (ours against the naive and the LP-refinement methods)

.. list-table::
   :header-rows: 1

   * - scene
     - contacts
     - planes
     - modes
     - apo_sym.modes
     - naive (budget 0.5 s)
     - ratio
     - sets agree
     - LP refinement
     - ratio
     - sets agree
   * - table
     - 4
     - cs only
     - 10
     - 0.5 ms
     - 0.0221 s
     - 46.4
     - yes
     - 0.029 s
     - 61.3
     - yes
   * - table
     - 4
     - 1
     - 46
     - 11.4 ms
     - 0.319 s
     - 27.9
     - yes
     - 0.313 s
     - 27.4
     - yes
   * - table
     - 4
     - 2
     - 196
     - 21.5 ms
     - ~20.4 s
     - ~948
     - not run
     - 1.77 s
     - 82.4
     - yes
   * - table
     - 4
     - 4
     - 708
     - 49.3 ms
     - ~1.04e+05 s
     - ~2.12e+06
     - not run
     - not run
     -
     -
   * - table+wall
     - 8
     - cs only
     - 46
     - 8.9 ms
     - 0.495 s
     - 55.6
     - yes
     - 0.45 s
     - 50.6
     - yes
   * - table+wall
     - 8
     - 1
     - 148
     - 23.9 ms
     - ~146 s
     - ~6.11e+03
     - not run
     - 2.26 s
     - 94.8
     - yes
   * - table+wall
     - 8
     - 2
     - 228
     - 36.5 ms
     - ~3.16e+05 s
     - ~8.67e+06
     - not run
     - 6.62 s
     - 182
     - yes
   * - table+wall
     - 8
     - 4
     - 780
     - 33.7 ms
     - ~7.52e+12 s
     - ~2.23e+14
     - not run
     - not run
     -
     -
   * - corner
     - 12
     - cs only
     - 136
     - 0.8 ms
     - ~4.56 s
     - ~5.86e+03
     - not run
     - 1.09 s
     - 1.4e+03
     - yes
   * - corner
     - 12
     - 1
     - 136
     - 30.6 ms
     - ~3.96e+04 s
     - ~1.29e+06
     - not run
     - 2.75 s
     - 89.8
     - yes
   * - corner
     - 12
     - 2
     - 136
     - 33.0 ms
     - ~2.41e+09 s
     - ~7.3e+10
     - not run
     - 8.33 s
     - 252
     - yes
   * - corner
     - 12
     - 4
     - 598
     - 128.7 ms
     - ~6.73e+20 s
     - ~5.22e+21
     - not run
     - not run
     -
     -
   * - stacked
     - 8
     - cs only
     - 100
     - 1.1 ms
     - ~1.2 s
     - ~1.09e+03
     - not run
     - 1.76 s
     - 1.61e+03
     - yes
   * - stacked
     - 8
     - 1
     - 2116
     - 22.9 ms
     - ~555 s
     - ~2.42e+04
     - not run
     - not run
     -
     -
   * - stacked
     - 8
     - 2
     - 38416
     - 29.7 ms
     - ~7.45e+05 s
     - ~2.51e+07
     - not run
     - not run
     -
     -


**Anchor test matrices**, cs modes: ours from the exact rows, one exact double description (DD) of the same cone, modus (C++, floats); ratios below 1 are faster

.. list-table::
   :header-rows: 1

   * - file
     - contacts
     - cs modes
     - stored, agree
     - ours
     - one DD
     - ours / DD
     - modus
     - ours / modus
   * - generated cs_modes/box-1
     - 4
     - 10
     - 10, yes
     - 0.14 ms
     - 0.51 ms
     - 0.3
     - 0.17 ms
     - 0.8
   * - generated cs_modes/box-2
     - 8
     - 46
     - 46, yes
     - 0.17 ms
     - 0.96 ms
     - 0.2
     - 0.53 ms
     - 0.3
   * - generated cs_modes/box-3
     - 12
     - 136
     - 136, yes
     - 0.26 ms
     - 1.22 ms
     - 0.2
     - 2.54 ms
     - 0.1
   * - generated cs_modes/box-4
     - 16
     - 10
     - 10, yes
     - 0.17 ms
     - 1.36 ms
     - 0.1
     - returned nothing
     - —
   * - generated cs_modes/box-5
     - 20
     - 2
     - 2, yes
     - 0.21 ms
     - 1.57 ms
     - 0.1
     - crashed (exit -11)
     - —
   * - generated cs_modes/box-box-1
     - 8
     - 100
     - 100, yes
     - 0.24 ms
     - 1.88 ms
     - 0.1
     - 1.16 ms
     - 0.2
   * - generated ss_modes/box-1
     - 4
     - 10
     - 194, yes
     - 0.11 ms
     - 0.44 ms
     - 0.3
     - 0.17 ms
     - 0.7
   * - generated ss_modes/box-2
     - 8
     - 46
     - 226, yes
     - 0.15 ms
     - 0.94 ms
     - 0.2
     - 0.53 ms
     - 0.3
   * - CMGMP cs_modes/box-1
     - 4
     - 10
     - 10, yes
     - 0.11 ms
     - 0.52 ms
     - 0.2
     - 0.16 ms
     - 0.7
   * - CMGMP cs_modes/box-2
     - 8
     - 46
     - 46, yes
     - 0.19 ms
     - 0.92 ms
     - 0.2
     - 0.57 ms
     - 0.3
   * - CMGMP cs_modes/box-3
     - 12
     - 136
     - 136, yes
     - 0.26 ms
     - 1.15 ms
     - 0.2
     - 2.20 ms
     - 0.1
   * - CMGMP cs_modes/box-4
     - 16
     - 10
     - 10, yes
     - 0.16 ms
     - 1.66 ms
     - 0.1
     - crashed (exit -11)
     - —
   * - CMGMP cs_modes/box-5
     - 20
     - 2
     - 2, yes
     - 0.24 ms
     - 1.85 ms
     - 0.1
     - crashed (exit -11)
     - —
   * - CMGMP cs_modes/box-box-1
     - 8
     - 100
     - 100, yes
     - 0.25 ms
     - 2.22 ms
     - 0.1
     - 1.25 ms
     - 0.2
   * - CMGMP ss_modes/box-1
     - 4
     - 10
     - 194, yes
     - 0.13 ms
     - 0.54 ms
     - 0.2
     - 0.17 ms
     - 0.8
   * - CMGMP ss_modes/box-2
     - 8
     - 46
     - 226, yes
     - 0.22 ms
     - 0.93 ms
     - 0.2
     - 0.54 ms
     - 0.4


**Any number of sliding planes**, against the exact LP refinement

.. list-table::
   :header-rows: 1

   * - scene
     - planes
     - modes
     - sets agree
     - ours
     - LP refinement
   * - edge
     - 3
     - 126
     - yes
     - 22.6 ms
     - 1.0 s
   * - edge
     - 5
     - 286
     - yes
     - 25.6 ms
     - 5.5 s
   * - edge
     - 6
     - 302
     - yes
     - 35.4 ms
     - 6.5 s
   * - edge
     - 8
     - 526
     - yes
     - 56.4 ms
     - 21.9 s


**Huge sets**: time per mode and peak memory (each in its own process)

.. list-table::
   :header-rows: 1

   * - set
     - operation
     - modes
     - time
     - per mode
     - peak RSS
     - baseline / ours
   * - pyramid
     - enumerate_modes at 6617a33 (baseline)
     - 229,184
     - 188.68 s
     - 823.26 µs
     - 501 MiB
     - 
   * - pyramid
     - enumerate
     - 229,184
     - 10.15 s
     - 44.28 µs
     - 174 MiB
     - 18.6
   * - pyramid
     - count
     - 229,184
     - 12.17 s
     - 53.09 µs
     - 95 MiB
     - 15.5
   * - pyramid
     - stream arrays
     - 229,184
     - 9.23 s
     - 40.28 µs
     - 96 MiB
     - 20.4
   * - pyramid
     - stream modes
     - 229,184
     - 17.27 s
     - 75.37 µs
     - 100 MiB
     - 10.9
   * - pyramid
     - iterate a mode set
     - 229,184
     - 7.31 s
     - 31.89 µs
     - 173 MiB
     - 25.8
   * - three stacked
     - count
     - 7,529,536
     - 0.07 s
     - 0.009 µs
     - 72 MiB
     - 
   * - three stacked
     - stream arrays
     - 7,529,536
     - 4.95 s
     - 0.657 µs
     - 72 MiB
     - 
   * - three stacked
     - stream modes
     - 200,000
     - 6.32 s
     - 31.596 µs
     - 79 MiB
     - 

