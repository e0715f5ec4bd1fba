// The only translation unit that runs IFC++'s reader and its carve geometry converter (a large
// header-only template library, so it is compiled once, here). Everything that leaves this file
// is a bauvox type.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include <ifcpp/IFC4/include/IfcBuilding.h>
#include <ifcpp/IFC4/include/IfcBuildingStorey.h>
#include <ifcpp/IFC4/include/IfcConversionBasedUnit.h>
#include <ifcpp/IFC4/include/IfcElement.h>
#include <ifcpp/IFC4/include/IfcFeatureElementSubtraction.h>
#include <ifcpp/IFC4/include/IfcGloballyUniqueId.h>
#include <ifcpp/IFC4/include/IfcLabel.h>
#include <ifcpp/IFC4/include/IfcLengthMeasure.h>
#include <ifcpp/IFC4/include/IfcPolyline.h>
#include <ifcpp/IFC4/include/IfcProduct.h>
#include <ifcpp/IFC4/include/IfcProductRepresentation.h>
#include <ifcpp/IFC4/include/IfcProject.h>
#include <ifcpp/IFC4/include/IfcRelAggregates.h>
#include <ifcpp/IFC4/include/IfcRelContainedInSpatialStructure.h>
#include <ifcpp/IFC4/include/IfcSIPrefix.h>
#include <ifcpp/IFC4/include/IfcSite.h>
#include <ifcpp/IFC4/include/IfcSIUnit.h>
#include <ifcpp/IFC4/include/IfcSIUnitName.h>
#include <ifcpp/IFC4/include/IfcSpace.h>
#include <ifcpp/IFC4/include/IfcSpatialElement.h>
#include <ifcpp/IFC4/include/IfcUnitAssignment.h>
#include <ifcpp/IFC4/include/IfcUnitEnum.h>
#include <ifcpp/geometry/Carve/GeometryConverter.h>
#include <ifcpp/model/BuildingException.h>
#include <ifcpp/model/BuildingModel.h>
#include <ifcpp/model/UnitConverter.h>
#include <ifcpp/reader/ReaderSTEP.h>

#include "bauvox/core/Error.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/IfcModel.hpp"
#include "ifc/IfcGeoreference.hpp"
#include "ifc/IfcSemantics.hpp"
#include "ifc/IfcText.hpp"
#include "ifc/StepHeader.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

/// IFC++ needs roughly this many bytes of memory per byte of STEP text (measured: about 20 on
/// the shared models; the entity objects, their inverse links and the geometry).
constexpr std::uint64_t kMemoryPerFileByte = 32;
constexpr std::size_t kKeptMessages = 20;
const glm::vec4 kDefaultColour{0.8f, 0.8f, 0.8f, 1.0f};

/// Collects what IFC++ reports (it never throws for a bad entity, it sends a message and goes on).
class MessageLog {
public:
    static void receive(void* self, shared_ptr<StatusCallback::Message> m) {
        static_cast<MessageLog*>(self)->add(*m);
    }
    void add(const StatusCallback::Message& m) {
        if (m.m_message_type != StatusCallback::MESSAGE_TYPE_ERROR &&
            m.m_message_type != StatusCallback::MESSAGE_TYPE_WARNING) {
            return;
        }
        ++count;
        if (kept.size() < kKeptMessages) {
            std::string text = ifc::toUtf8(m.m_message_text);
            while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
            if (m.m_entity) text = "#" + std::to_string(m.m_entity->m_entity_id) + ": " + text;
            kept.push_back(std::move(text));
        }
    }
    std::size_t count = 0;
    std::vector<std::string> kept;
};

std::string readWholeFile(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw FileError(file, "no such file");
    const std::uintmax_t size = fs::file_size(file, ec);
    if (ec) throw FileError(file, "cannot read its size: " + ec.message());
    if (size == 0) throw FileError(file, "empty file");
    checkAllocation(checkedMultiply(size, kMemoryPerFileByte, "IFC model memory estimate"),
                    "IFC model of " + std::to_string(size) + " bytes (about " +
                        std::to_string(kMemoryPerFileByte) + " bytes of memory per file byte)");
    std::string content(static_cast<std::size_t>(size), '\0');
    std::ifstream in(file, std::ios::binary);
    if (!in.read(content.data(), static_cast<std::streamsize>(size))) throw FileError(file, "cannot read the file");
    return content;
}

/// The length unit named in the project's IfcUnitAssignment ("MILLIMETRE", "FOOT").
std::string lengthUnitName(const shared_ptr<IfcProject>& project) {
    if (!project || !project->m_UnitsInContext) return "METRE";
    for (const shared_ptr<IfcUnit>& unit : project->m_UnitsInContext->m_Units) {
        const auto named = dynamic_pointer_cast<IfcNamedUnit>(unit);
        if (!named || !named->m_UnitType || named->m_UnitType->m_enum != IfcUnitEnum::ENUM_LENGTHUNIT) continue;
        if (const auto si = dynamic_pointer_cast<IfcSIUnit>(unit)) {
            std::string name = si->m_Name ? ifc::toUtf8(si->m_Name->toString()) : "METRE";
            if (si->m_Prefix) name = ifc::toUtf8(si->m_Prefix->toString()) + name;
            return name;
        }
        if (const auto converted = dynamic_pointer_cast<IfcConversionBasedUnit>(unit)) {
            return ifc::textOf(converted->m_Name);
        }
    }
    return "METRE";  // IFC's default when the project assigns no length unit
}

/// The name a spatial element is listed by: its Name, else its LongName, else @p fallback (an
/// unnamed site still makes a level of the tree).
template <typename Spatial>
std::string spatialName(const Spatial& element, const char* fallback) {
    std::string name = ifc::textOf(element.m_Name);
    if (name.empty()) name = ifc::textOf(element.m_LongName);
    return name.empty() ? std::string(fallback) : name;
}

/// Where an object sits in the IFC spatial structure: the storey, building, site and project
/// above it (each null when there is none).
struct SpatialPath {
    shared_ptr<IfcBuildingStorey> storey;
    shared_ptr<IfcBuilding> building;
    shared_ptr<IfcSite> site;
    shared_ptr<IfcProject> project;
};

/// The spatial structure above @p object, followed through spatial containment (an element in a
/// storey or in a space of it) and aggregation (a space, a part of an aggregate, a storey in a
/// building, a building in a site, a site in the project). The first element of each kind counts.
SpatialPath spatialPathOf(shared_ptr<IfcObjectDefinition> object) {
    SpatialPath path;
    // Containment chains are short; the bound guards against a cyclic (broken) file.
    for (int depth = 0; object && depth < 64; ++depth) {
        if (auto storey = dynamic_pointer_cast<IfcBuildingStorey>(object); storey && !path.storey) path.storey = storey;
        if (auto building = dynamic_pointer_cast<IfcBuilding>(object); building && !path.building) path.building = building;
        if (auto site = dynamic_pointer_cast<IfcSite>(object); site && !path.site) path.site = site;
        if (auto project = dynamic_pointer_cast<IfcProject>(object)) {
            path.project = project;
            break;
        }
        shared_ptr<IfcObjectDefinition> parent;
        if (const auto element = dynamic_pointer_cast<IfcElement>(object)) {
            for (const auto& weak : element->m_ContainedInStructure_inverse) {
                if (const auto rel = weak.lock(); rel && rel->m_RelatingStructure) {
                    parent = rel->m_RelatingStructure;
                    break;
                }
            }
        }
        if (!parent) {
            for (const auto& weak : object->m_Decomposes_inverse) {
                if (const auto rel = weak.lock(); rel && rel->m_RelatingObject) {
                    parent = rel->m_RelatingObject;
                    break;
                }
            }
        }
        object = parent;
    }
    return path;
}

/// Which representations are drawn: the body; the others (axis, footprint, bounding box, ...) are
/// plan symbols or helpers. A product without a body falls back to an unnamed representation.
int representationRank(const std::wstring& identifier) {
    if (identifier == L"Body") return 0;
    if (identifier == L"Body-FallBack" || identifier == L"Facetation") return 1;
    if (identifier.empty()) return 2;
    return -1;
}

/// The colour (RGB, alpha = opacity) of the first surface style in @p appearances, if any.
bool surfaceColour(const std::vector<shared_ptr<AppearanceData>>& appearances, glm::vec4& colour) {
    for (const shared_ptr<AppearanceData>& a : appearances) {
        if (!a || (a->m_apply_to_geometry_type != AppearanceData::GEOM_TYPE_SURFACE &&
                   a->m_apply_to_geometry_type != AppearanceData::GEOM_TYPE_ANY)) {
            continue;
        }
        const vec4& d = a->m_color_diffuse;
        // IFC++ stores opacity (1 - IFC Transparency) in the diffuse alpha.
        colour = glm::clamp(glm::vec4(static_cast<float>(d.r()), static_cast<float>(d.g()), static_cast<float>(d.b()),
                                      static_cast<float>(d.a())),
                            glm::vec4(0.0f), glm::vec4(1.0f));
        return true;
    }
    return false;
}

/// Triangles of one product, in building coordinates, before the parts are laid out.
struct PartGeometry {
    MeshPart part;
    int storeyRank = -1;
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec4> colours;
    bool coloured = false;
};

/// Appends one carve face (a planar polygon, possibly concave after the CSG) as triangles.
void warn(MessageLog& log, BuildingEntity* entity, const wchar_t* text) {
    StatusCallback::Message m;
    m.m_message_type = StatusCallback::MESSAGE_TYPE_WARNING;
    m.m_message_text = text;
    m.m_entity = entity;
    log.add(m);
}

/// Works around IFC++ crashes found by fuzzing (docs/fuzzing.md). IFC++ reads a reference to a
/// missing entity or one of the wrong type as null, and some of its converters dereference such
/// nulls unchecked:
/// - RepresentationConverter::subtractOpenings reads an opening's ObjectPlacement before testing
///   it (an optional attribute, so even a valid file can do this). Such an opening loses its
///   representation (subtractOpenings skips those): it is not cut.
/// - CurveConverter::convertIfcCurve reads an IfcPolyline's first point unchecked. Null points
///   are dropped from the polyline.
/// - subtractOpenings converts each representation of an opening unchecked. Null representations
///   are dropped from every product representation.
/// Each repair is reported in the log.
void repairForIfcPlusPlus(BuildingModel& model, MessageLog& log) {
    for (const auto& [id, entity] : model.getMapIfcEntities()) {
        if (const auto opening = dynamic_pointer_cast<IfcFeatureElementSubtraction>(entity)) {
            if (!opening->m_ObjectPlacement && opening->m_Representation) {
                opening->m_Representation.reset();
                warn(log, opening.get(), L"opening without an ObjectPlacement: not cut");
            }
        } else if (const auto shape = dynamic_pointer_cast<IfcProductRepresentation>(entity)) {
            auto& representations = shape->m_Representations;
            const auto kept = std::remove(representations.begin(), representations.end(), nullptr);
            if (kept != representations.end()) {
                representations.erase(kept, representations.end());
                warn(log, shape.get(), L"representation missing or not an IfcRepresentation: dropped");
            }
        } else if (const auto polyline = dynamic_pointer_cast<IfcPolyline>(entity)) {
            auto& points = polyline->m_Points;
            const auto kept = std::remove(points.begin(), points.end(), nullptr);
            if (kept != points.end()) {
                points.erase(kept, points.end());
                warn(log, polyline.get(), L"polyline point missing or not an IfcCartesianPoint: dropped");
            }
        }
    }
}

void addFace(const carve::mesh::Face<3>& face, const carve::math::Matrix& toBuilding, const glm::vec4& colour,
             PartGeometry& out) {
    std::vector<glm::dvec3> corners;
    corners.reserve(face.nVertices());
    const carve::mesh::Edge<3>* edge = face.edge;
    for (std::size_t i = 0; i < face.nVertices(); ++i, edge = edge->next) {
        const carve::geom::vector<3> p = toBuilding * edge->vert->v;
        corners.emplace_back(p.x, p.y, p.z);
    }
    if (corners.size() < 3) return;
    // Newell's normal: robust for any planar polygon, and already in building coordinates.
    glm::dvec3 normal(0.0);
    for (std::size_t i = 0; i < corners.size(); ++i) {
        const glm::dvec3& a = corners[i];
        const glm::dvec3& b = corners[(i + 1) % corners.size()];
        normal += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    const double length = glm::length(normal);
    if (!(length > 0.0) || !std::isfinite(length)) return;  // degenerate face
    normal /= length;

    std::vector<carve::triangulate::tri_idx> triangles;
    if (corners.size() == 3) {
        triangles.emplace_back(0, 1, 2);
    } else {
        // Project onto the plane's dominant axes and ear-clip.
        const glm::dvec3 n = glm::abs(normal);
        const int drop = n.x >= n.y && n.x >= n.z ? 0 : (n.y >= n.z ? 1 : 2);
        const int u = (drop + 1) % 3, v = (drop + 2) % 3;
        std::vector<carve::geom2d::P2> projected;
        projected.reserve(corners.size());
        for (const glm::dvec3& c : corners) projected.push_back(carve::geom::VECTOR(c[u], c[v]));
        try {
            carve::triangulate::triangulate(projected, triangles);
        } catch (const std::exception&) {
            triangles.clear();
        }
        if (triangles.size() != corners.size() - 2) {  // triangulation gave up: a fan is better than a hole
            triangles.clear();
            for (unsigned i = 1; i + 1 < corners.size(); ++i) triangles.emplace_back(0, i, i + 1);
        }
    }
    for (const carve::triangulate::tri_idx& t : triangles) {
        for (const unsigned k : t.v) {
            out.positions.emplace_back(corners[k]);
            out.normals.emplace_back(normal);
            out.colours.push_back(colour);
        }
    }
}

/// Converts the chosen representations of one product into triangles.
void addProductGeometry(ProductShapeData& shape, PartGeometry& out) {
    int bestRank = std::numeric_limits<int>::max();
    for (const auto& representation : shape.m_vec_representations) {
        const int rank = representation ? representationRank(representation->m_representation_identifier) : -1;
        if (rank < 0) continue;
        bool hasMeshes = false;
        for (const auto& item : representation->m_vec_item_data) {
            hasMeshes = hasMeshes || (item && (!item->m_meshsets.empty() || !item->m_meshsets_open.empty()));
        }
        if (hasMeshes) bestRank = std::min(bestRank, rank);
    }
    const carve::math::Matrix toBuilding = shape.getTransform();
    glm::vec4 productColour = kDefaultColour;
    const bool productStyled = surfaceColour(shape.getAppearances(), productColour);
    for (const auto& representation : shape.m_vec_representations) {
        if (!representation || representationRank(representation->m_representation_identifier) != bestRank) continue;
        glm::vec4 representationColour = productColour;
        const bool representationStyled =
            surfaceColour(representation->m_vec_representation_appearances, representationColour) || productStyled;
        for (const auto& item : representation->m_vec_item_data) {
            if (!item) continue;
            glm::vec4 colour = representationColour;
            const bool styled = surfaceColour(item->m_vec_item_appearances, colour) || representationStyled;
            if (styled && !out.coloured) {
                out.part.colour = colour;
                out.coloured = true;
            }
            for (const auto* meshsets : {&item->m_meshsets, &item->m_meshsets_open}) {
                for (const auto& meshset : *meshsets) {
                    if (!meshset) continue;
                    for (const carve::mesh::Mesh<3>* mesh : meshset->meshes) {
                        for (const carve::mesh::Face<3>* face : mesh->faces) addFace(*face, toBuilding, colour, out);
                    }
                }
            }
        }
    }
}

/// True if @p product has a representation meant to be drawn (so no triangles means it failed).
bool hasBodyRepresentation(const IfcProduct& product) {
    if (!product.m_Representation) return false;
    for (const auto& representation : product.m_Representation->m_Representations) {
        if (!representation || representation->m_Items.empty()) continue;
        const std::wstring id = representation->m_RepresentationIdentifier
                                    ? representation->m_RepresentationIdentifier->m_value
                                    : std::wstring();
        if (representationRank(id) >= 0) return true;
    }
    return false;
}

}  // namespace

bool isIfcFile(const fs::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".ifc";
}

IfcModel loadIfcModel(const fs::path& file, const IfcReadOptions& options) {
    reportProgress(options.progress, 0.0, "reading IFC");
    std::string content = readWholeFile(file);
    const ifc::StepHeader header = ifc::checkStepHeader(file, content);

    MessageLog log;
    auto model = std::make_shared<BuildingModel>();
    model->setMessageCallBack(&log, &MessageLog::receive);
    try {
        ReaderSTEP reader;
        reader.setMessageCallBack(&log, &MessageLog::receive);
        reader.loadModelFromString(content, model);  // edits content in place (strips comments)
    } catch (const OutOfMemoryException&) {
        throw LimitError(file.string() + ": out of memory while parsing the IFC model");
    } catch (const std::exception& e) {
        throw FileError(file, std::string("cannot read model: ") + e.what());
    } catch (...) {
        throw FileError(file, "cannot read model: IFC++ failed without saying why");
    }
    content = std::string();  // the text is no longer needed; the entities are
    if (model->getMapIfcEntities().empty()) {
        throw FileError(file, "cannot read model: the DATA section holds no entity IFC++ knows");
    }
    const shared_ptr<IfcProject> project = model->getIfcProject();
    if (!project) throw FileError(file, "cannot read model: no IfcProject");
    reportProgress(options.progress, 0.4, "IFC geometry");

    repairForIfcPlusPlus(*model, log);
    GeometryConverter converter(model);
    converter.setMessageCallBack(&log, &MessageLog::receive);
    try {
        converter.convertGeometry();
    } catch (const OutOfMemoryException&) {
        throw LimitError(file.string() + ": out of memory while converting the IFC geometry");
    } catch (const std::exception& e) {
        throw FileError(file, std::string("cannot convert the IFC geometry: ") + e.what());
    } catch (const carve::exception& e) {  // carve's exceptions are not std::exceptions
        throw FileError(file, "cannot convert the IFC geometry: " + e.str());
    } catch (...) {
        throw FileError(file, "cannot convert the IFC geometry: IFC++ failed without saying why");
    }
    reportProgress(options.progress, 0.9, "IFC parts");

    IfcModel out;
    out.schema = header.schema;
    out.metresPerUnit = model->getUnitConverter()->getLengthInMeterFactor();
    out.lengthUnit = lengthUnitName(project);
    const ifc::ProjectUnits units = ifc::projectUnits(project, out.metresPerUnit);
    out.georeference = ifc::readGeoreference(*model, out.metresPerUnit);

    // Storeys, lowest first: parts are grouped by them, so Mesh::storeys() lists them bottom-up.
    std::vector<std::pair<shared_ptr<IfcBuildingStorey>, double>> storeys;
    for (const auto& [id, entity] : model->getMapIfcEntities()) {
        if (auto storey = dynamic_pointer_cast<IfcBuildingStorey>(entity)) {
            const double elevation = storey->m_Elevation ? storey->m_Elevation->m_value * out.metresPerUnit
                                                         : std::numeric_limits<double>::quiet_NaN();
            storeys.emplace_back(storey, elevation);
        }
    }
    std::stable_sort(storeys.begin(), storeys.end(), [](const auto& a, const auto& b) {
        const double ea = std::isnan(a.second) ? 0.0 : a.second, eb = std::isnan(b.second) ? 0.0 : b.second;
        return ea < eb;
    });
    std::map<const IfcBuildingStorey*, int> storeyRank;
    for (const auto& [storey, elevation] : storeys) {
        storeyRank[storey.get()] = static_cast<int>(out.storeys.size());
        out.storeys.push_back({ifc::textOf(storey->m_Name), ifc::textOf(storey->m_GlobalId), elevation});
    }

    std::vector<PartGeometry> parts;
    std::map<std::string, int> idUses;
    for (const auto& [id, shape] : converter.getShapeInputData()) {
        if (!shape) continue;
        const auto product = dynamic_pointer_cast<IfcProduct>(shape->m_ifc_object_definition.lock());
        if (!product) continue;
        PartGeometry geometry;
        geometry.part.colour = kDefaultColour;
        addProductGeometry(*shape, geometry);
        if (geometry.positions.empty()) {
            if (hasBodyRepresentation(*product)) ++out.failedProducts;
            continue;
        }
        MeshPart& part = geometry.part;
        part.type = product->className();
        part.name = ifc::textOf(product->m_Name);
        part.id = ifc::textOf(product->m_GlobalId);
        if (part.id.empty()) part.id = "#" + std::to_string(id);
        // Ids must be unique even when a (broken) file repeats a GlobalId.
        if (const int n = idUses[part.id]++; n > 0) part.id.append("#").append(std::to_string(n));
        const SpatialPath spatial = spatialPathOf(product);
        if (spatial.storey) {
            part.storey = ifc::textOf(spatial.storey->m_Name);
            geometry.storeyRank = storeyRank[spatial.storey.get()];
        }
        if (spatial.building) part.building = spatialName(*spatial.building, "Building");
        if (spatial.site) part.site = spatialName(*spatial.site, "Site");
        if (spatial.project) part.project = spatialName(*spatial.project, "Project");
        // Rooms are kept for lists, clipping and framing, not drawn over the building.
        part.visible = !dynamic_pointer_cast<IfcSpace>(product);
        ifc::describeProduct(*product, units, part);
        if (!geometry.coloured) {
            if (const auto colour = ifc::materialColour(*product)) {
                part.colour = *colour;
                std::fill(geometry.colours.begin(), geometry.colours.end(), *colour);
            }
        }
        parts.push_back(std::move(geometry));
    }
    std::stable_sort(parts.begin(), parts.end(),
                     [](const PartGeometry& a, const PartGeometry& b) { return a.storeyRank < b.storeyRank; });

    std::uint64_t vertexCount = 0;
    for (const PartGeometry& g : parts) vertexCount += g.positions.size();
    if (vertexCount == 0) {
        throw FileError(file, out.failedProducts == 0 ? std::string("model contains no triangles")
                                                      : "model contains no triangles (" + std::to_string(out.failedProducts) +
                                                            " products with geometry IFC++ could not convert)");
    }
    if (vertexCount > std::numeric_limits<std::uint32_t>::max()) {
        throw FileError(file, "model has more than 4 billion vertices");
    }
    checkAllocation(checkedMultiply(vertexCount, sizeof(glm::vec3) * 2 + sizeof(glm::vec4) + sizeof(std::uint32_t),
                                    "IFC mesh size"),
                    "IFC mesh of " + std::to_string(vertexCount) + " vertices");
    Mesh& mesh = out.mesh;
    mesh.positions.reserve(vertexCount);
    mesh.normals.reserve(vertexCount);
    mesh.colours.reserve(vertexCount);
    mesh.indices.reserve(vertexCount);
    for (PartGeometry& g : parts) {
        const auto base = static_cast<std::uint32_t>(mesh.positions.size());
        g.part.firstIndex = static_cast<std::uint32_t>(mesh.indices.size());
        g.part.indexCount = static_cast<std::uint32_t>(g.positions.size());
        mesh.positions.insert(mesh.positions.end(), g.positions.begin(), g.positions.end());
        mesh.normals.insert(mesh.normals.end(), g.normals.begin(), g.normals.end());
        mesh.colours.insert(mesh.colours.end(), g.colours.begin(), g.colours.end());
        for (std::uint32_t i = 0; i < g.part.indexCount; ++i) mesh.indices.push_back(base + i);
        mesh.parts.push_back(std::move(g.part));
    }
    mesh.validate();
    out.messages = std::move(log.kept);
    out.messageCount = log.count;
    reportProgress(options.progress, 1.0, "IFC parts");
    return out;
}

}  // namespace bauvox::importers
