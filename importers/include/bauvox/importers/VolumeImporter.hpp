#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Volume.hpp"
#include "bauvox/importers/Hdf5File.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/importers/VtkFile.hpp"

namespace bauvox::importers {

/// Options common to every volume importer; each importer maps them onto its own options struct
/// (VdbReadOptions, Hdf5ReadOptions, VtkReadOptions, ...).
struct VolumeReadOptions {
    /// The part of the file to read: grid (OpenVDB), dataset path (HDF5) or point-data array
    /// (VTK). Empty: the file's first (each format's documentation says which that is).
    std::string grid;
    /// Read only this time step (the volume then has one step); nullopt: every step.
    std::optional<std::size_t> timeStep;
    /// Called with the fraction done; returning false cancels (the read throws Cancelled).
    ProgressCallback progress;
    /// Meshes resampled to a grid (unstructured, curvilinear, OpenFOAM): the sample spacing; 0
    /// chooses it from the cells (UnstructuredResampleOptions).
    double spacing = 0.0;
    /// Meshes: "cell" or "point"; empty: by where the field's values sit.
    std::string interpolation{};
    /// Meshes: the box sampled, in the file's coordinates; nullopt: the mesh's bounds.
    std::optional<Box3> box{};
    /// Fluent CFF: only the cells of these cell zones (by name); empty: every cell.
    std::vector<std::string> zones{};
};

/// One cell zone of a mesh file (Fluent CFF's /meshes/1/cells/zoneTopology), for `bauvox info`.
struct CellZoneInfo {
    std::string name;
    /// The solver's zone id.
    std::int64_t id = 0;
    std::uint64_t cells = 0;
};

/// One field of a mesh file, for `bauvox info`.
struct MeshFieldInfo {
    std::string name;
    /// OpenFOAM: "volScalarField", "volVectorField", ...; VTK: "cell_data" or "point_data".
    std::string fieldClass;
    int components = 1;
    /// The times at which the field has values.
    std::vector<double> times;
};

/// What a mesh file (unstructured, curvilinear, OpenFOAM) holds before resampling.
struct MeshContents {
    std::uint64_t cells = 0;
    std::uint64_t points = 0;
    /// OpenFOAM: the mesh's faces (constant/polyMesh/faces); nullopt for VTK files.
    std::optional<std::uint64_t> faces;
    /// Lower-dimensional cells skipped (triangles, quads, lines, vertices).
    std::uint64_t skippedCells = 0;
    std::vector<double> times;
    std::vector<MeshFieldInfo> fields;
    /// The box around the mesh's points, in its own coordinates.
    Box3 bounds;
};

/// What a volume file holds besides its default volume, for `bauvox info`: the list a user picks
/// from with `--grid`, `--dataset` or `--array`. Only the member of the file's format is filled.
struct VolumeFileContents {
    /// OpenVDB: every grid.
    std::vector<VdbGridInfo> grids;
    /// HDF5: every group and dataset, and the numbered series found.
    std::optional<Hdf5Tree> hdf5;
    /// VTK legacy and XML: the point-data arrays; Fluent CFF: the cell fields.
    std::vector<VtkArrayInfo> arrays;
    /// Meshes: cells, points, times and fields.
    std::optional<MeshContents> mesh;
    /// Fluent CFF: the cell zones (a case without zone topology: one zone of every cell).
    std::vector<CellZoneInfo> zones;
    /// False when the file holds nothing readable as a volume by default (an HDF5 file without a
    /// 1-D to 4-D numeric dataset of more than one sample per axis used).
    bool hasDefaultVolume = true;
};

/// One volume file format: recognised by its signature (magic bytes) first and its file extension
/// second, read with the common options. Implementations are stateless singletons registered in
/// volumeImporters().
class VolumeImporter {
public:
    virtual ~VolumeImporter() = default;

    /// Stable short name, used as `"format"` by `bauvox info --json` ("nrrd", "vti", "hdf5").
    virtual std::string_view format() const noexcept = 0;
    /// Human-readable name for messages ("NRRD", "VTK XML ImageData").
    virtual std::string_view displayName() const noexcept = 0;
    /// Lower-case file extensions with their dot (".nrrd", ".nhdr").
    virtual std::span<const std::string_view> extensions() const noexcept = 0;
    /// The name of the option that picks a part of a file ("grid", "dataset", "array"), or empty
    /// when the format holds one volume.
    virtual std::string_view selector() const noexcept { return {}; }
    /// True if @p head, the first bytes of a file (up to 4 KiB), carries this format's signature.
    virtual bool sniff(std::string_view head) const noexcept = 0;
    /// Whether this importer reads @p file, given its first bytes @p head: sniff(head) unless the
    /// format must look inside (a Fluent CFF file is an HDF5 file of a known structure).
    virtual bool recognises(const std::filesystem::path& file, std::string_view head) const noexcept {
        (void)file;
        return sniff(head);
    }
    /// Whether this importer reads @p path by its name alone, before any byte is read: a
    /// directory or a marker file (an OpenFOAM case). Checked before the signatures.
    virtual bool claimsPath(const std::filesystem::path& path) const noexcept {
        (void)path;
        return false;
    }
    /// The library that parses the file, for the error when it crashes ("the HDF5 library");
    /// empty: bauvox's own parser.
    virtual std::string_view library() const noexcept { return {}; }
    /// False for formats without a signature (raw data): these are chosen by extension alone.
    virtual bool hasSignature() const noexcept { return true; }
    /// True when the format's files can be meshes resampled onto a grid, so the mesh options of
    /// VolumeReadOptions (spacing, interpolation, box) apply to them.
    virtual bool readsMeshes() const noexcept { return false; }
    /// What the signature is, for the error on a file whose extension claims the format but whose
    /// bytes do not ("does not start with \"NRRD000\"").
    virtual std::string_view signatureDescription() const noexcept = 0;

    /// Reads the volume @p options select. @throws FileError naming the file and what is wrong;
    /// Cancelled when the progress callback says so.
    virtual std::shared_ptr<Volume> read(const std::filesystem::path& file, const VolumeReadOptions& options) const = 0;
    /// Lists what the file holds without reading the voxels (where the format allows).
    /// @throws FileError.
    virtual VolumeFileContents contents(const std::filesystem::path& file) const {
        (void)file;
        return {};
    }
};

/// Every registered importer, in sniffing order.
std::span<const VolumeImporter* const> volumeImporters();

/// The importer for @p file: the first whose signature matches the file's first bytes, else the
/// one registered for its extension. nullptr when neither matches (not a volume file).
/// @throws FileError if the file is missing or empty, or its extension names a format whose
///         signature its bytes lack ("not a NRRD file: does not start with ...").
const VolumeImporter* findVolumeImporter(const std::filesystem::path& file);

/// findVolumeImporter, but an unsupported file is an error listing the supported extensions.
/// @throws FileError.
const VolumeImporter& volumeImporterFor(const std::filesystem::path& file);

/// The supported volume extensions, comma-separated (for messages and help texts).
std::string supportedVolumeExtensions();

}  // namespace bauvox::importers
