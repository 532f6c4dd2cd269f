add_library(tocsim_io text_file.cpp yaml_document.cpp world_checks.cpp urdf_checks.cpp urdf_reader.cpp
                      world_reader.cpp world_random.cpp world_patch.cpp world_schema.cpp mesh_reader.cpp sweep_reader.cpp paper_manifest.cpp trace_writer.cpp trace_h5.cpp trace_reader.cpp run_folder.cpp)
target_link_libraries(tocsim_io PUBLIC tocsim_model PRIVATE PkgConfig::URDFDOM PkgConfig::ASSIMP yaml-cpp tinyxml nlohmann_json::nlohmann_json HDF5::HDF5)
