# The Bullet rigid-body scene (tables, blocks, robot bodies, grippers) and its queries; the
# kinematics module poses arm bodies from joint angles (arm_bodies.h).
add_library(cogbaxter_spatial STATIC
  arm_bodies.cc
  gripper.cc
  pose.cc
  queries.cc
  scene.cc
  specs.cc
  state.cc)
target_include_directories(cogbaxter_spatial PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cogbaxter_spatial
  PUBLIC Eigen3::Eigen cogbaxter_common cogbaxter::bullet cogbaxter_kinematics
  PRIVATE cogbaxter::warnings)
