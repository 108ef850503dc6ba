# Finds smf's dependencies (all Debian packages) and links them to a target.
# Shared by the build tree and by the installed smfConfig.cmake, so both agree.
include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tinyobjloader REQUIRED)   # compiled library; we use its float variant
find_package(nlohmann_json 3 REQUIRED) # configs, annotations, meta.json, checkpoints
find_package(Spectra REQUIRED)         # shift-invert eigensolver for the WKS

if(SMF_USE_OPENMP)
  find_package(OpenMP)
endif()

# Debian's libsuitesparse-dev ships no CMake config: find CHOLMOD by path.
if(SMF_USE_CHOLMOD AND NOT TARGET smf_cholmod)
  find_path(SMF_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(SMF_CHOLMOD_LIBRARY cholmod)
  if(SMF_CHOLMOD_INCLUDE_DIR AND SMF_CHOLMOD_LIBRARY)
    add_library(smf_cholmod INTERFACE IMPORTED)
    set_target_properties(smf_cholmod PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${SMF_CHOLMOD_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "${SMF_CHOLMOD_LIBRARY}"
      INTERFACE_COMPILE_DEFINITIONS "SMF_HAVE_CHOLMOD=1")
  endif()
endif()

# oneDNN: float GEMM 1.5-2x Eigen's on AVX-512 (tensor/gemm.hpp).
# Debian's dnnl-config requires OpenCL (its GPU runtime) and fails the configure without it, QUIET
# or not: look for OpenCL first and build on Eigen's GEMM where it is missing.
if(SMF_USE_ONEDNN AND NOT TARGET DNNL::dnnl)
  find_package(OpenCL QUIET)
  if(OpenCL_FOUND)
    find_package(dnnl CONFIG QUIET)
  else()
    message(STATUS "smf: OpenCL (ocl-icd-opencl-dev) not found, so oneDNN is not used: float GEMM on Eigen")
  endif()
endif()

if(SMF_USE_ASSIMP AND NOT TARGET assimp::assimp)
  find_package(assimp QUIET)
endif()

function(smf_link_dependencies target)
  target_link_libraries(${target} INTERFACE Eigen3::Eigen tinyobjloader::tinyobjloader
                        nlohmann_json::nlohmann_json Spectra::Spectra)
  if(TARGET OpenMP::OpenMP_CXX)
    target_link_libraries(${target} INTERFACE OpenMP::OpenMP_CXX)
  endif()
  if(TARGET smf_cholmod)
    target_link_libraries(${target} INTERFACE smf_cholmod)
  endif()
  if(SMF_USE_ONEDNN AND TARGET DNNL::dnnl)
    target_link_libraries(${target} INTERFACE DNNL::dnnl)
    target_compile_definitions(${target} INTERFACE SMF_HAVE_ONEDNN=1)
  endif()
  if(TARGET assimp::assimp)
    target_link_libraries(${target} INTERFACE assimp::assimp)
    target_compile_definitions(${target} INTERFACE SMF_HAVE_ASSIMP=1)
  endif()
endfunction()
