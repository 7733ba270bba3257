# The robot side (paper sections 2-3): interfaces, control laws, estimation, planning, simulators.
# No threads and no gRPC here.
add_subdirectory(hw)
add_subdirectory(control)
add_subdirectory(estimation)
add_subdirectory(planning)
add_subdirectory(sim)
