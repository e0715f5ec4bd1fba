# GoogleTest suites mirroring the source tree: tests/<module>/<Thing>Test.cpp.
# GL tests live in their own binary (label "gl") and skip, saying why, only when no OpenGL 4.5
# context can be made at all.
find_package(GTest REQUIRED)
include(GoogleTest)

# Real public sample files beside the repository (../shared/data); never copied into it.
get_filename_component(BAUVOX_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_library(bauvox_test_support STATIC support/TestSupport.cpp support/DamagedFiles.cpp)
target_include_directories(bauvox_test_support PUBLIC support)
target_link_libraries(bauvox_test_support PUBLIC bauvox::core GTest::gtest PRIVATE bauvox_warnings)
target_compile_definitions(bauvox_test_support PUBLIC
    BAUVOX_SHARED_DATA_DIR="${BAUVOX_SHARED_DATA_DIR}"
    BAUVOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BAUVOX_BINARY="$<TARGET_FILE:bauvox>")

# The mesh tests' helpers (expectSameMesh, reading through the reader process): they need importers.
add_library(bauvox_mesh_test_support STATIC support/MeshTestSupport.cpp)
target_link_libraries(bauvox_mesh_test_support PUBLIC bauvox_test_support bauvox::importers PRIVATE bauvox_warnings)

# bauvox_add_test(NAME <binary> SOURCES <files...> LIBS <targets...> [LABELS <labels...>])
function(bauvox_add_test)
    cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
    add_executable(${ARG_NAME} ${ARG_SOURCES})
    target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} bauvox_test_support GTest::gtest_main bauvox_warnings)
    gtest_discover_tests(${ARG_NAME}
        WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
        PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT 600
        DISCOVERY_TIMEOUT 60)
endfunction()

bauvox_add_test(NAME core_tests LABELS core
    SOURCES
        core/AnimationTest.cpp
        core/BrickedVolumeTest.cpp
        core/ColourTableTest.cpp
        core/DelimitedTextTest.cpp
        core/DerivativesTest.cpp
        core/ExpressionTest.cpp
        core/HistogramTest.cpp
        core/ImageTest.cpp
        core/MeshTest.cpp
        core/LayerResolutionTest.cpp
        core/MessageTextTest.cpp
        core/PointCloudTest.cpp
        core/RenderModeTest.cpp
        core/SceneJsonTest.cpp
        core/SceneRegistrationJsonTest.cpp
        core/SceneSchemaTest.cpp
        core/SizeLimitsTest.cpp
        core/TextFileTest.cpp
        core/TimeLineTest.cpp
        core/TransferFunctionTest.cpp
        core/VolumeTest.cpp
    LIBS bauvox::core)

bauvox_add_test(NAME importers_tests LABELS importers
    SOURCES
        importers/FileKindTest.cpp
        importers/FluentCffFileTest.cpp
        importers/Hdf5FileTest.cpp
        importers/IfcModelTest.cpp
        importers/MeshImporterTest.cpp
        importers/MetaImageFileTest.cpp
        importers/NrrdFileTest.cpp
        importers/RawVolumeFileTest.cpp
        importers/ReaderProcessTest.cpp
        importers/SceneLoaderTest.cpp
        importers/VdbBrickedTest.cpp
        importers/VdbFileTest.cpp
        importers/VolumeImporterTest.cpp
        importers/VtkFileTest.cpp
    # The fixtures are written through the libraries' own APIs (HDF5, OpenVDB, zlib).
    LIBS bauvox::importers bauvox_mesh_test_support bauvox::samples hdf5::hdf5 OpenVDB::openvdb ZLIB::ZLIB)
# ReaderProcessTest starts the bauvox executable as its reader process, and for the sandbox's
# write checks a probe: the same reader process with a job that tries to write.
add_executable(reader_sandbox_probe importers/ReaderSandboxProbe.cpp)
target_link_libraries(reader_sandbox_probe PRIVATE bauvox::importers bauvox_warnings)
add_dependencies(importers_tests bauvox reader_sandbox_probe)
target_compile_definitions(importers_tests PRIVATE BAUVOX_SANDBOX_PROBE="$<TARGET_FILE:reader_sandbox_probe>")

# Measurements: point clouds, sensor grids, georadar, the scene's control points, the bad-input
# harness, and the corpus of bad files for every reader (BadFilesTest).
# HDF5 directly, to write malformed gprMax files.
bauvox_add_test(NAME measurement_tests LABELS importers
    SOURCES
        importers/BadFilesTest.cpp
        importers/DztFileTest.cpp
        importers/GprMaxFileTest.cpp
        importers/GprProcessingTest.cpp
        importers/GprSurveyTest.cpp
        importers/MeasurementFuzzTest.cpp
        importers/PointCloudReaderTest.cpp
        importers/PointCloudResamplerTest.cpp
        importers/SceneRegistrationTest.cpp
        importers/SensorGridTest.cpp
    LIBS bauvox::importers bauvox::registration hdf5::hdf5)
# BadFilesTest reads what crashes libraries through the bauvox executable, its reader process.
add_dependencies(measurement_tests bauvox)

# Unstructured meshes (closed-form resampling, VTK and OpenFOAM readers).
bauvox_add_test(NAME unstructured_tests LABELS importers
    SOURCES
        importers/MeshSeriesTest.cpp
        importers/OpenFoamDecomposedTest.cpp
        importers/UnstructuredFileTest.cpp
        importers/UnstructuredResamplerTest.cpp
    LIBS bauvox::importers bauvox_mesh_test_support ZLIB::ZLIB)
# The hostile VTK files and the mesh job run through the bauvox executable, its reader process.
add_dependencies(unstructured_tests bauvox)

# Benchmark, not a test: VTK's reading beside the resampling time (docs/formats.md, performance.md).
add_executable(unstructured_bench ${PROJECT_SOURCE_DIR}/bench/UnstructuredBench.cpp)
target_link_libraries(unstructured_bench PRIVATE bauvox::importers bauvox_warnings)
# Benchmark, not a test: an IFC file through IFC++ or through Assimp, in-process (docs/performance.md).
add_executable(ifc_read_bench ${PROJECT_SOURCE_DIR}/bench/IfcReadBench.cpp)
target_link_libraries(ifc_read_bench PRIVATE bauvox::importers bauvox_warnings)
# Benchmark, not a test: 3-D Fluent CFF cases (written by the tests' writer) read and resampled.
add_executable(fluent_bench ${PROJECT_SOURCE_DIR}/bench/FluentBench.cpp)
target_include_directories(fluent_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/importers)
target_link_libraries(fluent_bench PRIVATE bauvox::importers hdf5::hdf5 bauvox_warnings)
# Sparse OpenVDB grids to bricks against their dense box (docs/performance.md); writes its grids itself.
add_executable(bricked_vdb_bench ${PROJECT_SOURCE_DIR}/bench/BrickedVdbBench.cpp)
target_link_libraries(bricked_vdb_bench PRIVATE bauvox::importers OpenVDB::openvdb bauvox_warnings)
# Layers drawn from bricks against one dense texture: first frame (upload) and frame time (docs/performance.md).
add_executable(bricked_render_bench ${PROJECT_SOURCE_DIR}/bench/BrickedRenderBench.cpp)
target_link_libraries(bricked_render_bench PRIVATE bauvox::render bauvox::importers OpenVDB::openvdb bauvox_warnings)
# How cost grows with the data: dense 128^3-1024^3, the corridor, sparse grids (docs/performance.md).
add_executable(growth_bench ${PROJECT_SOURCE_DIR}/bench/GrowthBench.cpp)
target_link_libraries(growth_bench PRIVATE bauvox::render bauvox::importers OpenVDB::openvdb nlohmann_json::nlohmann_json bauvox_warnings)

bauvox_add_test(NAME samples_tests LABELS samples
    SOURCES
        samples/ConcreteSpecimenTest.cpp
        samples/VentilatedRoomTest.cpp
        samples/DaylitHouseTest.cpp
    LIBS bauvox::samples bauvox::importers bauvox::registration)

bauvox_add_test(NAME registration_tests LABELS registration
    SOURCES
        registration/ControlPointReaderTest.cpp
        registration/EstimationTest.cpp
    LIBS bauvox::registration)

bauvox_add_test(NAME render_tests LABELS render
    SOURCES
        render/BrickedGradientTest.cpp
        render/FrameSetupTest.cpp
        render/ReferenceContoursTest.cpp
        render/ReferenceDerivedLayersTest.cpp
        render/ReferenceModesTest.cpp
        render/ReferenceRendererTest.cpp
        render/ReferenceRgbaOperatorsTest.cpp
        render/ReferenceTranslucentTest.cpp
        render/ShaderGenerationTest.cpp
    # BrickedGradientTest writes and reads a sparse grid through OpenVDB.
    LIBS bauvox::render bauvox::samples bauvox::importers OpenVDB::openvdb)
# The shader generator and library are private to render/: their tests see its src/.
target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR}/render/src)

bauvox_add_test(NAME render_gl_tests LABELS gl
    SOURCES
        render/GlBrickedTest.cpp
        render/GlContoursTest.cpp
        render/GlDerivedLayersTest.cpp
        render/GlModesTest.cpp
        render/GlRgbaOperatorsTest.cpp
        render/GlRendererTest.cpp
        render/GlStreamingTest.cpp
        render/GlTranslucentTest.cpp
    # GlBrickedTest and GlStreamingTest write sparse grids through OpenVDB; GlStreamingTest reads bench lines.
    LIBS bauvox::render bauvox::importers bauvox::samples OpenVDB::openvdb nlohmann_json::nlohmann_json)
# GlBrickedTest renders a sparse scene with the bauvox executable too.
add_dependencies(render_gl_tests bauvox)

bauvox_add_test(NAME app_tests LABELS app
    SOURCES
        app/AnimateCommandTest.cpp
        app/CommandLineTest.cpp
        app/InfoImportCommandTest.cpp
        app/MeasurementCommandsTest.cpp
        app/ProgressBarTest.cpp
        app/ReaderProcessCommandTest.cpp
        ${PROJECT_SOURCE_DIR}/app/src/ProgressBar.cpp
    # libavformat: AnimateCommandTest counts the frames of the MP4s it writes.
    LIBS bauvox::core nlohmann_json::nlohmann_json hdf5::hdf5 PkgConfig::FFMPEG)
target_include_directories(app_tests PRIVATE ${PROJECT_SOURCE_DIR}/app/src)
add_dependencies(app_tests bauvox)

# The viewer (Qt). Its pure parts need no window; the widget tests run under a virtual X server
# (tests/support/run-with-xvfb.sh, the launcher of every test in that binary) with OpenGL through
# Mesa (llvmpipe without a GPU), and drive the same MainWindow `bauvox view` opens.
bauvox_add_test(NAME viewer_unit_tests LABELS viewer
    SOURCES
        app/AnimationKeysTest.cpp
        app/ViewerGeometryTest.cpp
        app/ViewerPiecesTest.cpp
        app/SceneRecoveryTest.cpp
    LIBS bauvox::viewer)

add_executable(viewer_tests
    app/AnimationPanelTest.cpp
    app/ImportControllerTest.cpp
    app/MainWindowTest.cpp
    app/PanelsTest.cpp
    app/RegistrationPanelTest.cpp
    app/SceneDocumentTest.cpp
    app/TransferFunctionEditorTest.cpp
    app/ViewerBricksTest.cpp
    support/QtTestMain.cpp)
find_package(Qt6 REQUIRED COMPONENTS Test)
# ViewerBricksTest writes its sparse grid through OpenVDB.
target_link_libraries(viewer_tests PRIVATE bauvox::viewer bauvox::samples bauvox_test_support Qt6::Test GTest::gtest bauvox_warnings
                      OpenVDB::openvdb)
# ImportControllerTest reads through the bauvox executable as its reader process.
add_dependencies(viewer_tests bauvox)
set_target_properties(viewer_tests PROPERTIES AUTOMOC ON
    CROSSCOMPILING_EMULATOR "${CMAKE_CURRENT_SOURCE_DIR}/support/run-with-xvfb.sh")
gtest_discover_tests(viewer_tests
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    PROPERTIES LABELS "viewer;gl" TIMEOUT 600
    DISCOVERY_TIMEOUT 120)
add_dependencies(viewer_tests bauvox)

# Not a test: drives the viewer through docs/viewer.md's tasks and saves the window after each
# (scripts/make-docs-images.sh).
add_executable(viewer_tour app/ViewerTour.cpp)
target_link_libraries(viewer_tour PRIVATE bauvox::viewer bauvox::samples bauvox_test_support Qt6::Test bauvox_warnings)
