# The package's tests, included by CMakeLists.txt when CATKIN_ENABLE_TESTING.
#
# Every result file the tests must write is listed in the build folder (expected_test_results.txt), so that the
# test command can fail a test that wrote nothing (a crash, a step that never ran) instead of counting only the
# files that exist.
set(FW_EXPECTED_RESULTS "")

# ---------------------------------------------------------------- gtest: the core and io/, nothing of ROS
catkin_add_gtest(${PROJECT_NAME}_core_test
  test/unit/main.cpp
  test/unit/abduction_test.cpp
  test/unit/filters_test.cpp
  test/unit/admittance_test.cpp
  test/unit/fuzzy_engine_test.cpp
  test/unit/user_profile_test.cpp
  test/unit/walker_controller_test.cpp
  test/unit/ranger_protocol_test.cpp
  test/unit/ackermann_test.cpp
  test/unit/ranger_driver_test.cpp
  test/unit/rdt_protocol_test.cpp
  test/unit/netft_calibration_test.cpp
  test/unit/keypoints_test.cpp
  test/unit/safety_test.cpp
  test/unit/text_layout_test.cpp
  test/unit/wrench_tare_test.cpp
  test/unit/step_scheduler_test.cpp
  test/unit/send_phase_test.cpp
  test/unit/reconfigure_guard_test.cpp
  test/unit/rdt_client_test.cpp
  test/unit/contact_test.cpp
  test/unit/can_bus_test.cpp
  test/unit/realtime_test.cpp
  test/unit/handle_test.cpp
  test/unit/handle_average_test.cpp
  test/unit/middle_adaptation_test.cpp)
target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core ${PROJECT_NAME}_io)
fw_warnings(${PROJECT_NAME}_core_test)
list(APPEND FW_EXPECTED_RESULTS gtest-${PROJECT_NAME}_core_test.xml)

# ThreadSanitizer on the CAN link and the Ranger driver: the io/ sources and their tests built again with
# -fsanitize=thread; a race report aborts the run (halt_on_error, test/unit/tsan_options.cpp), so no result is
# written and the test command counts it as failed.
add_library(${PROJECT_NAME}_io_tsan STATIC src/io/can_bus.cpp src/io/ranger_driver.cpp src/core/base/ranger_protocol.cpp
  src/core/base/ackermann.cpp)
target_compile_options(${PROJECT_NAME}_io_tsan PRIVATE -fsanitize=thread -O1 -g)
fw_warnings(${PROJECT_NAME}_io_tsan)
catkin_add_gtest(${PROJECT_NAME}_tsan_test test/unit/main.cpp test/unit/tsan_options.cpp test/unit/can_bus_test.cpp
  test/unit/ranger_driver_test.cpp)
target_compile_options(${PROJECT_NAME}_tsan_test PRIVATE -fsanitize=thread -O1 -g)
target_link_libraries(${PROJECT_NAME}_tsan_test ${PROJECT_NAME}_io_tsan -fsanitize=thread pthread)
fw_warnings(${PROJECT_NAME}_tsan_test)
list(APPEND FW_EXPECTED_RESULTS gtest-${PROJECT_NAME}_tsan_test.xml)

# ThreadSanitizer on the control thread (shared by several nodelets' callbacks and ticks, left one at a time):
# its own test built again with -fsanitize=thread; roscpp's queue itself is not instrumented
catkin_add_gtest(${PROJECT_NAME}_callback_thread_tsan test/unit/main.cpp test/unit/tsan_options.cpp
  test/unit/callback_thread_test.cpp src/ros/callback_thread.cpp)
target_compile_options(${PROJECT_NAME}_callback_thread_tsan PRIVATE -fsanitize=thread -O1 -g)
target_link_libraries(${PROJECT_NAME}_callback_thread_tsan ${catkin_LIBRARIES} -fsanitize=thread pthread)
fw_warnings(${PROJECT_NAME}_callback_thread_tsan)
list(APPEND FW_EXPECTED_RESULTS gtest-${PROJECT_NAME}_callback_thread_tsan.xml)

# the cfg files against the core (links the generated Config classes, hence roscpp)
catkin_add_gtest(${PROJECT_NAME}_cfg_test test/unit/main.cpp test/unit/cfg_test.cpp)
add_dependencies(${PROJECT_NAME}_cfg_test ${${PROJECT_NAME}_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_cfg_test ${PROJECT_NAME}_core ${catkin_LIBRARIES})
fw_warnings(${PROJECT_NAME}_cfg_test)
list(APPEND FW_EXPECTED_RESULTS gtest-${PROJECT_NAME}_cfg_test.xml)

# the ROS side's own helpers that need roscpp but no master (the control path's callback threads)
catkin_add_gtest(${PROJECT_NAME}_ros_test test/unit/main.cpp test/unit/callback_thread_test.cpp src/ros/callback_thread.cpp)
target_link_libraries(${PROJECT_NAME}_ros_test ${catkin_LIBRARIES} pthread)
fw_warnings(${PROJECT_NAME}_ros_test)
list(APPEND FW_EXPECTED_RESULTS gtest-${PROJECT_NAME}_ros_test.xml)

# driver probe run inside the CAN test VM against vcan0 (test/python/test_can_vm.py)
add_executable(ranger_vm_probe test/can_vm/ranger_vm_probe.cpp)
target_link_libraries(ranger_vm_probe ${PROJECT_NAME}_io)
fw_warnings(ranger_vm_probe)
add_dependencies(tests ranger_vm_probe)

# ---------------------------------------------------------------- launch files and rostests
find_package(rostest REQUIRED)
find_package(roslaunch REQUIRED)
# every launch file; walker.launch in each camera mode that needs no ZED wrapper installed (with camera:=zed
# it includes the wrapper's launch file, which only a walker with the ZED SDK has)
file(GLOB FW_LAUNCH_FILES RELATIVE ${PROJECT_SOURCE_DIR} launch/*.launch)
foreach(f ${FW_LAUNCH_FILES})
  get_filename_component(n ${f} NAME_WE)
  if(n STREQUAL "walker")
    foreach(mode "camera:=zed zed_wrapper:=false" "camera:=rgbd" "camera:=webcam" "camera:=external" "camera:=none")
      string(REPLACE " " ";" mode_args "${mode}")
      roslaunch_add_file_check(${f} ${mode_args})
      string(REPLACE ":=" "_" tag "${mode}")
      string(REPLACE " " "__" tag "${tag}")
      list(APPEND FW_EXPECTED_RESULTS roslaunch-check_${n}__${tag}.launch.xml)
    endforeach()
  else()
    roslaunch_add_file_check(${f})
    string(REPLACE "/" "_" tag "${f}")
    list(APPEND FW_EXPECTED_RESULTS roslaunch-check_${tag}.xml)
  endif()
endforeach()

# clock_step.test's fixture: CLOCK_REALTIME shifted at the instant the test writes the offset (clock_shift.c),
# preloaded into the manager by clock_shift_exec, which finds it beside the package's test programs
add_library(fw_clock_shift MODULE test/integration/clock_shift.c)
target_link_libraries(fw_clock_shift ${CMAKE_DL_LIBS})
set_target_properties(fw_clock_shift PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
fw_warnings(fw_clock_shift)
add_dependencies(tests fw_clock_shift)

# zero-copy hand-over: the probe nodelet lives in the test binary (no test plugin is exported)
add_rostest_gtest(zero_copy_test test/integration/zero_copy.test test/integration/zero_copy_test.cpp)
add_dependencies(zero_copy_test ${${PROJECT_NAME}_EXPORTED_TARGETS} ${PROJECT_NAME}_nodelets)
target_link_libraries(zero_copy_test ${catkin_LIBRARIES})
fw_warnings(zero_copy_test)
# the base's guard behind the shared control thread: the test binary holds the process's fw_control, so it links
# the nodelet library that keeps it (CallbackThread::shared)
add_rostest_gtest(control_hang_test test/integration/control_hang.test test/integration/control_hang_test.cpp)
add_dependencies(control_hang_test ${${PROJECT_NAME}_EXPORTED_TARGETS} ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_sim)
target_link_libraries(control_hang_test ${PROJECT_NAME}_nodelets ${catkin_LIBRARIES})
fw_warnings(control_hang_test)
file(GLOB FW_ROSTESTS RELATIVE ${PROJECT_SOURCE_DIR} test/integration/*.test)
# left_arm.test runs from test/python/test_left_arm_profile.py, with a profile calibrate has just written
list(REMOVE_ITEM FW_ROSTESTS test/integration/left_arm.test)
foreach(t ${FW_ROSTESTS})
  if(NOT t STREQUAL "test/integration/zero_copy.test" AND NOT t STREQUAL "test/integration/control_hang.test")
    add_rostest(${t} DEPENDENCIES ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_sim)
  endif()
endforeach()
if(zed_interfaces_FOUND)  # the ZED adapter's tests, and walker.launch in the loop with the ZED objects fixture
  foreach(t test/integration/zed/zed_input.test test/integration/zed/hil.test)
    list(APPEND FW_ROSTESTS ${t})
    add_rostest(${t} DEPENDENCIES ${PROJECT_NAME}_zed ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_sim)
  endforeach()
endif()
foreach(t ${FW_ROSTESTS})
  string(REPLACE "/" "_" t "${t}")
  string(REGEX REPLACE "\\.test$" "" t "${t}")
  list(APPEND FW_EXPECTED_RESULTS rostest-${t}.xml)
endforeach()

# ---------------------------------------------------------------- test/python
# As a catkin test, so `catkin run_tests` runs it. FW_PYTEST_PYTHON: an interpreter with pytest and the oracles'
# PyPI packages (scripts/setup.sh's venv; the test command passes it).
set(FW_PYTEST_PYTHON "${PYTHON_EXECUTABLE}" CACHE FILEPATH "Python that runs test/python")
catkin_run_tests_target("pytest" "python" "pytest-python.xml"
  COMMAND "${FW_PYTEST_PYTHON} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/python --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-python.xml"
  DEPENDENCIES fis_tool ranger_vm_probe)
list(APPEND FW_EXPECTED_RESULTS pytest-python.xml)

# ---------------------------------------------------------------- the walker's usual OS (Noetic on Ubuntu 20.04)
# 1. Every translation unit of the package, with its own flags (-Werror, Eigen as SYSTEM), compiled against focal's
#    Eigen 3.3.7: FW_COMPAT_EIGEN_DIR, a folder of its headers (a test fixture: nothing is linked against it, and
#    nothing of it is installed). One object library per target, built only by this test.
set(FW_COMPAT_EIGEN_DIR "" CACHE PATH "Eigen 3.3.7 headers for the compile check (empty: no check)")
if(FW_COMPAT_EIGEN_DIR)
  if(NOT EXISTS "${FW_COMPAT_EIGEN_DIR}/Eigen/Core")
    message(FATAL_ERROR "FW_COMPAT_EIGEN_DIR=${FW_COMPAT_EIGEN_DIR} holds no Eigen/Core")
  endif()
  set(FW_COMPAT_OBJECTS "")
  get_directory_property(dir_incs INCLUDE_DIRECTORIES)  # they apply to the object libraries as they are
  foreach(t ${FW_TARGETS} ${PROJECT_NAME}_core_test ${PROJECT_NAME}_cfg_test ${PROJECT_NAME}_tsan_test ranger_vm_probe zero_copy_test control_hang_test)
    get_target_property(srcs ${t} SOURCES)
    get_target_property(opts ${t} COMPILE_OPTIONS)
    get_target_property(incs ${t} INCLUDE_DIRECTORIES)
    get_target_property(libs ${t} LINK_LIBRARIES)
    get_target_property(dir ${t} SOURCE_DIR)
    set(abs "")
    foreach(s ${srcs})
      if(IS_ABSOLUTE ${s})
        list(APPEND abs ${s})
      else()
        list(APPEND abs ${dir}/${s})
      endif()
    endforeach()
    add_library(${t}_eigen337 OBJECT EXCLUDE_FROM_ALL ${abs})
    # focal's Eigen first, as a system directory like the real one, so it shadows the installed Eigen
    target_include_directories(${t}_eigen337 SYSTEM BEFORE PRIVATE ${FW_COMPAT_EIGEN_DIR})
    foreach(i ${incs})  # the target's own include directories, all third-party (ZED messages, gtest, fuzzylite)
      list(FIND dir_incs "${i}" at)
      if(at EQUAL -1)
        target_include_directories(${t}_eigen337 SYSTEM PRIVATE ${i})
      endif()
    endforeach()
    foreach(l ${libs})  # the usage requirements (include directories) of imported targets such as benchmark
      if(TARGET ${l})
        get_target_property(li ${l} INTERFACE_INCLUDE_DIRECTORIES)
        if(li)
          target_include_directories(${t}_eigen337 SYSTEM PRIVATE ${li})
        endif()
      endif()
    endforeach()
    if(opts)
      target_compile_options(${t}_eigen337 PRIVATE ${opts})
    endif()
    add_dependencies(${t}_eigen337 ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
    list(APPEND FW_COMPAT_OBJECTS ${t}_eigen337)
  endforeach()
  add_custom_target(${PROJECT_NAME}_compat_eigen337 DEPENDS ${FW_COMPAT_OBJECTS})
  catkin_run_tests_target("compat" "eigen337" "compat-eigen337.xml"
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/compat/run_check.py --name eigen_3_3_7 --xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/compat-eigen337.xml -- ${CMAKE_MAKE_PROGRAM} -C ${PROJECT_BINARY_DIR} ${PROJECT_NAME}_compat_eigen337")
  list(APPEND FW_EXPECTED_RESULTS compat-eigen337.xml)
endif()

# 2. Every Python file of the package runs on Noetic's Python 3.8: vermin (PyPI), from FW_VERMIN.
set(FW_VERMIN "" CACHE FILEPATH "vermin executable for the Python 3.8 check (empty: no check)")
if(FW_VERMIN)
  catkin_run_tests_target("compat" "python38" "compat-python38.xml"
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/compat/run_check.py --name python_3_8 --xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/compat-python38.xml -- ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/compat/python_files.py --vermin ${FW_VERMIN} ${PROJECT_SOURCE_DIR}")
  list(APPEND FW_EXPECTED_RESULTS compat-python38.xml)
endif()

string(REPLACE ";" "\n" FW_EXPECTED_RESULTS "${FW_EXPECTED_RESULTS}")
file(WRITE ${PROJECT_BINARY_DIR}/expected_test_results.txt "${FW_EXPECTED_RESULTS}\n")
