# One target per pipeline stage; each links only the stages before it (../shared/STYLE.md).
add_subdirectory(core)
add_subdirectory(scene)
add_subdirectory(model)
add_subdirectory(obstacle)
add_subdirectory(integrate)
add_subdirectory(response)
add_subdirectory(cache)
add_subdirectory(sim)
