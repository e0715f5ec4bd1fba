#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "bauvox/core/Camera.hpp"
#include "bauvox/core/Mesh.hpp"
#include "bauvox/core/RenderMode.hpp"
#include "bauvox/core/TransferFunction.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox {

/// Parameters of the accumulation mode.
struct AccumulationSettings {
    /// The transfer function sees scale * (integral of the value along the ray segment, in value x
    /// metres). Unit 1/m; a scale of 1/L shows the mean value over a path of L metres.
    double scale = 1.0;
    bool operator==(const AccumulationSettings&) const = default;
};

/// One volume layer of a scene: which data, where it sits, and how it is shown.
struct VolumeLayer {
    /// Display name, unique within the scene ("air velocity").
    std::string name;
    /// The volume file (absolute once read from a scene file; written relative to the scene).
    std::filesystem::path file;
    /// Grid, dataset or array within the file; empty means the file's first one.
    std::string grid;
    /// Which time step to show.
    std::size_t timeStep = 0;
    bool visible = true;
    RenderMode mode = RenderMode::Maximum;
    /// The data values mapped to the ends of the transfer function; nullopt means the volume's
    /// own value range.
    std::optional<std::array<double, 2>> valueRange;
    TransferFunction transferFunction = TransferFunction::preset("viridis");
    /// Applied after the file's own local -> building transform (the manual "Location"
    /// adjustment). Identity by default.
    glm::dmat4 transform{1.0};
    AccumulationSettings accumulation;

    bool operator==(const VolumeLayer&) const = default;
};

/// The building model of a scene.
struct ModelSettings {
    std::filesystem::path file;
    /// Parts not drawn: matched against each part's id, name or IFC type.
    std::vector<std::string> hiddenParts;
    bool operator==(const ModelSettings&) const = default;
};

/// One directional light (plus ambient) that lights the mesh and, in later modes, the volumes.
struct Light {
    /// Direction from the scene towards the light, building coordinates (need not be unit).
    glm::dvec3 direction{0.4, -0.5, 0.8};
    double ambient = 0.3;
    double diffuse = 0.7;
    /// When true the light sits at the camera and `direction` is ignored.
    bool headlight = false;
    bool operator==(const Light&) const = default;
};

/// Settings of the whole image.
struct RenderSettings {
    int width = 640;
    int height = 480;
    /// Distance between samples along a ray, building metres; 0 means half the smallest voxel
    /// spacing of the visible layers.
    double stepSize = 0.0;
    /// Colour where no mesh is hit, RGB in [0, 1].
    glm::dvec3 background{1.0, 1.0, 1.0};
    bool operator==(const RenderSettings&) const = default;
};

/// A scene: the building model, its volume layers, the camera, the light and the render
/// settings. Read from and written to JSON (docs/scene-format.md) by SceneJson.
struct Scene {
    std::string name;
    std::optional<ModelSettings> model;
    std::vector<VolumeLayer> volumes;
    /// nullopt: frame the model (or the volumes) automatically.
    std::optional<Camera> camera;
    Light light;
    RenderSettings render;

    bool operator==(const Scene&) const = default;
};

/// A scene with its files loaded: what the renderers draw. volumes[i] belongs to
/// scene.volumes[i]. Shared pointers to const because the viewer and the renderer share them.
struct SceneData {
    Scene scene;
    std::shared_ptr<const Mesh> mesh;
    std::vector<std::shared_ptr<const Volume>> volumes;
};

/// True if a mesh part matches a hidden-part pattern: equal to its id, name or IFC type.
bool partMatches(const MeshPart& part, const std::string& pattern) noexcept;

}  // namespace bauvox
