# smf_add_programs([LIBRARY ...]): one executable per .cpp file of the calling folder, named after
# the file, linked to smf and the given libraries.
function(smf_add_programs)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE smf::smf smf_project_options ${ARGN})
  endforeach()
endfunction()
