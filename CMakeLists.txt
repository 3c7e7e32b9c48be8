cmake_minimum_required(VERSION 3.10)
project(fuzzy_walker)

if(NOT CMAKE_BUILD_TYPE)
  # The fuzzy engine and admittance steps sit on the control path; an unoptimised build is never what a user wants.
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(FW_WARNINGS -Wall -Wextra -Werror)

find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  DEPENDS EIGEN3
)

include_directories(include ${EIGEN3_INCLUDE_DIR})

# ---------------------------------------------------------------- ROS-free core
add_library(${PROJECT_NAME}_core
  src/core/abduction.cpp
  src/core/filters.cpp
  src/core/admittance.cpp
  src/core/fuzzy_engine.cpp
  src/core/user_profile.cpp
)
target_compile_options(${PROJECT_NAME}_core PRIVATE ${FW_WARNINGS} -fopenmp-simd)

# Command-line tools on the core: FIS export/evaluation (used by the oracle tests) and the decision demo.
add_executable(fis_tool src/tools/fis_tool.cpp)
target_link_libraries(fis_tool ${PROJECT_NAME}_core)
target_compile_options(fis_tool PRIVATE ${FW_WARNINGS})

add_executable(decision_demo src/tools/decision_demo.cpp)
target_link_libraries(decision_demo ${PROJECT_NAME}_core)
target_compile_options(decision_demo PRIVATE ${FW_WARNINGS})

# ---------------------------------------------------------------- benchmarks (not installed)
# fuzzylite is GPL-3: it is linked only into this benchmark binary, never into a shipped target.
find_package(benchmark QUIET)
find_library(FUZZYLITE_LIB fuzzylite)
find_path(FUZZYLITE_INCLUDE fl/Headers.h)
if(benchmark_FOUND AND FUZZYLITE_LIB AND FUZZYLITE_INCLUDE)
  add_executable(bench_fuzzy_engine bench/bench_fuzzy_engine.cpp)
  target_include_directories(bench_fuzzy_engine PRIVATE ${FUZZYLITE_INCLUDE})
  target_link_libraries(bench_fuzzy_engine ${PROJECT_NAME}_core benchmark::benchmark ${FUZZYLITE_LIB})
  target_compile_options(bench_fuzzy_engine PRIVATE -Wall -Wextra)
else()
  message(STATUS "bench_fuzzy_engine not built: needs libbenchmark-dev and libfuzzylite-dev")
endif()

# ---------------------------------------------------------------- install
install(TARGETS ${PROJECT_NAME}_core fis_tool decision_demo
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# ---------------------------------------------------------------- tests
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test
    test/unit/main.cpp
    test/unit/abduction_test.cpp
    test/unit/filters_test.cpp
    test/unit/admittance_test.cpp
    test/unit/fuzzy_engine_test.cpp
    test/unit/user_profile_test.cpp)
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core)
  target_compile_options(${PROJECT_NAME}_core_test PRIVATE ${FW_WARNINGS})
endif()
