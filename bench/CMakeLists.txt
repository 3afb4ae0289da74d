# C++ benchmark executables (built with the tests), driven by the bench/*.py scripts.
add_executable(ik_bench ik_bench.cc)
target_link_libraries(ik_bench PRIVATE cogbaxter_kinematics cogbaxter::kdl cogbaxter::warnings)
