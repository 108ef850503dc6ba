# The C++ side of the PyTorch peer (README.md here, run_peers.py); a benchmark, never part of the tests.
add_executable(peer_smf peer_smf.cpp)
target_link_libraries(peer_smf PRIVATE smf::smf smf_project_options CLI11::CLI11)
