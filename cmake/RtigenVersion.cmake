# The version every rtigen executable prints (--version) and the generator writes into
# its output: the project version, plus the commit when configured from a git checkout.
#
# rtigen_version.h is written at configure time into the build tree and only when its
# text changes (configure_file), and only generator/version/version.cpp includes it: a
# new commit recompiles that one file and relinks the three executables, nothing else.
# The configure step is re-run when HEAD moves (CMAKE_CONFIGURE_DEPENDS on git's HEAD
# and its reflog), so the commit printed is the one built.
set(RTIGEN_GIT_COMMIT "")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --short=12 HEAD
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE RTIGEN_GIT_COMMIT
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_rc)
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --absolute-git-dir
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE git_dir
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT git_rc EQUAL 0)
    set(RTIGEN_GIT_COMMIT "")
  endif()
  foreach(f HEAD logs/HEAD)
    if(git_dir AND EXISTS "${git_dir}/${f}")
      set_property(DIRECTORY "${PROJECT_SOURCE_DIR}" APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
        "${git_dir}/${f}")
    endif()
  endforeach()
endif()
set(RTIGEN_VERSION_HEADER_DIR "${PROJECT_BINARY_DIR}/generated")
configure_file("${CMAKE_CURRENT_LIST_DIR}/rtigen_version.h.in"
  "${RTIGEN_VERSION_HEADER_DIR}/rtigen_version.h" @ONLY)
if(RTIGEN_GIT_COMMIT)
  message(STATUS "rtigen: version ${PROJECT_VERSION} (git ${RTIGEN_GIT_COMMIT})")
else()
  message(STATUS "rtigen: version ${PROJECT_VERSION}")
endif()
