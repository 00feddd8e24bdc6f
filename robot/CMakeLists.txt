# stride_robot: the biped on MuJoCo (Debian's libmujoco-dev): model, kinematics, leg IK.
find_package(mujoco REQUIRED)
add_library(stride_robot STATIC biped.cpp inverse_dynamics.cpp reachable_set.cpp wrench_split.cpp)
target_include_directories(stride_robot PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>)
target_link_libraries(stride_robot PUBLIC stride_platform stride_solvers Eigen3::Eigen PRIVATE mujoco::mujoco)
