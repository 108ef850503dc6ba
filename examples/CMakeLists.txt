# The programs' command lines (command_line.hpp): CLI11, header-only, Debian's libcli11-dev.
find_package(CLI11 CONFIG REQUIRED)
include(smfPrograms)
smf_add_programs(CLI11::CLI11)
