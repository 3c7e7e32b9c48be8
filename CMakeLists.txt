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

# -Werror for this package's own code only: every third-party include directory is SYSTEM, so a warning raised
# inside Eigen 3.3.7 (focal's, -Wdeprecated-copy under gcc 9) or a ROS header never fails the build.
function(fw_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

# ---------------------------------------------------------------- messages, cfg, Python
# the Python package fuzzy_walker (src/fuzzy_walker) beside the generated messages; must precede generate_messages()
catkin_python_setup()
add_message_files(FILES Keypoint3D.msg Skeleton.msg Keypoint2D.msg Keypoints2D.msg Abduction.msg HandleInput.msg
  ControllerState.msg SafetyState.msg SimUser.msg CommandTiming.msg CanFrame.msg SampleReceipts.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
# must precede catkin_package()
generate_dynamic_reconfigure_options(cfg/FuzzyController.cfg cfg/Admittance.cfg cfg/Abduction.cfg cfg/Safety.cfg
  cfg/Handle.cfg)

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
  src/core/abduction.cpp
  src/core/filters.cpp
  src/core/admittance.cpp
  src/core/fuzzy_engine.cpp
  src/core/user_profile.cpp
  src/core/walker_controller.cpp
  src/core/middle_adaptation.cpp
  src/core/ranger_protocol.cpp
  src/core/ackermann.cpp
  src/core/rdt_protocol.cpp
  src/core/keypoints.cpp
  src/core/safety.cpp
  src/core/text_layout.cpp
  src/core/wrench_tare.cpp
  src/core/step_scheduler.cpp
  src/core/contact.cpp
  src/core/handle.cpp
  src/core/handle_average.cpp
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
  src/nodelets/conversions.cpp
  src/ros/handle_stage.cpp
  src/ros/callback_thread.cpp
  src/nodelets/ft_input.cpp
  src/nodelets/keypoint_input.cpp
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
list(APPEND FW_TARGETS ${PROJECT_NAME}_sim sim_ft_sensor fis_tool decision_demo)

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
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml zed_plugins.xml sim_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch cfg config rviz urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/synthetic_inputs scripts/trial scripts/calibrate scripts/preflight scripts/session
  scripts/sim_participant scripts/pose_detector
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# the manager's launch-prefix for realtime_priority:=N, found by walker.launch as $(find fuzzy_walker)/scripts/
install(PROGRAMS scripts/realtime_exec DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts)

# ---------------------------------------------------------------- tests
if(CATKIN_ENABLE_TESTING)
  include(test/tests.cmake)
endif()
