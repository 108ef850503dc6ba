# The programs' command lines through the examples' helper (examples/command_line.hpp, CLI11).
find_package(CLI11 CONFIG REQUIRED)
include_directories(${PROJECT_SOURCE_DIR}/examples)
include(smfPrograms)
smf_add_programs(CLI11::CLI11)

# The engine benchmark again with Eigen's products sent to OpenBLAS (EIGEN_USE_BLAS). It measured no
# gain over Eigen's own GEMM here, so smf has no BLAS option; this binary is kept to re-measure.
find_package(BLAS QUIET)
if(BLAS_FOUND AND TARGET bench_tensor)
  add_executable(bench_tensor_blas bench_tensor.cpp)
  target_link_libraries(bench_tensor_blas PRIVATE smf::smf smf_project_options ${BLAS_LIBRARIES})
  target_compile_definitions(bench_tensor_blas PRIVATE EIGEN_USE_BLAS)
endif()

# The PyTorch peer's C++ side (benchmarks/peers/README.md).
add_subdirectory(peers)
