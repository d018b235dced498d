# sph_io: the files a run writes (diagnostics.csv, particle dumps, run.json, checkpoints,
# VTK files).
add_library(sph_io output_dir.cpp run_folder.cpp diagnostics_csv.cpp particle_dump.cpp run_summary.cpp
                   checkpoint.cpp vtk.cpp)
add_library(sph::io ALIAS sph_io)
target_include_directories(sph_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
# run.json is written with nlohmann-json; its header is public (run_summary_json).
find_package(nlohmann_json 3.11 REQUIRED)
target_link_libraries(sph_io PUBLIC sph_core nlohmann_json::nlohmann_json PRIVATE sph_warnings)
