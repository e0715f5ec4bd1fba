#include "bauvox/importers/MetaImageFile.hpp"

#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "Importers.hpp"
#include "bauvox/core/DelimitedText.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "io/Allocate.hpp"
#include "io/DataFiles.hpp"
#include "io/InputFile.hpp"
#include "io/TextParsing.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;
using namespace io;

namespace {

constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;

std::optional<SampleType> metaType(std::string_view name) {
    // MetaIO's sizes: MET_LONG and MET_ULONG are 4 bytes, MET_LONG_LONG 8.
    static const std::map<std::string, SampleType, std::less<>> types{
        {"MET_CHAR", SampleType::Int8},         {"MET_UCHAR", SampleType::UInt8},
        {"MET_SHORT", SampleType::Int16},       {"MET_USHORT", SampleType::UInt16},
        {"MET_INT", SampleType::Int32},         {"MET_UINT", SampleType::UInt32},
        {"MET_LONG", SampleType::Int32},        {"MET_ULONG", SampleType::UInt32},
        {"MET_LONG_LONG", SampleType::Int64},   {"MET_ULONG_LONG", SampleType::UInt64},
        {"MET_FLOAT", SampleType::Float32},     {"MET_DOUBLE", SampleType::Float64},
    };
    const auto it = types.find(std::string(trim(name)));
    if (it == types.end()) return std::nullopt;
    return it->second;
}

/// The header's "Key = Value" fields, keys lower-cased; `dataOffset` is where LOCAL data starts.
struct MetaHeader {
    std::map<std::string, std::string> fields;
    std::vector<std::string> list;  ///< file names after ElementDataFile = LIST
    std::uint64_t dataOffset = 0;
};

MetaHeader parseHeader(const fs::path& file, InputFile& in) {
    const std::string text = in.head(kMaxHeaderBytes);
    MetaHeader header;
    TokenReader reader(text);
    std::size_t lineNumber = 0;
    bool sawDataFile = false;
    while (reader.position() < text.size()) {
        const std::string_view line = trim(reader.restOfLine());
        ++lineNumber;
        if (sawDataFile) {
            // Only a LIST continues after ElementDataFile: one file name per line.
            if (!line.empty()) header.list.emplace_back(line);
            continue;
        }
        if (line.empty()) continue;
        const auto eq = line.find('=');
        if (eq == std::string_view::npos) {
            throw FileError(file, "header line " + std::to_string(lineNumber) + " " + quoteForMessage(line) + " is not a \"Key = Value\" line");
        }
        const std::string key = delimited::lowerCase(trim(line.substr(0, eq)));
        const std::string value(trim(line.substr(eq + 1)));
        if (key.empty()) throw FileError(file, "header line " + std::to_string(lineNumber) + " has no key");
        if (header.fields.count(key) != 0) throw FileError(file, "header key " + quoteForMessage(std::string(trim(line.substr(0, eq)))) + " appears twice");
        header.fields[key] = value;
        if (key == "elementdatafile") {
            header.dataOffset = reader.position();
            const auto words = splitWords(value);
            if (words.empty() || words[0] != "LIST") break;  // the data (or nothing) follows
            sawDataFile = true;
        }
    }
    if (header.fields.count("elementdatafile") == 0) {
        if (text.size() == kMaxHeaderBytes && in.size() > kMaxHeaderBytes) throw FileError(file, "header is longer than 1 MiB");
        throw FileError(file, "required key \"ElementDataFile\" is missing");
    }
    return header;
}

const std::string* field(const MetaHeader& h, const std::string& key) {
    const auto it = h.fields.find(key);
    return it == h.fields.end() ? nullptr : &it->second;
}

const std::string& required(const fs::path& file, const MetaHeader& h, const std::string& key, const char* spelling) {
    const std::string* v = field(h, key);
    if (v == nullptr) throw FileError(file, std::string("required key \"") + spelling + "\" is missing");
    return *v;
}

bool parseBool(const fs::path& file, const char* key, const std::string& value) {
    const std::string v = delimited::lowerCase(value);
    if (v == "true" || v == "1" || v == "yes") return true;
    if (v == "false" || v == "0" || v == "no") return false;
    throw FileError(file, std::string(key) + ": " + quoteForMessage(value) + " is neither True nor False");
}

std::shared_ptr<Volume> read(const fs::path& file, const MetaImageReadOptions& options) {
    InputFile in(file);
    if (in.size() == 0) throw FileError(file, "file is empty");
    const MetaHeader h = parseHeader(file, in);

    if (const std::string* object = field(h, "objecttype"); object && delimited::lowerCase(*object) != "image") {
        throw FileError(file, "ObjectType " + quoteForMessage(*object) + " is not an image");
    }
    const std::uint64_t ndims = parseCount(file, "NDims", required(file, h, "ndims", "NDims"));
    if (ndims < 2 || ndims > 3) throw FileError(file, "NDims " + std::to_string(ndims) + " is not supported (2 or 3)");
    const std::size_t n = static_cast<std::size_t>(ndims);
    const auto sizes = parseCountList(file, "DimSize", required(file, h, "dimsize", "DimSize"), n);
    Dims3 dims{1, 1, 1};
    for (std::size_t a = 0; a < n; ++a) {
        if (sizes[a] == 0) throw FileError(file, "DimSize: axis " + std::to_string(a) + " has size 0");
        dims[a] = sizes[a];
    }
    const std::string& typeName = required(file, h, "elementtype", "ElementType");
    const auto type = metaType(typeName);
    if (!type) throw FileError(file, "ElementType " + quoteForMessage(typeName) + " is not supported");
    if (const std::string* channels = field(h, "elementnumberofchannels")) {
        if (parseCount(file, "ElementNumberOfChannels", *channels) != 1) {
            throw FileError(file, "ElementNumberOfChannels " + *channels + " is not supported (only 1)");
        }
    }

    glm::dvec3 spacing(1.0), origin(0.0);
    glm::dmat3 direction(1.0);
    const std::string* spacingText = field(h, "elementspacing");
    if (spacingText == nullptr) spacingText = field(h, "elementsize");
    if (spacingText) {
        const auto s = parseFiniteList(file, "ElementSpacing", *spacingText, n);
        for (std::size_t a = 0; a < n; ++a) spacing[a] = s[a];
    }
    for (const char* key : {"offset", "origin", "position"}) {
        if (const std::string* o = field(h, key)) {
            const auto v = parseFiniteList(file, "Offset", *o, n);
            for (std::size_t a = 0; a < n; ++a) origin[a] = v[a];
            break;
        }
    }
    for (const char* key : {"transformmatrix", "rotation", "orientation"}) {
        if (const std::string* m = field(h, key)) {
            const auto v = parseFiniteList(file, "TransformMatrix", *m, n * n);
            // MetaIO lists the direction of axis 0, then of axis 1, ...
            for (std::size_t a = 0; a < n; ++a) {
                glm::dvec3 axis(0.0);
                for (std::size_t c = 0; c < n; ++c) axis[static_cast<int>(c)] = v[a * n + c];
                direction[static_cast<int>(a)] = axis;
            }
            if (n == 2) direction[2] = glm::dvec3(0, 0, 1);
            for (int a = 0; a < 3; ++a) {
                const double length = glm::length(direction[a]);
                if (!(length > 0)) throw FileError(file, "TransformMatrix: axis " + std::to_string(a) + " has length 0");
                direction[a] /= length;
            }
            break;
        }
    }

    Endian order = Endian::Little;
    for (const char* key : {"elementbyteordermsb", "binarydatabyteordermsb"}) {
        if (const std::string* msb = field(h, key)) {
            order = parseBool(file, "ElementByteOrderMSB", *msb) ? Endian::Big : Endian::Little;
            break;
        }
    }
    bool binary = true;
    if (const std::string* b = field(h, "binarydata")) binary = parseBool(file, "BinaryData", *b);
    bool compressed = false;
    if (const std::string* c = field(h, "compresseddata")) compressed = parseBool(file, "CompressedData", *c);
    if (compressed && !binary) throw FileError(file, "CompressedData needs BinaryData = True");
    const Encoding encoding = !binary ? Encoding::Ascii : compressed ? Encoding::Zlib : Encoding::Raw;
    std::int64_t headerSize = 0;
    if (const std::string* hs = field(h, "headersize")) headerSize = parseInteger(file, "HeaderSize", *hs);

    const std::uint64_t count = checkedVoxelCount(dims);
    const std::string& dataFile = required(file, h, "elementdatafile", "ElementDataFile");
    const auto words = splitWords(dataFile);
    std::vector<DataPiece> pieces;
    const fs::path folder = folderOf(file);
    const auto filesNeeded = [&](std::size_t subdim) {
        if (subdim < 1 || subdim > n) throw FileError(file, "ElementDataFile: subdim must be 1 to " + std::to_string(n));
        std::uint64_t files = 1;
        for (std::size_t a = subdim; a < n; ++a) files = checkedMultiply(files, sizes[a], "data file count");
        return files;
    };
    std::vector<std::string> names;
    if (words.size() == 1 && delimited::lowerCase(words[0]) == "local") {
        pieces.push_back({file, static_cast<std::int64_t>(h.dataOffset) + std::max<std::int64_t>(headerSize, 0), 0});
        if (headerSize == -1) pieces.back().byteSkip = -1;
    } else if (!words.empty() && words[0] == "LIST") {
        const std::size_t subdim = words.size() >= 2 ? static_cast<std::size_t>(parseCount(file, "ElementDataFile subdim", words[1])) : n - 1;
        const std::uint64_t needed = filesNeeded(subdim);
        if (h.list.size() != needed) {
            throw FileError(file, "ElementDataFile: LIST names " + std::to_string(h.list.size()) + " files but DimSize needs " +
                                      std::to_string(needed));
        }
        names = h.list;
    } else if (words.size() == 4 || words.size() == 5) {
        const std::size_t subdim = words.size() == 5 ? static_cast<std::size_t>(parseCount(file, "ElementDataFile subdim", words[4])) : n - 1;
        names = expandNumberedFiles(file, "ElementDataFile", words[0], parseInteger(file, "ElementDataFile min", words[1]),
                                    parseInteger(file, "ElementDataFile max", words[2]),
                                    parseInteger(file, "ElementDataFile step", words[3]), filesNeeded(subdim));
    } else if (!words.empty()) {
        names = {dataFile};
    } else {
        throw FileError(file, "ElementDataFile names no file");
    }
    for (const std::string& name : names) {
        const fs::path p(name);
        pieces.push_back({p.is_absolute() ? p : folder / p, headerSize, 0});
    }

    auto volume = allocateVolume(file, dims, volumeTypeFor(*type));
    setGeometry(file, *volume, spacing, origin, direction);
    volume->setName(file.stem().string());
    readDataPieces(file, pieces, encoding, *type, order, volume->mutableBytes(), count, options.progress, 0.0, 1.0);
    return volume;
}

/// MetaImage has no magic number; its headers start with one of these keys (as ITK checks).
constexpr std::array<std::string_view, 9> kFirstKeys{"ObjectType", "NDims", "TransformType", "ID", "ParentID",
                                                     "BinaryData", "Comment", "AcquisitionDate", "Modality"};

class MetaImageImporter final : public VolumeImporter {
public:
    std::string_view format() const noexcept override { return "metaimage"; }
    std::string_view displayName() const noexcept override { return "MetaImage"; }
    std::span<const std::string_view> extensions() const noexcept override { return kExtensions; }
    bool sniff(std::string_view head) const noexcept override {
        const std::string_view t = trim(head);
        for (const std::string_view key : kFirstKeys) {
            if (t.starts_with(key)) {
                const std::string_view rest = trim(t.substr(key.size()));
                if (!rest.empty() && rest[0] == '=') return true;
            }
        }
        return false;
    }
    std::string_view signatureDescription() const noexcept override {
        return "does not start with a MetaImage key such as \"ObjectType = Image\" or \"NDims = 3\"";
    }
    std::shared_ptr<Volume> read(const fs::path& file, const VolumeReadOptions& options) const override {
        detail::requireSingleVolume(file, displayName(), options);
        return readMetaImage(file, {.progress = options.progress});
    }

private:
    static constexpr std::array<std::string_view, 2> kExtensions{".mhd", ".mha"};
};

}  // namespace

std::shared_ptr<Volume> readMetaImage(const fs::path& file, const MetaImageReadOptions& options) {
    return io::namingLimits(file, [&] { return read(file, options); });
}

const VolumeImporter& detail::metaImageImporter() {
    static const MetaImageImporter importer;
    return importer;
}

}  // namespace bauvox::importers
