# aquavis::scenes — the built-in scenes (Pillars, Shipwreck, clutter, the narrow passage, the
# hard scenes and their cloud forms): deterministic problems for the tests, the benchmarks, the
# simulator, the demo and downstream users. Planner types only; the planner never links it.
add_library(aquavis_scenes SHARED src/builtin_scenes.cc src/degraded_maps.cc src/hard_scenes.cc)
add_library(aquavis::scenes ALIAS aquavis_scenes)
set_target_properties(aquavis_scenes PROPERTIES
  OUTPUT_NAME aquavis_scenes
  EXPORT_NAME scenes
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(aquavis_scenes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(aquavis_scenes PUBLIC aquavis::planner PRIVATE aquavis_warnings)

install(TARGETS aquavis_scenes EXPORT AquaVisscenesTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT AquaVisscenesTargets NAMESPACE AquaVis::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/AquaVis)
