# Configures, builds and runs the consumer project. MODE is find_package or add_subdirectory.
# The consumer is built without optimisation (no build type): what is tested is that the package is
# found and <smf/smf.hpp> compiles, links and runs, and optimising all of smf would only add compile time.
file(REMOVE_RECURSE ${WORK})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()
if(MODE STREQUAL "find_package")
  run(${CMAKE_COMMAND} -S ${SMF_SOURCE} -B ${WORK}/smf-build -DSMF_BUILD_TESTS=OFF
      -DSMF_BUILD_EXAMPLES=OFF -DSMF_BUILD_BENCHMARKS=OFF -DSMF_INSTALL=ON
      -DCMAKE_INSTALL_PREFIX=${WORK}/prefix)
  run(${CMAKE_COMMAND} --install ${WORK}/smf-build)
  run(${CMAKE_COMMAND} -S ${CONSUMER} -B ${WORK}/consumer-build
      -DSMF_CONSUMER_MODE=find_package -DCMAKE_PREFIX_PATH=${WORK}/prefix)
else()
  run(${CMAKE_COMMAND} -S ${CONSUMER} -B ${WORK}/consumer-build
      -DSMF_CONSUMER_MODE=add_subdirectory -DSMF_SOURCE=${SMF_SOURCE})
endif()
run(${CMAKE_COMMAND} --build ${WORK}/consumer-build)
run(${WORK}/consumer-build/consumer)
