cmake_minimum_required(VERSION 3.21)
project(bifr_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

# The ROS 2 Jazzy wheels on PyPI export `*__rosidl_generator_py` targets whose
# INTERFACE_INCLUDE_DIRECTORIES name directories of the machine that built the wheels
# (/opt/python/cpXY-cpXY/...). CMake's generate step fails on include directories that
# do not exist, so drop those entries once every imported target of this directory
# exists. On a regular ROS 2 install no entry matches and this does nothing.
function(bifr_msgs_drop_wheel_build_include_dirs)
  get_property(imported_targets DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" PROPERTY IMPORTED_TARGETS)
  foreach(target IN LISTS imported_targets)
    get_target_property(include_dirs "${target}" INTERFACE_INCLUDE_DIRECTORIES)
    if(include_dirs)
      list(FILTER include_dirs EXCLUDE REGEX "^/opt/python/")
      set_target_properties("${target}" PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${include_dirs}")
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
  CALL bifr_msgs_drop_wheel_build_include_dirs)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Marker.msg"
  "msg/MarkerFrame.msg"
  "msg/StroboscopeFrequency.msg"
  "msg/BenchState.msg"
  "msg/VibrationVelocity.msg"
  "msg/CycleKinematics.msg"
  "msg/MeanThrust.msg"
  "msg/CyclePrediction.msg"
  "msg/LoadCellZero.msg"
  "srv/EnterStroboscopeReading.srv"
  DEPENDENCIES std_msgs geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
