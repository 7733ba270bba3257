# The robot side: laws, kinematics, estimation, planning, simulators, closed loops (label: robot).
set(robot_libs vfreg::robot_sim vfreg::robot_control vfreg::robot_estimation
               vfreg::robot_planning vfreg::robot_hw vfreg::geometry vfreg::phantom)
vfreg_add_test(robot_control_test SOURCES control_test.cpp kinematics_test.cpp LIBS ${robot_libs}
               LABELS robot)
vfreg_add_test(robot_estimation_planning_test SOURCES estimation_planning_test.cpp
               LIBS ${robot_libs} LABELS robot)
vfreg_add_test(robot_sim_test SOURCES sim_test.cpp LIBS ${robot_libs} LABELS robot)
vfreg_add_test(robot_closed_loop_test SOURCES closed_loop_test.cpp
               LIBS ${robot_libs} vfreg_test_support LABELS robot)
