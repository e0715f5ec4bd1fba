# importers: file formats -> core types (building models through Assimp; volumes: OpenVDB, HDF5,
# Fluent CFF, NRRD, MetaImage, VTK legacy and XML, raw + JSON sidecar; point clouds resampled with
# PCL's kd-tree; georadar from GSSI DZT and gprMax HDF5; scene loading). No GL, no Qt.
# (HDF5 is found at the top level: the tests write HDF5 fixtures too.)

# Only PCL's common/kdtree/search modules: its io and registration modules pull in VTK and Qt.
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search)

# IFC++ (Debian libifcplusplus-dev) reads IFC2X3 and IFC4; it ships no CMake package. Only
# src/ifc/ includes its headers (SYSTEM: they are not warning-clean).
find_path(IFCPP_INCLUDE_DIR ifcpp/model/BuildingModel.h REQUIRED)
find_library(IFCPP_LIBRARY IfcPlusPlus REQUIRED)
find_library(IFCPP_CARVE_LIBRARY carve REQUIRED)

add_library(bauvox_importers STATIC
    src/ByteCursor.cpp
    src/FileKind.cpp
    src/FileSurvey.cpp
    src/FluentCffFile.cpp
    src/Hdf5File.cpp
    src/Hdf5Support.cpp
    src/MeasurementImport.cpp
    src/MeshImporter.cpp
    src/MetaImageFile.cpp
    src/NrrdFile.cpp
    src/RawVolumeFile.cpp
    src/SceneLoader.cpp
    src/VdbFile.cpp
    src/VolumeImporter.cpp
    src/VolumeWriter.cpp
    src/VtiFile.cpp
    src/VtkCommon.cpp
    src/VtkLegacyFile.cpp
    src/ifc/IfcGeoreference.cpp
    src/ifc/IfcModelReader.cpp
    src/ifc/IfcSemantics.cpp
    src/ifc/StepHeader.cpp
    src/gpr/DztFile.cpp
    src/gpr/GprMaxFile.cpp
    src/gpr/GprProcessing.cpp
    src/gpr/GprSurvey.cpp
    src/io/Base64.cpp
    src/io/Compression.cpp
    src/io/DataFiles.cpp
    src/io/InputFile.cpp
    src/io/MappedFile.cpp
    src/io/Resample.cpp
    src/io/SampleType.cpp
    src/io/TextParsing.cpp
    src/reader/ReaderJobs.cpp
    src/reader/ReaderProcess.cpp
    src/reader/ReaderServer.cpp
    src/reader/ReaderProtocol.cpp
    src/pointcloud/LasReader.cpp
    src/pointcloud/PcdReader.cpp
    src/pointcloud/PlyReader.cpp
    src/pointcloud/PlyWriter.cpp
    src/pointcloud/PointCloudReader.cpp
    src/pointcloud/PointCloudResampler.cpp
    src/pointcloud/TextPointReader.cpp
    src/sensor/SensorGrid.cpp
    src/unstructured/CellGeometry.cpp
    src/unstructured/MeshSeries.cpp
    src/unstructured/UnstructuredMesh.cpp
    src/unstructured/UnstructuredResampler.cpp
    src/vtk/UnstructuredImporters.cpp
    src/vtk/VtkMeshReader.cpp
)
add_library(bauvox::importers ALIAS bauvox_importers)

# VTK 9.1 reads unstructured and curvilinear grids and OpenFOAM cases, behind src/vtk/ only: its
# common, data-model and IO modules (IOGeometry brings RenderingCore's data classes, no GL, no Qt;
# IOParallel's vtkPOpenFOAMReader reads decomposed cases, with ParallelCore's one-process dummy
# controller: no MPI).
# (Found at the top level, before OpenVDB: see there.)
# (Imported targets' include directories are SYSTEM: VTK's headers raise no warnings of ours.)
target_include_directories(bauvox_importers PUBLIC include PRIVATE src)
target_include_directories(bauvox_importers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bauvox_importers PRIVATE ${PCL_DEFINITIONS})
target_include_directories(bauvox_importers SYSTEM PRIVATE ${IFCPP_INCLUDE_DIR})
# registration: the scene loader places layers by their control points.
target_link_libraries(bauvox_importers
    PUBLIC bauvox::core
    PRIVATE bauvox::registration assimp::assimp OpenVDB::openvdb ${PCL_LIBRARIES} hdf5::hdf5 ZLIB::ZLIB
            nlohmann_json::nlohmann_json Eigen3::Eigen Threads::Threads bauvox_warnings
            ${IFCPP_LIBRARY} ${IFCPP_CARVE_LIBRARY}
            VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOLegacy VTK::IOXML VTK::IOGeometry VTK::IOParallel VTK::ParallelCore)
