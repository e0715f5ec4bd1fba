# importers: file formats -> core types (building models through Assimp, volumes through OpenVDB).
# No GL, no Qt.
add_library(bauvox_importers STATIC
    src/MeshImporter.cpp
    src/SceneLoader.cpp
    src/VdbFile.cpp
    src/VolumeReader.cpp
)
add_library(bauvox::importers ALIAS bauvox_importers)
target_include_directories(bauvox_importers PUBLIC include)
target_link_libraries(bauvox_importers
    PUBLIC bauvox::core
    PRIVATE assimp::assimp OpenVDB::openvdb bauvox_warnings)
