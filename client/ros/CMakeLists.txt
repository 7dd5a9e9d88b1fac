# aquavis_ros_bridge (optional): the ROS 1 node between a vehicle's navigation stack and the
# service (bridge_node.cc), on Debian's roscpp 1.15 and common messages. AQUAVIS_BUILD_ROS=AUTO
# builds it where roscpp is found, ON requires it, OFF leaves it out.
#
# Installed as a ROS package that roslaunch and rosrun find on the default ROS_PACKAGE_PATH
# (/usr/share), the node where ROS keeps nodes (lib/PACKAGE, not on PATH):
#   PREFIX/lib/aquavis_ros_bridge/aquavis_ros_bridge, PREFIX/share/aquavis_ros_bridge/{package.xml,
#   launch/}, and PREFIX/share/aquavis_ros_bridge/aquavis_ros_bridge -> the node.
# The build tree holds the same package in BUILD/ros/aquavis_ros_bridge (the test's
# ROS_PACKAGE_PATH).
add_library(aquavis_ros_messages STATIC bridge_options.cc ros_messages.cc)
target_include_directories(aquavis_ros_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(aquavis_ros_messages SYSTEM PUBLIC ${ROSCPP_INCLUDE_DIRS})
target_link_libraries(aquavis_ros_messages PUBLIC aquavis::proto PkgConfig::ROSCPP
                      Eigen3::Eigen PRIVATE aquavis_warnings)

add_executable(aquavis_ros_bridge bridge_node.cc)
target_link_libraries(aquavis_ros_bridge PRIVATE aquavis_ros_messages aquavis::client aquavis::program
                      PkgConfig::TF2_ROS aquavis_warnings)
set_target_properties(aquavis_ros_bridge PROPERTIES INSTALL_RPATH "$ORIGIN/..")
install(TARGETS aquavis_ros_bridge RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/aquavis_ros_bridge)

set(_pkg ${PROJECT_BINARY_DIR}/ros/aquavis_ros_bridge)
configure_file(package.xml ${_pkg}/package.xml @ONLY)
configure_file(launch/aquavis_ros_bridge.launch ${_pkg}/launch/aquavis_ros_bridge.launch COPYONLY)
add_custom_command(TARGET aquavis_ros_bridge POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:aquavis_ros_bridge>
          ${_pkg}/aquavis_ros_bridge)
set(_share ${CMAKE_INSTALL_DATADIR}/aquavis_ros_bridge)
install(FILES ${_pkg}/package.xml DESTINATION ${_share})
install(FILES launch/aquavis_ros_bridge.launch DESTINATION ${_share}/launch)
install(CODE "execute_process(COMMAND ${CMAKE_COMMAND} -E create_symlink
  ../../${CMAKE_INSTALL_LIBDIR}/aquavis_ros_bridge/aquavis_ros_bridge
  \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${_share}/aquavis_ros_bridge\")")
# Debian's roslaunch looks for packages in /usr/share only, unless ROS_PACKAGE_PATH says
# otherwise: share/aquavis_ros_bridge/setup.sh, written with the prefix of the install itself
# (`cmake --install --prefix` included), puts this prefix's share on that path. Sourced:
#   . /usr/local/share/aquavis_ros_bridge/setup.sh && roslaunch aquavis_ros_bridge ...
install(CODE "set(ROS_SHARE \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}\")
  configure_file(\"${CMAKE_CURRENT_SOURCE_DIR}/setup.sh.in\"
                 \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${_share}/setup.sh\" @ONLY)")
