cmake_minimum_required(VERSION 3.10)
project(fuzzy_walker)

# ---------------------------------------------------------------- dependencies
set(FW_CATKIN_COMPONENTS
  roscpp nodelet pluginlib dynamic_reconfigure message_generation std_msgs std_srvs
  geometry_msgs visualization_msgs nav_msgs sensor_msgs diagnostic_msgs diagnostic_updater tf2 tf2_ros
  tf2_geometry_msgs message_filters cv_bridge)
find_package(catkin REQUIRED COMPONENTS ${FW_CATKIN_COMPONENTS})
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
find_package(CURL REQUIRED)
find_package(tinyxml2 QUIET)
if(TARGET tinyxml2::tinyxml2)
  set(FW_TINYXML2 tinyxml2::tinyxml2)
else()
  set(FW_TINYXML2 tinyxml2)  # Ubuntu 20.04 ships no CMake config for it
endif()
# ZED ROS 1 wrapper v3.x messages: only where a zed_interfaces package exists (the test command supplies a
# fixture with the v3.x definitions, test/fixtures/zed_interfaces)
find_package(zed_interfaces QUIET)
# benchmarks only: Google Benchmark and fuzzylite (GPL-3, never linked into a shipped target)
find_package(benchmark QUIET)
find_library(FUZZYLITE_LIB fuzzylite)
find_path(FUZZYLITE_INCLUDE fl/Headers.h)

if(NOT CMAKE_BUILD_TYPE)
  # The fuzzy engine and admittance steps sit on the control path; an unoptimised build is never what a user wants.
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# Warnings on for this package's own code; as errors only with FW_WERROR (the test command turns it on, so a
# warning fails CI; a lab's build with another compiler, gcc 9 on focal say, is not broken by a new warning).
# Every third-party include directory is SYSTEM, so a warning raised inside Eigen 3.3.7 or a ROS header is none.
option(FW_WERROR "treat this package's compiler warnings as errors" OFF)
function(fw_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(FW_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# ---------------------------------------------------------------- messages, cfg, Python
# the Python package fuzzy_walker (src/fuzzy_walker) beside the generated messages; must precede generate_messages()
catkin_python_setup()
add_message_files(FILES Keypoint3D.msg Skeleton.msg Keypoint2D.msg Keypoints2D.msg Abduction.msg HandleInput.msg
  ControllerState.msg SafetyState.msg SimUser.msg CommandTiming.msg CanFrame.msg SampleReceipts.msg)
add_service_files(FILES SessionCommand.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
# must precede catkin_package()
set(FW_CFGS FuzzyController Admittance Abduction Safety Handle)
set(FW_CFG_FILES "")
foreach(c ${FW_CFGS})
  list(APPEND FW_CFG_FILES cfg/${c}.cfg)
endforeach()
generate_dynamic_reconfigure_options(${FW_CFG_FILES})
# the rows the cfg files share (cfg/walker_params.py): a change there regenerates every config
foreach(c ${FW_CFGS})
  add_custom_command(OUTPUT ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_INCLUDE_DESTINATION}/${c}Config.h APPEND
    DEPENDS ${PROJECT_SOURCE_DIR}/cfg/walker_params.py)
endforeach()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_io ${PROJECT_NAME}_nodelets
  # what the installed headers include: include/fuzzy_walker/ros/* (nodelet, reconfigure, diagnostics, messages)
  CATKIN_DEPENDS message_runtime std_msgs geometry_msgs roscpp nodelet dynamic_reconfigure diagnostic_updater tf2_ros
    std_srvs
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${OpenCV_INCLUDE_DIRS} ${CURL_INCLUDE_DIRS})

# ---------------------------------------------------------------- ROS-free core
add_library(${PROJECT_NAME}_core
  # shared helpers
  src/core/filters.cpp
  src/core/step_scheduler.cpp
  src/core/text_layout.cpp
  # F/T and the handle: RDT codec, tare, the handle quantities, the contact test
  src/core/ft/rdt_protocol.cpp
  src/core/ft/wrench_tare.cpp
  src/core/ft/handle.cpp
  src/core/ft/handle_average.cpp
  src/core/ft/contact.cpp
  # body and posture: keypoints, the shoulder abduction
  src/core/body/keypoints.cpp
  src/core/body/abduction.cpp
  # control: the admittance, the fuzzy system, the steering laws, the controller
  src/core/control/admittance.cpp
  src/core/control/fuzzy_engine.cpp
  src/core/control/user_profile.cpp
  src/core/control/middle_adaptation.cpp
  src/core/control/param_source.cpp
  src/core/control/steering_law.cpp
  src/core/control/fuzzy_law.cpp
  src/core/control/admittance_law.cpp
  src/core/control/walker_controller.cpp
  # safety: the supervisor's rules
  src/core/safety/supervisor.cpp
  # the base: the Ranger protocol, Double-Ackermann, the send tick's phase
  src/core/base/ranger_protocol.cpp
  src/core/base/ackermann.cpp
  src/core/base/send_phase.cpp
)
fw_warnings(${PROJECT_NAME}_core)
target_compile_options(${PROJECT_NAME}_core PRIVATE -fopenmp-simd)

# Transports and device links: ROS-free too, but they touch the OS (SocketCAN, UDP, HTTP), so they are kept apart.
add_library(${PROJECT_NAME}_io
  src/io/can_bus.cpp
  src/io/ranger_driver.cpp
  src/io/netft_calibration.cpp
  src/io/rdt_client.cpp
  src/io/realtime.cpp
)
target_link_libraries(${PROJECT_NAME}_io ${PROJECT_NAME}_core ${CURL_LIBRARIES} ${FW_TINYXML2} pthread)
fw_warnings(${PROJECT_NAME}_io)

# ---------------------------------------------------------------- nodelets (thin wrappers of the core)
add_library(${PROJECT_NAME}_nodelets
  src/ros/conversions.cpp
  src/ros/handle_stage.cpp
  src/ros/callback_thread.cpp
  src/ros/base_interlock.cpp
  src/nodelets/handle_stage.cpp
  src/nodelets/skeleton_filter.cpp
  src/nodelets/abduction_estimator.cpp
  src/nodelets/admittance_controller.cpp
  src/nodelets/fuzzy_controller.cpp
  src/nodelets/walker_viz.cpp
  src/nodelets/ranger_base.cpp
  src/nodelets/ft_driver.cpp
  src/nodelets/keypoint_depth_input.cpp
  src/nodelets/safety_supervisor.cpp
)
add_dependencies(${PROJECT_NAME}_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_core ${PROJECT_NAME}_io ${catkin_LIBRARIES} ${OpenCV_LIBS})
fw_warnings(${PROJECT_NAME}_nodelets)
set(FW_TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_io ${PROJECT_NAME}_nodelets)

if(zed_interfaces_FOUND)
  message(STATUS "zed_interfaces found: building the ZED body-tracking adapter")
  add_library(${PROJECT_NAME}_zed src/nodelets/zed_body_input.cpp)
  target_include_directories(${PROJECT_NAME}_zed SYSTEM PRIVATE ${zed_interfaces_INCLUDE_DIRS})
  add_dependencies(${PROJECT_NAME}_zed ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
  target_link_libraries(${PROJECT_NAME}_zed ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  fw_warnings(${PROJECT_NAME}_zed)
  install(TARGETS ${PROJECT_NAME}_zed LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  list(APPEND FW_TARGETS ${PROJECT_NAME}_zed)
else()
  message(STATUS "zed_interfaces not found: the ZED adapter is not built")
endif()

# ---------------------------------------------------------------- the simulated walker (never in walker.launch)
# Its own library and plugin manifest (sim_plugins.xml), so the product's manifest lists only the product.
add_library(${PROJECT_NAME}_sim src/sim/sim_ranger_base.cpp)
add_dependencies(${PROJECT_NAME}_sim ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_sim ${PROJECT_NAME}_core ${PROJECT_NAME}_io ${catkin_LIBRARIES})
fw_warnings(${PROJECT_NAME}_sim)

# simulated F/T sensor (RDT over UDP, calibration over HTTP) for tests, benchmarks and the simulator
add_executable(sim_ft_sensor src/sim/sim_ft_sensor.cpp)
add_dependencies(sim_ft_sensor ${catkin_EXPORTED_TARGETS})
target_link_libraries(sim_ft_sensor ${PROJECT_NAME}_core ${catkin_LIBRARIES} pthread)
fw_warnings(sim_ft_sensor)

# Command-line tools on the core: FIS export/evaluation (used by the oracle tests) and the decision demo.
add_executable(fis_tool src/tools/fis_tool.cpp)
target_link_libraries(fis_tool ${PROJECT_NAME}_core)
fw_warnings(fis_tool)
add_executable(decision_demo src/tools/decision_demo.cpp)
target_link_libraries(decision_demo ${PROJECT_NAME}_core)
fw_warnings(decision_demo)
# commissioning: the base's own command timeout, measured with the wheels lifted (scripts/base_timeout_check)
add_executable(base_timeout_probe src/tools/base_timeout_probe.cpp)
target_link_libraries(base_timeout_probe ${PROJECT_NAME}_io)
fw_warnings(base_timeout_probe)
list(APPEND FW_TARGETS ${PROJECT_NAME}_sim sim_ft_sensor fis_tool decision_demo base_timeout_probe)

# ---------------------------------------------------------------- benchmarks (not installed)
if(benchmark_FOUND AND FUZZYLITE_LIB AND FUZZYLITE_INCLUDE)
  add_executable(bench_fuzzy_engine bench/bench_fuzzy_engine.cpp)
  target_include_directories(bench_fuzzy_engine SYSTEM PRIVATE ${FUZZYLITE_INCLUDE})
  target_link_libraries(bench_fuzzy_engine ${PROJECT_NAME}_core benchmark::benchmark ${FUZZYLITE_LIB})
  fw_warnings(bench_fuzzy_engine)
  list(APPEND FW_TARGETS bench_fuzzy_engine)
else()
  message(STATUS "bench_fuzzy_engine not built: needs libbenchmark-dev and libfuzzylite-dev")
endif()
# the bench's floor: the F/T-to-CAN relay without ROS (bench/ft_relay.cpp), on the ROS-free core and io only
add_executable(ft_relay bench/ft_relay.cpp)
target_link_libraries(ft_relay ${PROJECT_NAME}_io ${PROJECT_NAME}_core pthread)
fw_warnings(ft_relay)
list(APPEND FW_TARGETS ft_relay)

# ---------------------------------------------------------------- install
install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_io ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_sim fis_tool decision_demo sim_ft_sensor
  base_timeout_probe
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml zed_plugins.xml sim_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch cfg config rviz urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/synthetic_inputs scripts/trial scripts/calibrate scripts/preflight scripts/session
  scripts/arm scripts/base_timeout_check
  scripts/sim_participant scripts/pose_detector
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# the manager's launch-prefix for realtime_priority:=N, found by walker.launch as $(find fuzzy_walker)/scripts/
install(PROGRAMS scripts/realtime_exec DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts)

# ---------------------------------------------------------------- tests
if(CATKIN_ENABLE_TESTING)
  include(test/tests.cmake)
endif()
