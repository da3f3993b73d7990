# fsi-rigid in place of fsi-solid through the coupler (one line of the scene changed).
add_test(NAME verification_rigid_swap_poiseuille_block
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/swap_poiseuille_block.py --root ${CMAKE_SOURCE_DIR}
          --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/swap_poiseuille_block)
set_tests_properties(verification_rigid_swap_poiseuille_block PROPERTIES LABELS "verification" TIMEOUT 300 RUN_SERIAL TRUE)
