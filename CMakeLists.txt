cmake_minimum_required(VERSION 3.16)
project(sar_slam)

# The workspace picks the build type (the Makefile passes Release); it is never forced here.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)

# The catkin packages the libraries use, listed once: the build adds message_generation, the
# export message_runtime (msg/, srv/).
set(SAR_SLAM_CATKIN_PACKAGES
  camera_calibration_parsers
  camera_info_manager
  cv_bridge
  diagnostic_msgs
  diagnostic_updater
  geometry_msgs
  image_transport
  message_filters
  nav_msgs
  rosbag
  roscpp
  rosgraph_msgs
  roslib
  sensor_msgs
  std_msgs
  std_srvs
  tf2
  tf2_geometry_msgs
  tf2_msgs
  tf2_ros
  visualization_msgs
)
set(SAR_SLAM_BUILD_PACKAGES ${SAR_SLAM_CATKIN_PACKAGES} message_generation)
list(SORT SAR_SLAM_BUILD_PACKAGES)
set(SAR_SLAM_RUN_PACKAGES ${SAR_SLAM_CATKIN_PACKAGES} message_runtime)
list(SORT SAR_SLAM_RUN_PACKAGES)
find_package(catkin REQUIRED COMPONENTS ${SAR_SLAM_BUILD_PACKAGES})
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS calib3d core features2d imgproc imgcodecs videoio)
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML_CPP REQUIRED IMPORTED_TARGET yaml-cpp)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
# The executables allocate through jemalloc: the shared grid's per-cell entry lists grow and
# shrink by the million, and on jemalloc the filter takes a median 0.88x the wall time it takes
# on glibc's malloc (BENCHMARKS.md).
pkg_check_modules(JEMALLOC REQUIRED IMPORTED_TARGET jemalloc)
# The particle filter spreads its particles' proposals over the cores (core/dpslam).
find_package(OpenMP REQUIRED)

# Project messages, only where no standard one fits (DESIGN.md): msg/ and srv/.
add_message_files(DIRECTORY msg FILES Submap.msg)
add_service_files(DIRECTORY srv FILES SaveFile.srv)
generate_messages(DEPENDENCIES geometry_msgs nav_msgs std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS ${SAR_SLAM_RUN_PACKAGES}
  DEPENDS EIGEN3 OpenCV
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

# Sources are collected per folder: one library per layer, one executable per node or tool.
# CONFIGURE_DEPENDS re-globs on every build, so adding a file never needs a CMake edit.

# ---- ROS-free core -------------------------------------------------------------------------
file(GLOB_RECURSE SAR_SLAM_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
add_library(${PROJECT_NAME}_core ${SAR_SLAM_CORE_SOURCES})
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${OpenCV_LIBS} PkgConfig::YAML_CPP PRIVATE OpenMP::OpenMP_CXX)

# ---- ROS layer -----------------------------------------------------------------------------
file(GLOB_RECURSE SAR_SLAM_ROS_SOURCES CONFIGURE_DEPENDS src/ros/*.cpp)
add_library(${PROJECT_NAME}_ros ${SAR_SLAM_ROS_SOURCES})
target_link_libraries(${PROJECT_NAME}_ros PUBLIC ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

# ---- nodes and offline tools ---------------------------------------------------------------
file(GLOB SAR_SLAM_EXECUTABLE_SOURCES CONFIGURE_DEPENDS src/nodes/*_node.cpp src/tools/*.cpp)
set(SAR_SLAM_EXECUTABLES)
foreach(source ${SAR_SLAM_EXECUTABLE_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  # jemalloc on the executable itself, ahead of libc, so that its malloc is the process's.
  target_link_libraries(${name} ${PROJECT_NAME}_ros PkgConfig::JEMALLOC)
  list(APPEND SAR_SLAM_EXECUTABLES ${name})
endforeach()

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_ros ${SAR_SLAM_EXECUTABLES}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY bags config launch urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS scripts/install_deps.sh scripts/run scripts/static_checks.sh
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/test_summary.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- tests ---------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # The project source directory, so tests find config/, urdf/, bags/ and test/data/.
  set(SAR_SLAM_TEST_DEFINITIONS SAR_SLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  file(GLOB SAR_SLAM_CORE_TESTS CONFIGURE_DEPENDS test/core/*_test.cpp)
  catkin_add_gtest(core_tests ${SAR_SLAM_CORE_TESTS} test/test_main.cpp)
  target_link_libraries(core_tests ${PROJECT_NAME}_core)
  target_compile_definitions(core_tests PRIVATE ${SAR_SLAM_TEST_DEFINITIONS})

  file(GLOB SAR_SLAM_ROS_TESTS CONFIGURE_DEPENDS test/ros/*_test.cpp)
  catkin_add_gtest(ros_tests ${SAR_SLAM_ROS_TESTS} test/test_main.cpp)
  target_link_libraries(ros_tests ${PROJECT_NAME}_ros PkgConfig::URDFDOM)
  target_compile_definitions(ros_tests PRIVATE ${SAR_SLAM_TEST_DEFINITIONS})

  # Integration tests: each test/rostest/NAME.test may have a C++ test node NAME_node.cpp.
  file(GLOB SAR_SLAM_ROSTEST_NODES CONFIGURE_DEPENDS test/rostest/*_node.cpp)
  foreach(source ${SAR_SLAM_ROSTEST_NODES})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} EXCLUDE_FROM_ALL ${source})
    target_link_libraries(${name} ${PROJECT_NAME}_ros ${GTEST_LIBRARIES})
    target_compile_definitions(${name} PRIVATE ${SAR_SLAM_TEST_DEFINITIONS})
    add_dependencies(tests ${name})
  endforeach()
  file(GLOB SAR_SLAM_ROSTESTS CONFIGURE_DEPENDS test/rostest/*.test)
  foreach(launch ${SAR_SLAM_ROSTESTS})
    add_rostest(${launch})
  endforeach()
endif()
