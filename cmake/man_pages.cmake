# Man pages generated from each installed program's --help and --version (Debian's help2man), and
# the bash completion of `aquavis` (and of every other program, below) generated from its flag
# tables: both made at build time from the
# programs themselves, so that neither can drift from what is parsed. Installed to
# share/man/man1 and share/bash-completion/completions.
option(AQUAVIS_BUILD_MAN "Generate and install man pages (needs help2man)" ON)

set(_aquavis_man_pages "")
set(_aquavis_man_names aquavis aquavis-server aquavis-scene aquavis-demo aquavis-experiments
                       aquavis-follower-receiver aquavis-probe aquavis-load)
if(TARGET aquavis_ros_bridge)
  list(APPEND _aquavis_man_names aquavis_ros_bridge)
endif()
# SEE ALSO of one page: every other AquaVis page and the README.
function(_aquavis_see_also target out)
  set(text "[SEE ALSO]\n")
  foreach(other ${_aquavis_man_names})
    if(NOT other STREQUAL target)
      string(REPLACE "-" "\\-" roff ${other})
      string(APPEND text ".BR ${roff} (1),\n")
    endif()
  endforeach()
  string(APPEND text "and README.md in the AquaVis source tree (Quick start, Command\\-line programs).\n")
  file(WRITE ${out} "${text}")
endfunction()
# aquavis_man_page(TARGET "one-line description" [INCLUDE]): TARGET.1 by help2man from
# `TARGET --help-man` (the help without its verbatim sections) and two --include files: the
# program's own `TARGET --man-include` (EXAMPLES and the other sections as no-fill text,
# ENVIRONMENT from the flag tables; aquavis::program's FlagTable::ManInclude) or, for a program
# without a flag table, the INCLUDE file given; and SEE ALSO, written here.
function(aquavis_man_page target description)
  set(page ${CMAKE_BINARY_DIR}/man/${target}.1)
  set(see_also ${CMAKE_BINARY_DIR}/man/${target}.see-also.h2m)
  _aquavis_see_also(${target} ${see_also})
  set(include_depends "")
  if(ARGC GREATER 2)
    set(include ${ARGV2})
    set(include_depends ${ARGV2})
    set(help_option --help)
    set(make_include ${CMAKE_COMMAND} -E true)
  else()
    set(include ${CMAKE_BINARY_DIR}/man/${target}.h2m)
    set(help_option --help-man)
    set(make_include sh -c "ASAN_OPTIONS=detect_leaks=0 \"$0\" --man-include > \"$1\""
                     $<TARGET_FILE:${target}> ${include})
  endif()
  add_custom_command(
    OUTPUT ${page}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
    COMMAND ${make_include}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
            ${HELP2MAN} --no-info --no-discard-stderr --section=1 --source=AquaVis
            "--name=${description}" --help-option=${help_option}
            --version-string=${PROJECT_VERSION} --include=${include} --include=${see_also}
            --output=${page} $<TARGET_FILE:${target}>
    DEPENDS ${target} ${include_depends}
    COMMENT "help2man ${target}"
    VERBATIM)
  set(_aquavis_man_pages ${_aquavis_man_pages} ${page} PARENT_SCOPE)
endfunction()

if(AQUAVIS_BUILD_MAN)
  find_program(HELP2MAN help2man)
  if(NOT HELP2MAN)
    message(FATAL_ERROR "help2man not found: run deploy/install-deps.sh, or -DAQUAVIS_BUILD_MAN=OFF")
  endif()
  aquavis_man_page(aquavis "the command-line client of the AquaVis planning service")
  aquavis_man_page(aquavis-server "perception-aware trajectory planning service over gRPC")
  aquavis_man_page(aquavis-scene "write a built-in scene as an AquaVis plan request")
  aquavis_man_page(aquavis-demo "the AquaVis main job in-process on a built-in scene")
  aquavis_man_page(aquavis-experiments "the AquaVis paper's experiments against a server")
  aquavis_man_page(aquavis-follower-receiver "reference receiver of aquavis follow messages")
  aquavis_man_page(aquavis-probe "ask an aquavis-server whether it is serving")
  aquavis_man_page(aquavis-load "load an aquavis-server with one request and report latency")
  if(TARGET aquavis_ros_bridge)
    # The node has no flag table (ROS parameters); its examples and environment are written out.
    aquavis_man_page(aquavis_ros_bridge "ROS 1 node that replans through an AquaVis server"
                     ${CMAKE_SOURCE_DIR}/client/ros/aquavis_ros_bridge.h2m)
  endif()
  add_custom_target(aquavis_man ALL DEPENDS ${_aquavis_man_pages})
  install(FILES ${_aquavis_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

set(_aquavis_completion ${CMAKE_BINARY_DIR}/completion/aquavis)
add_custom_command(
  OUTPUT ${_aquavis_completion}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/completion
  COMMAND sh -c "ASAN_OPTIONS=detect_leaks=0 \"$0\" completion bash > \"$1\""
          $<TARGET_FILE:aquavis> ${_aquavis_completion}
  DEPENDS aquavis
  COMMENT "aquavis completion bash"
  VERBATIM)
add_custom_target(aquavis_completion ALL DEPENDS ${_aquavis_completion})
install(FILES ${_aquavis_completion} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)

# Every other program's completion from its flag table (cmake/completion.sh reads --list-flags):
# flag names, each flag's choices (presets, policies), file names after FILE and DIR flags.
set(_aquavis_completions "")
foreach(program aquavis-server aquavis-scene aquavis-demo aquavis-experiments
                aquavis-follower-receiver aquavis-probe aquavis-load)
  set(_file ${CMAKE_BINARY_DIR}/completion/${program})
  add_custom_command(
    OUTPUT ${_file}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/completion
    COMMAND sh -c "sh \"$0\" \"$1\" \"$2\" > \"$3\""
            ${CMAKE_SOURCE_DIR}/cmake/completion.sh ${program} $<TARGET_FILE:${program}> ${_file}
    DEPENDS ${program} ${CMAKE_SOURCE_DIR}/cmake/completion.sh
    COMMENT "${program} completion bash"
    VERBATIM)
  list(APPEND _aquavis_completions ${_file})
endforeach()
add_custom_target(aquavis_completions ALL DEPENDS ${_aquavis_completions})
install(FILES ${_aquavis_completions}
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
