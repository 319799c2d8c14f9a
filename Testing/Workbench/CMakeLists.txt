# The Workbench's tests: scripts run inside TubularWorkbench (its console's interpreter, real Qt
# events for clicks and keys), and a driver that starts it as a user does. They need a display:
# the test command runs under xvfb-run.

set(TUBULAR_WB_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(TUBULAR_WB_OUT ${CMAKE_CURRENT_BINARY_DIR})

foreach(test colon_workflow console logic_error scene_roundtrip layouts cli_panel run_module
    screenshots reading_safety scene_reading strips fly_through)
  add_test(NAME Workbench.${test}
    COMMAND TubularWorkbench --testing --python-script ${TUBULAR_WB_DIR}/${test}.py
      ${TUBULAR_WB_OUT}/${test} --exit-after-script)
  set_tests_properties(Workbench.${test} PROPERTIES LABELS "workbench;gui" TIMEOUT 600
    FAIL_REGULAR_EXPRESSION "FAIL ")
endforeach()

add_test(NAME Workbench.polyp_candidates
  COMMAND TubularWorkbench --testing --python-script ${TUBULAR_WB_DIR}/polyp_candidates.py
    ${TUBULAR_WB_OUT}/polyp_candidates $<TARGET_FILE:tubular> --exit-after-script)
set_tests_properties(Workbench.polyp_candidates PROPERTIES LABELS "workbench;gui" TIMEOUT 600
  FAIL_REGULAR_EXPRESSION "FAIL ")

foreach(mode script-exit no-display startup)
  add_test(NAME Workbench.driver.${mode}
    COMMAND ${Python3_EXECUTABLE} ${TUBULAR_WB_DIR}/workbench_driver.py ${mode}
      $<TARGET_FILE:TubularWorkbench> ${TUBULAR_WB_OUT}/driver-${mode})
  set_tests_properties(Workbench.driver.${mode} PROPERTIES LABELS "workbench;gui" TIMEOUT 600)
endforeach()
add_test(NAME Workbench.driver.module-removed
  COMMAND ${Python3_EXECUTABLE} ${TUBULAR_WB_DIR}/workbench_driver.py module-removed
    $<TARGET_FILE:TubularWorkbench> ${TUBULAR_WB_OUT}/driver-module-removed
    ${TUBULAR_LOADABLE_MODULES_DIR})
set_tests_properties(Workbench.driver.module-removed PROPERTIES LABELS "workbench;gui" TIMEOUT 600)

add_test(NAME Workbench.outside
  COMMAND ${Python3_EXECUTABLE} ${TUBULAR_WB_DIR}/test_outside.py)
set_tests_properties(Workbench.outside PROPERTIES LABELS "workbench;python"
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")

add_test(NAME Workbench.colon_registration
  COMMAND TubularWorkbench --testing --python-script ${TUBULAR_WB_DIR}/colon_registration.py
    ${TUBULAR_WB_OUT}/colon_registration $<TARGET_FILE:tubular> --exit-after-script)
set_tests_properties(Workbench.colon_registration PROPERTIES LABELS "workbench;gui" TIMEOUT 600
  FAIL_REGULAR_EXPRESSION "FAIL ")
