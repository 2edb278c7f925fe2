# storm::reports: what storm report, sweep, fidelity and view make from results (tables, the
# figures' data, Markdown and HTML, the fidelity page, bird's-eye views). It reads results and what
# a frame gave; it never runs a detector or the simulator (tests/check_layout.py holds it to that).
# The figures themselves are drawn by plots.py (matplotlib) beside it.
add_library(storm_reports STATIC
  bev_view.cpp
  collect.cpp
  fidelity.cpp
  plot_data.cpp
  report.cpp
  report_doc.cpp
  report_sections.cpp)
add_library(storm::reports ALIAS storm_reports)
target_include_directories(storm_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(storm_reports PUBLIC storm::harness opencv_core nlohmann_json::nlohmann_json PRIVATE opencv_imgproc fmt::fmt storm::warnings)
