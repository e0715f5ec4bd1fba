#include <array>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "Importers.hpp"
#include "VtkCommon.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/VtkFile.hpp"
#include "io/Allocate.hpp"
#include "io/Base64.hpp"
#include "io/Compression.hpp"
#include "io/MappedFile.hpp"
#include "io/TextParsing.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;
using namespace io;

namespace {

/// One XML start or end tag.
struct XmlTag {
    std::string name;
    std::map<std::string, std::string> attributes;
    bool closing = false;
    bool selfClosing = false;
    std::size_t begin = 0;  ///< offset of '<'
    std::size_t end = 0;    ///< offset after '>'
};

/// A small XML tag scanner, enough for VTK's files: elements, attributes, comments, processing
/// instructions. It stops being used at <AppendedData>, after which the bytes are not XML.
class XmlScanner {
public:
    XmlScanner(const fs::path& file, std::string_view text) : file_(file), text_(text) {}

    /// The next tag at or after the current position; nullopt at the end of the text.
    std::optional<XmlTag> next() {
        while (true) {
            const std::size_t lt = text_.find('<', pos_);
            if (lt == std::string_view::npos) return std::nullopt;
            if (text_.compare(lt, 4, "<!--") == 0) {
                pos_ = skipPast(lt, "-->", "comment");
                continue;
            }
            if (text_.compare(lt, 2, "<?") == 0) {
                pos_ = skipPast(lt, "?>", "processing instruction");
                continue;
            }
            if (text_.compare(lt, 2, "<!") == 0) {
                pos_ = skipPast(lt, ">", "declaration");
                continue;
            }
            return parseTag(lt);
        }
    }

    void seek(std::size_t position) noexcept { pos_ = position; }

private:
    std::size_t skipPast(std::size_t from, std::string_view terminator, const char* what) {
        const std::size_t at = text_.find(terminator, from);
        if (at == std::string_view::npos) throw FileError(file_, std::string("XML: unterminated ") + what);
        return at + terminator.size();
    }

    static bool isNameChar(char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
               c == ':' || c == '.';
    }
    static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

    XmlTag parseTag(std::size_t lt) {
        XmlTag tag;
        tag.begin = lt;
        std::size_t i = lt + 1;
        if (i < text_.size() && text_[i] == '/') {
            tag.closing = true;
            ++i;
        }
        const std::size_t nameStart = i;
        while (i < text_.size() && isNameChar(text_[i])) ++i;
        tag.name = std::string(text_.substr(nameStart, i - nameStart));
        if (tag.name.empty()) throw FileError(file_, "XML: malformed tag at offset " + std::to_string(lt));
        while (true) {
            while (i < text_.size() && isSpace(text_[i])) ++i;
            if (i >= text_.size()) throw FileError(file_, "XML: tag <" + tag.name + "> is not closed");
            if (text_[i] == '>') {
                ++i;
                break;
            }
            if (text_[i] == '/' && i + 1 < text_.size() && text_[i + 1] == '>') {
                tag.selfClosing = true;
                i += 2;
                break;
            }
            const std::size_t attrStart = i;
            while (i < text_.size() && isNameChar(text_[i])) ++i;
            const std::string attr(text_.substr(attrStart, i - attrStart));
            while (i < text_.size() && isSpace(text_[i])) ++i;
            if (attr.empty() || i >= text_.size() || text_[i] != '=') {
                throw FileError(file_, "XML: malformed attribute in <" + tag.name + "> at offset " + std::to_string(attrStart));
            }
            ++i;
            while (i < text_.size() && isSpace(text_[i])) ++i;
            if (i >= text_.size() || (text_[i] != '"' && text_[i] != '\'')) {
                throw FileError(file_, "XML: attribute " + attr + " of <" + tag.name + "> has no quoted value");
            }
            const char quote = text_[i++];
            const std::size_t close = text_.find(quote, i);
            if (close == std::string_view::npos) throw FileError(file_, "XML: unterminated value of attribute " + attr);
            tag.attributes[attr] = decodeEntities(text_.substr(i, close - i));
            i = close + 1;
        }
        tag.end = i;
        pos_ = i;
        return tag;
    }

    static std::string decodeEntities(std::string_view v) {
        std::string out;
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (v[i] == '&') {
                static const std::array<std::pair<std::string_view, char>, 5> entities{
                    {{"&lt;", '<'}, {"&gt;", '>'}, {"&amp;", '&'}, {"&quot;", '"'}, {"&apos;", '\''}}};
                bool matched = false;
                for (const auto& [e, c] : entities) {
                    if (v.compare(i, e.size(), e) == 0) {
                        out += c;
                        i += e.size() - 1;
                        matched = true;
                        break;
                    }
                }
                if (matched) continue;
            }
            out += v[i];
        }
        return out;
    }

    fs::path file_;
    std::string_view text_;
    std::size_t pos_ = 0;
};

std::optional<SampleType> xmlType(std::string_view name) {
    static const std::map<std::string, SampleType, std::less<>> types{
        {"Int8", SampleType::Int8},     {"UInt8", SampleType::UInt8},     {"Int16", SampleType::Int16},
        {"UInt16", SampleType::UInt16}, {"Int32", SampleType::Int32},     {"UInt32", SampleType::UInt32},
        {"Int64", SampleType::Int64},   {"UInt64", SampleType::UInt64},   {"Float32", SampleType::Float32},
        {"Float64", SampleType::Float64}};
    const auto it = types.find(name);
    if (it == types.end()) return std::nullopt;
    return it->second;
}

enum class ArrayFormat { Ascii, Binary, Appended };

struct XmlArray {
    VtkArrayInfo info;
    SampleType type = SampleType::Float32;
    ArrayFormat format = ArrayFormat::Ascii;
    std::size_t contentBegin = 0, contentEnd = 0;  ///< inline text
    std::uint64_t offset = 0;                      ///< appended: offset after the '_'
};

struct XmlPiece {
    std::array<std::int64_t, 6> extent{};
    std::vector<XmlArray> arrays;
    std::string activeScalars;
};

struct VtiFile {
    Endian order = Endian::Little;
    bool header64 = false;
    bool compressed = false;
    std::array<std::int64_t, 6> wholeExtent{};
    glm::dvec3 origin{0.0}, spacing{1.0};
    glm::dmat3 direction{1.0};
    std::vector<XmlPiece> pieces;
    std::optional<std::size_t> appendedBase;  ///< offset of the byte after '_'
    bool appendedBase64 = false;
};

const std::string* attribute(const XmlTag& tag, const std::string& name) {
    const auto it = tag.attributes.find(name);
    return it == tag.attributes.end() ? nullptr : &it->second;
}

std::array<std::int64_t, 6> parseExtent(const fs::path& file, const std::string& what, const std::string& text) {
    const auto words = splitWords(text);
    if (words.size() != 6) throw FileError(file, what + ": expected 6 integers, got " + std::to_string(words.size()));
    std::array<std::int64_t, 6> e{};
    for (std::size_t i = 0; i < 6; ++i) {
        e[i] = parseInteger(file, what, words[i]);
        if (std::abs(e[i]) > (std::int64_t{1} << 40)) throw FileError(file, what + ": value " + std::string(words[i]) + " is out of range");
    }
    for (std::size_t a = 0; a < 3; ++a) {
        if (e[2 * a + 1] < e[2 * a]) throw FileError(file, what + ": axis " + std::to_string(a) + " is empty (" + text + ")");
    }
    return e;
}

Dims3 extentDims(const std::array<std::int64_t, 6>& e) {
    return {static_cast<std::uint64_t>(e[1] - e[0] + 1), static_cast<std::uint64_t>(e[3] - e[2] + 1),
            static_cast<std::uint64_t>(e[5] - e[4] + 1)};
}

VtiFile parseVti(const fs::path& file, std::string_view text) {
    VtiFile vti;
    XmlScanner xml(file, text);
    bool sawFile = false, sawImage = false, inPointData = false;
    XmlPiece* piece = nullptr;
    while (auto tag = xml.next()) {
        if (tag->closing) {
            if (tag->name == "PointData") inPointData = false;
            if (tag->name == "Piece") piece = nullptr;
            continue;
        }
        if (tag->name == "VTKFile") {
            sawFile = true;
            const std::string* type = attribute(*tag, "type");
            if (!type || *type != "ImageData") {
                throw FileError(file, "VTK XML file of type " + quoteForMessage((type ? *type : std::string())) + " is not ImageData (.vti)");
            }
            if (const std::string* order = attribute(*tag, "byte_order")) {
                if (*order == "BigEndian") vti.order = Endian::Big;
                else if (*order != "LittleEndian") throw FileError(file, "byte_order " + quoteForMessage(*order) + " is neither LittleEndian nor BigEndian");
            }
            if (const std::string* header = attribute(*tag, "header_type")) {
                if (*header == "UInt64") vti.header64 = true;
                else if (*header != "UInt32") throw FileError(file, "header_type " + quoteForMessage(*header) + " is neither UInt32 nor UInt64");
            }
            if (const std::string* compressor = attribute(*tag, "compressor")) {
                if (*compressor == "vtkZLibDataCompressor") vti.compressed = true;
                else if (!compressor->empty()) throw FileError(file, "compressor " + quoteForMessage(*compressor) + " is not supported (only vtkZLibDataCompressor)");
            }
        } else if (tag->name == "ImageData") {
            if (!sawFile) throw FileError(file, "<ImageData> outside <VTKFile>");
            sawImage = true;
            const std::string* whole = attribute(*tag, "WholeExtent");
            if (!whole) throw FileError(file, "<ImageData> has no WholeExtent");
            vti.wholeExtent = parseExtent(file, "WholeExtent", *whole);
            if (const std::string* o = attribute(*tag, "Origin")) {
                const auto v = parseFiniteList(file, "Origin", *o, 3);
                vti.origin = {v[0], v[1], v[2]};
            }
            if (const std::string* s = attribute(*tag, "Spacing")) {
                const auto v = parseFiniteList(file, "Spacing", *s, 3);
                vti.spacing = {v[0], v[1], v[2]};
            }
            if (const std::string* d = attribute(*tag, "Direction")) {
                const auto v = parseFiniteList(file, "Direction", *d, 9);
                // Row-major; column c is the direction of index axis c.
                for (int r = 0; r < 3; ++r) {
                    for (int c = 0; c < 3; ++c) vti.direction[c][r] = v[static_cast<std::size_t>(3 * r + c)];
                }
            }
        } else if (tag->name == "Piece") {
            if (!sawImage) throw FileError(file, "<Piece> outside <ImageData>");
            const std::string* extent = attribute(*tag, "Extent");
            if (!extent) throw FileError(file, "<Piece> has no Extent");
            XmlPiece p;
            p.extent = parseExtent(file, "Piece Extent", *extent);
            for (std::size_t a = 0; a < 3; ++a) {
                if (p.extent[2 * a] < vti.wholeExtent[2 * a] || p.extent[2 * a + 1] > vti.wholeExtent[2 * a + 1]) {
                    throw FileError(file, "Piece Extent " + quoteForMessage(*extent) + " lies outside the WholeExtent");
                }
            }
            vti.pieces.push_back(std::move(p));
            piece = &vti.pieces.back();
        } else if (tag->name == "PointData") {
            if (piece == nullptr) throw FileError(file, "<PointData> outside <Piece>");
            inPointData = !tag->selfClosing;
            if (const std::string* scalars = attribute(*tag, "Scalars")) piece->activeScalars = *scalars;
        } else if (tag->name == "DataArray") {
            const bool pointArray = inPointData && piece != nullptr;
            XmlArray a;
            if (pointArray) {
                const std::string* typeName = attribute(*tag, "type");
                const std::string* name = attribute(*tag, "Name");
                if (!typeName) throw FileError(file, "<DataArray> without a type");
                const auto type = xmlType(*typeName);
                const std::string arrayName = name ? *name : "array" + std::to_string(piece->arrays.size());
                if (!type) throw FileError(file, "DataArray " + quoteForMessage(arrayName) + ": type " + quoteForMessage(*typeName) + " is not supported");
                a.type = *type;
                std::uint64_t comps = 1;
                if (const std::string* c = attribute(*tag, "NumberOfComponents")) comps = parseCount(file, "NumberOfComponents", *c);
                if (comps < 1 || comps > 1024) throw FileError(file, "DataArray " + quoteForMessage(arrayName) + ": " + std::to_string(comps) + " components");
                a.info = {arrayName, std::string(sampleTypeName(*type)), static_cast<int>(comps), "point_data"};
                const std::string* format = attribute(*tag, "format");
                const std::string f = format ? *format : "ascii";
                if (f == "ascii") a.format = ArrayFormat::Ascii;
                else if (f == "binary") a.format = ArrayFormat::Binary;
                else if (f == "appended") a.format = ArrayFormat::Appended;
                else throw FileError(file, "DataArray " + quoteForMessage(arrayName) + ": format " + quoteForMessage(f) + " is not ascii, binary or appended");
                if (a.format == ArrayFormat::Appended) {
                    const std::string* offset = attribute(*tag, "offset");
                    if (!offset) throw FileError(file, "DataArray " + quoteForMessage(arrayName) + ": appended without an offset");
                    a.offset = parseCount(file, "DataArray offset", *offset);
                }
            }
            if (!tag->selfClosing) {
                const std::size_t close = text.find("</DataArray>", tag->end);
                if (close == std::string_view::npos) throw FileError(file, "XML: <DataArray> is not closed");
                a.contentBegin = tag->end;
                a.contentEnd = close;
                xml.seek(close + std::strlen("</DataArray>"));
            }
            if (pointArray) piece->arrays.push_back(std::move(a));
        } else if (tag->name == "AppendedData") {
            const std::string* encoding = attribute(*tag, "encoding");
            const std::string e = encoding ? *encoding : "raw";
            if (e == "base64") vti.appendedBase64 = true;
            else if (e != "raw") throw FileError(file, "AppendedData encoding " + quoteForMessage(e) + " is neither raw nor base64");
            const std::size_t underscore = text.find('_', tag->end);
            if (underscore == std::string_view::npos) throw FileError(file, "AppendedData has no '_' before its data");
            vti.appendedBase = underscore + 1;
            break;  // what follows is not XML
        }
    }
    if (!sawFile) throw FileError(file, "not a VTK XML file: no <VTKFile> element");
    if (!sawImage) throw FileError(file, "no <ImageData> element");
    if (vti.pieces.empty()) throw FileError(file, "<ImageData> has no <Piece>");
    return vti;
}

/// Bytes of an array in the file, wherever and however they are stored.
class ByteSource {
public:
    virtual ~ByteSource() = default;
    /// Exactly out.size() bytes. @throws FileError if the data ends.
    virtual void read(std::span<std::byte> out) = 0;
    /// At most this many bytes can still come (guards allocations sized by the file).
    virtual std::uint64_t remainingAtMost() const = 0;
};

class RawSource final : public ByteSource {
public:
    RawSource(const fs::path& file, std::string what, std::string_view text, std::size_t start)
        : file_(file), what_(std::move(what)), text_(text), pos_(start) {}
    void read(std::span<std::byte> out) override {
        if (pos_ > text_.size() || out.size() > text_.size() - pos_) {
            throw FileError(file_, "truncated: " + what_ + " needs " + std::to_string(out.size()) + " bytes at offset " +
                                       std::to_string(pos_) + ", the file has " + std::to_string(text_.size()));
        }
        std::memcpy(out.data(), text_.data() + pos_, out.size());
        pos_ += out.size();
    }
    std::uint64_t remainingAtMost() const override { return pos_ > text_.size() ? 0 : text_.size() - pos_; }

private:
    fs::path file_;
    std::string what_;
    std::string_view text_;
    std::size_t pos_;
};

class Base64Source final : public ByteSource {
public:
    Base64Source(const fs::path& file, const std::string& what, std::string_view text)
        : reader_(file, what, text), size_(text.size()) {}
    void read(std::span<std::byte> out) override { reader_.read(out); }
    std::uint64_t remainingAtMost() const override { return (size_ - reader_.position()) / 4 * 3 + 3; }

private:
    Base64Reader reader_;
    std::size_t size_;
};

std::uint64_t readHeaderWord(ByteSource& source, const VtiFile& vti) {
    std::byte b[8]{};
    const std::size_t n = vti.header64 ? 8 : 4;
    source.read(std::span(b, n));
    if (vti.order != kNativeEndian) std::reverse(b, b + n);
    if (vti.header64) {
        std::uint64_t v;
        std::memcpy(&v, b, 8);
        return v;
    }
    std::uint32_t v;
    std::memcpy(&v, b, 4);
    return v;
}

/// Decodes one binary (inline or appended) array of @p count values into @p sink.
void decodeBinary(const fs::path& file, const std::string& what, ByteSource& source, const VtiFile& vti,
                  SampleType type, std::uint64_t count, SampleSink& sink) {
    const std::uint64_t expected = sourceByteCount(type, count);
    std::vector<std::byte> buffer;
    const auto deliver = [&](std::uint64_t bytes, const std::function<void(std::span<std::byte>)>& fill) {
        std::span<std::byte> target = sink.directTarget();
        if (!target.empty()) {
            fill(target.first(static_cast<std::size_t>(bytes)));
            sink.commitDirect(static_cast<std::size_t>(bytes));
        } else {
            buffer.resize(static_cast<std::size_t>(bytes));
            fill(buffer);
            sink.append(buffer);
        }
    };
    if (!vti.compressed) {
        const std::uint64_t bytes = readHeaderWord(source, vti);
        if (bytes != expected) {
            throw FileError(file, what + " holds " + std::to_string(bytes) + " bytes but its extent needs " + std::to_string(expected));
        }
        constexpr std::uint64_t kPiece = std::uint64_t{4} << 20;
        for (std::uint64_t done = 0; done < bytes;) {
            const std::uint64_t n = std::min(kPiece, bytes - done);
            deliver(n, [&](std::span<std::byte> out) { source.read(out); });
            done += n;
        }
        return;
    }
    const std::uint64_t blocks = readHeaderWord(source, vti);
    const std::uint64_t blockSize = readHeaderWord(source, vti);
    const std::uint64_t lastBlockSize = readHeaderWord(source, vti);
    if (expected == 0 && blocks == 0) return;
    if (blocks == 0 || blockSize == 0 || blocks > expected / blockSize + 1 || lastBlockSize > blockSize) {
        throw FileError(file, what + ": inconsistent compression header (" + std::to_string(blocks) + " blocks of " +
                                  std::to_string(blockSize) + " bytes, last " + std::to_string(lastBlockSize) + ")");
    }
    const std::uint64_t last = lastBlockSize == 0 ? blockSize : lastBlockSize;
    if ((blocks - 1) * blockSize + last != expected) {
        throw FileError(file, what + " decompresses to " + std::to_string((blocks - 1) * blockSize + last) +
                                  " bytes but its extent needs " + std::to_string(expected));
    }
    if (blocks * (vti.header64 ? 8 : 4) > source.remainingAtMost()) throw FileError(file, "truncated: " + what + ": the block sizes are missing");
    std::vector<std::uint64_t> sizes(static_cast<std::size_t>(blocks));
    for (auto& s : sizes) s = readHeaderWord(source, vti);
    std::vector<std::byte> compressedBlock;
    for (std::uint64_t b = 0; b < blocks; ++b) {
        const std::uint64_t cs = sizes[static_cast<std::size_t>(b)];
        if (cs > source.remainingAtMost()) {
            throw FileError(file, "truncated: " + what + ": block " + std::to_string(b) + " needs " + std::to_string(cs) +
                                      " compressed bytes, fewer are left");
        }
        compressedBlock.resize(static_cast<std::size_t>(cs));
        source.read(compressedBlock);
        const std::uint64_t outBytes = b + 1 == blocks ? last : blockSize;
        deliver(outBytes, [&](std::span<std::byte> out) {
            inflateExactly(file, what + " block " + std::to_string(b), compressedBlock, out);
        });
    }
}

/// Decodes an array of a piece into @p out: count values of volumeTypeFor(type), native order.
void decodeArray(const fs::path& file, std::string_view text, const VtiFile& vti, const XmlArray& a, std::uint64_t count,
                 std::span<std::byte> out) {
    const std::string what = "DataArray " + quoteForMessage(a.info.name);
    if (a.format == ArrayFormat::Ascii) {
        TokenReader tokens(text.substr(0, a.contentEnd), a.contentBegin);
        parseAsciiSamples(file, what, tokens, volumeTypeFor(a.type), out, count);
        return;
    }
    SampleSink sink(file, a.type, vti.order, out, count);
    if (a.format == ArrayFormat::Binary) {
        Base64Source source(file, what, text.substr(a.contentBegin, a.contentEnd - a.contentBegin));
        decodeBinary(file, what, source, vti, a.type, count, sink);
    } else {
        if (!vti.appendedBase) throw FileError(file, what + " is appended but the file has no <AppendedData>");
        const std::uint64_t at = *vti.appendedBase + a.offset;
        if (a.offset > text.size() || at > text.size()) {
            throw FileError(file, "truncated: " + what + " starts at appended offset " + std::to_string(a.offset) + ", after the end of the file");
        }
        if (vti.appendedBase64) {
            Base64Source source(file, what, text.substr(static_cast<std::size_t>(at)));
            decodeBinary(file, what, source, vti, a.type, count, sink);
        } else {
            RawSource source(file, what, text, static_cast<std::size_t>(at));
            decodeBinary(file, what, source, vti, a.type, count, sink);
        }
    }
    if (!sink.full()) throw FileError(file, what + ": fewer values than its extent needs");
}

std::vector<VtkArrayInfo> arrayInfos(const XmlPiece& piece) {
    std::vector<VtkArrayInfo> out;
    for (const XmlArray& a : piece.arrays) out.push_back(a.info);
    return out;
}

std::shared_ptr<Volume> readImageData(const fs::path& file, const VtkReadOptions& options) {
    const MappedFile mapped(file);
    const std::string_view text = mapped.text();
    reportProgress(options.progress, 0.0, "reading");
    const VtiFile vti = parseVti(file, text);
    const XmlPiece& first = vti.pieces.front();
    const std::vector<VtkArrayInfo> infos = arrayInfos(first);
    std::size_t defaultIndex = 0;
    for (std::size_t i = 0; i < infos.size(); ++i) {
        if (infos[i].name == first.activeScalars) defaultIndex = i;
    }
    const detail::ArraySelection selection = detail::parseArraySelection(options.array);
    const std::size_t index = detail::chooseArray(file, infos, selection, defaultIndex);
    const VtkArrayInfo& chosen = infos[index];
    const SampleType type = first.arrays[index].type;

    const Dims3 dims = extentDims(vti.wholeExtent);
    const bool whole = chosen.components == 1;
    const ScalarType outType = whole ? volumeTypeFor(type) : detail::reducedType(type);
    auto volume = allocateVolume(file, dims, outType);
    const glm::dvec3 firstIndex(static_cast<double>(vti.wholeExtent[0]), static_cast<double>(vti.wholeExtent[2]),
                                static_cast<double>(vti.wholeExtent[4]));
    setGeometry(file, *volume, vti.spacing, vti.origin + vti.direction * (vti.spacing * firstIndex), vti.direction);
    volume->setName(selection.component >= 0 ? chosen.name + "[" + std::to_string(selection.component) + "]" : chosen.name);

    for (std::size_t p = 0; p < vti.pieces.size(); ++p) {
        const XmlPiece& piece = vti.pieces[p];
        const auto it = std::find_if(piece.arrays.begin(), piece.arrays.end(), [&](const XmlArray& a) { return a.info.name == chosen.name; });
        if (it == piece.arrays.end()) throw FileError(file, "Piece " + std::to_string(p) + " has no array " + quoteForMessage(chosen.name));
        if (it->type != type || it->info.components != chosen.components) {
            throw FileError(file, "array " + quoteForMessage(chosen.name) + " differs in type between pieces");
        }
        const Dims3 pd = extentDims(piece.extent);
        const std::uint64_t tuples = checkedVoxelCount(pd);
        const std::uint64_t values = checkedMultiply(tuples, static_cast<std::uint64_t>(chosen.components), "array size");
        const bool coversAll = pd == dims;
        if (whole && coversAll) {
            decodeArray(file, text, vti, *it, values, volume->mutableBytes());
        } else {
            // Decode the piece, then fold components and place its rows into the volume.
            const std::uint64_t bytes = checkedMultiply(values, scalarSize(volumeTypeFor(type)), "array size");
            namingLimits(file, [&] { checkAllocation(bytes, "DataArray " + quoteForMessage(chosen.name) + " of piece " + std::to_string(p)); });
            std::vector<std::byte> decoded(static_cast<std::size_t>(bytes));
            decodeArray(file, text, vti, *it, values, decoded);
            std::vector<double> reduced;
            if (!whole) {
                reduced.resize(static_cast<std::size_t>(tuples));
                detail::TupleReducer reducer(chosen.components, selection.component, reduced);
                visitScalarType(volumeTypeFor(type), [&]<class T>(T) {
                    const T* v = reinterpret_cast<const T*>(decoded.data());
                    for (std::uint64_t i = 0; i < values; ++i) reducer.push(static_cast<double>(v[i]));
                });
            }
            const std::uint64_t ox = static_cast<std::uint64_t>(piece.extent[0] - vti.wholeExtent[0]);
            const std::uint64_t oy = static_cast<std::uint64_t>(piece.extent[2] - vti.wholeExtent[2]);
            const std::uint64_t oz = static_cast<std::uint64_t>(piece.extent[4] - vti.wholeExtent[4]);
            visitScalarType(outType, [&]<class T>(T) {
                auto dst = volume->mutableValues<T>();
                for (std::uint64_t z = 0; z < pd[2]; ++z) {
                    for (std::uint64_t y = 0; y < pd[1]; ++y) {
                        const std::uint64_t src = pd[0] * (y + pd[1] * z);
                        T* row = dst.data() + volume->linearIndex(ox, oy + y, oz + z);
                        if (whole) std::memcpy(row, decoded.data() + src * sizeof(T), pd[0] * sizeof(T));
                        else for (std::uint64_t x = 0; x < pd[0]; ++x) row[x] = static_cast<T>(reduced[src + x]);
                    }
                }
            });
        }
        reportProgress(options.progress, static_cast<double>(p + 1) / static_cast<double>(vti.pieces.size()), "reading");
    }
    return volume;
}

class VtiImporter final : public VolumeImporter {
public:
    std::string_view format() const noexcept override { return "vti"; }
    std::string_view displayName() const noexcept override { return "VTK XML ImageData"; }
    std::span<const std::string_view> extensions() const noexcept override { return kExtensions; }
    std::string_view selector() const noexcept override { return "array"; }
    bool sniff(std::string_view head) const noexcept override {
        const std::string_view t = trim(head);
        // Any VTK XML file: one of another type is then refused with a message naming its type.
        return t.starts_with("<") && head.find("<VTKFile") != std::string_view::npos;
    }
    std::string_view signatureDescription() const noexcept override { return "is not a VTK XML file (no <VTKFile> element)"; }
    std::shared_ptr<Volume> read(const fs::path& file, const VolumeReadOptions& options) const override {
        if (options.timeStep && *options.timeStep != 0) throw FileError(file, "a .vti file has one time step; step " + std::to_string(*options.timeStep) + " does not exist");
        return readVti(file, {.array = options.grid, .maxUpsampling = 4, .progress = options.progress});
    }
    VolumeFileContents contents(const fs::path& file) const override {
        VolumeFileContents c;
        c.arrays = listVtkArrays(file);
        return c;
    }

private:
    static constexpr std::array<std::string_view, 1> kExtensions{".vti"};
};

}  // namespace

std::shared_ptr<Volume> readVti(const fs::path& file, const VtkReadOptions& options) {
    return io::namingLimits(file, [&] { return readImageData(file, options); });
}

std::vector<VtkArrayInfo> listVtkArrays(const fs::path& file) {
    {
        const MappedFile mapped(file);
        if (mapped.text().starts_with("# vtk DataFile Version")) return detail::listLegacyArrays(file);
    }
    return detail::listVtiArrays(file);
}

namespace detail {
std::vector<VtkArrayInfo> listVtiArrays(const fs::path& file) {
    return io::namingLimits(file, [&] {
        const MappedFile mapped(file);
        return arrayInfos(parseVti(file, mapped.text()).pieces.front());
    });
}

const VolumeImporter& vtiImporter() {
    static const VtiImporter importer;
    return importer;
}
}  // namespace detail

}  // namespace bauvox::importers
