# Cortex-M4F cross-build of a firmware translation unit around heliest::Estimator<float> (issue 3, part 4),
# twice (both filter modes; the decoupled one alone): fails when either has text > 64 KiB or data + bss
# > 8 KiB, links the heap or software double; skips (77) only without the ARM toolchain outside CI.
get_target_property(_heliest_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(GET _heliest_eigen_include 0 _heliest_eigen_include)
add_test(NAME embedded_cortex_m4f_size
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cross_build.sh
    ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include ${_heliest_eigen_include}
    ${CMAKE_CURRENT_BINARY_DIR}/cortex-m4f)
set_tests_properties(embedded_cortex_m4f_size PROPERTIES LABELS embedded SKIP_RETURN_CODE 77 TIMEOUT 900
  COST 120)

# Instructions per step under QEMU (issue 15 part 3): a second image of the same firmware for the
# mps2-an386 board, run under qemu-system-arm -icount; fails when its calibration counts wrong, when
# an estimate is off the recorded hover's truth, or above the budgets in icount_run.sh. Skips (77)
# only without the toolchain or qemu outside CI.
add_test(NAME embedded_cortex_m4f_instructions
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/icount_run.sh
    ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include ${_heliest_eigen_include}
    ${CMAKE_CURRENT_BINARY_DIR}/mps2-an386)
set_tests_properties(embedded_cortex_m4f_instructions PROPERTIES LABELS embedded SKIP_RETURN_CODE 77 TIMEOUT 900
  COST 100)
