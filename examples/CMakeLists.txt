# The programs' command lines (command_line.hpp): CLI11, header-only, Debian's libcli11-dev.
find_package(CLI11 CONFIG REQUIRED)
include(smfPrograms)
# One executable per program, their code compiled together (cmake/smfPrograms.cmake); with
# SMF_UNITY_BUILD=OFF each program on its own, so that editing one recompiles only it.
if(SMF_UNITY_BUILD)
  smf_add_programs_in_one_unit(CLI11::CLI11)
else()
  smf_add_programs(CLI11::CLI11)
endif()
