# The Cortex-M4F firmware's tests, each a script given the firmware sources, heliest's and Eigen's
# include directories and an output directory; each skips (77) only without its tools outside CI.
get_target_property(_heliest_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(GET _heliest_eigen_include 0 _heliest_eigen_include)
function(heliest_embedded_test name script out cost)
  add_test(NAME ${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script}
      ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include ${_heliest_eigen_include}
      ${CMAKE_CURRENT_BINARY_DIR}/${out})
  set_tests_properties(${name} PROPERTIES LABELS embedded SKIP_RETURN_CODE 77 TIMEOUT 900 COST ${cost})
endfunction()

# Cross-build of a firmware translation unit around heliest::Estimator<float> (issue 3, part 4), twice
# (both filter modes; the decoupled one alone): fails when either has text > 64 KiB or data + bss
# > 8 KiB, links the heap or software double.
heliest_embedded_test(embedded_cortex_m4f_size cross_build.sh cortex-m4f 120)

# Instructions per step under QEMU (issue 15 part 3): a second image of the same firmware for the
# mps2-an386 board, run under qemu-system-arm -icount; fails when its calibration counts wrong, when
# an estimate is off the recorded hover's truth, or above the budgets in icount_run.sh.
heliest_embedded_test(embedded_cortex_m4f_instructions icount_run.sh mps2-an386 100)
