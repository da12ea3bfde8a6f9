# The reduced results report: tools/make-report --quick on the binaries just built (10 seeds, a 120 s
# hover, a 15-minute long run; about 15 s), its numbers checked against the paper's goals with
# statistical margins (tools/results/make_report.py check): an accuracy regression fails here.
if(TARGET heliest-sim AND TARGET heliest-results)
  add_test(NAME results_reduced_report
    COMMAND ${PROJECT_SOURCE_DIR}/tools/make-report --quick --no-build --build ${PROJECT_BINARY_DIR}
            --out ${CMAKE_CURRENT_BINARY_DIR}/report-quick)
  set_tests_properties(results_reduced_report PROPERTIES LABELS "sim;results" TIMEOUT 300 COST 10)
endif()
# The generators of docs/results.md and docs/performance.md refuse a work tree with uncommitted
# changes unless --allow-dirty (tools/results/provenance.py), on throw-away git repositories; the
# report refuses a non-finite statistic.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME results_generators
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_generators.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(results_generators PROPERTIES LABELS "results" TIMEOUT 120)
endif()
