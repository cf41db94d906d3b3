.. list-table::
   :header-rows: 1

   * - scene
     - observed start
     - closed loop (10 starts)
     - open loop (10 starts)
     - run time (s)
   * - ``latch_rotation_about_contact``
     - passed
     - 10/10
     - 5/10
     - 0.83
   * - ``noisy_observations``
     - passed
     - 10/10
     - 9/10
     - 0.70
   * - ``peg_in_slot``
     - passed
     - 10/10
     - 6/10
     - 2.52
   * - ``peg_in_slot_mm``
     - passed
     - 10/10
     - 6/10
     - 0.39
   * - ``rhombus_rotation_about_centre``
     - passed
     - 10/10
     - 0/10
     - 0.49
   * - ``snug_peg_in_slot``
     - passed
     - 10/10
     - 1/10
     - 2.21
   * - ``stacked_blocks``
     - passed
     - 10/10
     - 4/10
     - 1.84
   * - ``three_part_assembly``
     - passed
     - 9/10
     - 0/10
     - 3.75
   * - ``tile_into_pocket``
     - passed
     - 10/10
     - 4/10
     - 1.33
   * - ``two_parts``
     - passed
     - 9/10
     - 2/10
     - 3.82
