# One doctest binary per layer (tests mirror include/smf/<layer>/); each layer's .cpp files are
# globbed, so adding a test file needs no CMake change.
find_package(doctest REQUIRED)

add_library(smf_test_main OBJECT main.cpp)
target_link_libraries(smf_test_main PUBLIC smf::smf doctest::doctest smf_project_options)
target_include_directories(smf_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

foreach(layer io tensor nn geom ode data model eval)
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(layer_sources)
    add_executable(smf_test_${layer} ${layer_sources})
    # One translation unit per batch of test files: the Eigen and tape templates are compiled
    # once per batch instead of once per file, which is most of the suite's build time. (Each
    # file keeps its helpers in a namespace of its own, so that their names cannot collide.)
    set_target_properties(smf_test_${layer} PROPERTIES UNITY_BUILD ${SMF_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
    target_link_libraries(smf_test_${layer} PRIVATE smf_test_main)
    target_compile_definitions(smf_test_${layer} PRIVATE
      SMF_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
      SMF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_test(NAME ${layer} COMMAND smf_test_${layer})
    # Its OpenMP loops take every core: ctest -j runs it alone, the one-thread checks side by side.
    set_tests_properties(${layer} PROPERTIES PROCESSORS 2)
  endif()
endforeach()

add_subdirectory(packaging)

# The readers under libFuzzer with ASan + UBSan, 10 s each (skipped without clang); longer runs:
# scripts/fuzz.sh SECONDS. Not in the sanitized build (it is one already).
if(NOT SMF_SANITIZE)
  add_test(NAME fuzz_readers COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh 10)
  set_tests_properties(fuzz_readers PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1200)
endif()

# Output checked in a real client where one is installed (skipped with the reason otherwise).
if(SMF_BUILD_EXAMPLES)
  # The programs' command lines behave alike (examples/command_line.hpp).
  add_test(NAME command_lines COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_command_lines.sh $<TARGET_FILE_DIR:transfer>)
  add_test(NAME blender_pc2 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender/check_pc2.sh $<TARGET_FILE:make_character>
                                    $<TARGET_FILE:transfer> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/blender_pc2)
  set_tests_properties(blender_pc2 PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME gltf_validator COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender/check_glb.sh validator $<TARGET_FILE:make_character>
                                       $<TARGET_FILE:transfer> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gltf_validator)
  add_test(NAME blender_glb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender/check_glb.sh blender $<TARGET_FILE:make_character>
                                    $<TARGET_FILE:transfer> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/blender_glb)
  set_tests_properties(gltf_validator blender_glb PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME viewer_chromium COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/check_viewer.sh $<TARGET_FILE:make_character>
                                        $<TARGET_FILE:transfer> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/viewer_chromium)
  set_tests_properties(viewer_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  set_tests_properties(command_lines blender_pc2 gltf_validator blender_glb viewer_chromium PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
endif()
