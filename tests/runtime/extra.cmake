# An independent ROS 2-style peer for tests/runtime/ros_peer_test.cpp: its own IDL of
# geometry_msgs/msg/Twist compiled apart from cotrack's (never linked with cotrack_runtime),
# once with XTypes type information and once without (-t, as rmw_cyclonedds).
set(peer_dir ${CMAKE_CURRENT_SOURCE_DIR}/runtime/ros_peer)
foreach(variant typeinfo notypeinfo)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/ros_peer_${variant})
  if(variant STREQUAL "typeinfo")
    set(flags -x final)
  else()
    set(flags -x final -t)
  endif()
  add_custom_command(
    OUTPUT ${out}/Twist.c ${out}/Twist.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
    COMMAND ${COTRACK_IDLC} ${flags} -o ${out} ${peer_dir}/Twist.idl
    DEPENDS ${peer_dir}/Twist.idl
    COMMENT "idlc (peer, ${variant}) Twist.idl"
    VERBATIM)
  add_executable(ros_twist_peer_${variant} ${peer_dir}/ros_twist_peer.c ${out}/Twist.c)
  target_include_directories(ros_twist_peer_${variant} PRIVATE ${out})
  target_link_libraries(ros_twist_peer_${variant} PRIVATE CycloneDDS::ddsc)
  add_dependencies(test_runtime ros_twist_peer_${variant})
endforeach()
target_compile_definitions(test_runtime PRIVATE
  COTRACK_ROS_PEER_TYPEINFO="$<TARGET_FILE:ros_twist_peer_typeinfo>"
  COTRACK_ROS_PEER_NOTYPEINFO="$<TARGET_FILE:ros_twist_peer_notypeinfo>")

# An independent ROS 2 graph and TF observer for tests/runtime/ros_graph_test.cpp: its own IDL
# of rmw_dds_common's ParticipantEntitiesInfo and tf2_msgs' TFMessage, once per Gid size
# (Jazzy 16 bytes, Humble 24), never linked with cotrack_runtime.
foreach(distro jazzy humble)
  if(distro STREQUAL "jazzy")
    set(gid_size 16)
  else()
    set(gid_size 24)
  endif()
  set(out ${CMAKE_CURRENT_BINARY_DIR}/ros_graph_peer_${distro}_idl)
  add_custom_command(
    OUTPUT ${out}/RosGraph.c ${out}/RosGraph.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
    COMMAND ${COTRACK_IDLC} -x final -t -D GID_SIZE=${gid_size} -o ${out} ${peer_dir}/RosGraph.idl
    DEPENDS ${peer_dir}/RosGraph.idl
    COMMENT "idlc (graph peer, ${distro}) RosGraph.idl"
    VERBATIM)
  add_executable(ros_graph_peer_${distro} ${peer_dir}/ros_graph_peer.c ${out}/RosGraph.c)
  target_include_directories(ros_graph_peer_${distro} PRIVATE ${out})
  target_compile_definitions(ros_graph_peer_${distro} PRIVATE GID_SIZE=${gid_size})
  target_link_libraries(ros_graph_peer_${distro} PRIVATE CycloneDDS::ddsc)
  add_dependencies(test_runtime ros_graph_peer_${distro})
endforeach()
target_compile_definitions(test_runtime PRIVATE
  COTRACK_ROS_GRAPH_PEER_JAZZY="$<TARGET_FILE:ros_graph_peer_jazzy>"
  COTRACK_ROS_GRAPH_PEER_HUMBLE="$<TARGET_FILE:ros_graph_peer_humble>")

# `cotrack launch` end to end (tests/launch): six processes paced by the wall clock, so these
# run alone (RUN_SERIAL) — another test's load on 2 cores would add scheduling lag to the
# deviation they measure (docs/runtime.md, "The tolerance of a network run").
add_executable(test_launch ${CMAKE_CURRENT_SOURCE_DIR}/launch/launch_test.cpp
                           ${CMAKE_CURRENT_SOURCE_DIR}/launch/netns_fleet_test.cpp)
target_include_directories(test_launch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_launch PRIVATE cotrack GTest::gtest_main)
target_compile_definitions(test_launch PRIVATE
  COTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COTRACK_CLI="$<TARGET_FILE:cotrack_cli>")
add_dependencies(test_launch cotrack_cli)
gtest_discover_tests(test_launch DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
