#pragma once

// The importers' reads as reader-process jobs: each public entry point (readVolume,
// importMeasurement, loadMesh) sends its call here when readsInReaderProcess(); VTK's mesh
// readers send theirs whenever a reader executable is known (readVtkMesh).

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Mesh.hpp"
#include "bauvox/importers/MeasurementImport.hpp"
#include "bauvox/importers/MeshImporter.hpp"
#include "bauvox/importers/ReaderProtocol.hpp"
#include "bauvox/importers/SceneLoader.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/importers/VolumeImporter.hpp"
#include "../vtk/VtkMeshReader.hpp"

namespace bauvox::importers::detail {

using reader::MessageReader;
using reader::MessageWriter;
using reader::ReaderChannel;
using reader::ReaderJob;
using reader::ReplyStream;

std::shared_ptr<Volume> readVolumeInReader(const std::filesystem::path& file, const VolumeReadOptions& options);
MeasurementImport importMeasurementInReader(const std::filesystem::path& file, const MeasurementImportOptions& options);
Mesh loadMeshInReader(const std::filesystem::path& file, const MeshImportOptions& options);
/// readVtkMesh's read in a reader process (the job "unstructured-mesh"). @throws FileError naming
/// the file (a crash: "the VTK library crashed while reading it"); Cancelled.
UnstructuredMesh readVtkMeshInReader(const std::filesystem::path& file, VtkMeshFormat format, const UnstructuredReadOptions& options);

/// A scene layer's OpenVDB grid as the sparse-grid rule keeps it (keepsOnlyAsBricks on
/// vdbGridShape: bricks from readVdbBricked, else the dense readVolume), read in this process
/// (SceneLoader.cpp).
LayerGrid readVdbLayerGrid(const std::filesystem::path& file, const VdbReadOptions& options);
/// readVdbLayerGrid in a reader process (the job "vdb-layer-grid": the shape is looked at and the
/// grid read by one child). @throws FileError naming the file; Cancelled.
LayerGrid readVdbLayerGridInReader(const std::filesystem::path& file, const VdbReadOptions& options);

/// A bricked volume as a result: @p lead's fields, then dims, scalar type, writeGridPlacement's
/// fields, the uniform values and the counts in the header; then the page table and each stored
/// brick (in stored order) as bulk bytes.
void sendBricks(ReaderChannel& reply, const BrickedVolume& bricks, const MessageWriter& lead = {});
/// The other end of sendBricks (the caller has read the lead's fields): the page table is checked (every stored index once, every uniform
/// index known) and the bricks rebuilt with setBrick / setUniformBrick, under this process's cap.
/// @throws MalformedMessage; LimitError.
std::shared_ptr<BrickedVolume> receiveBricks(ReplyStream& reply);

/// The job "survey" (FileSurvey.cpp): classifies the file and lists its parts in the child.
void surveyJob(const std::filesystem::path& file, MessageReader& request, ReaderChannel& reply);

/// Adds the jobs above to the reader process's table.
void addImporterJobs(std::map<std::string, ReaderJob, std::less<>>& table);

/// A volume as a result: @p lead's fields and the volume's header (writeVolumeHeader), then each
/// step's voxels as bulk bytes.
void sendVolume(ReaderChannel& reply, const Volume& volume, const MessageWriter& lead = {});
/// The other end of sendVolume (the caller has read the lead's fields): the voxels go straight from
/// the pipe into the new volume's buffers.
std::shared_ptr<Volume> receiveVolume(ReplyStream& reply);

}  // namespace bauvox::importers::detail
