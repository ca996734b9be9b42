# Configures, builds and runs a consumer project of shoal in a fresh directory.
# With SHOAL_BUILD_DIR: installs that build into WORK_DIR/prefix and uses find_package.
# With SHOAL_SOURCE_DIR: the consumer calls add_subdirectory on the shoal sources.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

set(config_args -S "${CONSUMER_SOURCE_DIR}" -B "${WORK_DIR}/build" -DCMAKE_BUILD_TYPE=Release
                -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
if(DEFINED SHOAL_BUILD_DIR)
  run_step(${CMAKE_COMMAND} --install "${SHOAL_BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
  if(NOT EXISTS "${WORK_DIR}/prefix/share/cmake/shoal/shoalConfigVersion.cmake")
    message(FATAL_ERROR "install did not produce shoalConfigVersion.cmake")
  endif()
  # Relocatable: move the prefix before using it.
  file(RENAME "${WORK_DIR}/prefix" "${WORK_DIR}/moved_prefix")
  list(APPEND config_args -DCMAKE_PREFIX_PATH=${WORK_DIR}/moved_prefix)
else()
  list(APPEND config_args -DSHOAL_SOURCE_DIR=${SHOAL_SOURCE_DIR})
endif()
run_step(${CMAKE_COMMAND} ${config_args})
run_step(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run_step("${WORK_DIR}/build/consumer")
