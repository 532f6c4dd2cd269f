# One library per module; dependencies run one way (scripts/module-graph.py checks the includes):
# app -> {run, plot, render, view} ; view -> {run, render, io} ; api -> run -> factory -> {sim, io}
# -> {engine, control} -> model -> core (see STYLE.md).
add_subdirectory(core)
add_subdirectory(model)
add_subdirectory(io)
add_subdirectory(control)
add_subdirectory(engine)
add_subdirectory(sim)
add_subdirectory(factory)
add_subdirectory(run)
add_subdirectory(plot)
add_subdirectory(render)
add_subdirectory(view)
add_subdirectory(app)
add_subdirectory(api)
