#include "bauvox/importers/MeshImporter.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <map>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/ProgressHandler.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "bauvox/core/Error.hpp"
#include "bauvox/importers/IfcModel.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "reader/ReaderJobs.hpp"

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kIfcGlobalIdLength = 22;

bool isIfcGlobalIdChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '$';
}

std::string lowerExtension(const fs::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

glm::dmat4 toGlm(const aiMatrix4x4& m) {
    // aiMatrix4x4 is row-major (m[row][col]); glm is column-major.
    glm::dmat4 out;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) out[c][r] = m[static_cast<unsigned>(r)][static_cast<unsigned>(c)];
    }
    return out;
}

/// Rotates a Y-up frame into the Z-up building frame: (x, y, z) -> (x, -z, y).
glm::dmat4 yUpToZUp() {
    glm::dmat4 m(1.0);
    m[1] = glm::dvec4(0, 0, 1, 0);   // old +y becomes +z
    m[2] = glm::dvec4(0, -1, 0, 0);  // old +z becomes -y
    return m;
}

class AssimpProgress final : public Assimp::ProgressHandler {
public:
    explicit AssimpProgress(const ProgressCallback& callback) : callback_(callback) {}
    bool Update(float percentage) override {
        if (!callback_) return true;
        const double fraction = percentage < 0 ? 0.0 : std::min(1.0, static_cast<double>(percentage));
        cancelled_ = !callback_(0.9 * fraction, "reading model");
        return !cancelled_;
    }
    bool cancelled() const { return cancelled_; }

private:
    const ProgressCallback& callback_;
    bool cancelled_ = false;
};

/// Geometry gathered for one part before the parts are laid out one after another.
struct PartGeometry {
    MeshPart part;
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec4> colours;
    std::vector<std::uint32_t> indices;
};

class SceneWalker {
public:
    SceneWalker(const aiScene& scene, bool ifc) : scene_(scene), ifc_(ifc) {}

    void walk(const aiNode& node, const glm::dmat4& parentTransform, int partIndex, const std::string& storey,
              const std::string& path) {
        const glm::dmat4 transform = parentTransform * toGlm(node.mTransformation);
        const std::string name = node.mName.C_Str();
        const std::string nodePath = path.empty() ? name : path + "/" + name;
        std::string currentStorey = storey;

        if (ifc_) {
            if (auto parsed = parseIfcNodeName(name)) {
                if (parsed->type == "IfcBuildingStorey") currentStorey = parsed->name;
                MeshPart part;
                part.name = parsed->name;
                part.type = parsed->type;
                part.id = parsed->globalId;
                part.storey = currentStorey;
                partIndex = addPart(std::move(part));
            }
        } else if (node.mNumMeshes > 0) {
            MeshPart part;
            part.name = name.empty() ? "part " + std::to_string(parts_.size() + 1) : name;
            part.id = nodePath;
            partIndex = addPart(std::move(part));
        }

        if (node.mNumMeshes > 0) {
            if (partIndex < 0) {
                MeshPart part;  // IFC geometry outside any element node
                part.name = name.empty() ? "unnamed" : name;
                part.id = nodePath;
                partIndex = addPart(std::move(part));
            }
            for (unsigned i = 0; i < node.mNumMeshes; ++i) {
                addMesh(*scene_.mMeshes[node.mMeshes[i]], transform, parts_[static_cast<std::size_t>(partIndex)]);
            }
        }
        for (unsigned c = 0; c < node.mNumChildren; ++c) {
            walk(*node.mChildren[c], transform, partIndex, currentStorey, nodePath);
        }
    }

    std::vector<PartGeometry>& parts() { return parts_; }

private:
    int addPart(MeshPart&& part) {
        PartGeometry geometry;
        geometry.part = std::move(part);
        parts_.push_back(std::move(geometry));
        return static_cast<int>(parts_.size() - 1);
    }

    glm::vec4 materialColour(unsigned materialIndex) const {
        glm::vec4 colour{0.8f, 0.8f, 0.8f, 1.0f};
        if (materialIndex >= scene_.mNumMaterials) return colour;
        const aiMaterial* material = scene_.mMaterials[materialIndex];
        aiColor4D diffuse;
        if (material->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) {
            colour = glm::vec4(diffuse.r, diffuse.g, diffuse.b, 1.0f);
        }
        float opacity = 1.0f;
        if (material->Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS) colour.a = opacity;
        return glm::clamp(colour, glm::vec4(0.0f), glm::vec4(1.0f));
    }

    void addMesh(const aiMesh& mesh, const glm::dmat4& transform, PartGeometry& target) {
        if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || mesh.mNumVertices == 0) return;
        const glm::vec4 colour = materialColour(mesh.mMaterialIndex);
        if (target.positions.empty() && target.indices.empty()) target.part.colour = colour;
        const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(transform)));
        const auto base = static_cast<std::uint32_t>(target.positions.size());
        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
            const aiVector3D& p = mesh.mVertices[v];
            target.positions.emplace_back(transform * glm::dvec4(p.x, p.y, p.z, 1.0));
            glm::dvec3 n(0.0, 0.0, 1.0);
            if (mesh.mNormals) n = normalMatrix * glm::dvec3(mesh.mNormals[v].x, mesh.mNormals[v].y, mesh.mNormals[v].z);
            const double length = glm::length(n);
            target.normals.emplace_back(length > 0.0 && std::isfinite(length) ? n / length : glm::dvec3(0, 0, 1));
            target.colours.push_back(colour);
        }
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            if (face.mNumIndices != 3) continue;
            for (unsigned k = 0; k < 3; ++k) {
                if (face.mIndices[k] >= mesh.mNumVertices) goto next_face;  // corrupt face: skip it
            }
            for (unsigned k = 0; k < 3; ++k) target.indices.push_back(base + face.mIndices[k]);
        next_face:;
        }
    }

    const aiScene& scene_;
    bool ifc_;
    std::vector<PartGeometry> parts_;
};

}  // namespace

std::optional<IfcNodeName> parseIfcNodeName(std::string_view nodeName) {
    if (nodeName.size() < 3 + 1 + 1 + kIfcGlobalIdLength || nodeName.substr(0, 3) != "Ifc") return std::nullopt;
    const std::size_t typeEnd = nodeName.find('_');
    const std::size_t idStart = nodeName.size() - kIfcGlobalIdLength;
    if (typeEnd == std::string_view::npos || typeEnd + 1 > idStart || nodeName[idStart - 1] != '_') {
        return std::nullopt;
    }
    const std::string_view id = nodeName.substr(idStart);
    if (!std::all_of(id.begin(), id.end(), isIfcGlobalIdChar)) return std::nullopt;
    IfcNodeName out;
    out.type = std::string(nodeName.substr(0, typeEnd));
    out.name = typeEnd + 1 < idStart - 1 ? std::string(nodeName.substr(typeEnd + 1, idStart - 1 - (typeEnd + 1))) : "";
    out.globalId = std::string(id);
    return out;
}

bool isMeshFile(const fs::path& file) {
    if (isIfcFile(file)) return true;
    const std::string ext = lowerExtension(file);
    return !ext.empty() && Assimp::Importer().IsExtensionSupported(ext);
}

std::vector<std::string> meshFileExtensions() {
    std::string list;  // "*.3ds;*.obj;..."
    Assimp::Importer().GetExtensionList(list);
    std::vector<std::string> out;
    for (std::size_t start = 0; start < list.size();) {
        std::size_t end = list.find(';', start);
        if (end == std::string::npos) end = list.size();
        std::string ext = list.substr(start, end - start);
        if (ext.starts_with('*')) ext.erase(0, 1);
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (ext.size() > 1 && ext[0] == '.' && std::find(out.begin(), out.end(), ext) == out.end()) out.push_back(ext);
        start = end + 1;
    }
    return out;
}

Mesh loadMesh(const fs::path& file, const MeshImportOptions& options) {
    if (readsInReaderProcess()) return detail::loadMeshInReader(file, options);
    // IFC goes through IFC++ (IFC2X3 and IFC4, openings cut, BIM semantics); IFC is always Z-up.
    if (isIfcFile(file)) return loadIfcModel(file, {.progress = options.progress}).mesh;
    return loadMeshThroughAssimp(file, options);
}

Mesh loadMeshThroughAssimp(const fs::path& file, const MeshImportOptions& options) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw FileError(file, "no such file");
    const std::string ext = lowerExtension(file);
    const bool ifc = ext == ".ifc";

    Assimp::Importer importer;
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, 30.0f);
    auto* progress = new AssimpProgress(options.progress);
    importer.SetProgressHandler(progress);  // the importer owns and deletes it
    reportProgress(options.progress, 0.0, "reading model");
    const aiScene* scene = importer.ReadFile(
        file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                           aiProcess_SortByPType | aiProcess_FindDegenerates | aiProcess_ValidateDataStructure);
    if (progress->cancelled()) throw Cancelled();
    if (!scene || !scene->mRootNode) {
        const std::string why = importer.GetErrorString();
        throw FileError(file, "cannot read model" + (why.empty() ? std::string() : ": " + why));
    }

    // Building coordinates are Z up. Assimp's IFC loader rotates IFC's Z-up into Y-up at the root;
    // undo that. glTF is Y-up by specification.
    // The IFC schema is always Z-up, so for IFC the option is not consulted.
    const UpAxis up = options.upAxis.value_or(ext == ".gltf" || ext == ".glb" ? UpAxis::Y : UpAxis::Z);
    const glm::dmat4 rootCorrection = (ifc || up == UpAxis::Y) ? yUpToZUp() : glm::dmat4(1.0);

    SceneWalker walker(*scene, ifc);
    walker.walk(*scene->mRootNode, rootCorrection, -1, "", "");
    reportProgress(options.progress, 0.95, "building parts");

    Mesh mesh;
    std::map<std::string, int> idUses;
    for (PartGeometry& g : walker.parts()) {
        if (g.indices.empty()) continue;
        if (mesh.positions.size() + g.positions.size() > std::numeric_limits<std::uint32_t>::max()) {
            throw FileError(file, "model has more than 4 billion vertices");
        }
        const auto base = static_cast<std::uint32_t>(mesh.positions.size());
        g.part.firstIndex = static_cast<std::uint32_t>(mesh.indices.size());
        g.part.indexCount = static_cast<std::uint32_t>(g.indices.size());
        // Ids must be unique even when a file repeats a node name.
        if (const int n = idUses[g.part.id]++; n > 0) g.part.id.append("#").append(std::to_string(n));
        mesh.positions.insert(mesh.positions.end(), g.positions.begin(), g.positions.end());
        mesh.normals.insert(mesh.normals.end(), g.normals.begin(), g.normals.end());
        mesh.colours.insert(mesh.colours.end(), g.colours.begin(), g.colours.end());
        for (std::uint32_t i : g.indices) mesh.indices.push_back(base + i);
        mesh.parts.push_back(std::move(g.part));
    }
    if (mesh.indices.empty()) throw FileError(file, "model contains no triangles");
    mesh.validate();
    reportProgress(options.progress, 1.0, "building parts");
    return mesh;
}

}  // namespace bauvox::importers
