// A small IFC4 STEP writer for the sample models: one product per mesh part, its triangles as a
// faceted B-rep, its colour and transparency as a surface style, contained in (or, for rooms,
// aggregated into) its storey. Enough for bauvox's IFC reader (IFC++) and for other IFC viewers to
// show the model with its classes, storeys and rooms; not a general IFC exporter.

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <sstream>

#include "bauvox/core/AtomicFile.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/samples/Samples.hpp"

namespace bauvox::samples {

namespace fs = std::filesystem;

namespace {

/// A STEP real: the shortest digits that read back as @p v (so a float coordinate is written as
/// "0.3", not as its double expansion), always with a decimal point ("2.", "1.E-05").
template <typename Real> std::string real(Real v) {
    std::array<char, 64> buffer{};
    const auto end = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v).ptr;
    std::string s(buffer.data(), end);
    const auto e = s.find('e');
    std::string mantissa = e == std::string::npos ? s : s.substr(0, e);
    if (mantissa.find('.') == std::string::npos) mantissa += '.';
    if (e != std::string::npos) {
        mantissa += 'E';
        mantissa.append(s, e + 1);
    }
    return mantissa;
}

/// A STEP string: quotes doubled; the sample names are ASCII.
std::string text(std::string_view s) {
    std::string out = "'";
    for (char c : s) {
        if (c == '\'') out += "''";
        else out += c;
    }
    return out + "'";
}

/// A deterministic IFC GlobalId (22 characters of IFC's base-64 alphabet) from @p key: two FNV-1a
/// hashes make the 128 bits, so the same model gives the same ids every run.
std::string globalId(std::string_view key) {
    static constexpr char kAlphabet[] = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";
    const auto fnv = [&](std::uint64_t seed) {
        std::uint64_t h = seed;
        for (char c : key) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
        return h;
    };
    const std::uint64_t hi = fnv(0xcbf29ce484222325ull), lo = fnv(0x84222325cbf29ce4ull);
    std::string id(22, '0');
    // 2 bits in the first character, then 21 x 6 bits.
    id[0] = kAlphabet[hi >> 62];
    for (int i = 1; i < 22; ++i) {
        const int bit = 128 - 2 - 6 * i;  // the lowest bit of this character's 6
        const std::uint64_t six = bit >= 64 ? (hi >> (bit - 64)) & 63u
                                            : bit > 58 ? ((hi << (64 - bit)) | (lo >> bit)) & 63u : (lo >> bit) & 63u;
        id[static_cast<std::size_t>(i)] = kAlphabet[six];
    }
    return id;
}

/// IFC4 entity and predefined type (as a STEP enumeration, ".FLOOR.") of a part: the part's own
/// MeshPart::predefinedType, or its class's usual one when it has none.
struct ProductKind {
    std::string entity;
    std::string predefined;
};

ProductKind kindOf(const MeshPart& part) {
    const auto kind = [&](const char* entity, const char* usual) {
        std::string predefined(1, '.');
        predefined.append(part.predefinedType.empty() ? usual : part.predefinedType).append(".");
        return ProductKind{entity, predefined};
    };
    if (part.type == "IfcSlab") return kind("IFCSLAB", "FLOOR");
    if (part.type == "IfcRoof") return kind("IFCROOF", "GABLE_ROOF");
    if (part.type == "IfcWindow") return kind("IFCWINDOW", "WINDOW");
    if (part.type == "IfcSpace") return kind("IFCSPACE", "INTERNAL");
    return kind("IFCWALL", "SOLIDWALL");
}

class StepWriter {
public:
    /// Appends entity @p body ("IFCCARTESIANPOINT((0.,0.,0.))") and returns its reference "#n".
    std::string add(const std::string& body) {
        data_ << '#' << ++next_ << '=' << body << ";\n";
        std::string reference(1, '#');  // (not "#" + ...: GCC 12 warns falsely, -Wrestrict)
        reference += std::to_string(next_);
        return reference;
    }
    std::string data() const { return data_.str(); }

private:
    std::ostringstream data_;
    int next_ = 0;
};

std::string list(const std::vector<std::string>& refs) {
    std::string out = "(";
    for (std::size_t i = 0; i < refs.size(); ++i) {
        if (i > 0) out += ',';
        out += refs[i];
    }
    return out + ")";
}

}  // namespace

void writeIfc4(const Mesh& mesh, const std::vector<IfcStoreyOut>& storeys, const std::vector<std::size_t>& partStorey,
               const fs::path& file, const std::string& projectName) {
    if (partStorey.size() != mesh.parts.size()) throw Error("writeIfc4: one storey index per part is needed");
    StepWriter w;
    const std::string person = w.add("IFCPERSON($,$,'bauvox',$,$,$,$,$)");
    const std::string organisation = w.add("IFCORGANIZATION($,'bauvox',$,$,$)");
    const std::string owner = w.add("IFCPERSONANDORGANIZATION(" + person + "," + organisation + ",$)");
    const std::string application = w.add("IFCAPPLICATION(" + organisation + ",'1','bauvox samples','bauvox')");
    // A fixed creation date keeps the file the same bytes every run.
    const std::string history = w.add("IFCOWNERHISTORY(" + owner + "," + application + ",$,.ADDED.,1765756800," + owner + "," + application + ",1765756800)");
    const std::string origin = w.add("IFCCARTESIANPOINT((0.,0.,0.))");
    const std::string zAxis = w.add("IFCDIRECTION((0.,0.,1.))");
    const std::string xAxis = w.add("IFCDIRECTION((1.,0.,0.))");
    const std::string frame = w.add("IFCAXIS2PLACEMENT3D(" + origin + "," + zAxis + "," + xAxis + ")");
    const std::string north = w.add("IFCDIRECTION((0.,1.))");
    const std::string context = w.add("IFCGEOMETRICREPRESENTATIONCONTEXT($,'Model',3,1.E-05," + frame + "," + north + ")");
    const std::string body = w.add("IFCGEOMETRICREPRESENTATIONSUBCONTEXT('Body','Model',*,*,*,*," + context + ",$,.MODEL_VIEW.,$)");
    const std::string metre = w.add("IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)");
    const std::string units = w.add("IFCUNITASSIGNMENT((" + metre + "))");
    const std::string rel = "," + history + ",$,$,";
    const std::string project = w.add("IFCPROJECT(" + text(globalId(projectName + "/project")) + "," + history + "," + text(projectName) +
                                      ",$,$,$,$,(" + context + ")," + units + ")");
    const std::string sitePlacement = w.add("IFCLOCALPLACEMENT($," + frame + ")");
    const std::string site = w.add("IFCSITE(" + text(globalId(projectName + "/site")) + "," + history + ",'Site',$,$," + sitePlacement +
                                   ",$,$,.ELEMENT.,$,$,$,$,$)");
    w.add("IFCRELAGGREGATES(" + text(globalId(projectName + "/project-site")) + rel + project + ",(" + site + "))");
    const std::string buildingPlacement = w.add("IFCLOCALPLACEMENT(" + sitePlacement + "," + frame + ")");
    const std::string building = w.add("IFCBUILDING(" + text(globalId(projectName + "/building")) + "," + history + "," + text(projectName) +
                                       ",$,$," + buildingPlacement + ",$,$,.ELEMENT.,$,$,$)");
    w.add("IFCRELAGGREGATES(" + text(globalId(projectName + "/site-building")) + rel + site + ",(" + building + "))");
    std::vector<std::string> storeyRefs, storeyPlacements;
    for (const IfcStoreyOut& s : storeys) {
        storeyPlacements.push_back(w.add("IFCLOCALPLACEMENT(" + buildingPlacement + "," + frame + ")"));
        storeyRefs.push_back(w.add("IFCBUILDINGSTOREY(" + text(globalId(projectName + "/storey/" + s.name)) + "," + history + "," + text(s.name) +
                                   ",$,$," + storeyPlacements.back() + ",$,$,.ELEMENT.," + real(s.elevation) + ")"));
    }
    w.add("IFCRELAGGREGATES(" + text(globalId(projectName + "/building-storeys")) + rel + building + "," + list(storeyRefs) + ")");

    std::vector<std::vector<std::string>> contained(storeys.size()), rooms(storeys.size());
    for (std::size_t i = 0; i < mesh.parts.size(); ++i) {
        const MeshPart& part = mesh.parts[i];
        if (partStorey[i] >= storeys.size()) throw Error("writeIfc4: part " + part.name + " has no storey");
        const bool enumeration = std::all_of(part.predefinedType.begin(), part.predefinedType.end(),
                                             [](char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'; });
        if (!enumeration) throw Error("writeIfc4: part " + part.name + ": predefined type \"" + part.predefinedType + "\" is not an IFC enumeration");
        // The part's triangles as a faceted B-rep: its own points, one triangular face each.
        std::vector<std::string> points;
        std::vector<std::uint32_t> localOf(mesh.positions.size(), UINT32_MAX);
        std::vector<std::string> faces;
        for (std::uint64_t k = part.firstIndex; k + 3 <= std::uint64_t{part.firstIndex} + part.indexCount; k += 3) {
            std::array<std::string, 3> corner;
            for (int c = 0; c < 3; ++c) {
                const std::uint32_t v = mesh.indices[k + static_cast<std::uint64_t>(c)];
                if (localOf[v] == UINT32_MAX) {
                    const glm::vec3& p = mesh.positions[v];
                    localOf[v] = static_cast<std::uint32_t>(points.size());
                    points.push_back(w.add("IFCCARTESIANPOINT((" + real(p.x) + "," + real(p.y) + "," + real(p.z) + "))"));
                }
                corner[static_cast<std::size_t>(c)] = points[localOf[v]];
            }
            const std::string loop = w.add("IFCPOLYLOOP((" + corner[0] + "," + corner[1] + "," + corner[2] + "))");
            const std::string bound = w.add("IFCFACEOUTERBOUND(" + loop + ",.T.)");
            faces.push_back(w.add("IFCFACE((" + bound + "))"));
        }
        const std::string shell = w.add("IFCCLOSEDSHELL(" + list(faces) + ")");
        const std::string brep = w.add("IFCFACETEDBREP(" + shell + ")");
        const std::string colour = w.add("IFCCOLOURRGB($," + real(part.colour.r) + "," + real(part.colour.g) + "," + real(part.colour.b) + ")");
        const std::string rendering = w.add("IFCSURFACESTYLERENDERING(" + colour + "," + real(1.0f - part.colour.a) + ",$,$,$,$,$,$,.NOTDEFINED.)");
        const std::string style = w.add("IFCSURFACESTYLE(" + text(part.name) + ",.BOTH.,(" + rendering + "))");
        const std::string assignment = w.add("IFCPRESENTATIONSTYLEASSIGNMENT((" + style + "))");
        w.add("IFCSTYLEDITEM(" + brep + ",(" + assignment + "),$)");
        const std::string representation = w.add("IFCSHAPEREPRESENTATION(" + body + ",'Body','Brep',(" + brep + "))");
        const std::string shape = w.add("IFCPRODUCTDEFINITIONSHAPE($,$,(" + representation + "))");
        const std::string placement = w.add("IFCLOCALPLACEMENT(" + storeyPlacements[partStorey[i]] + "," + frame + ")");
        const ProductKind kind = kindOf(part);
        const std::string head = std::string(kind.entity) + "(" + text(globalId(projectName + "/part/" + part.name)) + "," + history + "," +
                                 text(part.name) + ",$,$," + placement + "," + shape + ",";
        if (part.type == "IfcSpace") {
            rooms[partStorey[i]].push_back(w.add(head + text(part.longName) + ",.ELEMENT.," + kind.predefined + ",$)"));
        } else if (part.type == "IfcWindow") {
            contained[partStorey[i]].push_back(w.add(head + "$,$,$," + kind.predefined + ",.SINGLE_PANEL.,$)"));
        } else {
            contained[partStorey[i]].push_back(w.add(head + "$," + kind.predefined + ")"));
        }
    }
    for (std::size_t s = 0; s < storeys.size(); ++s) {
        const std::string key = projectName + "/storey/" + storeys[s].name;
        if (!contained[s].empty()) {
            w.add("IFCRELCONTAINEDINSPATIALSTRUCTURE(" + text(globalId(key + "/contains")) + rel + list(contained[s]) + "," + storeyRefs[s] + ")");
        }
        if (!rooms[s].empty()) w.add("IFCRELAGGREGATES(" + text(globalId(key + "/spaces")) + rel + storeyRefs[s] + "," + list(rooms[s]) + ")");
    }

    writeFileAtomically(file, [&](std::ostream& out) {
        out << "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ViewDefinition [ReferenceView]'),'2;1');\n"
            << "FILE_NAME(" << text(file.filename().string()) << ",'2025-12-15T00:00:00',(''),(''),'bauvox samples','bauvox','');\n"
            << "FILE_SCHEMA(('IFC4'));\nENDSEC;\nDATA;\n"
            << w.data() << "ENDSEC;\nEND-ISO-10303-21;\n";
    });
}

}  // namespace bauvox::samples
