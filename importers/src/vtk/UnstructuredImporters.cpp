// Unstructured-mesh files as volumes: the registry's importers for VTK XML unstructured and
// curvilinear grids and OpenFOAM cases (legacy .vtk comes through VtkLegacyFile.cpp), all reading
// through VtkMeshReader and resampling with resampleUnstructuredFile.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "Importers.hpp"
#include "VtkMeshReader.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/UnstructuredFile.hpp"
#include "io/Allocate.hpp"
#include "io/InputFile.hpp"
#include "io/MappedFile.hpp"
#include "unstructured/MeshSeries.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

/// The `type` of a VTK XML file's root element ("UnstructuredGrid"), or empty.
std::string xmlType(std::string_view head) {
    const std::size_t root = head.find("<VTKFile");
    if (root == std::string_view::npos) return {};
    const std::size_t end = head.find('>', root);
    const std::string_view tag = head.substr(root, end == std::string_view::npos ? std::string_view::npos : end - root);
    const std::size_t type = tag.find(" type=\"");
    if (type == std::string_view::npos) return {};
    const std::size_t start = type + 7, close = tag.find('"', start);
    if (close == std::string_view::npos) return {};
    return std::string(tag.substr(start, close - start));
}

/// The DATASET of a legacy VTK file's header ("unstructured_grid"), lower case, or empty.
std::string legacyDataset(std::string_view head) {
    std::size_t at = 0;
    while ((at = head.find("DATASET", at)) != std::string_view::npos) {
        if (at == 0 || head[at - 1] == '\n' || head[at - 1] == '\r') {
            std::size_t start = at + 7;
            while (start < head.size() && (head[start] == ' ' || head[start] == '\t')) ++start;
            std::size_t end = start;
            while (end < head.size() && head[end] != ' ' && head[end] != '\t' && head[end] != '\n' && head[end] != '\r') ++end;
            return delimited::lowerCase(head.substr(start, end - start));
        }
        ++at;
    }
    return {};
}

// VTK's readers trust the counts in a file and allocate what they say before reading. These checks
// bound every declared count by the bytes that must back it (at least one byte per value; zlib at
// most 1032:1), so a hostile header is refused here instead of exhausting memory inside VTK.

constexpr std::uint64_t kZlibMaxRatio = 1032;

/// The unsigned number at the start of @p text (after blanks), or nullopt.
std::optional<std::uint64_t> leadingCount(std::string_view text) {
    std::size_t i = 0;
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    std::uint64_t n = 0;
    std::size_t digits = 0;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
        if (n > (UINT64_MAX - 9) / 10) return UINT64_MAX;
        n = 10 * n + static_cast<std::uint64_t>(text[i++] - '0');
        ++digits;
    }
    if (digits == 0) return std::nullopt;
    return n;
}

void requireBacked(const fs::path& file, std::string_view what, std::uint64_t values, std::uint64_t available) {
    if (values > available) {
        throw FileError(file, std::string(what) + " declares " + std::to_string(values) + " values, more than the file's " +
                                  std::to_string(available) + " bytes can hold (truncated or corrupt)");
    }
}

/// What VTK will allocate for the mesh, against the memory cap.
void requireMeshFits(std::uint64_t points, std::uint64_t cells) {
    const std::uint64_t bytes = checkedMultiply(points, 48, "points") + checkedMultiply(cells, 96, "cells");
    checkAllocation(bytes, "a mesh of " + std::to_string(points) + " points and " + std::to_string(cells) + " cells");
}

void checkLegacyCounts(const fs::path& file) {
    const io::MappedFile mapped(file);
    const std::string_view text = mapped.text();
    const std::uint64_t size = text.size();
    std::uint64_t points = 0, cells = 0;
    for (std::size_t at = 0; at < text.size();) {
        const std::size_t end = std::min(text.find('\n', at), text.size());
        const std::string_view line = text.substr(at, end - at);
        auto count = [&](std::string_view key) -> std::optional<std::uint64_t> {
            if (!line.starts_with(key) || line.size() <= key.size() || line[key.size()] != ' ') return std::nullopt;
            return leadingCount(line.substr(key.size()));
        };
        if (const auto n = count("POINTS")) {
            requireBacked(file, "POINTS", checkedMultiply(*n, 3, "POINTS"), size);
            points = *n;
        } else if (const auto c = count("CELLS")) {
            requireBacked(file, "CELLS", *c, size);
            cells = *c;
            if (const auto second = leadingCount(line.substr(line.find(' ', 6) == std::string_view::npos ? line.size() : line.find(' ', 6)))) {
                requireBacked(file, "CELLS", *second, size);
            }
        } else if (const auto t = count("CELL_TYPES")) {
            requireBacked(file, "CELL_TYPES", *t, size);
        } else if (const auto d = count("POINT_DATA")) {
            requireBacked(file, "POINT_DATA", *d, size);
        } else if (const auto e = count("CELL_DATA")) {
            requireBacked(file, "CELL_DATA", *e, size);
        }
        at = end + 1;
    }
    requireMeshFits(points, cells);
}

/// The values of every `name="N"` attribute in @p text.
std::vector<std::uint64_t> attributeCounts(std::string_view text, std::string_view name) {
    std::vector<std::uint64_t> out;
    // (Built with append: GCC 12's -Wrestrict misfires on "literal" + std::string here.)
    std::string key(" ");
    key.append(name).append("=\"");
    for (std::size_t at = text.find(key); at != std::string_view::npos; at = text.find(key, at + 1)) {
        if (const auto n = leadingCount(text.substr(at + key.size(), 24))) out.push_back(*n);
    }
    return out;
}

void checkXmlCounts(const fs::path& file, int depth = 0) {
    const io::MappedFile mapped(file);
    const std::string_view text = mapped.text();
    const std::uint64_t available = text.find("compressor=") != std::string_view::npos ? checkedMultiply(text.size(), kZlibMaxRatio, "size") : text.size();
    std::uint64_t points = 0, cells = 0;
    for (const std::uint64_t n : attributeCounts(text, "NumberOfPoints")) {
        requireBacked(file, "NumberOfPoints", checkedMultiply(n, 3, "points"), available);
        points += n;
    }
    for (const std::uint64_t n : attributeCounts(text, "NumberOfCells")) {
        requireBacked(file, "NumberOfCells", n, available);
        cells += n;
    }
    requireMeshFits(points, cells);
    // Parallel files: every piece (a file beside this one) is checked the same way.
    if (depth > 0) return;
    const std::string key = "<Piece Source=\"";
    for (std::size_t at = text.find(key); at != std::string_view::npos; at = text.find(key, at + 1)) {
        const std::size_t start = at + key.size(), close = text.find('"', start);
        if (close == std::string_view::npos) break;
        const fs::path piece = file.parent_path() / std::string(text.substr(start, close - start));
        std::error_code ec;
        if (!fs::is_regular_file(piece, ec)) throw FileError(file, "piece \"" + piece.filename().string() + "\" does not exist");
        checkXmlCounts(piece, depth + 1);
    }
}

/// OpenFOAM lists start with their length: `N (` in ASCII, `N(` then bytes in binary. The mesh
/// files' first list and every field's `List<...> N` are bounded by the file's size.
void checkFoamCounts(const fs::path& caseDir) {
    std::error_code ec;
    auto check = [&](const fs::path& file, bool fieldFile) {
        if (!fs::is_regular_file(file, ec)) return;
        if (file.extension() == ".gz") return;  // compressed: VTK inflates it; not bounded here
        const io::MappedFile mapped(file);
        const std::string_view text = mapped.text();
        if (fieldFile) {
            for (std::size_t at = text.find("List<"); at != std::string_view::npos; at = text.find("List<", at + 1)) {
                const std::size_t close = text.find('>', at);
                if (close == std::string_view::npos) break;
                std::size_t i = close + 1;
                while (i < text.size() && (text[i] == ' ' || text[i] == '\n' || text[i] == '\r' || text[i] == '\t')) ++i;
                if (const auto n = leadingCount(text.substr(i, 24))) requireBacked(file, "a list", *n, text.size());
            }
            return;
        }
        // The first line after the header's closing brace that is a bare number.
        std::size_t at = text.find("FoamFile");
        at = at == std::string_view::npos ? 0 : text.find('}', at);
        for (at = at == std::string_view::npos ? 0 : at + 1; at < text.size();) {
            const std::size_t end = std::min(text.find('\n', at), text.size());
            const std::string_view line = text.substr(at, end - at);
            if (const auto n = leadingCount(line)) {
                requireBacked(file, "the list", *n, text.size());
                return;
            }
            at = end + 1;
        }
    };
    auto checkMeshAndTimes = [&](const fs::path& dir) {
        const fs::path mesh = dir / "constant" / "polyMesh";
        for (const char* name : {"points", "faces", "owner", "neighbour"}) check(mesh / name, false);
        for (const auto& entry : fs::directory_iterator(dir, ec)) {
            if (!entry.is_directory(ec) || !leadingCount(entry.path().filename().string())) continue;
            for (const auto& field : fs::directory_iterator(entry.path(), ec)) check(field.path(), true);
        }
    };
    checkMeshAndTimes(caseDir);
    // A decomposed case: each processor folder has its own mesh and time directories.
    if (detail::isDecomposedOpenFoamCase(caseDir)) {
        for (const auto& entry : fs::directory_iterator(caseDir, ec)) {
            const std::string name = entry.path().filename().string();
            if (entry.is_directory(ec) && name.starts_with("processor") && leadingCount(name.substr(9))) checkMeshAndTimes(entry.path());
        }
    }
}

detail::VtkMeshFormat formatOf(const fs::path& file) {
    if (isOpenFoamCase(file)) return detail::VtkMeshFormat::OpenFoam;
    io::InputFile in(file);
    if (in.size() == 0) throw FileError(file, "file is empty");
    const std::string head = in.head(4096);
    if (head.starts_with("# vtk DataFile Version")) {
        const std::string dataset = legacyDataset(head);
        if (dataset == "unstructured_grid") return detail::VtkMeshFormat::LegacyUnstructured;
        if (dataset == "structured_grid") return detail::VtkMeshFormat::LegacyStructured;
        throw FileError(file, "legacy VTK DATASET " + (dataset.empty() ? std::string("(none in the header)") : dataset) +
                                  " is not an unstructured or structured grid");
    }
    const std::string type = xmlType(head);
    if (type == "UnstructuredGrid") return detail::VtkMeshFormat::XmlUnstructured;
    if (type == "StructuredGrid") return detail::VtkMeshFormat::XmlStructured;
    if (type == "PUnstructuredGrid") return detail::VtkMeshFormat::XmlParallelUnstructured;
    if (type == "PStructuredGrid") return detail::VtkMeshFormat::XmlParallelStructured;
    throw FileError(file, type.empty() ? "not a VTK mesh file (legacy .vtk, .vtu, .vts, .pvtu, .pvts) or OpenFOAM case"
                                       : "VTK XML type \"" + type + "\" is not an unstructured or structured grid");
}

/// `N` from the first count line of an OpenFOAM list file, or nullopt.
std::optional<std::uint64_t> foamListCount(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return std::nullopt;
    const io::MappedFile mapped(file);
    const std::string_view text = mapped.text();
    std::size_t at = text.find("FoamFile");
    at = at == std::string_view::npos ? 0 : text.find('}', at);
    for (at = at == std::string_view::npos ? 0 : at + 1; at < text.size();) {
        const std::size_t end = std::min(text.find('\n', at), text.size());
        if (const auto n = leadingCount(text.substr(at, end - at))) return n;
        at = end + 1;
    }
    return std::nullopt;
}

std::string foamFieldClass(int components) {
    switch (components) {
    case 1: return "volScalarField";
    case 3: return "volVectorField";
    case 6: return "volSymmTensorField";
    case 9: return "volTensorField";
    default: return "vol" + std::to_string(components) + "ComponentField";
    }
}

MeshContents meshContents(const fs::path& file, const UnstructuredMesh& mesh) {
    MeshContents c;
    c.cells = mesh.cellCount();
    c.points = mesh.points.size();
    c.skippedCells = mesh.skippedCells;
    c.times = mesh.times;
    c.bounds = mesh.bounds();
    const bool foam = isOpenFoamCase(file);
    if (foam) c.faces = foamListCount(detail::openFoamControlDict(file).parent_path().parent_path() / "constant" / "polyMesh" / "faces");
    for (const UnstructuredField& f : mesh.fields) {
        MeshFieldInfo info{f.name, foam ? foamFieldClass(f.components) : (f.location == FieldLocation::Cell ? "cell_data" : "point_data"),
                           f.components, {}};
        for (std::size_t s = 0; s < f.steps.size(); ++s) {
            if (!f.steps[s].empty()) info.times.push_back(mesh.times[s]);
        }
        c.fields.push_back(std::move(info));
    }
    return c;
}

std::vector<VtkArrayInfo> fieldList(const UnstructuredMesh& mesh) {
    std::vector<VtkArrayInfo> out;
    for (const UnstructuredField& f : mesh.fields) {
        out.push_back({f.name, "float32", f.components, f.location == FieldLocation::Cell ? "cell_data" : "point_data"});
    }
    return out;
}

/// How a registered mesh format is recognised.
enum class MeshSignature {
    /// A VTK XML file whose root element has this `type`.
    XmlType,
    /// An OpenFOAM case, by its path (a folder has no bytes to sniff).
    OpenFoamPath,
    /// A VTK file-series JSON (`foo.vtu.series`).
    FileSeriesJson,
};

/// One registered format read through VTK into the unstructured resampler.
class UnstructuredImporter final : public VolumeImporter {
public:
    constexpr UnstructuredImporter(std::string_view format, std::string_view name, MeshSignature signature, std::string_view xmlType,
                                   std::span<const std::string_view> extensions)
        : format_(format), name_(name), signature_(signature), xmlType_(xmlType), extensions_(extensions) {}

    std::string_view format() const noexcept override { return format_; }
    std::string_view displayName() const noexcept override { return name_; }
    std::span<const std::string_view> extensions() const noexcept override { return extensions_; }
    std::string_view selector() const noexcept override { return "array"; }
    std::string_view library() const noexcept override { return "the VTK library"; }
    bool readsMeshes() const noexcept override { return true; }
    bool sniff(std::string_view head) const noexcept override {
        switch (signature_) {
        case MeshSignature::OpenFoamPath: return head.find("FoamFile") != std::string_view::npos && head.find("controlDict") != std::string_view::npos;
        case MeshSignature::FileSeriesJson: return detail::isFileSeriesHead(head);
        case MeshSignature::XmlType:
            try {
                return xmlType(head) == xmlType_;
            } catch (...) {
                return false;
            }
        }
        return false;
    }
    bool recognises(const fs::path& file, std::string_view head) const noexcept override {
        // An OpenFOAM case is found by its path (claimsPath); the controlDict alone is no volume.
        if (signature_ == MeshSignature::OpenFoamPath) return false;
        (void)file;
        return sniff(head);
    }
    bool claimsPath(const fs::path& path) const noexcept override { return signature_ == MeshSignature::OpenFoamPath && isOpenFoamCase(path); }
    std::string_view signatureDescription() const noexcept override {
        switch (signature_) {
        case MeshSignature::OpenFoamPath: return "is not beside an OpenFOAM case's system/controlDict";
        case MeshSignature::FileSeriesJson: return "is not a JSON object with \"file-series-version\"";
        case MeshSignature::XmlType: return "is not a VTK XML file of this grid type";
        }
        return {};
    }
    std::shared_ptr<Volume> read(const fs::path& file, const VolumeReadOptions& options) const override {
        return readUnstructuredVolume(file, detail::unstructuredVolumeOptions(file, options));
    }
    VolumeFileContents contents(const fs::path& file) const override {
        return detail::unstructuredContents(file);
    }

private:
    std::string_view format_, name_;
    MeshSignature signature_;
    std::string_view xmlType_;
    std::span<const std::string_view> extensions_;
};

constexpr std::array<std::string_view, 1> kVtu{".vtu"}, kVts{".vts"}, kPvtu{".pvtu"}, kPvts{".pvts"};
constexpr std::array<std::string_view, 2> kFoam{".foam", ".openfoam"};
constexpr std::array<std::string_view, 1> kPvd{".pvd"}, kSeries{".series"};

}  // namespace

bool isOpenFoamCase(const fs::path& path) noexcept {
    std::error_code ec;
    if (fs::is_directory(path, ec)) return fs::is_regular_file(path / "system" / "controlDict", ec);
    if (path.filename() == "controlDict") return fs::is_regular_file(path, ec) && path.parent_path().filename() == "system";
    const std::string ext = delimited::lowerCase(path.extension().string());
    return (ext == ".foam" || ext == ".openfoam") && fs::is_regular_file(path.parent_path() / "system" / "controlDict", ec);
}

UnstructuredMesh readUnstructuredMesh(const fs::path& file, const UnstructuredReadOptions& options) {
    return io::namingLimits(file, [&] {
        std::error_code ec;
        if (!fs::exists(file, ec)) throw FileError(file, "no such file");
        // A series' index goes to the reader process with its entries (one child for them all).
        if (const auto series = detail::meshSeriesFormat(file)) {
            switch (*series) {
            case detail::MeshSeriesFormat::ParaViewCollection: return detail::readVtkMesh(file, detail::VtkMeshFormat::ParaViewCollection, options);
            case detail::MeshSeriesFormat::FileSeriesJson: return detail::readVtkMesh(file, detail::VtkMeshFormat::FileSeries, options);
            }
        }
        const detail::VtkMeshFormat format = formatOf(file);
        switch (format) {
        case detail::VtkMeshFormat::LegacyUnstructured:
        case detail::VtkMeshFormat::LegacyStructured: checkLegacyCounts(file); break;
        case detail::VtkMeshFormat::XmlUnstructured:
        case detail::VtkMeshFormat::XmlStructured:
        case detail::VtkMeshFormat::XmlParallelUnstructured:
        case detail::VtkMeshFormat::XmlParallelStructured: checkXmlCounts(file); break;
        case detail::VtkMeshFormat::OpenFoam: checkFoamCounts(detail::openFoamControlDict(file).parent_path().parent_path()); break;
        // (formatOf names no series: they are dispatched above, their entries checked one by one.)
        case detail::VtkMeshFormat::ParaViewCollection:
        case detail::VtkMeshFormat::FileSeries: break;
        }
        return detail::readVtkMesh(file, format, options);
    });
}

std::shared_ptr<Volume> readUnstructuredVolume(const fs::path& file, const UnstructuredVolumeOptions& options) {
    return io::namingLimits(file, [&] {
        const auto scaled = [&](double from, double to) -> ProgressCallback {
            if (!options.progress) return {};
            return [&options, from, to](double f, std::string_view stage) { return options.progress(from + (to - from) * f, stage); };
        };
        const UnstructuredMesh mesh = readUnstructuredMesh(file, {.timeStep = options.timeStep, .progress = scaled(0.0, 0.4)});
        UnstructuredResampleOptions resample;
        resample.field = options.field;
        resample.interpolation = options.interpolation;
        resample.spacing = options.spacing;
        resample.samplesAlongLongestAxis = options.samplesAlongLongestAxis;
        resample.box = options.box;
        resample.progress = scaled(0.4, 1.0);
        return resampleUnstructuredFile(file, mesh, resample).volume;
    });
}

namespace detail {

VolumeFileContents unstructuredContents(const fs::path& file) {
    VolumeFileContents c;
    const UnstructuredMesh mesh = readUnstructuredMesh(file);
    c.arrays = fieldList(mesh);
    c.mesh = meshContents(file, mesh);
    return c;
}

bool isLegacyUnstructuredGrid(const fs::path& file) {
    io::InputFile in(file);
    const std::string head = in.head(4096);
    return head.starts_with("# vtk DataFile Version") && legacyDataset(head) == "unstructured_grid";
}

UnstructuredVolumeOptions unstructuredVolumeOptions(const fs::path& file, const VolumeReadOptions& options) {
    UnstructuredVolumeOptions out;
    out.field = options.grid;
    out.timeStep = options.timeStep;
    out.spacing = options.spacing;
    out.box = options.box;
    if (!options.interpolation.empty()) {
        out.interpolation = cellInterpolationFromName(options.interpolation);
        if (!out.interpolation) throw FileError(file, "interpolation is cell or point, got \"" + options.interpolation + "\"");
    }
    out.progress = options.progress;
    return out;
}

const VolumeImporter& vtuImporter() {
    static const UnstructuredImporter importer("vtu", "VTK XML UnstructuredGrid", MeshSignature::XmlType, "UnstructuredGrid", kVtu);
    return importer;
}
const VolumeImporter& vtsImporter() {
    static const UnstructuredImporter importer("vts", "VTK XML StructuredGrid", MeshSignature::XmlType, "StructuredGrid", kVts);
    return importer;
}
const VolumeImporter& pvtuImporter() {
    static const UnstructuredImporter importer("pvtu", "VTK XML PUnstructuredGrid", MeshSignature::XmlType, "PUnstructuredGrid", kPvtu);
    return importer;
}
const VolumeImporter& pvtsImporter() {
    static const UnstructuredImporter importer("pvts", "VTK XML PStructuredGrid", MeshSignature::XmlType, "PStructuredGrid", kPvts);
    return importer;
}
const VolumeImporter& openFoamImporter() {
    static const UnstructuredImporter importer("openfoam", "OpenFOAM case", MeshSignature::OpenFoamPath, "", kFoam);
    return importer;
}
const VolumeImporter& pvdImporter() {
    static const UnstructuredImporter importer("pvd", "ParaView data collection", MeshSignature::XmlType, "Collection", kPvd);
    return importer;
}
const VolumeImporter& meshSeriesImporter() {
    static const UnstructuredImporter importer("vtk-series", "VTK file series", MeshSignature::FileSeriesJson, "", kSeries);
    return importer;
}

}  // namespace detail

}  // namespace bauvox::importers
