# libstudy: campaigns of piles (the sphere-count study, the calibration; meter sweeps to come)
# and their statistics. Above libdem and libshape; knows no CLI.
find_package(Boost REQUIRED)
add_library(clumpkit_study src/statistics.cpp src/design.cpp src/response_surface.cpp src/pile_jobs.cpp src/sphere_count_study.cpp src/sequential_study.cpp
            src/study_report.cpp src/calibration.cpp src/calibration_report.cpp src/calibration_plots.cpp
            src/sample_comparison.cpp src/sample_input.cpp src/job_pool.cpp src/meter_campaign.cpp src/until_decided.cpp)
add_library(clumpkit::study ALIAS clumpkit_study)
target_include_directories(clumpkit_study PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(clumpkit_study PROPERTIES EXPORT_NAME study)
target_link_libraries(clumpkit_study PUBLIC clumpkit::core clumpkit::dem clumpkit::shape PRIVATE Boost::headers fmt::fmt nlohmann_json::nlohmann_json ${CLUMPKIT_NLOPT})
