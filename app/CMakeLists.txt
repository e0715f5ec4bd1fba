# app: the `bauvox` executable (command line; the Qt viewer joins it in its own issue).
# The only target allowed to link Qt.
add_executable(bauvox
    src/Arguments.cpp
    src/BenchCommand.cpp
    src/ImportCommand.cpp
    src/InfoCommand.cpp
    src/ProgressBar.cpp
    src/RegisterCommand.cpp
    src/RenderCommand.cpp
    src/SamplesCommand.cpp
    src/SceneOverrides.cpp
    src/VolumeSelection.cpp
    src/main.cpp
)
target_compile_definitions(bauvox PRIVATE BAUVOX_VERSION="${PROJECT_VERSION}")
target_link_libraries(bauvox PRIVATE bauvox::core bauvox::importers bauvox::registration bauvox::render bauvox::samples
    nlohmann_json::nlohmann_json bauvox_warnings)
set_target_properties(bauvox PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
