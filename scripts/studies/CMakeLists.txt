# Studies: programs that measure a modelling choice and print the table a doc quotes
# (scripts/doc_figures.py reruns them and checks the docs against their output).
add_executable(hessian_step_study hessian_step_study.cpp)
target_link_libraries(hessian_step_study PRIVATE cytoquake_sim cytoquake_io cytoquake_stability)
