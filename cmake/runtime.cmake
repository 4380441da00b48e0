# The runtime layer (include/cotrack/runtime, src/runtime): Cyclone DDS's C API and the C
# types idlc generates from idl/ at build time. A static library of its own, above io and
# below apps, so that the core layers never link DDS.

enable_language(C)
find_package(CycloneDDS 0.10 REQUIRED)
find_program(COTRACK_IDLC idlc REQUIRED)

set(COTRACK_IDL_DIR ${PROJECT_SOURCE_DIR}/idl)
set(COTRACK_IDL_OUT ${PROJECT_BINARY_DIR}/generated/idl)
set(COTRACK_IDL_TYPES
  builtin_interfaces/msg/Time
  std_msgs/msg/Header
  geometry_msgs/msg/Vector3
  geometry_msgs/msg/Point
  geometry_msgs/msg/Quaternion
  geometry_msgs/msg/Pose
  geometry_msgs/msg/PoseStamped
  geometry_msgs/msg/PoseWithCovariance
  geometry_msgs/msg/Twist
  geometry_msgs/msg/TwistStamped
  geometry_msgs/msg/TwistWithCovariance
  geometry_msgs/msg/Transform
  geometry_msgs/msg/TransformStamped
  nav_msgs/msg/Odometry
  rosgraph_msgs/msg/Clock
  tf2_msgs/msg/TFMessage
  rmw_dds_common/msg/Gid
  rmw_dds_common/msg/NodeEntitiesInfo
  rmw_dds_common/msg/ParticipantEntitiesInfo
  rmw_dds_common/humble/Gid
  rmw_dds_common/humble/NodeEntitiesInfo
  rmw_dds_common/humble/ParticipantEntitiesInfo
  cotrack_msgs/msg/Broadcast
  cotrack_msgs/msg/Ready
  cotrack_msgs/msg/Origin)

# idlc flags:
#   -x final  every struct final (the IDL says @final too; idlc warns its default may change);
#   -t        no XTypes type information in the topic descriptors, as rmw_cyclonedds: Cyclone
#             0.10 then matches on the type name, against ROS 2 endpoints and against peers that
#             do send type information alike (tests/runtime/ros_peer checks both, both ways).
set(COTRACK_IDLC_FLAGS -x final -t)

file(GLOB_RECURSE COTRACK_IDL_FILES CONFIGURE_DEPENDS ${COTRACK_IDL_DIR}/*.idl)
set(COTRACK_IDL_SOURCES)
foreach(type IN LISTS COTRACK_IDL_TYPES)
  get_filename_component(dir ${type} DIRECTORY)
  add_custom_command(
    OUTPUT ${COTRACK_IDL_OUT}/${type}.c ${COTRACK_IDL_OUT}/${type}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${COTRACK_IDL_OUT}/${dir}
    COMMAND ${COTRACK_IDLC} ${COTRACK_IDLC_FLAGS} -I ${COTRACK_IDL_DIR} -o ${COTRACK_IDL_OUT}/${dir}
            ${COTRACK_IDL_DIR}/${type}.idl
    DEPENDS ${COTRACK_IDL_FILES}
    COMMENT "idlc ${type}.idl"
    VERBATIM)
  list(APPEND COTRACK_IDL_SOURCES ${COTRACK_IDL_OUT}/${type}.c)
endforeach()

set(COTRACK_RUNTIME_SOURCES
  cdr.cpp clock.cpp cmd_vel.cpp control_threads.cpp conversions.cpp cpu_latency.cpp dds.cpp domain.cpp
  fleet_monitor.cpp fleet_topics.cpp foreign_writers.cpp foxglove_server.cpp launch.cpp launch_plan.cpp launch_report.cpp
  leader_process.cpp live_bridge.cpp mcap_recorder.cpp monitor_process.cpp monitor_report.cpp monitor_rules.cpp node_core.cpp node_process.cpp
  node_report.cpp odometry_recorder.cpp plant.cpp plausibility.cpp ros2_mcap.cpp ros_bindings.cpp ros_graph.cpp
  run_recording.cpp stop.cpp
  supervisor.cpp tf.cpp
  security/environment.cpp security/keystore.cpp security/openssl.cpp security/policy.cpp)
list(TRANSFORM COTRACK_RUNTIME_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/src/runtime/)
add_library(cotrack_runtime STATIC ${COTRACK_RUNTIME_SOURCES} ${COTRACK_IDL_SOURCES})
target_include_directories(cotrack_runtime PRIVATE ${COTRACK_IDL_OUT})
# Above io, beside view; it uses no use case (use/) and no view.
# The Foxglove WebSocket server (foxglove_server.cpp) is Boost.Beast, header-only, with a thread.
target_link_libraries(cotrack_runtime PUBLIC cotrack_io CycloneDDS::ddsc Threads::Threads)
add_dependencies(cotrack_runtime cotrack_layer_check)

# cotrack_msgs' .msg files, embedded for the ros2msg schemas of MCAP recordings
# (runtime/ros2_mcap.hpp): a recording carries the definitions as the repository has them.
file(READ ${PROJECT_SOURCE_DIR}/msg/Broadcast.msg COTRACK_BROADCAST_MSG)
file(READ ${PROJECT_SOURCE_DIR}/msg/Ready.msg COTRACK_READY_MSG)
file(READ ${PROJECT_SOURCE_DIR}/msg/Origin.msg COTRACK_ORIGIN_MSG)
configure_file(cmake/ros2_msg_files.hpp.in ${PROJECT_BINARY_DIR}/generated/cotrack/ros2_msg_files.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/msg/Broadcast.msg ${PROJECT_SOURCE_DIR}/msg/Ready.msg
             ${PROJECT_SOURCE_DIR}/msg/Origin.msg)
