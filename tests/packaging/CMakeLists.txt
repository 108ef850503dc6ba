# Two ctests that build a tiny consumer project against smf: once through an installed
# find_package(smf), once through add_subdirectory(). They run cmake, so they need no compiler flags here.
set(consumer ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
set(work ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME packaging_find_package
  COMMAND ${CMAKE_COMMAND} -DSMF_SOURCE=${PROJECT_SOURCE_DIR} -DCONSUMER=${consumer}
          -DWORK=${work}/find_package -DMODE=find_package -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
add_test(NAME packaging_add_subdirectory
  COMMAND ${CMAKE_COMMAND} -DSMF_SOURCE=${PROJECT_SOURCE_DIR} -DCONSUMER=${consumer}
          -DWORK=${work}/add_subdirectory -DMODE=add_subdirectory -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
