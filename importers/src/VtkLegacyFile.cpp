#include <array>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "Importers.hpp"
#include "VtkCommon.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/VtkFile.hpp"
#include "io/Allocate.hpp"
#include "io/MappedFile.hpp"
#include "io/Resample.hpp"
#include "io/TextParsing.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;
using namespace io;

namespace {

constexpr std::string_view kMagic = "# vtk DataFile Version";

std::optional<SampleType> legacyType(std::string_view name) {
    static const std::map<std::string, SampleType, std::less<>> types{
        {"bit", SampleType::Bit},          {"unsigned_char", SampleType::UInt8}, {"char", SampleType::Int8},
        {"signed_char", SampleType::Int8}, {"unsigned_short", SampleType::UInt16}, {"short", SampleType::Int16},
        {"unsigned_int", SampleType::UInt32}, {"int", SampleType::Int32},
        // VTK writes `long` for its 64-bit (LP64) vtkLongArray.
        {"unsigned_long", SampleType::UInt64}, {"long", SampleType::Int64},
        {"vtktypeuint64", SampleType::UInt64}, {"vtktypeint64", SampleType::Int64},
        {"vtkidtype", SampleType::Int64},  {"float", SampleType::Float32}, {"double", SampleType::Float64},
        {"vtktypeuint32", SampleType::UInt32}, {"vtktypeint32", SampleType::Int32},
        {"vtktypeuint16", SampleType::UInt16}, {"vtktypeint16", SampleType::Int16},
        {"vtktypeuint8", SampleType::UInt8}, {"vtktypeint8", SampleType::Int8},
        {"vtktypefloat32", SampleType::Float32}, {"vtktypefloat64", SampleType::Float64},
    };
    const auto it = types.find(delimited::lowerCase(name));
    if (it == types.end()) return std::nullopt;
    return it->second;
}

/// VTK escapes special characters in names as %XX.
std::string decodeName(std::string_view name) {
    std::string out;
    for (std::size_t i = 0; i < name.size(); ++i) {
        if (name[i] == '%' && i + 2 < name.size() && std::isxdigit(static_cast<unsigned char>(name[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(name[i + 2]))) {
            out += static_cast<char>(std::stoi(std::string(name.substr(i + 1, 2)), nullptr, 16));
            i += 2;
        } else {
            out += name[i];
        }
    }
    return out;
}

/// Where an array's values lie in the file.
struct DataRef {
    SampleType type = SampleType::Float32;
    std::uint64_t values = 0;  ///< tuples * components
    std::size_t start = 0;     ///< byte offset (binary) or text position of the first token (ASCII)
};

struct LegacyArray {
    VtkArrayInfo info;
    DataRef data;
    std::uint64_t tuples = 0;
};

/// The structure of a legacy file: its geometry and where each point-data array is.
struct LegacyFile {
    bool binary = false;
    std::string dataset;
    std::optional<Dims3> dims;
    glm::dvec3 origin{0.0};
    glm::dvec3 spacing{1.0};
    std::optional<DataRef> points;
    std::array<std::optional<DataRef>, 3> axes;  ///< RECTILINEAR_GRID coordinates
    std::optional<std::uint64_t> pointCount;
    std::vector<LegacyArray> pointArrays;
    std::optional<std::size_t> firstScalars;
    bool hasCellData = false;
};

class LegacyParser {
public:
    enum class Section { Dataset, Points, Cells };

    LegacyParser(const fs::path& file, std::string_view text) : file_(file), text_(text), tokens_(text) {}

    LegacyFile parse() {
        if (!text_.starts_with(kMagic)) throw FileError(file_, "not a legacy VTK file: it does not start with " + quoteForMessage(std::string(kMagic)));
        tokens_.restOfLine();
        tokens_.restOfLine();  // title
        // Blank lines may follow the title (as in VTK's own old data files).
        const std::string mode = delimited::lowerCase(tokens_.next());
        tokens_.restOfLine();
        if (mode == "binary") vtk_.binary = true;
        else if (mode != "ascii") throw FileError(file_, "line 3 must be ASCII or BINARY, got " + quoteForMessage(mode));
        Section section = Section::Dataset;
        while (true) {
            const auto line = nextLine();
            if (!line) break;
            const std::vector<std::string_view>& w = *line;
            const std::string key = delimited::lowerCase(w[0]);
            if (key == "dataset") {
                need(w, 2, "DATASET type");
                vtk_.dataset = delimited::lowerCase(w[1]);
                if (vtk_.dataset != "structured_points" && vtk_.dataset != "structured_grid" && vtk_.dataset != "rectilinear_grid") {
                    throw FileError(file_, "DATASET " + escapeForMessage(w[1]) +
                                               " is not a grid bauvox reads (STRUCTURED_POINTS, STRUCTURED_GRID, RECTILINEAR_GRID, UNSTRUCTURED_GRID)");
                }
            } else if (key == "dimensions") {
                need(w, 4, "DIMENSIONS nx ny nz");
                Dims3 d{};
                for (int a = 0; a < 3; ++a) {
                    d[static_cast<std::size_t>(a)] = parseCount(file_, "DIMENSIONS", w[static_cast<std::size_t>(a) + 1]);
                    if (d[static_cast<std::size_t>(a)] == 0) throw FileError(file_, "DIMENSIONS: a dimension is 0");
                }
                vtk_.dims = d;
            } else if (key == "origin") {
                need(w, 4, "ORIGIN x y z");
                for (int a = 0; a < 3; ++a) vtk_.origin[a] = parseFinite(file_, "ORIGIN", w[static_cast<std::size_t>(a) + 1]);
            } else if (key == "spacing" || key == "aspect_ratio") {
                need(w, 4, "SPACING sx sy sz");
                for (int a = 0; a < 3; ++a) vtk_.spacing[a] = parseFinite(file_, "SPACING", w[static_cast<std::size_t>(a) + 1]);
            } else if (key == "points") {
                need(w, 3, "POINTS n type");
                const std::uint64_t n = parseCount(file_, "POINTS", w[1]);
                vtk_.points = dataRef(w[2], checkedMultiply(n, 3, "POINTS"), "POINTS");
            } else if (key == "x_coordinates" || key == "y_coordinates" || key == "z_coordinates") {
                need(w, 3, "X_COORDINATES n type");
                const std::size_t axis = static_cast<std::size_t>(key[0] - 'x');
                vtk_.axes[axis] = dataRef(w[2], parseCount(file_, w[0], w[1]), std::string(w[0]));
            } else if (key == "point_data") {
                need(w, 2, "POINT_DATA n");
                vtk_.pointCount = parseCount(file_, "POINT_DATA", w[1]);
                section = Section::Points;
            } else if (key == "cell_data") {
                need(w, 2, "CELL_DATA n");
                cellCount_ = parseCount(file_, "CELL_DATA", w[1]);
                vtk_.hasCellData = true;
                section = Section::Cells;
            } else if (key == "metadata") {
                skipMetadata();
            } else if (key == "field") {
                need(w, 3, "FIELD name count");
                const std::uint64_t arrays = parseCount(file_, "FIELD", w[2]);
                for (std::uint64_t a = 0; a < arrays; ++a) {
                    const auto arrayLine = nextLine();
                    if (!arrayLine) throw FileError(file_, "truncated: FIELD " + std::string(w[1]) + " ends after " + std::to_string(a) + " arrays");
                    const auto& f = *arrayLine;
                    if (delimited::lowerCase(f[0]) == "null_array") continue;
                    if (delimited::lowerCase(f[0]) == "metadata") {
                        skipMetadata();
                        --a;
                        continue;
                    }
                    need(f, 4, "field array: name components tuples type");
                    const std::uint64_t comps = parseCount(file_, "field array components", f[1]);
                    const std::uint64_t tuples = parseCount(file_, "field array tuples", f[2]);
                    if (comps == 0 || comps > 1024) throw FileError(file_, "field array " + quoteForMessage(f[0]) + ": " + std::to_string(comps) + " components");
                    addArray(section == Section::Points, decodeName(f[0]), f[3], static_cast<int>(comps), tuples, "field");
                }
            } else if (section == Section::Dataset) {
                throw FileError(file_, "unexpected " + quoteForMessage(w[0]) + " in the dataset header");
            } else if (key == "scalars") {
                need(w, 3, "SCALARS name type [components]");
                std::uint64_t comps = 1;
                if (w.size() >= 4) comps = parseCount(file_, "SCALARS components", w[3]);
                if (comps < 1 || comps > 4) throw FileError(file_, "SCALARS " + quoteForMessage(w[1]) + ": " + std::to_string(comps) + " components (1 to 4)");
                // The optional LOOKUP_TABLE line names the table; its data is elsewhere.
                const std::size_t mark = tokens_.position();
                const auto next = nextLine();
                if (!(next && delimited::lowerCase((*next)[0]) == "lookup_table" && next->size() == 2)) tokens_.seek(mark);
                if (section == Section::Points && !vtk_.firstScalars) vtk_.firstScalars = vtk_.pointArrays.size();
                addArray(section == Section::Points, decodeName(w[1]), w[2], static_cast<int>(comps), sectionCount(section), "scalars");
            } else if (key == "vectors" || key == "normals") {
                need(w, 3, "VECTORS name type");
                addArray(section == Section::Points, decodeName(w[1]), w[2], 3, sectionCount(section), key);
            } else if (key == "tensors" || key == "tensors6") {
                need(w, 3, "TENSORS name type");
                addArray(section == Section::Points, decodeName(w[1]), w[2], key == "tensors" ? 9 : 6, sectionCount(section), "tensors");
            } else if (key == "texture_coordinates") {
                need(w, 4, "TEXTURE_COORDINATES name dim type");
                const std::uint64_t dim = parseCount(file_, "TEXTURE_COORDINATES dim", w[2]);
                if (dim < 1 || dim > 3) throw FileError(file_, "TEXTURE_COORDINATES: dimension " + std::to_string(dim));
                addArray(section == Section::Points, decodeName(w[1]), w[3], static_cast<int>(dim), sectionCount(section), "texture_coordinates");
            } else if (key == "color_scalars") {
                need(w, 3, "COLOR_SCALARS name components");
                const std::uint64_t comps = parseCount(file_, "COLOR_SCALARS components", w[2]);
                if (comps < 1 || comps > 4) throw FileError(file_, "COLOR_SCALARS: " + std::to_string(comps) + " components");
                // Binary colour scalars are bytes, ASCII ones floats in [0, 1].
                addArray(section == Section::Points, decodeName(w[1]), vtk_.binary ? "unsigned_char" : "float",
                         static_cast<int>(comps), sectionCount(section), "color_scalars");
            } else if (key == "lookup_table") {
                need(w, 3, "LOOKUP_TABLE name size");
                const std::uint64_t size = parseCount(file_, "LOOKUP_TABLE size", w[2]);
                // dataRef skips the table's data itself (skipping it again read past the next section).
                dataRef(vtk_.binary ? "unsigned_char" : "float", checkedMultiply(size, 4, "LOOKUP_TABLE"), "LOOKUP_TABLE");
            } else if (key == "global_ids" || key == "pedigree_ids") {
                need(w, 3, "GLOBAL_IDS name type");
                addArray(false, decodeName(w[1]), w[2], 1, sectionCount(section), key);
            } else {
                throw FileError(file_, "unsupported keyword " + quoteForMessage(w[0]));
            }
        }
        if (vtk_.dataset.empty()) throw FileError(file_, "no DATASET line");
        return vtk_;
    }

private:
    /// The words of the next non-empty line; nullopt at the end of the file.
    std::optional<std::vector<std::string_view>> nextLine() {
        while (!tokens_.atEnd()) {
            auto words = splitWords(tokens_.restOfLine());
            if (!words.empty()) return words;
        }
        return std::nullopt;
    }

    void need(const std::vector<std::string_view>& w, std::size_t n, const char* form) {
        if (w.size() < n) throw FileError(file_, "expected " + quoteForMessage(std::string(form)) + ", got " + quoteForMessage(std::string(w[0])));
    }

    std::uint64_t sectionCount(Section section) const {
        return section == Section::Points ? vtk_.pointCount.value_or(0) : cellCount_;
    }

    DataRef dataRef(std::string_view typeName, std::uint64_t values, const std::string& what) {
        const auto type = legacyType(typeName);
        if (!type) throw FileError(file_, what + ": data type " + quoteForMessage(typeName) + " is not supported");
        DataRef ref{*type, values, tokens_.position()};
        skipData(ref, what);
        return ref;
    }

    void skipData(const DataRef& ref, const std::string& what = "data") {
        if (vtk_.binary) {
            const std::uint64_t bytes = sourceByteCount(ref.type, ref.values);
            if (ref.start > text_.size() || bytes > text_.size() - ref.start) {
                throw FileError(file_, "truncated: " + what + " needs " + std::to_string(bytes) + " bytes at offset " +
                                           std::to_string(ref.start) + ", the file has " + std::to_string(text_.size()));
            }
            tokens_.seek(ref.start + static_cast<std::size_t>(bytes));
        } else {
            for (std::uint64_t i = 0; i < ref.values; ++i) {
                if (tokens_.next().empty()) {
                    throw FileError(file_, "truncated: " + what + " ends after " + std::to_string(i) + " of " +
                                               std::to_string(ref.values) + " values");
                }
            }
        }
    }

    void addArray(bool pointData, const std::string& name, std::string_view typeName, int components, std::uint64_t tuples,
                  const std::string& kind) {
        const DataRef ref = dataRef(typeName, checkedMultiply(tuples, static_cast<std::uint64_t>(components), name), "array " + quoteForMessage(name));
        if (!pointData) return;
        LegacyArray a;
        a.info = {name, std::string(sampleTypeName(ref.type)), components, kind};
        a.data = ref;
        a.tuples = tuples;
        vtk_.pointArrays.push_back(std::move(a));
    }

    void skipMetadata() {
        // METADATA blocks (VTK 8+) end with an empty line (atEnd() would skip it: not used here).
        while (tokens_.position() < text_.size()) {
            const std::size_t mark = tokens_.position();
            const std::string_view line = tokens_.restOfLine();
            if (trim(line).empty() && mark != tokens_.position()) break;
        }
    }

    fs::path file_;
    std::string_view text_;
    TokenReader tokens_;
    LegacyFile vtk_;
    std::uint64_t cellCount_ = 0;
};

/// Decodes @p ref's values into @p out (count values of volumeTypeFor(type)), unconverted.
void decodeDirect(const fs::path& file, std::string_view text, bool binary, const DataRef& ref, const std::string& what,
                  std::span<std::byte> out) {
    if (binary) {
        SampleSink sink(file, ref.type, Endian::Big, out, ref.values);
        sink.append(std::as_bytes(std::span(text.data() + ref.start, static_cast<std::size_t>(sourceByteCount(ref.type, ref.values)))));
    } else {
        TokenReader tokens(text, ref.start);
        parseAsciiSamples(file, what, tokens, volumeTypeFor(ref.type), out, ref.values);
    }
}

/// One double per tuple: the magnitude or one component.
std::vector<double> decodeReduced(const fs::path& file, std::string_view text, bool binary, const DataRef& ref,
                                  int components, int component, const std::string& what) {
    const std::uint64_t tuples = ref.values / static_cast<std::uint64_t>(components);
    io::namingLimits(file, [&] { checkAllocation(checkedMultiply(tuples, sizeof(double), what), what); });
    std::vector<double> out(static_cast<std::size_t>(tuples));
    detail::TupleReducer reducer(components, component, out);
    if (binary) {
        detail::pushBinaryValues(std::as_bytes(std::span(text.data() + ref.start, static_cast<std::size_t>(sourceByteCount(ref.type, ref.values)))),
                                 ref.type, Endian::Big, ref.values, reducer);
    } else {
        TokenReader tokens(text, ref.start);
        for (std::uint64_t i = 0; i < ref.values; ++i) reducer.push(nextAsciiNumber(file, what, tokens, i, ref.values));
    }
    return out;
}

LegacyFile parseFile(const fs::path& file, std::string_view text) { return LegacyParser(file, text).parse(); }

/// The unstructured path for grids this reader does not resample itself.
std::shared_ptr<Volume> readAsMesh(const fs::path& file, const VtkReadOptions& options) {
    VolumeReadOptions common;
    common.grid = options.array;
    common.progress = options.progress;
    common.spacing = options.meshSpacing;
    common.interpolation = options.meshInterpolation;
    common.box = options.meshBox;
    return readUnstructuredVolume(file, detail::unstructuredVolumeOptions(file, common));
}

std::shared_ptr<Volume> readLegacy(const fs::path& file, const VtkReadOptions& options) {
    if (detail::isLegacyUnstructuredGrid(file)) return readAsMesh(file, options);
    const MappedFile mapped(file);
    const std::string_view text = mapped.text();
    reportProgress(options.progress, 0.0, "reading");
    const LegacyFile vtk = parseFile(file, text);
    if (!vtk.dims) throw FileError(file, "no DIMENSIONS line");
    const Dims3 dims = *vtk.dims;
    const std::uint64_t nodes = checkedVoxelCount(dims);
    if (!vtk.pointCount) {
        throw FileError(file, vtk.hasCellData ? "holds only cell data; bauvox reads point data" : "has no POINT_DATA");
    }
    if (*vtk.pointCount != nodes) {
        throw FileError(file, "POINT_DATA " + std::to_string(*vtk.pointCount) + " does not match DIMENSIONS (" +
                                  std::to_string(nodes) + " points)");
    }
    std::vector<VtkArrayInfo> infos;
    for (const LegacyArray& a : vtk.pointArrays) infos.push_back(a.info);
    const detail::ArraySelection selection = detail::parseArraySelection(options.array);
    const std::size_t index = detail::chooseArray(file, infos, selection, vtk.firstScalars.value_or(0));
    const LegacyArray& array = vtk.pointArrays[index];
    const std::string what = "array " + quoteForMessage(array.info.name);
    reportProgress(options.progress, 0.3, "reading");

    // Grid coordinates per axis (STRUCTURED_POINTS: implied by origin and spacing).
    std::array<std::vector<double>, 3> coords;
    if (vtk.dataset == "structured_grid") {
        if (!vtk.points) throw FileError(file, "STRUCTURED_GRID has no POINTS");
        if (vtk.points->values != checkedMultiply(nodes, 3, "POINTS")) {
            throw FileError(file, "POINTS " + std::to_string(vtk.points->values / 3) + " does not match DIMENSIONS (" + std::to_string(nodes) + ")");
        }
        const std::vector<double> p = decodeReduced(file, text, vtk.binary, *vtk.points, 1, -1, "POINTS");
        for (std::size_t a = 0; a < 3; ++a) {
            coords[a].resize(static_cast<std::size_t>(dims[a]));
            for (std::uint64_t i = 0; i < dims[a]; ++i) {
                const std::uint64_t node = a == 0 ? i : a == 1 ? i * dims[0] : i * dims[0] * dims[1];
                coords[a][static_cast<std::size_t>(i)] = p[static_cast<std::size_t>(3 * node + a)];
            }
        }
        // Axis-aligned: x depends on i only, y on j only, z on k only; else a curvilinear mesh.
        bool aligned = true;
        std::array<double, 3> tolerance;
        for (std::size_t a = 0; a < 3; ++a) tolerance[a] = 1e-5 * std::max(std::abs(coords[a].back() - coords[a].front()), 1e-9);
        for (std::uint64_t k = 0; k < dims[2]; ++k) {
            for (std::uint64_t j = 0; j < dims[1]; ++j) {
                for (std::uint64_t i = 0; i < dims[0]; ++i) {
                    const std::size_t node = static_cast<std::size_t>(i + dims[0] * (j + dims[1] * k));
                    const std::array<std::uint64_t, 3> ijk{i, j, k};
                    for (std::size_t a = 0; a < 3; ++a) {
                        aligned = aligned && std::abs(p[3 * node + a] - coords[a][static_cast<std::size_t>(ijk[a])]) <= tolerance[a];
                    }
                }
            }
        }
        if (!aligned) return readAsMesh(file, options);
    } else if (vtk.dataset == "rectilinear_grid") {
        for (std::size_t a = 0; a < 3; ++a) {
            const char axis = static_cast<char>('X' + a);
            if (!vtk.axes[a]) throw FileError(file, std::string("RECTILINEAR_GRID has no ") + axis + "_COORDINATES");
            if (vtk.axes[a]->values != dims[a]) {
                throw FileError(file, std::string(1, axis) + "_COORDINATES has " + std::to_string(vtk.axes[a]->values) +
                                          " values but DIMENSIONS says " + std::to_string(dims[a]));
            }
            coords[a] = decodeReduced(file, text, vtk.binary, *vtk.axes[a], 1, -1, std::string(1, axis) + "_COORDINATES");
        }
    }

    if (options.meshBox) {
        throw FileError(file, "is a regular " + vtk.dataset + ", not a mesh bauvox resamples: a grid box (--box, --room) does not apply");
    }
    std::array<AxisPlan, 3> plans;
    bool uniform = true;
    if (vtk.dataset == "structured_points") {
        for (int a = 0; a < 3; ++a) {
            plans[static_cast<std::size_t>(a)] = {vtk.origin[a], vtk.spacing[a], dims[static_cast<std::size_t>(a)], true};
        }
    } else {
        for (std::size_t a = 0; a < 3; ++a) {
            plans[a] = planAxis(file, static_cast<char>('x' + a), coords[a], options.maxUpsampling);
            uniform = uniform && plans[a].uniform;
        }
    }
    const glm::dvec3 origin(plans[0].origin, plans[1].origin, plans[2].origin);
    const glm::dvec3 spacing(plans[0].spacing, plans[1].spacing, plans[2].spacing);
    const bool whole = array.info.components == 1;
    std::shared_ptr<Volume> volume;
    if (uniform && whole) {
        volume = allocateVolume(file, dims, volumeTypeFor(array.data.type));
        decodeDirect(file, text, vtk.binary, array.data, what, volume->mutableBytes());
    } else {
        const std::vector<double> values = decodeReduced(file, text, vtk.binary, array.data, array.info.components, selection.component, what);
        reportProgress(options.progress, 0.6, "reading");
        const Dims3 outDims{plans[0].count, plans[1].count, plans[2].count};
        volume = allocateVolume(file, outDims, detail::reducedType(array.data.type));
        if (uniform) storeValues(values, *volume);
        else resampleRectilinear(coords, plans, values, *volume, options.progress, 0.6, 1.0);
    }
    setGeometry(file, *volume, spacing, origin);
    volume->setName(selection.component >= 0 ? array.info.name + "[" + std::to_string(selection.component) + "]" : array.info.name);
    reportProgress(options.progress, 1.0, "reading");
    return volume;
}

class VtkLegacyImporter final : public VolumeImporter {
public:
    std::string_view format() const noexcept override { return "vtk"; }
    std::string_view displayName() const noexcept override { return "legacy VTK"; }
    std::span<const std::string_view> extensions() const noexcept override { return kExtensions; }
    std::string_view selector() const noexcept override { return "array"; }
    bool readsMeshes() const noexcept override { return true; }  // UNSTRUCTURED_GRID, curvilinear STRUCTURED_GRID
    bool sniff(std::string_view head) const noexcept override { return head.starts_with(kMagic); }
    std::string_view signatureDescription() const noexcept override { return "does not start with \"# vtk DataFile Version\""; }
    std::shared_ptr<Volume> read(const fs::path& file, const VolumeReadOptions& options) const override {
        if (options.timeStep && *options.timeStep != 0) throw FileError(file, "a legacy VTK file has one time step; step " + std::to_string(*options.timeStep) + " does not exist");
        return readVtkLegacy(file, {.array = options.grid, .maxUpsampling = 4, .progress = options.progress,
                                    .meshSpacing = options.spacing, .meshInterpolation = options.interpolation,
                                    .meshBox = options.box});
    }
    VolumeFileContents contents(const fs::path& file) const override {
        if (detail::isLegacyUnstructuredGrid(file)) return detail::unstructuredContents(file);
        VolumeFileContents c;
        c.arrays = listVtkArrays(file);
        return c;
    }

private:
    static constexpr std::array<std::string_view, 1> kExtensions{".vtk"};
};

}  // namespace

std::shared_ptr<Volume> readVtkLegacy(const fs::path& file, const VtkReadOptions& options) {
    return io::namingLimits(file, [&] { return readLegacy(file, options); });
}

namespace detail {
std::vector<VtkArrayInfo> listLegacyArrays(const fs::path& file) {
    return io::namingLimits(file, [&] {
        std::vector<VtkArrayInfo> out;
        if (isLegacyUnstructuredGrid(file)) {
            // The mesh's fields, cell data first (UnstructuredImporters' list).
            for (const UnstructuredField& f : readUnstructuredMesh(file).fields) {
                out.push_back({f.name, "float32", f.components, f.location == FieldLocation::Cell ? "cell_data" : "point_data"});
            }
            return out;
        }
        const MappedFile mapped(file);
        for (const LegacyArray& a : parseFile(file, mapped.text()).pointArrays) out.push_back(a.info);
        return out;
    });
}

const VolumeImporter& vtkLegacyImporter() {
    static const VtkLegacyImporter importer;
    return importer;
}
}  // namespace detail

}  // namespace bauvox::importers
