# app: the `bauvox` executable (command line and the Qt viewer). The only folder allowed to use Qt.
find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets OpenGLWidgets Concurrent)

# The viewer as a library, so the viewer tests drive the very same widgets.
add_library(bauvox_viewer STATIC
    src/AnimationExport.cpp
    src/VideoWriter.cpp
    src/viewer/AnimationKeys.cpp
    src/viewer/AnimationPanel.cpp
    src/viewer/BackgroundTask.cpp
    src/viewer/CameraNavigator.cpp
    src/viewer/ClipPlaneTools.cpp
    src/viewer/ImportController.cpp
    src/viewer/ImportDialog.cpp
    src/viewer/LayerPlacement.cpp
    src/viewer/MainWindow.cpp
    src/viewer/PanelArea.cpp
    src/viewer/ParameterGroup.cpp
    src/viewer/RenderView.cpp
    src/viewer/SceneDocument.cpp
    src/viewer/SceneRecovery.cpp
    src/viewer/SceneTree.cpp
    src/viewer/TimeBar.cpp
    src/viewer/ValueProbe.cpp
    src/viewer/panels/ClippingPanel.cpp
    src/viewer/panels/ColourPanel.cpp
    src/viewer/panels/GlobalPanels.cpp
    src/viewer/panels/LayerPanels.cpp
    src/viewer/panels/ModePanels.cpp
    src/viewer/panels/ModelPanel.cpp
    src/viewer/panels/RegistrationPanel.cpp
    src/viewer/panels/ScenePanel.cpp
    src/viewer/widgets/ColourButton.cpp
    src/viewer/widgets/ColourLegend.cpp
    src/viewer/widgets/ColourMath.cpp
    src/viewer/widgets/ContourEditor.cpp
    src/viewer/widgets/LayerChecklist.cpp
    src/viewer/widgets/LegendTicks.cpp
    src/viewer/widgets/NumberSlider.cpp
    src/viewer/widgets/SurfaceEditor.cpp
    src/viewer/widgets/TransferFunctionEditor.cpp
)
add_library(bauvox::viewer ALIAS bauvox_viewer)
set_target_properties(bauvox_viewer PROPERTIES AUTOMOC ON)
target_include_directories(bauvox_viewer PUBLIC src)
target_compile_definitions(bauvox_viewer PRIVATE BAUVOX_VERSION="${PROJECT_VERSION}")
target_link_libraries(bauvox_viewer
    PUBLIC Qt6::Widgets Qt6::OpenGLWidgets bauvox::core bauvox::importers bauvox::registration bauvox::render
    PRIVATE Qt6::Concurrent bauvox_warnings)

add_executable(bauvox
    src/AnimateCommand.cpp
    src/Arguments.cpp
    src/BenchCommand.cpp
    src/FileDescription.cpp
    src/ImportCommand.cpp
    src/InfoCommand.cpp
    src/ProcessGroup.cpp
    src/ProgressBar.cpp
    src/RegisterCommand.cpp
    src/RenderCommand.cpp
    src/SamplesCommand.cpp
    src/SceneOverrides.cpp
    src/ViewCommand.cpp
    src/VolumeSelection.cpp
    src/main.cpp
)
target_compile_definitions(bauvox PRIVATE BAUVOX_VERSION="${PROJECT_VERSION}")
target_link_libraries(bauvox PRIVATE bauvox::core bauvox::importers bauvox::registration bauvox::render bauvox::samples bauvox::viewer
    nlohmann_json::nlohmann_json bauvox_warnings)
set_target_properties(bauvox PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

# The reader process bauvox starts for each read (bauvox finds it beside itself; without it,
# bauvox is its own reader). Only the readers: no Qt, renderer or viewer, so it starts faster.
add_executable(bauvox-reader
    src/Arguments.cpp
    src/FileDescription.cpp
    src/ReaderMain.cpp
    src/VolumeSelection.cpp
)
target_link_libraries(bauvox-reader PRIVATE bauvox::core bauvox::importers nlohmann_json::nlohmann_json bauvox_warnings)
set_target_properties(bauvox-reader PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
add_dependencies(bauvox bauvox-reader)

# `bauvox animate` writes MP4 (H.264) through FFmpeg's libraries (Debian's libavcodec with libx264).
# GLOBAL: the app tests read the videos back with libavformat.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET GLOBAL libavformat libavcodec libswscale libavutil)
target_link_libraries(bauvox PRIVATE PkgConfig::FFMPEG)
# The viewer exports animations through the same code (AnimationExport, VideoWriter).
target_link_libraries(bauvox_viewer PRIVATE PkgConfig::FFMPEG)
# MPI is optional: found -> `mpirun -n N bauvox animate` splits the frames over the ranks.
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
    target_link_libraries(bauvox PRIVATE MPI::MPI_C)
    # The C API only: without these, Open MPI's mpi.h drags in its deprecated C++ bindings.
    target_compile_definitions(bauvox PRIVATE BAUVOX_WITH_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
    message(STATUS "bauvox animate: MPI found, frames split over ranks")
else()
    target_compile_definitions(bauvox PRIVATE BAUVOX_WITH_MPI=0)
    message(STATUS "bauvox animate: MPI not found, single process only")
endif()
