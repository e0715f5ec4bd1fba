# importers: file formats -> core types (building models through Assimp, volumes through OpenVDB,
# point clouds resampled with PCL's kd-tree, georadar from GSSI DZT and gprMax HDF5). No GL, no Qt.

# Only PCL's common/kdtree/search modules: its io and registration modules pull in VTK and Qt.
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search)
find_package(HDF5 REQUIRED COMPONENTS C)

add_library(bauvox_importers STATIC
    src/ByteCursor.cpp
    src/MeasurementImport.cpp
    src/MeshImporter.cpp
    src/SceneLoader.cpp
    src/VdbFile.cpp
    src/VolumeReader.cpp
    src/gpr/DztFile.cpp
    src/gpr/GprMaxFile.cpp
    src/gpr/GprProcessing.cpp
    src/gpr/GprSurvey.cpp
    src/pointcloud/LasReader.cpp
    src/pointcloud/PcdReader.cpp
    src/pointcloud/PlyReader.cpp
    src/pointcloud/PlyWriter.cpp
    src/pointcloud/PointCloudReader.cpp
    src/pointcloud/PointCloudResampler.cpp
    src/pointcloud/TextPointReader.cpp
)
add_library(bauvox::importers ALIAS bauvox_importers)
target_include_directories(bauvox_importers PUBLIC include)
target_include_directories(bauvox_importers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bauvox_importers PRIVATE ${PCL_DEFINITIONS})
# registration: the scene loader places layers by their control points.
target_link_libraries(bauvox_importers
    PUBLIC bauvox::core
    PRIVATE bauvox::registration assimp::assimp OpenVDB::openvdb ${PCL_LIBRARIES} hdf5::hdf5 Eigen3::Eigen
            Threads::Threads bauvox_warnings)
