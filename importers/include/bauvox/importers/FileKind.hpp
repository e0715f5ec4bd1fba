#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bauvox/core/Error.hpp"

namespace bauvox::importers {

/// What bauvox can make of a file: the three things the viewer's import dialog offers.
enum class FileUse : unsigned {
    /// Read as a volume (VolumeImporter).
    Volume = 1u << 0,
    /// A measurement turned into a volume (importMeasurement).
    Measurement = 1u << 1,
    /// A building model (loadMesh).
    BuildingModel = 1u << 2,
};

/// Every kind of file bauvox reads. Each has one entry in fileKinds(); a `switch` over it lists
/// every enumerator (no `default:`), so a new kind that `bauvox info` cannot describe does not
/// compile.
enum class FileKindId {
    /// A georadar survey: JSON holding "bauvox_gpr_survey" (GprSurvey.hpp).
    GprSurvey,
    /// gprMax output: HDF5 with a root attribute "gprMax" or a /rxs group (GprMaxFile.hpp).
    GprMax,
    /// A GSSI .DZT georadar profile (DztFile.hpp).
    Dzt,
    /// A volume file one of volumeImporters() reads.
    Volume,
    /// A sensor-grid result (.res .ill .da .csv) with its sensor points file (SensorGrid.hpp).
    SensorGrid,
    /// A point cloud (PointCloudReader.hpp): PCD, LAS, text, and PLY without faces.
    PointCloud,
    /// A PLY file with faces: a building model whose vertices can also be resampled as points.
    PlyMesh,
    /// Any other model Assimp reads (IFC, OBJ, glTF, STL, ...).
    BuildingModel,
};

/// One kind of file: how it is recognised and what it can become.
struct FileKind {
    FileKindId id;
    /// Stable short name, `"kind"` in `bauvox info --json` ("gpr-survey", "gpr-profile", "volume",
    /// "points", "mesh"); kinds that info describes alike share it (DZT and gprMax profiles).
    std::string_view name;
    /// For messages and file dialogs ("GSSI DZT georadar profile").
    std::string_view label;
    /// What importing the file does unless the user asks for another of its uses.
    FileUse primaryUse;
    /// Every use the file allows (FileUse bits): gprMax output is also an HDF5 volume, a PLY mesh's
    /// vertices are also a point cloud.
    unsigned uses;
    /// Lower-case extensions with their dot, for file dialog filters (".dzt"); a kind recognised
    /// by content lists the extensions it usually has.
    std::vector<std::string> (*extensions)();
    /// Whether @p file, whose first bytes are @p head (up to 4 KiB), is of this kind; cheap (no
    /// full read). May throw FileError for a file that claims the kind but is broken.
    bool (*recognises)(const std::filesystem::path& file, std::string_view head);

    /// True if the file allows @p use.
    bool allows(FileUse use) const noexcept { return (uses & static_cast<unsigned>(use)) != 0; }
};

/// Every kind, in the order classifyFile tries them (content-recognised kinds before the
/// extension-recognised kinds that would also claim their files).
std::span<const FileKind> fileKinds();

/// The entry of @p id in fileKinds().
const FileKind& fileKind(FileKindId id);

/// The kind of @p file: the first of fileKinds() that recognises it, nullptr when none does.
/// @throws FileError when the file is missing or empty, or its extension names a format whose
///         signature its bytes lack.
const FileKind* classifyFile(const std::filesystem::path& file);

/// classifyFile, but a file of no kind is an error listing what bauvox reads. @throws FileError.
const FileKind& fileKindOf(const std::filesystem::path& file);

/// The error fileKindOf throws for @p file, which no kind recognises (a folder, or what bauvox reads).
FileError noKindError(const std::filesystem::path& file);

/// The extensions of every kind that allows @p use, each once, in registry order ("*.ext" is the
/// caller's business).
std::vector<std::string> extensionsFor(FileUse use);

/// Whether importing @p file, of kind @p kind, as @p use resamples it onto a grid box the user may
/// choose (`bauvox import --box` / `--room`, the import dialog's "Grid box"): point clouds, PLY
/// meshes' vertices and sensor grids as measurements; volume files whose importer reads meshes
/// (unstructured, curvilinear, OpenFOAM, Fluent). A georadar survey's grid follows its lines.
/// @throws FileError as findVolumeImporter does.
bool takesGridBox(const FileKind& kind, FileUse use, const std::filesystem::path& file);

/// What bauvox reads, for error messages: "volumes: .vdb, .h5, ...; point clouds: ...".
std::string describeReadableFiles();

}  // namespace bauvox::importers
