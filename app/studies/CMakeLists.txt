# Studies over the renderers: the thesis' figures and claims (valo figures), the time-against-error
# sweep (valo bench) and the numerical-stability catalogue (valo stress).
add_library(valo_studies claim_scenes.cpp figures_sweep.cpp operation_count.cpp stress_catalogue.cpp stress_report.cpp stress_run.cpp sweep_report.cpp thesis_figures.cpp
  time_error_sweep.cpp timing_verdict.cpp thesis_costs.cpp timed_frame.cpp highlight_shape.cpp
  outline_deviation.cpp slope_change.cpp vector_diagram.cpp)
add_library(valo::studies ALIAS valo_studies)
target_include_directories(valo_studies PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(valo_studies
  PUBLIC valo::scene nlohmann_json::nlohmann_json
  PRIVATE valo::backend valo::reference valo::realtime valo::compare valo::web valo::options TBB::tbb fmt::fmt)
if(VALO_GL)
  target_link_libraries(valo_studies PRIVATE valo::realtime_gl)
endif()
