# The experiment scripts (scripts/fleet-scaling, scripts/fault-campaign) in their quick
# modes, label `scripts`: what they write is checked so that they cannot rot.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(check fleet-scaling fault-campaign bad-flags)
  add_test(NAME Scripts.${check}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_experiments.py ${check}
                   $<TARGET_FILE:roverloop> ${CMAKE_CURRENT_BINARY_DIR}/${check})
  set_tests_properties(Scripts.${check} PROPERTIES LABELS scripts TIMEOUT 300)
endforeach()
