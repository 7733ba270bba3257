# The robot side (paper sections 2-3): interfaces, control laws, estimation, planning, simulators,
# the real-time executive, fixture snapshots, TeleOp, and the vfreg-robot process (app/). Only
# app/ knows gRPC exists; none of it links the registration engine.
add_subdirectory(hw)
add_subdirectory(control)
add_subdirectory(estimation)
add_subdirectory(planning)
add_subdirectory(sim)
add_subdirectory(rt)
add_subdirectory(hw/net)
add_subdirectory(hw/ati)
add_subdirectory(hw/dvrk)
add_subdirectory(hw/cartesian)
add_subdirectory(model)
add_subdirectory(teleop)
add_subdirectory(safety)
add_subdirectory(app)
