# cogbaxter_kinematics: URDF -> chain (urdfdom), forward kinematics, Jacobian and IK.
add_library(cogbaxter_kinematics STATIC xml_check.cc urdf_chain.cc chain.cc ik.cc)
target_include_directories(cogbaxter_kinematics PUBLIC ${PROJECT_SOURCE_DIR}/cpp)
target_link_libraries(cogbaxter_kinematics
  PUBLIC Eigen3::Eigen cogbaxter::kdl
  PRIVATE cogbaxter::urdfdom cogbaxter::warnings)
